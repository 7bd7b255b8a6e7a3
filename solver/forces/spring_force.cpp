// SPDX-License-Identifier: MIT
#include "solver/forces/spring_force.hpp"

#include "solver/kernels/parallel.hpp"
#include "solver/kernels/spring_gather.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <type_traits>

namespace softlab::inline solver {

namespace {

// What the per-spring kernel reads and writes: plain arrays of coordinates (x0 y0 z0 x1 ...).
template <class Real>
struct SpringArgs {
  Real ks, kd, kd_dt;
  const Index* ends;  // a0 b0 a1 b1 ...
  const Real* rest;   // l0 per spring
  const Real* x;
  const Real* v;
  std::size_t points;  // in x and v
  Real* out;           // each spring's force on its first end
};

// Springs [begin, end) in blocks, the scalar twin: first the endpoint differences of a block are
// gathered into small arrays (solver/kernels/spring_gather.hpp), then the arithmetic runs over those
// arrays, which the compiler vectorises (sqrt and division are correctly rounded in every lane,
// so each result is the one scalar code gives). The operations and their order are those of the
// vector expressions in the comments.
template <class Real, DampingForm Damping>
void springs_in_blocks(const SpringArgs<Real>& p, std::size_t begin, std::size_t end) {
  constexpr std::size_t kBlock = 256;  // 6 arrays of it: 12 KiB in double, inside L1
  alignas(64) Real dx[kBlock], dy[kBlock], dz[kBlock], dvx[kBlock], dvy[kBlock], dvz[kBlock];
  const Index* ab = p.ends;
  const Real* xs = p.x;
  const Real* vs = p.v;
  for (std::size_t e0 = begin; e0 < end; e0 += kBlock) {
    const std::size_t n = std::min(kBlock, end - e0);
    gather_differences_scalar(ab + 2 * e0, xs, vs, n, Differences<Real>{dx, dy, dz, dvx, dvy, dvz});
    const Real* __restrict rest = p.rest + e0;
    Real* __restrict fo = p.out + 3 * e0;
    for (std::size_t k = 0; k < n; ++k) {
      const Real len = std::sqrt(dx[k] * dx[k] + dy[k] * dy[k] + dz[k] * dz[k]);  // |d|
      // A zero-length spring has no direction: no spring force, only the isotropic damping.
      const bool has_dir = len > Real(0);
      const Real safe = has_dir ? len : Real(1);
      const Real ux = dx[k] / safe, uy = dy[k] / safe, uz = dz[k] / safe;  // d̂ = d / |d|
      const Real s = p.ks * (len - rest[k]);                               // 3.50: k_s (|d| − l0) d̂
      Real fx = s * ux, fy = s * uy, fz = s * uz;
      if constexpr (Damping == DampingForm::axial) {  // 2.4: k_d (Δv·d̂) d̂
        const Real c = p.kd * (dvx[k] * ux + dvy[k] * uy + dvz[k] * uz);
        fx += c * ux;
        fy += c * uy;
        fz += c * uz;
      }
      fx = has_dir ? fx : Real(0);
      fy = has_dir ? fy : Real(0);
      fz = has_dir ? fz : Real(0);
      if constexpr (Damping == DampingForm::isotropic) {  // 3.51: k_d dt Δv
        fx += p.kd_dt * dvx[k];
        fy += p.kd_dt * dvy[k];
        fz += p.kd_dt * dvz[k];
      }
      fo[3 * k] = fx;
      fo[3 * k + 1] = fy;
      fo[3 * k + 2] = fz;
    }
  }
}

#if SOFTLAB_POINT_AVX512
// springs_in_blocks for eight springs at a time, in registers: the endpoint differences of
// eight springs (eight_differences, solver/kernels/spring_gather.hpp) transposed to one vector per
// component, then the same operations in the same order, each lane a spring, stored as eight
// forces of three coordinates (point_simd::store8x3). A block of eight with an end at the last
// point loads every endpoint in two parts, so no load reads past the arrays. The springs left
// over after the last eight take springs_in_blocks.
template <DampingForm Damping>
void springs_simd(const SpringArgs<double>& p, std::size_t begin, std::size_t end) {
  using namespace point_simd;
  const __m512d ks = _mm512_set1_pd(p.ks), kd = _mm512_set1_pd(p.kd), kd_dt = _mm512_set1_pd(p.kd_dt);
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
  const auto last = static_cast<Index>(p.points - 1);
  std::size_t e = begin;
  for (; e + 8 <= end; e += 8) {
    const Index* ab = p.ends + 2 * e;
    __m256d dp[8], dv[8];
    if (!any_is<16>(ab, last))
      eight_differences<load3_next>(ab, p.x, p.v, dp, dv);
    else
      eight_differences<load3>(ab, p.x, p.v, dp, dv);
    __m512d dx, dy, dz, dvx, dvy, dvz;
    transpose8x3(dp, dx, dy, dz);
    transpose8x3(dv, dvx, dvy, dvz);
    const __m512d len = _mm512_sqrt_pd(
        _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz)));
    const __mmask8 has_dir = _mm512_cmp_pd_mask(len, zero, _CMP_GT_OQ);
    const __m512d safe = _mm512_mask_blend_pd(has_dir, one, len);
    const __m512d ux = _mm512_div_pd(dx, safe), uy = _mm512_div_pd(dy, safe), uz = _mm512_div_pd(dz, safe);
    const __m512d s = _mm512_mul_pd(ks, _mm512_sub_pd(len, _mm512_loadu_pd(p.rest + e)));  // 3.50
    __m512d fx = _mm512_mul_pd(s, ux), fy = _mm512_mul_pd(s, uy), fz = _mm512_mul_pd(s, uz);
    if constexpr (Damping == DampingForm::axial) {  // 2.4
      const __m512d c = _mm512_mul_pd(
          kd, _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dvx, ux), _mm512_mul_pd(dvy, uy)), _mm512_mul_pd(dvz, uz)));
      fx = _mm512_add_pd(fx, _mm512_mul_pd(c, ux));
      fy = _mm512_add_pd(fy, _mm512_mul_pd(c, uy));
      fz = _mm512_add_pd(fz, _mm512_mul_pd(c, uz));
    }
    fx = _mm512_maskz_mov_pd(has_dir, fx);
    fy = _mm512_maskz_mov_pd(has_dir, fy);
    fz = _mm512_maskz_mov_pd(has_dir, fz);
    if constexpr (Damping == DampingForm::isotropic) {  // 3.51
      fx = _mm512_add_pd(fx, _mm512_mul_pd(kd_dt, dvx));
      fy = _mm512_add_pd(fy, _mm512_mul_pd(kd_dt, dvy));
      fz = _mm512_add_pd(fz, _mm512_mul_pd(kd_dt, dvz));
    }
    store8x3(p.out + 3 * e, fx, fy, fz);
  }
  if (e < end) springs_in_blocks<double, Damping>(p, e, end);
}
#endif

