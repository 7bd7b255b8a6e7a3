#include "solver/spring_force.hpp"

#include "solver/parallel.hpp"

namespace softlab {

namespace {

// Force on the lower-index end a of spring e = (a, b).
template <class Real>
Vec3<Real> spring_force_on_lower(const SoftBody<Real>& body, std::size_t e,
                                 std::span<const Vec3<Real>> x, std::span<const Vec3<Real>> v,
                                 Real ks, Real kd, Real dt) {
  const auto [a, b] = body.topology.edges[e];
  const Vec3<Real> d = x[b] - x[a];
  const Real len = d.norm();
  Vec3<Real> force = Vec3<Real>::Zero();
  const Vec3<Real> dv = v[b] - v[a];
  if (len > Real(0)) {
    const Vec3<Real> dir = d / len;
    force = ks * (len - body.rest_length[e]) * dir;              // 3.50
    if (body.spec.damping == DampingForm::axial)
      force += kd * dv.dot(dir) * dir;                            // 2.4
  }
  // A zero-length spring has no direction: no spring force, only the isotropic damping.
  if (body.spec.damping == DampingForm::isotropic) force += kd * dt * dv;  // 3.51
  return force;
}

}  // namespace

template <class Real>
void accumulate_spring_forces(const SoftBody<Real>& body, std::span<const Vec3<Real>> x,
                              std::span<const Vec3<Real>> v, Real weight, Real dt,
                              std::span<Vec3<Real>> f) {
  const Real ks = static_cast<Real>(body.spec.ks), kd = static_cast<Real>(body.spec.kd);
  parallel_for_points(x.size(), [&](std::size_t i) {
    Vec3<Real> sum = Vec3<Real>::Zero();
    for (Index e : body.topology.point_edges.row(i)) {
      const Vec3<Real> fe = spring_force_on_lower(body, e, x, v, ks, kd, dt);
      if (body.topology.edges[e][0] == i) sum += fe;
      else sum -= fe;
    }
    f[i] += weight * sum;  // 3.49, weighted by α (3.1)
  });
}

template <class Real>
double spring_energy(const SoftBody<Real>& body, std::span<const Vec3<Real>> x) {
  const double ks = body.spec.ks;
  return deterministic_sum(body.topology.edges.size(), 0.0, [&](std::size_t e) {
    const auto [a, b] = body.topology.edges[e];
    const double stretch = static_cast<double>((x[b] - x[a]).norm() - body.rest_length[e]);
    return 0.5 * ks * stretch * stretch;
  });
}

template void accumulate_spring_forces<float>(const SoftBody<float>&, std::span<const Vec3<float>>, std::span<const Vec3<float>>, float, float, std::span<Vec3<float>>);
template void accumulate_spring_forces<double>(const SoftBody<double>&, std::span<const Vec3<double>>, std::span<const Vec3<double>>, double, double, std::span<Vec3<double>>);
template double spring_energy<float>(const SoftBody<float>&, std::span<const Vec3<float>>);
template double spring_energy<double>(const SoftBody<double>&, std::span<const Vec3<double>>);

}  // namespace softlab
