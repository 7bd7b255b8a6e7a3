// SPDX-License-Identifier: MIT
// The undulation measure (solver/measures/measures.hpp) on analytic shapes of an icosphere: nothing at
// rest or under a shift, a scaling or a stretch into an ellipsoid (degree <= 2 is removed);
// for a zonal wave R (1 + A P_l(cos theta)), the RMS A / sqrt(2l + 1) and the wavelength
// 2 pi R / (l + 1/2) between the wave's zero circles.
#include "solver/measures/measures.hpp"
#include "solver/mesh/generators.hpp"
#include "solver/world/make_body.hpp"
#include "test_util.hpp"

#include <cmath>
#include <numbers>

namespace softlab {
namespace {

double legendre(int l, double x) {
  double p0 = 1, p1 = x;
  if (l == 0) return p0;
  for (int k = 2; k <= l; ++k) {
    const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  return p1;
}

SoftBody<double> ball() {
  BodySpec spec;
  spec.weights = {1, 0, 0, 0};
  return make_soft_body<double>(spec, icosphere(5, 1.0), "brute");  // 10,242 points
}

TEST(Undulation, NoneAtRestNorUnderAShiftAScalingOrAStretch) {
  SoftBody<double> b = ball();
  EXPECT_EQ(undulation(b).amplitude, 0.0);
  EXPECT_EQ(undulation(b).wavelength, 0.0);
  const double eps = 0.01;
  for (auto& p : b.x) p = Vec3d(1.3 * (1 + eps) * p.x(), 1.3 * p.y(), 1.3 * (1 - eps) * p.z()) + Vec3d(2, -1, 5);
  // The stretch's r(u) is R (1 + eps (u_x^2 - u_z^2)) + O(eps^2): degree 2 but for eps^2.
  EXPECT_LT(undulation(b).amplitude, eps * eps);
}

TEST(Undulation, AZonalWaveHasItsAmplitudeAndWavelength) {
  const double amplitude = 0.02;
  double wavelength[2];
  int k = 0;
  for (const int l : {6, 12}) {
    SoftBody<double> b = ball();
    for (auto& p : b.x) p *= 1 + amplitude * legendre(l, p.y() / p.norm());
    const Undulation u = undulation(b);
    EXPECT_NEAR(u.amplitude, amplitude / std::sqrt(2 * l + 1), 0.01 * amplitude / std::sqrt(2 * l + 1)) << "l = " << l;
    const double want = 2 * std::numbers::pi / (l + 0.5);
    EXPECT_NEAR(u.wavelength, want, 0.05 * want) << "l = " << l;
    wavelength[k++] = u.wavelength;
  }
  EXPECT_NEAR(wavelength[1] / wavelength[0], 6.5 / 12.5, 0.05 * 6.5 / 12.5);
}

}  // namespace
}  // namespace softlab
