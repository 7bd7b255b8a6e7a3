// SPDX-License-Identifier: MIT
#include "solver/forces/sph_force.hpp"

#include "core/errors.hpp"
#include "solver/kernels/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace softlab::inline solver {

template <class Real>
void find_sph_neighbors(SoftBody<Real>& body, std::span<const Vec3<Real>> x, bool checked) {
  using Finiteness = typename neighbors::NeighborSearch<Real>::Finiteness;
  try {
    body.search->build(x, static_cast<Real>(body.spec().sph_h), checked ? Finiteness::known : Finiteness::check);
  } catch (const InputError& e) {  // a point gone to NaN or infinity within a step (an RK4 stage): a blow-up
    throw SimulationError("body '" + body.spec().name + "': SPH neighbour search: " + e.what());
  }
  body.search->query_all(body.neighbors);
}

template <class Real>
void compute_sph_density(SoftBody<Real>& body, std::span<const Vec3<Real>> x) {
  const SphKernels<Real> kern = body.sph();  // a copy: stores to the arrays cannot alias it
  const Real m = body.point_mass(), k = static_cast<Real>(body.spec().sph_k);
  body.density.resize(x.size());
  body.pressure.resize(x.size());
  parallel_for_points(x.size(), [&](std::size_t i) {
    Real rho = m * kern.w_poly6(Real(0));  // j = i
    for (Index j : body.neighbors.row(i)) rho += m * kern.w_poly6(neighbors::distance2(x[i], x[j]));
    body.density[i] = rho;                                  // 3.52
    body.pressure[i] = k * (rho - body.rest_density()[i]);  // 3.53
  });
}

namespace {

// One point's pair terms, a block of its neighbours at a time: the neighbours' data gathered one
// load at a time, the pair terms (a sqrt and three divisions each) computed vectorised over the
// block, then added to the sums in the list's order. Each term is the value the vector
// expressions in the comments give, and the sums see them in the same order.
template <class Real>
struct SphPairs {
  static constexpr std::size_t kBlock = 64;
  alignas(64) Real rx[kBlock], ry[kBlock], rz[kBlock], dvx[kBlock], dvy[kBlock], dvz[kBlock];
  alignas(64) Real rho_j[kBlock], l_j[kBlock];
  alignas(64) Real px[kBlock], py[kBlock], pz[kBlock], vx[kBlock], vy[kBlock], vz[kBlock];
};

template <class Real>
[[gnu::noinline, gnu::optimize("no-tree-vectorize")]] void gather_pairs(
    const Index* __restrict js, std::size_t n, const Real* __restrict x, const Real* __restrict v,
    const Real* __restrict rho, const Real* __restrict L, std::size_t i, SphPairs<Real>& p) {
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t j = js[k];
    p.rx[k] = x[3 * i] - x[3 * j];  // r = x_i − x_j
    p.ry[k] = x[3 * i + 1] - x[3 * j + 1];
    p.rz[k] = x[3 * i + 2] - x[3 * j + 2];
    p.dvx[k] = v[3 * j] - v[3 * i];  // v_j − v_i
    p.dvy[k] = v[3 * j + 1] - v[3 * i + 1];
    p.dvz[k] = v[3 * j + 2] - v[3 * i + 2];
    p.rho_j[k] = rho[j];
    p.l_j[k] = L[j];
  }
}

}  // namespace