// Each spring's force on its first end a, e = (a, b), into out[e].
template <class Real, DampingForm Damping>
void spring_forces_per_edge(const SoftBody<Real>& body, std::span<const Vec3<Real>> x, std::span<const Vec3<Real>> v,
                            Real dt, std::span<Vec3<Real>> out) {
  SpringArgs<Real> p;
  p.ks = static_cast<Real>(body.spec().ks);
  p.kd = static_cast<Real>(body.spec().kd);
  p.kd_dt = p.kd * dt;
  p.ends = scalars(std::span<const Edge>(body.topology().edges));
  p.rest = body.rest_length().data();
  p.x = scalars(x);
  p.v = scalars(v);
  p.points = x.size();
  p.out = scalars(out);
#if SOFTLAB_POINT_AVX512
  if constexpr (std::is_same_v<Real, double>)
    if (point_simd::enabled())
      return parallel_for_blocks(out.size(),
                                 [&p](std::size_t begin, std::size_t end) { springs_simd<Damping>(p, begin, end); });
#endif
  parallel_for_blocks(out.size(),
                      [&p](std::size_t begin, std::size_t end) { springs_in_blocks<Real, Damping>(p, begin, end); });
}

#if SOFTLAB_POINT_AVX512
// gather_spring_forces' loop (below) with a point per 256-bit vector, each lane the scalar
// loop's operations in its order. per_edge has a spare force after its last.
template <bool Overwrite, bool Plus>
void gather_spring_forces_simd(const Index* rows, const Index* items, const double* pe, double weight,
                               const Vec3d& plus, double* pf, std::size_t n) {
  using namespace point_simd;
  const __m256d w = _mm256_set1_pd(weight);
  const __m256d add = _mm256_setr_pd(plus.x(), plus.y(), plus.z(), 0.0);
  parallel_for_blocks(n, [=](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      __m256d sum = _mm256_setzero_pd();
      const Index* second = items + rows[2 * i];
      const Index* first = items + rows[2 * i + 1];
      const Index* last = items + rows[2 * i + 2];
      for (const Index* k = second; k != first; ++k) sum = _mm256_sub_pd(sum, load3_padded(pe + *k));
      for (const Index* k = first; k != last; ++k) sum = _mm256_add_pd(sum, load3_padded(pe + *k));
      double* fi = pf + 3 * i;
      // Loaded whole but at the block's last point, which may be another thread's block's first.
      const __m256d old = Overwrite ? _mm256_setzero_pd() : i + 1 < end ? load3_next(fi) : load3(fi);
      // 3.49, weighted by α (3.1)
      __m256d r = _mm256_add_pd(old, _mm256_mul_pd(w, sum));
      if constexpr (Plus) r = _mm256_add_pd(r, add);
      store3(fi, r);
    }
  });
}
#endif

