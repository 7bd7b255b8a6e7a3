// SPDX-License-Identifier: MIT
#include "lab/cases.hpp"

#include "solver/forces/pressure_force.hpp"
#include "solver/forces/spring_force.hpp"
#include "solver/scene/scene.hpp"
#include "solver/world/make_body.hpp"

#include <cmath>
#include <numbers>

namespace softlab::lab {

std::vector<Case> error_cases(bool quick) {
  const auto pow2 = [](int k) { return std::ldexp(1.0, k); };
  std::vector<Case> cases;
  if (quick) {
    cases.push_back({"spring_chain", CaseKind::spring_chain, 0.125, {pow2(-7), pow2(-9)}, pow2(-9)});
    return cases;
  }
  // Steps 2^-7 … 2^-13 s (7.8 ms … 0.12 ms): the chain's explicit limit lies inside. 0.25 s:
  // the plucked chain is chaotic (nearby trajectories part at about e^(10 t)), so over a
  // second every first-order scheme's error saturates at the motion's own size.
  cases.push_back({"spring_chain",
                   CaseKind::spring_chain,
                   0.25,
                   {pow2(-7), pow2(-8), pow2(-9), pow2(-10), pow2(-11), pow2(-12), pow2(-13)},
                   pow2(-10)});
  cases.push_back({"pressurised_sphere",
                   CaseKind::pressurised_sphere,
                   0.5,
                   {pow2(-8), pow2(-9), pow2(-10), pow2(-11), pow2(-12), pow2(-13)},
                   pow2(-11)});
  // 0.1875 s: the sphere is still falling (its lowest point reaches the floor at about 0.3 s).
  cases.push_back({"falling_sphere",
                   CaseKind::falling_sphere,
                   0.1875,
                   {pow2(-8), pow2(-9), pow2(-10), pow2(-11), pow2(-12)},
                   pow2(-11)});
  return cases;
}

template <class Real>
World<Real> make_case_world(const Case& c, std::string integrator, double dt, double cg_tolerance) {
  Scene scene;
  switch (c.kind) {
    case CaseKind::falling_sphere:
      scene = load_scene("default");
      scene.backend = "grid";  // the trajectory is the same with every backend; grid is the fastest
      break;
    case CaseKind::pressurised_sphere:
      scene = one_body_scene(
          c.name.c_str(),
          blob_body(
              {.name = "sphere", .subdivisions = 3, .kd = 0.05, .pressure_n = 20, .weights = {1.0, 0.0, 1.0, 0.0}}));
      break;
    case CaseKind::spring_chain:
      scene.name = c.name;
      break;
  }
  scene.dt = dt;
  scene.integrator = integrator;
  scene.cg_tolerance = cg_tolerance;
  scene.cg_max_iterations = 1000;
  scene.max_speed = 1e3;
  if (c.kind != CaseKind::spring_chain) return World<Real>(scene);

  BodySpec b;
  b.name = "chain";
  b.mass = 0.1;  // 10 g per point
  b.ks = 100;
  b.kd = 0.02;
  b.weights = {1.0, 0.0, 0.0, 0.0};
  std::vector<Vec3d> pts;
  std::vector<Edge> springs;
  for (int i = 0; i < 10; ++i) {
    pts.emplace_back(0.1 * i, 0.0, 0.0);
    if (i > 0) springs.push_back({Index(i - 1), Index(i)});
  }
  std::vector<SoftBody<Real>> bodies;
  bodies.push_back(make_spring_body<Real>(b, pts, springs, "brute"));
  SoftBody<Real>& chain = bodies.back();
  for (int i = 0; i < 10; ++i) {  // stretched by 10 % along x and plucked sideways
    chain.x[i].x() = static_cast<Real>(0.11 * i);
    chain.v[i].y() = static_cast<Real>(0.5 * std::sin(std::numbers::pi * i / 9.0));
  }
  return World<Real>(scene, std::move(bodies));
}

template <class Real>
std::vector<Vec3d> positions(const World<Real>& w) {
  std::vector<Vec3d> out;
  for (const auto& b : w.bodies())
    for (const auto& p : b.in_user_order(b.x)) out.push_back(p.template cast<double>());
  return out;
}

PositionError position_error(const std::vector<Vec3d>& a, const std::vector<Vec3d>& b) {
  PositionError e;
  if (a.empty() || a.size() != b.size()) return e;
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = (a[i] - b[i]).norm();
    sum += d * d;
    e.max = std::max(e.max, d);
  }
  e.rms = std::sqrt(sum / static_cast<double>(a.size()));
  return e;
}

template <class Real>
double mechanical_energy(const World<Real>& w) {
  double e = 0;
  for (const auto& b : w.bodies()) {
    for (const auto& v : b.v) e += 0.5 * static_cast<double>(b.point_mass()) * static_cast<double>(v.squaredNorm());
    e += b.spec().weights.alpha * spring_energy<Real>(b, b.x);
    if (b.spec().weights.gamma > 0 && b.gas_n > 0 && !b.triangles().empty())
      e -= b.spec().weights.gamma * b.gas_n * std::log(static_cast<double>(enclosed_volume<Real>(b.x, b.triangles())));
  }
  return e;
}

#define SOFTLAB_INSTANTIATE(Real)                                                       \
  template World<Real> make_case_world<Real>(const Case&, std::string, double, double); \
  template std::vector<Vec3d> positions<Real>(const World<Real>&);                      \
  template double mechanical_energy<Real>(const World<Real>&);
SOFTLAB_INSTANTIATE(float)
SOFTLAB_INSTANTIATE(double)
#undef SOFTLAB_INSTANTIATE

}  // namespace softlab::lab
