#include "solver/body_collision.hpp"

#include "solver/parallel.hpp"

#include <algorithm>

namespace softlab {

template <class Real>
BodyCollision<Real>::BodyCollision(double distance, double restitution, std::string_view backend)
    : distance_(static_cast<Real>(distance)),
      restitution_(static_cast<Real>(restitution)),
      search_(neighbors::make_neighbor_search<Real>(backend)) {}

template <class Real>
std::size_t BodyCollision<Real>::resolve(std::vector<SoftBody<Real>>& bodies) {
  if (bodies.size() < 2) return 0;
  // Every body's points into one array, body by body in parallel (first_[b]: body b's first).
  first_.assign(bodies.size() + 1, 0);
  for (std::size_t b = 0; b < bodies.size(); ++b) first_[b + 1] = first_[b] + bodies[b].size();
  const std::size_t n = first_.back();
  x_.resize(n);
  v_.resize(n);
  mass_.resize(n);
  body_of_.resize(n);
  const auto each_body = [&](auto&& fn) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, bodies.size(), 16),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t b = r.begin(); b != r.end(); ++b) fn(b, bodies[b], first_[b]);
                      });
  };
  each_body([&](std::size_t b, const SoftBody<Real>& body, std::size_t at) {
    std::copy(body.x.begin(), body.x.end(), x_.begin() + at);
    std::copy(body.v.begin(), body.v.end(), v_.begin() + at);
    std::fill_n(mass_.begin() + at, body.size(), body.point_mass);
    std::fill_n(body_of_.begin() + at, body.size(), static_cast<Index>(b));
  });
  search_->build(x_, distance_);
  search_->query_all(lists_);
  dx_.assign(n, Vec3<Real>::Zero());
  dv_.assign(n, Vec3<Real>::Zero());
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
  each_body([&](std::size_t, SoftBody<Real>& body, std::size_t at) {
    for (std::size_t i = 0; i < body.size(); ++i) {
      body.x[i] += dx_[at + i];
      body.v[i] += dv_[at + i];
    }
  });
  pairs_ = touching;
  return touching;
}

template class BodyCollision<float>;
template class BodyCollision<double>;

}  // namespace softlab
