// SPDX-License-Identifier: MIT
#include "solver/forces/pressure_force.hpp"

#include "core/errors.hpp"
#include "solver/kernels/parallel.hpp"
#include "solver/kernels/point_simd.hpp"

#include <algorithm>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace softlab::inline solver {

namespace {

#if SOFTLAB_POINT_AVX512
// The corners of eight triangles, each loaded by Load (point_simd::load3 or load3_next).
template <__m256d (*Load)(const double*)>
void eight_triangles(const double* px, const Triangle* tris, __m256d (&r0)[8], __m256d (&r1)[8], __m256d (&r2)[8]) {
  for (int j = 0; j < 8; ++j) {
    r0[j] = Load(px + 3 * std::size_t{tris[j][0]});
    r1[j] = Load(px + 3 * std::size_t{tris[j][1]});
    r2[j] = Load(px + 3 * std::size_t{tris[j][2]});
  }
}

// triangle_pass' block in AVX-512, each lane the scalar loop's operations: eight triangles at a
// time with a coordinate per 512-bit vector, the rest with a point per 256-bit one. The dot
// product adds its products as Eigen's does, (x + y) + z. px holds `points` points; a block of
// eight triangles none of which has the last one loads each corner in one instruction
// (point_simd::load3_next).
template <bool Normals, bool Volume>
double triangle_block_simd(const double* px, std::size_t points, std::span<const Triangle> tris, double* pn,
                           std::size_t begin, std::size_t end) {
  using namespace point_simd;
  static_assert(sizeof(Triangle) == 3 * sizeof(unsigned));
  const auto last = static_cast<Index>(points - 1);
  double six_v = 0;
  std::size_t t = begin;
  for (; t + 8 <= end; t += 8) {  // eight triangles, one per lane
    __m256d r0[8], r1[8], r2[8];
    if (!any_is<24>(tris[t].data(), last))
      eight_triangles<load3_next>(px, &tris[t], r0, r1, r2);
    else
      eight_triangles<load3>(px, &tris[t], r0, r1, r2);
    __m512d p0x, p0y, p0z, p1x, p1y, p1z, p2x, p2y, p2z;
    transpose8x3(r0, p0x, p0y, p0z);
    transpose8x3(r1, p1x, p1y, p1z);
    transpose8x3(r2, p2x, p2y, p2z);
    // a × b as cross3 has it: (a_y b_z − a_z b_y, a_z b_x − a_x b_z, a_x b_y − a_y b_x).
    const auto cross = [](__m512d ax, __m512d ay, __m512d az, __m512d bx, __m512d by, __m512d bz, __m512d& cx,
                          __m512d& cy, __m512d& cz) {
      cx = _mm512_sub_pd(_mm512_mul_pd(ay, bz), _mm512_mul_pd(az, by));
      cy = _mm512_sub_pd(_mm512_mul_pd(az, bx), _mm512_mul_pd(ax, bz));
      cz = _mm512_sub_pd(_mm512_mul_pd(ax, by), _mm512_mul_pd(ay, bx));
    };
    if constexpr (Normals) {
      __m512d nx, ny, nz;
      cross(_mm512_sub_pd(p1x, p0x), _mm512_sub_pd(p1y, p0y), _mm512_sub_pd(p1z, p0z), _mm512_sub_pd(p2x, p0x),
            _mm512_sub_pd(p2y, p0y), _mm512_sub_pd(p2z, p0z), nx, ny, nz);
      store8x3(pn + 3 * t, nx, ny, nz);
    }
    if constexpr (Volume) {
      __m512d cx, cy, cz;
      cross(p1x, p1y, p1z, p2x, p2y, p2z, cx, cy, cz);
      alignas(64) double term[8];
      _mm512_store_pd(
          term, _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(p0x, cx), _mm512_mul_pd(p0y, cy)), _mm512_mul_pd(p0z, cz)));
      for (int j = 0; j < 8; ++j) six_v += term[j];  // in triangle order
    }
  }
  for (; t < end; ++t) {
    const Triangle& tri = tris[t];
    const __m256d p0 = load3(px + 3 * std::size_t{tri[0]});
    const __m256d p1 = load3(px + 3 * std::size_t{tri[1]});
    const __m256d p2 = load3(px + 3 * std::size_t{tri[2]});
    if constexpr (Normals) store3(pn + 3 * t, cross3(_mm256_sub_pd(p1, p0), _mm256_sub_pd(p2, p0)));
    if constexpr (Volume) {
      const __m256d prod = _mm256_mul_pd(p0, cross3(p1, p2));
      const __m128d xy = _mm256_castpd256_pd128(prod);
      six_v += _mm_cvtsd_f64(_mm_add_sd(_mm_add_sd(xy, _mm_unpackhi_pd(xy, xy)), _mm256_extractf128_pd(prod, 1)));
    }
  }
  return six_v;
}
#endif