template <class Real>
void accumulate_sph_forces(const SoftBody<Real>& body, std::span<const Vec3<Real>> x, std::span<const Vec3<Real>> v,
                           Real weight, std::span<Vec3<Real>> f) {
  const SphKernels<Real> kern = body.sph();  // a copy: stores to the arrays cannot alias it
  const Real m = body.point_mass(), mu = static_cast<Real>(body.spec().sph_mu);
  const Real sign = body.spec().sph_form == SphPressureForm::symmetric ? Real(1) : Real(-1);
  const Real* px = scalars(x);
  const Real* pv = scalars(v);
  const Real* rho = body.density.data();
  const Real* L = body.pressure.data();
  const Csr& lists = body.neighbors;
  parallel_for_blocks(x.size(), [&](std::size_t begin, std::size_t end) {
    SphPairs<Real> p;
    for (std::size_t i = begin; i < end; ++i) {
      Real fpx = 0, fpy = 0, fpz = 0, fvx = 0, fvy = 0, fvz = 0;
      const std::size_t count = lists.row_size(i);
      const Index* row = count > 0 ? lists.items.data() + lists.offsets[i] : nullptr;
      for (std::size_t k0 = 0; k0 < count; k0 += SphPairs<Real>::kBlock) {
        const std::size_t n = std::min(SphPairs<Real>::kBlock, count - k0);
        gather_pairs(row + k0, n, px, pv, rho, L, i, p);
        const Real li = L[i];
        for (std::size_t k = 0; k < n; ++k) {
          const Real len = std::sqrt(p.rx[k] * p.rx[k] + p.ry[k] * p.ry[k] + p.rz[k] * p.rz[k]);
          const Real q = kern.h - len;
          const bool apart = len > Real(0);
          // ∇W_spiky(r) = −45/(π h⁶) (h − |r|)² r/|r|
          const Real g = -kern.spiky_grad * q * q / (apart ? len : Real(1));
          const Real pl = li + sign * p.l_j[k];  // L_i + L_j, or L_i − L_j (the seed's form)
          const Real c = m * pl / (Real(2) * p.rho_j[k]);
          p.px[k] = apart ? c * (g * p.rx[k]) : Real(0);  // 3.54, none for coincident points
          p.py[k] = apart ? c * (g * p.ry[k]) : Real(0);
          p.pz[k] = apart ? c * (g * p.rz[k]) : Real(0);
          const Real s = mu * m / p.rho_j[k] * kern.visc_lap * q;  // 3.55
          p.vx[k] = s * p.dvx[k];
          p.vy[k] = s * p.dvy[k];
          p.vz[k] = s * p.dvz[k];
        }
        for (std::size_t k = 0; k < n; ++k) {
          fpx -= p.px[k];
          fpy -= p.py[k];
          fpz -= p.pz[k];
          fvx += p.vx[k];
          fvy += p.vy[k];
          fvz += p.vz[k];
        }
      }
      // 3.56 as a force (m_i f_i / ρ_i), weighted by β (3.1)
      const Real scale = weight * (m / rho[i]);
      Real* fi = scalars(f) + 3 * i;
      fi[0] += scale * (fpx + fvx);
      fi[1] += scale * (fpy + fvy);
      fi[2] += scale * (fpz + fvz);
    }
  });
}

template void find_sph_neighbors<float>(SoftBody<float>&, std::span<const Vec3<float>>, bool);
template void find_sph_neighbors<double>(SoftBody<double>&, std::span<const Vec3<double>>, bool);
template void compute_sph_density<float>(SoftBody<float>&, std::span<const Vec3<float>>);
template void compute_sph_density<double>(SoftBody<double>&, std::span<const Vec3<double>>);
template void accumulate_sph_forces<float>(const SoftBody<float>&, std::span<const Vec3<float>>,
                                           std::span<const Vec3<float>>, float, std::span<Vec3<float>>);
template void accumulate_sph_forces<double>(const SoftBody<double>&, std::span<const Vec3<double>>,
                                            std::span<const Vec3<double>>, double, std::span<Vec3<double>>);

template <class Real>
void sph_term(const TermCall<Real>& c) {
  {
    ScopedTimer t(c.times, Phase::neighbors);
    find_sph_neighbors(c.body, c.x, c.x_checked);
  }
  ScopedTimer t(c.times, Phase::sph);
  compute_sph_density(c.body, c.x);
  accumulate_sph_forces<Real>(c.body, c.x, c.v, c.weight, c.f);
}

template void sph_term<float>(const TermCall<float>&);
template void sph_term<double>(const TermCall<double>&);

}  // namespace softlab::solver
