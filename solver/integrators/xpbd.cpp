// SPDX-License-Identifier: MIT
#include "solver/integrators/xpbd.hpp"

#include "solver/kernels/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace softlab::inline solver {

std::vector<std::vector<Index>> colour_springs(std::size_t points, const std::vector<Edge>& edges) {
  // used[i]: bit c set when point i has a spring of colour c (64 colours; a point of degree d
  // needs at most 2d − 1, and meshes here have d ≤ 16); beyond that, a slow search.
  std::vector<std::uint64_t> used(points, 0);
  std::vector<std::vector<Index>> colours;
  std::vector<std::vector<Index>> overflow_of(points);  // colours ≥ 64 each point already has
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const auto [a, b] = edges[e];
    const std::uint64_t taken = used[a] | used[b];
    std::size_t c = 0;
    if (~taken != 0) {
      while (taken >> c & 1) ++c;
      used[a] |= std::uint64_t{1} << c;
      used[b] |= std::uint64_t{1} << c;
    } else {
      c = 64;
      const auto has = [&](Index p, std::size_t k) {
        return std::find(overflow_of[p].begin(), overflow_of[p].end(), Index(k)) != overflow_of[p].end();
      };
      while (has(a, c) || has(b, c)) ++c;
      overflow_of[a].push_back(Index(c));
      overflow_of[b].push_back(Index(c));
    }
    if (colours.size() <= c) colours.resize(c + 1);
    colours[c].push_back(static_cast<Index>(e));
  }
  return colours;
}

template <class Real>
void Xpbd<Real>::advance(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval) {
  using V3 = Vec3<Real>;
  const std::size_t n = body.size();
  const std::vector<Edge>& edges = body.topology().edges;
  if (coloured_ != body.shape.get()) {  // the springs in colour order, once per topology
    const std::vector<std::vector<Index>> colours = colour_springs(n, edges);
    order_.clear();
    colour_begin_.assign(1, 0);
    for (const std::vector<Index>& colour : colours) {
      for (Index e : colour) order_.push_back({edges[e][0], edges[e][1], e});
      colour_begin_.push_back(order_.size());
    }
    coloured_ = body.shape.get();
  }
  eval(body.x, body.v, body.f);  // everything but the springs
  const Real w = Real(1) / body.point_mass();
  p_.resize(n);
  parallel_for_points(n, [&](std::size_t i) {
    body.v[i] += dt * w * body.f[i];
    p_[i] = body.x[i] + dt * body.v[i];
  });

  const Real alpha = static_cast<Real>(body.spec().weights.alpha);
  const Real ks = alpha * static_cast<Real>(body.spec().ks);
  Real c = alpha * static_cast<Real>(body.spec().kd);
  if (body.spec().damping == DampingForm::isotropic) c *= dt;
  if (ks > Real(0)) {
    // Per spring in colour order: its rest length, its span at the start of the step (so that
    // ∇C·(p − x) = n̂·((p_b − p_a) − (x_b − x_a)) reads only the two moving ends) and λ. The
    // iterations then read these in sequence and the points at random.
    const std::size_t m = order_.size();
    span_.resize(m);
    rest_.resize(m);
    lambda_.assign(m, Real(0));
    parallel_for_blocks(m, [&](std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end; ++k) {
        span_[k] = body.x[order_[k].b] - body.x[order_[k].a];
        rest_[k] = body.rest_length()[order_[k].edge];
      }
    });
    const Real compliance = Real(1) / (ks * dt * dt);  // α̃
    const Real gamma = compliance * c * dt;            // α̃ dt² c / dt
    const Real denominator = (Real(1) + gamma) * (w + w) + compliance;
    for (int it = 0; it < iterations_; ++it)
      for (std::size_t colour = 0; colour + 1 < colour_begin_.size(); ++colour) {
        const std::size_t first = colour_begin_[colour];
        parallel_for_blocks(colour_begin_[colour + 1] - first, [&](std::size_t begin, std::size_t end) {
          for (std::size_t k = first + begin; k < first + end; ++k) {
            const Index a = order_[k].a, b = order_[k].b;
            const V3 d = p_[b] - p_[a];
            const Real len = d.norm();
            if (!(len > Real(0))) continue;  // no direction
            const V3 u = d / len;
            const Real constraint = len - rest_[k];
            const Real moved = u.dot(d - span_[k]);  // ∇C·(p − x)
            const Real dl = (-constraint - compliance * lambda_[k] - gamma * moved) / denominator;
            lambda_[k] += dl;
            p_[a] -= (w * dl) * u;
            p_[b] += (w * dl) * u;
          }
        });
      }
  }
  const Real inv_dt = Real(1) / dt;
  parallel_for_points(n, [&](std::size_t i) {
    body.v[i] = (p_[i] - body.x[i]) * inv_dt;
    body.x[i] = p_[i];
  });
}

template class Xpbd<float>;
template class Xpbd<double>;

}  // namespace softlab::solver