// One pass over the triangles: each one's doubled area normal n_t = (p1 − p0) × (p2 − p0) into
// normal[t] when Normals, and 6V = Σ p0 · (p1 × p2) when Volume (the divergence theorem), summed
// over deterministic_sum's fixed split of the triangles, each block from zero in triangle order
// (bitwise the same for any thread count). The pressure force takes both from one read of the
// corners; enclosed_volume takes the sum alone.
template <class Real, bool Normals, bool Volume>
Real triangle_pass(std::span<const Vec3<Real>> x, std::span<const Triangle> tris, Vec3<Real>* normal) {
  const auto block = [&](std::size_t begin, std::size_t end) {
    Real six_v = 0;
    for (std::size_t t = begin; t < end; ++t) {
      const Triangle& tri = tris[t];
      const Vec3<Real>& p0 = x[tri[0]];
      const Vec3<Real>& p1 = x[tri[1]];
      const Vec3<Real>& p2 = x[tri[2]];
      if constexpr (Normals) normal[t] = (p1 - p0).cross(p2 - p0);
      if constexpr (Volume) six_v += p0.dot(p1.cross(p2));
    }
    return six_v;
  };
#if SOFTLAB_POINT_AVX512
  if constexpr (std::is_same_v<Real, double>)
    if (point_simd::enabled()) {
      const auto block_simd = [&](std::size_t begin, std::size_t end) {
        return triangle_block_simd<Normals, Volume>(scalars(x), x.size(), tris, reinterpret_cast<double*>(normal),
                                                    begin, end);
      };
      if constexpr (Volume) return pinned_block_sum(tris.size(), 0.0, block_simd);
      parallel_for_blocks(tris.size(), block_simd);
      return 0;
    }
#endif
  if constexpr (Volume) return pinned_block_sum(tris.size(), Real(0), block);
  parallel_for_blocks(tris.size(), block);
  return 0;
}

}  // namespace

template <class Real>
Real enclosed_volume(std::span<const Vec3<Real>> x, std::span<const Triangle> tris) {
  return triangle_pass<Real, false, true>(x, tris, nullptr) / Real(6);
}

template <class Real>
Real bounding_box_volume(std::span<const Vec3<Real>> x) {
  if (x.empty()) return 0;
  Vec3<Real> lo = x[0], hi = x[0];
  for (const auto& p : x) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec3<Real> e = hi - lo;
  return e.x() * e.y() * e.z();
}

namespace {

template <class Real>
Vec3<Real> centroid(std::span<const Vec3<Real>> x, const std::vector<Index>& loop) {
  Vec3<Real> g = Vec3<Real>::Zero();
  for (Index k : loop) g += x[k];
  return g / static_cast<Real>(loop.size());
}

// The body's volume from its triangles' (enclosed_volume), its caps added.
template <class Real>
Real body_volume_from(const SoftBody<Real>& body, std::span<const Vec3<Real>> x, Real triangles_volume) {
  Real six_v = Real(6) * triangles_volume;
  for (const auto& loop : body.caps()) {  // fan triangles (loop[k+1], loop[k], g)
    const Vec3<Real> g = centroid(x, loop);
    for (std::size_t k = 0; k < loop.size(); ++k) six_v += x[loop[(k + 1) % loop.size()]].dot(x[loop[k]].cross(g));
  }
  return six_v / Real(6);
}

}  // namespace

template <class Real>
Real body_volume(const SoftBody<Real>& body, std::span<const Vec3<Real>> x) {
  return body_volume_from(body, x, enclosed_volume<Real>(x, body.triangles()));
}

