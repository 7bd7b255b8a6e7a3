#include "solver/sph_force.hpp"

#include "solver/parallel.hpp"

#include <numbers>

namespace softlab {

template <class Real>
SphKernels<Real>::SphKernels(Real support) : h(support), h2(support * support) {
  const Real pi = std::numbers::pi_v<Real>;
  const Real h3 = h * h * h, h6 = h3 * h3, h9 = h6 * h3;
  poly6 = Real(315) / (Real(64) * pi * h9);
  spiky_grad = Real(45) / (pi * h6);
  visc_lap = Real(45) / (pi * h6);
}

template <class Real>
void find_sph_neighbors(SoftBody<Real>& body, std::span<const Vec3<Real>> x) {
  body.search->build(x, static_cast<Real>(body.spec.sph_h));
  body.search->query_all(body.neighbors);
}

template <class Real>
void compute_sph_density(SoftBody<Real>& body, std::span<const Vec3<Real>> x) {
  const SphKernels<Real> kern(static_cast<Real>(body.spec.sph_h));
  const Real m = body.point_mass, k = static_cast<Real>(body.spec.sph_k);
  body.density.resize(x.size());
  body.pressure.resize(x.size());
  parallel_for_points(x.size(), [&](std::size_t i) {
    Real rho = m * kern.w_poly6(Real(0));  // j = i
    for (Index j : body.neighbors.row(i)) rho += m * kern.w_poly6(neighbors::distance2(x[i], x[j]));
    body.density[i] = rho;                                     // 3.52
    body.pressure[i] = k * (rho - body.rest_density[i]);          // 3.53
  });
}

template <class Real>
void accumulate_sph_forces(const SoftBody<Real>& body, std::span<const Vec3<Real>> x,
                           std::span<const Vec3<Real>> v, Real weight, std::span<Vec3<Real>> f) {
  const SphKernels<Real> kern(static_cast<Real>(body.spec.sph_h));
  const Real m = body.point_mass, mu = static_cast<Real>(body.spec.sph_mu);
  const bool symmetric = body.spec.sph_form == SphPressureForm::symmetric;
  const auto& rho = body.density;
  const auto& L = body.pressure;
  parallel_for_points(x.size(), [&](std::size_t i) {
    Vec3<Real> fp = Vec3<Real>::Zero(), fv = Vec3<Real>::Zero();
    for (Index j : body.neighbors.row(i)) {
      const Vec3<Real> r = x[i] - x[j];
      const Real len = r.norm();
      const Real q = kern.h - len;
      if (len > Real(0)) {
        // ∇W_spiky(r) = −45/(π h⁶) (h − |r|)² r/|r|
        const Vec3<Real> grad = -kern.spiky_grad * q * q / len * r;
        const Real pl = symmetric ? L[i] + L[j] : L[i] - L[j];
        fp -= m * pl / (Real(2) * rho[j]) * grad;                       // 3.54
      }
      fv += mu * m / rho[j] * kern.visc_lap * q * (v[j] - v[i]);        // 3.55
    }
    f[i] += weight * (m / rho[i]) * (fp + fv);  // 3.56 as a force (m_i f_i / ρ_i), weighted by β (3.1)
  });
}

template struct SphKernels<float>;
template struct SphKernels<double>;
template void find_sph_neighbors<float>(SoftBody<float>&, std::span<const Vec3<float>>);
template void find_sph_neighbors<double>(SoftBody<double>&, std::span<const Vec3<double>>);
template void compute_sph_density<float>(SoftBody<float>&, std::span<const Vec3<float>>);
template void compute_sph_density<double>(SoftBody<double>&, std::span<const Vec3<double>>);
template void accumulate_sph_forces<float>(const SoftBody<float>&, std::span<const Vec3<float>>, std::span<const Vec3<float>>, float, std::span<Vec3<float>>);
template void accumulate_sph_forces<double>(const SoftBody<double>&, std::span<const Vec3<double>>, std::span<const Vec3<double>>, double, std::span<Vec3<double>>);

}  // namespace softlab
