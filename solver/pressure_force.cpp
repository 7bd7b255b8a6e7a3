#include "solver/pressure_force.hpp"

#include "solver/parallel.hpp"
#include "solver/simulation_error.hpp"

#include <algorithm>
#include <limits>

namespace softlab {

template <class Real>
Real enclosed_volume(std::span<const Vec3<Real>> x, std::span<const Triangle> tris) {
  const Real six_v = deterministic_sum(tris.size(), Real(0), [&](std::size_t t) {
    const Triangle& tri = tris[t];
    return x[tri[0]].dot(x[tri[1]].cross(x[tri[2]]));
  });
  return six_v / Real(6);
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

template <class Real>
Real pressure_volume(const SoftBody<Real>& body, std::span<const Vec3<Real>> x) {
  return body.spec.volume == VolumeMode::enclosed ? enclosed_volume<Real>(x, body.triangles)
                                                  : bounding_box_volume<Real>(x);
}

template <class Real>
void accumulate_pressure_forces(const SoftBody<Real>& body, std::span<const Vec3<Real>> x,
                                Real weight, std::span<Vec3<Real>> f) {
  const Real volume = pressure_volume(body, x);
  if (!(volume > std::numeric_limits<Real>::min()))
    throw SimulationError("body '" + body.spec.name + "': " +
                          (body.spec.volume == VolumeMode::enclosed ? "enclosed" : "bounding-box") +
                          " volume is " + std::to_string(volume) +
                          " (flat or inside-out body), so the gas pressure N/V is undefined");
  const Real p = static_cast<Real>(body.spec.pressure_n) / volume;            // P = N / V
  const Real corner = body.spec.area == AreaMode::third ? Real(1) / Real(3) : Real(1);
  // a_t n̂_t = ½ (p1 − p0) × (p2 − p0); the same expression for all three corners.
  const Real scale = weight * p * corner * Real(0.5);
  parallel_for_points(x.size(), [&](std::size_t i) {
    Vec3<Real> sum = Vec3<Real>::Zero();
    for (Index t : body.topology.point_triangles.row(i)) {
      const Triangle& tri = body.triangles[t];
      sum += (x[tri[1]] - x[tri[0]]).cross(x[tri[2]] - x[tri[0]]);
    }
    f[i] += scale * sum;  // 3.57, weighted by γ (3.1)
  });
}

#define SOFTLAB_INSTANTIATE(Real)                                                               \
  template Real enclosed_volume<Real>(std::span<const Vec3<Real>>, std::span<const Triangle>); \
  template Real bounding_box_volume<Real>(std::span<const Vec3<Real>>);                        \
  template Real pressure_volume<Real>(const SoftBody<Real>&, std::span<const Vec3<Real>>);     \
  template void accumulate_pressure_forces<Real>(const SoftBody<Real>&,                        \
                                                 std::span<const Vec3<Real>>, Real,            \
                                                 std::span<Vec3<Real>>);
SOFTLAB_INSTANTIATE(float)
SOFTLAB_INSTANTIATE(double)
#undef SOFTLAB_INSTANTIATE

}  // namespace softlab
