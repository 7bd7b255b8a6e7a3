// SPDX-License-Identifier: MIT
// A run's frames as a ParaView time series (--format vtp) and the viewer's index of them.
//
// The frames folder holds, for a run of B bodies:
//   frame_FFFFFF_bodyK.vtp  one per written frame and body: the body's surface, and per point
//                           velocity (m/s), contact (1 within kContactDistance of a collider's
//                           surface or inside it, else 0) and, where β > 0, the SPH density ρ
//                           (kg/m³, eq. 3.52) and pressure L (eq. 3.53) of the frame's last
//                           force evaluation (the start of its last step, as the solver holds them);
//                           with a force budget, force_body, force_fluid, force_volume,
//                           force_gravity and force_collision (N) where the body computes them;
//   run.pvd                 the collection: each file at its simulated time, body K as part K;
//                           rewritten after every frame, so a run that stops keeps its series;
//   colliders.vtp           the colliders as static surfaces (cell array `collider`: the index
//                           in the scene; a plane is a square around the bodies, a sphere an
//                           icosphere), when the scene has any;
//   run.json                what `softlab view` needs: scene, CSV, bodies, colliders, files.
// Positions and velocities are the run's own type (Float64 for double, Float32 for float).
#pragma once

#include "run/vtk_files.hpp"
#include "solver/world/force_budget.hpp"
#include "solver/world/world.hpp"

#include <filesystem>
#include <vector>

namespace softlab::inline run {

inline constexpr double kContactDistance = 1e-6;  // m

// `budget` (may be null): adds force_TERM (N, 3 components) for each term the body computes.
template <class Real>
[[nodiscard]] VtkPolyData body_frame(const World<Real>& world, std::size_t body,
                                     const ForceBudget<Real>* budget = nullptr);

// The scene's colliders as surfaces, planes as squares of side `plane_size` around `center`.
[[nodiscard]] VtkPolyData collider_surfaces(const Scene& scene, const Vec3d& center, double plane_size);

template <class Real>
class VtkSeries {
 public:
  // Writes colliders.vtp and run.json into `dir`; `csv` (may be empty) is named relative to it.
  VtkSeries(files::Folder dir, const World<Real>& world, const std::filesystem::path& csv, int every);
  void write(const World<Real>& world, long long frame, const ForceBudget<Real>* budget = nullptr);

 private:
  files::Folder dir_;
  std::vector<PvdEntry> entries_;
};

}  // namespace softlab::run