// f[i] (+)= weight · Σ ±out[e] over point i's springs (BodyTopology::spring_gather: − where i is
// the spring's second end, + where it is its first), in the rows' order, then + plus when Plus
// (the caller's last term, added here instead of in a pass of its own). per_edge has a spare
// force after its last (the SIMD twin reads each as four lanes).
template <class Real, bool Overwrite, bool Plus>
void gather_spring_forces(const SoftBody<Real>& body, std::span<const Vec3<Real>> per_edge, Real weight,
                          const Vec3<Real>& plus, std::span<Vec3<Real>> f) {
  const Index* rows = body.shape->spring_gather.offsets.data();  // 2i: second ends, 2i + 1: first
  const Index* items = body.shape->spring_gather.items.data();   // 3e
  const Real* pe = scalars(per_edge);
  Real* pf = scalars(f);
#if SOFTLAB_POINT_AVX512
  if constexpr (std::is_same_v<Real, double>)
    if (point_simd::enabled())
      return gather_spring_forces_simd<Overwrite, Plus>(rows, items, pe, weight, plus, pf, f.size());
#endif
  parallel_for_blocks(f.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      Real sx = 0, sy = 0, sz = 0;
      for (Index k = rows[2 * i]; k < rows[2 * i + 1]; ++k) {
        const Real* c = pe + items[k];  // the spring's force
        sx -= c[0];
        sy -= c[1];
        sz -= c[2];
      }
      for (Index k = rows[2 * i + 1]; k < rows[2 * i + 2]; ++k) {
        const Real* c = pe + items[k];
        sx += c[0];
        sy += c[1];
        sz += c[2];
      }
      // 3.49, weighted by α (3.1). Overwriting adds to +0, as accumulating into zeros would.
      Real* fi = pf + 3 * i;
      fi[0] = (Overwrite ? Real(0) : fi[0]) + weight * sx;
      fi[1] = (Overwrite ? Real(0) : fi[1]) + weight * sy;
      fi[2] = (Overwrite ? Real(0) : fi[2]) + weight * sz;
      if constexpr (Plus) {
        fi[0] += plus.x();
        fi[1] += plus.y();
        fi[2] += plus.z();
      }
    }
  });
}

template <class Real, bool Overwrite>
void spring_forces(const SoftBody<Real>& body, std::span<const Vec3<Real>> x, std::span<const Vec3<Real>> v,
                   Real weight, Real dt, std::span<Vec3<Real>> f, const std::optional<Vec3<Real>>& plus) {
  // One spare force after the last: the gather reads each force as four lanes.
  body.edge_force.resize(body.topology().edges.size() + 1);
  const std::span<Vec3<Real>> per_edge = std::span(body.edge_force).first(body.topology().edges.size());
  if (body.spec().damping == DampingForm::axial)
    spring_forces_per_edge<Real, DampingForm::axial>(body, x, v, dt, per_edge);
  else
    spring_forces_per_edge<Real, DampingForm::isotropic>(body, x, v, dt, per_edge);
  if (plus)
    gather_spring_forces<Real, Overwrite, true>(body, per_edge, weight, *plus, f);
  else
    gather_spring_forces<Real, Overwrite, false>(body, per_edge, weight, Vec3<Real>::Zero(), f);
}

}  // namespace

template <class Real>
void accumulate_spring_forces(const SoftBody<Real>& body, std::span<const Vec3<Real>> x, std::span<const Vec3<Real>> v,
                              Real weight, Real dt, std::span<Vec3<Real>> f) {
  spring_forces<Real, false>(body, x, v, weight, dt, f, std::nullopt);
}

template <class Real>
void set_spring_forces(const SoftBody<Real>& body, std::span<const Vec3<Real>> x, std::span<const Vec3<Real>> v,
                       Real weight, Real dt, std::span<Vec3<Real>> f, const std::optional<Vec3<Real>>& plus) {
  spring_forces<Real, true>(body, x, v, weight, dt, f, plus);
}

template <class Real>
double spring_energy(const SoftBody<Real>& body, std::span<const Vec3<Real>> x) {
  const double ks = body.spec().ks;
  return deterministic_sum(body.topology().edges.size(), 0.0, [&](std::size_t e) {
    const auto [a, b] = body.topology().edges[e];
    const double stretch = static_cast<double>((x[b] - x[a]).norm() - body.rest_length()[e]);
    return 0.5 * ks * stretch * stretch;
  });
}

#define SOFTLAB_INSTANTIATE(Real)                                                                               \
  template void accumulate_spring_forces<Real>(const SoftBody<Real>&, std::span<const Vec3<Real>>,              \
                                               std::span<const Vec3<Real>>, Real, Real, std::span<Vec3<Real>>); \
  template void set_spring_forces<Real>(const SoftBody<Real>&, std::span<const Vec3<Real>>,                     \
                                        std::span<const Vec3<Real>>, Real, Real, std::span<Vec3<Real>>,         \
                                        const std::optional<Vec3<Real>>&);                                      \
  template double spring_energy<Real>(const SoftBody<Real>&, std::span<const Vec3<Real>>);
SOFTLAB_INSTANTIATE(float)
SOFTLAB_INSTANTIATE(double)
#undef SOFTLAB_INSTANTIATE

template <class Real>
void spring_term(const TermCall<Real>& c) {
  ScopedTimer t(c.times, Phase::spring);
  set_spring_forces<Real>(c.body, c.x, c.v, c.weight, c.dt, c.f, c.plus);
}

template void spring_term<float>(const TermCall<float>&);
template void spring_term<double>(const TermCall<double>&);

}  // namespace softlab::solver