template <class Real>
Real pressure_volume(const SoftBody<Real>& body, std::span<const Vec3<Real>> x) {
  return body.spec().volume == VolumeMode::enclosed ? body_volume<Real>(body, x) : bounding_box_volume<Real>(x);
}

namespace {

// The caps of an open mesh (serial: a loop has few points): each fan triangle's corner forces
// on its two loop points, and its centroid corner's force shared by the whole loop.
template <class Real>
void add_cap_forces(const SoftBody<Real>& body, std::span<const Vec3<Real>> x, Real scale, std::span<Vec3<Real>> f) {
  for (const auto& loop : body.caps()) {
    const std::size_t m = loop.size();
    const Vec3<Real> g = centroid(x, loop);
    Vec3<Real> to_centroid = Vec3<Real>::Zero();
    for (std::size_t k = 0; k < m; ++k) {
      const Index a = loop[(k + 1) % m], b = loop[k];
      const Vec3<Real> an = scale * (x[b] - x[a]).cross(g - x[a]);
      f[a] += an;
      f[b] += an;
      to_centroid += an;
    }
    for (Index k : loop) f[k] += to_centroid / static_cast<Real>(m);
  }
}

#if SOFTLAB_POINT_AVX512
// PressureGather's block with a point per 256-bit vector, each lane the scalar loop's operations
// in its order; `normal` has a spare after its last.
void gather_block_simd(const Csr& incident, const Vec3d* normal, double scale, const Vec3d* plus, double* pf,
                       std::size_t begin, std::size_t end) {
  using namespace point_simd;
  const double* pn = normal->data();
  const __m256d s = _mm256_set1_pd(scale);
  const __m256d a = plus ? _mm256_setr_pd(plus->x(), plus->y(), plus->z(), 0.0) : _mm256_setzero_pd();
  const Index* offsets = incident.offsets.data();
  const Index* items = incident.items.data();
  for (std::size_t i = begin; i < end; ++i) {
    __m256d sum = _mm256_setzero_pd();
    for (Index k = offsets[i]; k < offsets[i + 1]; ++k)
      sum = _mm256_add_pd(sum, load3_padded(pn + 3 * std::size_t{items[k]}));
    double* fi = pf + 3 * i;
    // Loaded whole but at the block's last point, which may be another thread's block's first.
    const __m256d old = i + 1 < end ? load3_next(fi) : load3(fi);
    __m256d r = _mm256_add_pd(old, _mm256_mul_pd(s, sum));  // 3.57, weighted by γ (3.1)
    if (plus) r = _mm256_add_pd(r, a);
    store3(fi, r);
  }
}
#endif

template <class Real, bool Plus>
void gather_block(const Csr& incident, const Vec3<Real>* normal, Real scale, const Vec3<Real>& add,
                  std::span<Vec3<Real>> f, std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i) {
    Vec3<Real> sum = Vec3<Real>::Zero();
    for (Index t : incident.row(i)) sum += normal[t];
    f[i] += scale * sum;  // 3.57, weighted by γ (3.1)
    if constexpr (Plus) f[i] += add;
  }
}

// Each triangle's doubled area normal into body.triangle_normal and the volume from the same
// pass, checked; returns the gather that completes the force, its scale γ P c / 2.
template <class Real>
PressureGather<Real> triangles_then_gather(const SoftBody<Real>& body, std::span<const Vec3<Real>> x, Real weight,
                                           const std::optional<Vec3<Real>>& plus) {
  const std::vector<Triangle>& tris = body.triangles();
  std::vector<Vec3<Real>>& normal = body.triangle_normal;
  normal.resize(tris.size() + 1);  // one spare after the last: the gather reads four lanes
  const Real volume = body.spec().volume == VolumeMode::enclosed
                          ? body_volume_from(body, x, triangle_pass<Real, true, true>(x, tris, normal.data()) / Real(6))
                          : (triangle_pass<Real, true, false>(x, tris, normal.data()), bounding_box_volume<Real>(x));
  // Flat to rounding (a billionth of the rest volume) counts as flat: N/V would be noise.
  const Real flat = std::max(std::numeric_limits<Real>::min(), Real(1e-9) * std::abs(body.rest_volume()));
  if (!(volume > flat)) {
    std::ostringstream msg;
    msg << "body '" << body.spec().name
        << "': " << (body.spec().volume == VolumeMode::enclosed ? "enclosed" : "bounding-box") << " volume is "
        << volume << " m^3 (flat or inside-out body), so the gas pressure N/V is undefined";
    throw SimulationError(msg.str());
  }
  const Real p = static_cast<Real>(body.gas_n) / volume;  // P = N / V
  const Real corner = body.spec().area == AreaMode::third ? Real(1) / Real(3) : Real(1);
  // a_t n̂_t = ½ (p1 − p0) × (p2 − p0); the same expression for all three corners.
  return {&body.topology().point_triangles, normal.data(), weight * p * corner * Real(0.5), plus};
}

}  // namespace

