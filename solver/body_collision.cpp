#include "solver/body_collision.hpp"

#include "solver/parallel.hpp"

namespace softlab {

template <class Real>
BodyCollision<Real>::BodyCollision(double distance, double restitution, std::string_view backend)
    : distance_(static_cast<Real>(distance)),
      restitution_(static_cast<Real>(restitution)),
      search_(neighbors::make_neighbor_search<Real>(backend)) {}

template <class Real>
std::size_t BodyCollision<Real>::resolve(std::vector<SoftBody<Real>>& bodies) {
  if (bodies.size() < 2) return 0;
  x_.clear();
  v_.clear();
  mass_.clear();
  body_of_.clear();
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    x_.insert(x_.end(), bodies[b].x.begin(), bodies[b].x.end());
    v_.insert(v_.end(), bodies[b].v.begin(), bodies[b].v.end());
    mass_.insert(mass_.end(), bodies[b].size(), bodies[b].point_mass);
    body_of_.insert(body_of_.end(), bodies[b].size(), Index(b));
  }
  const std::size_t n = x_.size();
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
  std::size_t k = 0;
  for (SoftBody<Real>& body : bodies) {
    for (std::size_t i = 0; i < body.size(); ++i, ++k) {
      body.x[i] += dx_[k];
      body.v[i] += dv_[k];
    }
  }
  pairs_ = touching;
  return touching;
}

template class BodyCollision<float>;
template class BodyCollision<double>;

}  // namespace softlab
