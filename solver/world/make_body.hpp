// SPDX-License-Identifier: MIT
// Bodies made from a scene's specs: the mesh built and checked, the rest state measured with the
// force terms' own kernels (SPH rest densities, the fluid strength, the gas caps' volume). Above
// the forces, since it uses them; the body itself (solver/model/soft_body.hpp) is below them.
#pragma once

#include "solver/model/soft_body.hpp"

#include <string_view>
#include <vector>

namespace softlab::inline solver {

// Builds the mesh a MeshSource names (generator or file), then applies scale and translation.
[[nodiscard]] Mesh build_mesh(const MeshSource& source, double scale, const Vec3d& translate);

// Creates a body from its spec: builds the mesh, checks it, sets masses and rest lengths, and
// the rest density ρ0 of eq. 3.53. The seed calls ρ0 "the initial density"; when the scene gives
// no number we read that per point: ρ0_i is point i's own SPH density in the rest shape, so a
// body at rest feels no SPH pressure however unevenly its mesh samples the surface (a UV
// sphere's points crowd at the poles). A number in the scene is used for every point.
template <class Real>
[[nodiscard]] SoftBody<Real> make_soft_body(const BodySpec& spec, neighbors::BackendChoice backend,
                                            const neighbors::BackendOptions& options = {});

// Same, from a mesh already at hand (tests and tools).
template <class Real>
[[nodiscard]] SoftBody<Real> make_soft_body(const BodySpec& spec, const Mesh& mesh, neighbors::BackendChoice backend,
                                            const neighbors::BackendOptions& options = {});

// A body of points and springs without triangles (a chain, a pair): no gas pressure.
template <class Real>
[[nodiscard]] SoftBody<Real> make_spring_body(const BodySpec& spec, const std::vector<Vec3d>& points,
                                              std::vector<Edge> springs, neighbors::BackendChoice backend,
                                              const neighbors::BackendOptions& options = {});

}  // namespace softlab::solver