template <class Real>
void PressureGather<Real>::operator()(std::span<Vec3<Real>> f, std::size_t begin, std::size_t end) const {
  if (!incident) return;
#if SOFTLAB_POINT_AVX512
  if constexpr (std::is_same_v<Real, double>)
    if (point_simd::enabled())
      return gather_block_simd(*incident, normal, scale, plus ? &*plus : nullptr, scalars(f), begin, end);
#endif
  if (plus)
    gather_block<Real, true>(*incident, normal, scale, *plus, f, begin, end);
  else
    gather_block<Real, false>(*incident, normal, scale, Vec3<Real>::Zero(), f, begin, end);
}

template <class Real>
PressureGather<Real> prepare_pressure_forces(const SoftBody<Real>& body, std::span<const Vec3<Real>> x, Real weight,
                                             const std::optional<Vec3<Real>>& plus) {
  if (!body.caps().empty())
    throw InternalError("prepare_pressure_forces: a body with caps adds its cap forces after the gather");
  return triangles_then_gather(body, x, weight, plus);
}

template <class Real>
void accumulate_pressure_forces(const SoftBody<Real>& body, std::span<const Vec3<Real>> x, Real weight,
                                std::span<Vec3<Real>> f, const std::optional<Vec3<Real>>& plus) {
  if (plus && !body.caps().empty())
    throw InternalError("accumulate_pressure_forces: a body with caps cannot add a constant in the gather");
  // Each triangle's doubled area normal once, then each point gathers its triangles' in its
  // incidence order (the sum of the per-corner evaluation this replaces, term for term). The
  // enclosed volume comes from the normals' pass.
  const PressureGather<Real> gather = triangles_then_gather(body, x, weight, plus);
  parallel_for_blocks(x.size(), [&](std::size_t begin, std::size_t end) { gather(f, begin, end); });
  add_cap_forces(body, x, gather.scale, f);
}

#define SOFTLAB_INSTANTIATE(Real)                                                                                 \
  template Real enclosed_volume<Real>(std::span<const Vec3<Real>>, std::span<const Triangle>);                    \
  template Real bounding_box_volume<Real>(std::span<const Vec3<Real>>);                                           \
  template Real pressure_volume<Real>(const SoftBody<Real>&, std::span<const Vec3<Real>>);                        \
  template Real body_volume<Real>(const SoftBody<Real>&, std::span<const Vec3<Real>>);                            \
  template void accumulate_pressure_forces<Real>(const SoftBody<Real>&, std::span<const Vec3<Real>>, Real,        \
                                                 std::span<Vec3<Real>>, const std::optional<Vec3<Real>>&);        \
  template struct PressureGather<Real>;                                                                           \
  template PressureGather<Real> prepare_pressure_forces<Real>(const SoftBody<Real>&, std::span<const Vec3<Real>>, \
                                                              Real, const std::optional<Vec3<Real>>&);
SOFTLAB_INSTANTIATE(float)
SOFTLAB_INSTANTIATE(double)
#undef SOFTLAB_INSTANTIATE

template <class Real>
void pressure_term(const TermCall<Real>& c) {
  ScopedTimer t(c.times, Phase::pressure);
  if (c.deferred)
    *c.deferred = prepare_pressure_forces<Real>(c.body, c.x, c.weight, c.plus);
  else
    accumulate_pressure_forces<Real>(c.body, c.x, c.weight, c.f, c.plus);
}

template void pressure_term<float>(const TermCall<float>&);
template void pressure_term<double>(const TermCall<double>&);

}  // namespace softlab::solver
