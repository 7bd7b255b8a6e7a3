// SPDX-License-Identifier: MIT
// Volume control: internal ideal-gas pressure, eq. 3.57.
//
//   P = N / V,      F_v,i = Σ_{triangles t at i} c · P · a_t · n̂_t
//
// N is proportional to the number of molecules (nRT, in joules). V is the body's enclosed volume
// by the divergence theorem (default, consistent) or, as in the seed, the volume B of its
// axis-aligned bounding box this frame. c = 1/3 gives each corner a third of the triangle's
// force, which makes F the exact gradient of N ln V when V is the enclosed volume (Matyka &
// Ollila's pressure model); c = 1 is the seed's whole area on every corner.
#pragma once

#include "solver/forces/term_call.hpp"
#include "solver/model/soft_body.hpp"

#include <optional>
#include <span>

namespace softlab::inline solver {

// Volume enclosed by the triangles, Σ p0·(p1 × p2) / 6 (bitwise reproducible sum).
template <class Real>
[[nodiscard]] Real enclosed_volume(std::span<const Vec3<Real>> x, std::span<const Triangle> tris);

// Volume of the axis-aligned bounding box of x.
template <class Real>
[[nodiscard]] Real bounding_box_volume(std::span<const Vec3<Real>> x);

// The body's enclosed volume: its triangles plus, for an open mesh, the centroid fans that close
// its boundary loops (SoftBody::caps).
template <class Real>
[[nodiscard]] Real body_volume(const SoftBody<Real>& body, std::span<const Vec3<Real>> x);

// The volume the body's pressure uses (its spec chooses enclosed or bounding box).
template <class Real>
[[nodiscard]] Real pressure_volume(const SoftBody<Real>& body, std::span<const Vec3<Real>> x);

// f[i] += weight · F_v,i. Throws SimulationError when V <= 0 (a flat or inside-out body: P = N/V
// is undefined). With plus, f[i] += plus afterwards too, in the same pass over the points (a
// caller's last, constant term); a body with caps (open mesh) does not take one, as its cap
// forces come after the pass.
template <class Real>
void accumulate_pressure_forces(const SoftBody<Real>& body, std::span<const Vec3<Real>> x, Real weight,
                                std::span<Vec3<Real>> f, const std::optional<Vec3<Real>>& plus = std::nullopt);

// The per-point half of accumulate_pressure_forces, f[i] += scale · Σ_{t at i} n_t, then
// f[i] += plus if given: what it runs over all the points after its pass over the triangles,
// held for a caller that runs it block by block inside a pass of its own (the integration's,
// right before each block's update: the forces it completes are read from the core's cache).
template <class Real>
struct PressureGather {
  const Csr* incident = nullptr;       // each point's triangles; null: nothing to add
  const Vec3<Real>* normal = nullptr;  // each triangle's doubled area normal, a spare after the last
  Real scale = 0;                      // γ P c / 2
  std::optional<Vec3<Real>> plus;

  // Adds to f[i] for i in [begin, end); any split of the points gives the same bits.
  void operator()(std::span<Vec3<Real>> f, std::size_t begin, std::size_t end) const;
};

// accumulate_pressure_forces' pass over the triangles and its volume check, the same error
// included; returns the gather that completes it (valid until the body's triangle normals are
// next written). Throws InternalError for a body with caps, whose cap forces follow the gather.
template <class Real>
[[nodiscard]] PressureGather<Real> prepare_pressure_forces(const SoftBody<Real>& body, std::span<const Vec3<Real>> x,
                                                           Real weight,
                                                           const std::optional<Vec3<Real>>& plus = std::nullopt);

// The volume term of eq. 3.1 (solver/forces/force_terms.hpp): f += γ F_v (+ plus), the pressure
// phase; with c.deferred, only the pass over the triangles, its gather held there.
template <class Real>
void pressure_term(const TermCall<Real>& c);

}  // namespace softlab::solver
