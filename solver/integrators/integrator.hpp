// SPDX-License-Identifier: MIT
// Time integration behind one interface (seed eqs. 3.59–3.74, docs/design.md "Integration").
// Every scheme updates a body's velocities and positions over one step of length dt, asking
// `eval` for the composite force (3.1) at whatever states it needs.
#pragma once

#include "core/errors.hpp"
#include "solver/integrators/table.hpp"
#include "solver/kernels/parallel.hpp"
#include "solver/model/soft_body.hpp"

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

namespace softlab::inline solver {

template <class Real>
using ForceEval =
    std::function<void(std::span<const Vec3<Real>> x, std::span<const Vec3<Real>> v, std::span<Vec3<Real>> f)>;

// Work on the points [begin, end) of a body once the step has moved them (the world's colliders
// and state check): each point's own, so it may run in any split of the points.
using PointBlock = std::function<void(std::size_t begin, std::size_t end)>;

template <class Real>
class Integrator {
 public:
  virtual ~Integrator() = default;
  [[nodiscard]] virtual std::string_view name() const = 0;
  // Advances body.x and body.v by dt; leaves the force at the start of the step in body.f.
  virtual void advance(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval) = 0;
  // advance, then `then` over all the points. A scheme whose last pass updates each point on its
  // own runs `then` inside that pass, a chunk of points (kPassChunk) behind the update, and says so in
  // fuses_point_pass: one pass over the points and one fork and join instead of two, with the
  // same operations on every point in the same order. Otherwise `then` is a pass of its own.
  // Such a scheme evaluates the force once, and `finish`, when given, completes body.f on a
  // block of points after that evaluation and before the block's update (the caller's last
  // force term, left out of eval: see World::step). A scheme that does not fuse takes none.
  virtual void advance_then(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval, const PointBlock& then,
                            const PointBlock& finish) {
    if (finish)
      throw InternalError(std::string(name()) + ": only a scheme that fuses its point pass takes a finishing block");
    advance(body, dt, eval);
    parallel_for_blocks(body.size(), then);
  }
  [[nodiscard]] virtual bool fuses_point_pass() const { return false; }
  // Iterations of the latest step's solve (CG, constraint or local/global); 0 for explicit schemes.
  [[nodiscard]] virtual int last_iterations() const { return 0; }
  // Whether the spring term α·F_b (3.49, with its damping) is this scheme's own, as
  // constraints or an implicit solve: then `eval` leaves it out of the composite force.
  [[nodiscard]] virtual bool owns_springs() const { return false; }
};

// The base of a scheme whose last pass updates each point on its own (fuses_point_pass): its
// step is advance_then, and advance is the same with nothing to run behind the update.
template <class Real>
class FusedPointPass : public Integrator<Real> {
 public:
  void advance(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval) final {
    this->advance_then(body, dt, eval, {}, {});
  }
  [[nodiscard]] bool fuses_point_pass() const final { return true; }
};

template <class Real>
[[nodiscard]] std::unique_ptr<Integrator<Real>> make_integrator(std::string_view name,
                                                                const IntegratorSettings& settings = {});

// The effective spring stiffness the implicit schemes use: α·k_s (the spring force is weighted
// by α in eq. 3.1).
template <class Real>
[[nodiscard]] inline Real effective_stiffness(const SoftBody<Real>& body) {
  return static_cast<Real>(body.spec().weights.alpha * body.spec().ks);
}

}  // namespace softlab::solver
