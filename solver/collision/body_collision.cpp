// SPDX-License-Identifier: MIT
#include "solver/collision/body_collision.hpp"

#include "solver/kernels/parallel.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <sstream>

namespace softlab::inline solver {

template <class Real>
BodyCollision<Real>::BodyCollision(double distance, double restitution, neighbors::BackendChoice backend)
    : distance_(static_cast<Real>(distance)),
      restitution_(static_cast<Real>(restitution)),
      search_(backend->make<Real>({})) {}

template <class Real>
Real BodyCollision<Real>::find_partners(const std::vector<SoftBody<Real>>& bodies) {
  const std::size_t nb = bodies.size();
  using V3 = Vec3<Real>;
  lo_.resize(nb);
  hi_.resize(nb);
  parallel_for_bodies(nb, [&](std::size_t b) {
    V3 lo = V3::Constant(std::numeric_limits<Real>::infinity()), hi = -lo;
    for (const V3& p : bodies[b].x) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    lo_[b] = lo;
    hi_[b] = hi;
  });
  // Boxes grow by the contact distance, and by a margin over the rounding of a coordinate
  // difference, so that no pair the search would find is left out.
  Real scale = 0;
  order_.clear();
  for (std::size_t b = 0; b < nb; ++b)
    if (!bodies[b].x.empty()) {
      order_.push_back(static_cast<Index>(b));
      scale = std::max({scale, lo_[b].cwiseAbs().maxCoeff(), hi_[b].cwiseAbs().maxCoeff()});
    }
  const Real pad = distance_ * Real(1.001) + Real(16) * std::numeric_limits<Real>::epsilon() * scale;
  // Sweep and prune along x: each body against those whose boxes start before its own ends.
  std::stable_sort(order_.begin(), order_.end(), [&](Index a, Index b) { return lo_[a].x() < lo_[b].x(); });
  overlaps_.clear();
  for (std::size_t k = 0; k < order_.size(); ++k) {
    const Index a = order_[k];
    for (std::size_t l = k + 1; l < order_.size() && lo_[order_[l]].x() <= hi_[a].x() + pad; ++l) {
      const Index b = order_[l];
      if (lo_[b].y() <= hi_[a].y() + pad && lo_[a].y() <= hi_[b].y() + pad && lo_[b].z() <= hi_[a].z() + pad &&
          lo_[a].z() <= hi_[b].z() + pad) {
        overlaps_.emplace_back(a, b);
        overlaps_.emplace_back(b, a);
      }
    }
  }
  std::sort(overlaps_.begin(), overlaps_.end());
  partner_start_.assign(nb + 1, 0);
  partners_.resize(overlaps_.size());
  for (std::size_t k = 0; k < overlaps_.size(); ++k) {
    ++partner_start_[overlaps_[k].first + 1];
    partners_[k] = overlaps_[k].second;
  }
  std::partial_sum(partner_start_.begin(), partner_start_.end(), partner_start_.begin());
  return pad;
}

template <class Real>
void BodyCollision<Real>::broad_phase(const std::vector<SoftBody<Real>>& bodies) {
  using V3 = Vec3<Real>;
  const std::size_t nb = bodies.size();
  const Real pad = find_partners(bodies);
  // Each body's points inside a partner's grown box are kept: first marked, then copied to
  // their places in the kept array (bodies in order, each body's points in order).
  all_first_.assign(nb + 1, 0);
  for (std::size_t b = 0; b < nb; ++b) all_first_[b + 1] = all_first_[b] + bodies[b].size();
  kept_.resize(all_first_.back());
  first_.assign(nb + 1, 0);
  parallel_for_bodies(nb, [&](std::size_t b) {
    std::size_t count = 0;
    std::uint8_t* kept = kept_.data() + all_first_[b];
    const auto& x = bodies[b].x;
    for (std::size_t i = 0; i < x.size(); ++i) {
      bool near = false;
      for (std::size_t k = partner_start_[b]; k < partner_start_[b + 1] && !near; ++k) {
        const V3 lo = lo_[partners_[k]].array() - pad, hi = hi_[partners_[k]].array() + pad;
        near = (x[i].array() >= lo.array()).all() && (x[i].array() <= hi.array()).all();
      }
      kept[i] = near;
      count += near;
    }
    first_[b + 1] = count;
  });
  std::partial_sum(first_.begin(), first_.end(), first_.begin());
  const std::size_t n = first_.back();
  x_.resize(n);
  v_.resize(n);
  mass_.resize(n);
  body_of_.resize(n);
  point_of_.resize(n);
  parallel_for_bodies(nb, [&](std::size_t b) {
    const SoftBody<Real>& body = bodies[b];
    const std::uint8_t* kept = kept_.data() + all_first_[b];
    std::size_t at = first_[b];
    for (std::size_t i = 0; i < body.size(); ++i) {
      if (!kept[i]) continue;
      x_[at] = body.x[i];
      v_[at] = body.v[i];
      mass_[at] = body.point_mass();
      body_of_[at] = static_cast<Index>(b);
      point_of_[at] = static_cast<Index>(i);
      ++at;
    }
  });
}

template <class Real>
std::size_t BodyCollision<Real>::resolve(std::vector<SoftBody<Real>>& bodies) {
  pairs_ = 0;
  if (bodies.size() < 2) return 0;
  broad_phase(bodies);
  const std::size_t n = x_.size();
  if (n == 0) return 0;
  search_->build(x_, distance_);
  search_->query_all(lists_);
  dx_.resize(n);
  dv_.resize(n);
  const std::size_t touching = deterministic_sum(n, std::size_t(0), [&](std::size_t i) -> std::size_t {
    Vec3<Real> dx = Vec3<Real>::Zero(), dv = Vec3<Real>::Zero();
    bool contact = false;
    for (Index j : lists_.row(i)) {
      if (body_of_[j] == body_of_[i]) continue;
      const Vec3<Real> d = x_[i] - x_[j];
      const Real len = d.norm();
      if (!(len < distance_)) continue;
      contact = true;
      const Vec3<Real> nrm = len > Real(0) ? Vec3<Real>(d / len) : Vec3<Real>::UnitY();
      const Real w = mass_[j] / (mass_[i] + mass_[j]);
      dx += w * (distance_ - len) * nrm;
      const Real vn = (v_[i] - v_[j]).dot(nrm);
      if (vn < Real(0)) dv -= w * (Real(1) + restitution_) * vn * nrm;
    }
    dx_[i] = dx;
    dv_[i] = dv;
    return contact ? 1 : 0;
  });
  // Each kept point is one point of one body: no two write the same place.
  parallel_for_points(n, [&](std::size_t k) {
    SoftBody<Real>& body = bodies[body_of_[k]];
    body.x[point_of_[k]] += dx_[k];
    body.v[point_of_[k]] += dv_[k];
  });
  pairs_ = touching;
  return touching;
}

template <class Real>
void BodyCollision<Real>::check_apart(const std::vector<SoftBody<Real>>& bodies) {
  if (bodies.size() < 2) return;
  broad_phase(bodies);
  if (x_.empty()) return;
  search_->build(x_, distance_);
  search_->query_all(lists_);
  for (std::size_t i = 0; i < x_.size(); ++i)
    for (Index j : lists_.row(i)) {
      const Real len = (x_[i] - x_[j]).norm();
      if (body_of_[j] == body_of_[i] || !(len < distance_)) continue;
      const SoftBody<Real>&a = bodies[body_of_[i]], &b = bodies[body_of_[j]];
      std::ostringstream msg;
      msg << "bodies '" << a.spec().name << "' and '" << b.spec().name << "' start in contact: point "
          << a.user_point(point_of_[i]) << " of '" << a.spec().name << "' is " << len << " m from point "
          << b.user_point(point_of_[j]) << " of '" << b.spec().name << "', closer than contact_distance " << distance_
          << " m; move them apart (translate, spacing) or set contact_distance = 0";
      throw InputError(msg.str());
    }
}

template class BodyCollision<float>;
template class BodyCollision<double>;

}  // namespace softlab::solver
