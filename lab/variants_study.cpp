// SPDX-License-Identifier: MIT
// The seed's variants (docs/design.md) against the consistent forms, each measured in the quantity it
// affects. One row per variant and quantity.
#include "lab/cases.hpp"
#include "lab/run_util.hpp"
#include "lab/studies.hpp"
#include "run/csv.hpp"
#include "solver/forces/force_terms.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <ostream>

namespace softlab::lab {

namespace {

double angular_momentum_y(const World<double>& w) {
  double l = 0;
  for (const auto& b : w.bodies())
    for (std::size_t i = 0; i < b.size(); ++i) l += b.point_mass() * b.x[i].cross(b.v[i]).y();
  return l;
}

// The pressurised sphere of the analytic test: icosphere(3), r = 0.1 m, k_s = 200, damped, no
// gravity, N chosen so that the consistent model settles at s = 1.1 times the rest size, where
//   s (s − 1) = 3 N / (k_s Σ l0²)
// (the stationary point of ½ k_s (s − 1)² Σ l0² − N ln(s³ V0)).
Scene pressurised(VolumeMode volume, AreaMode area) {
  BodySpec b = blob_body({.name = "sphere",
                          .subdivisions = 3,
                          .radius = 0.1,
                          .mass = 0.05,
                          .ks = 200,
                          .kd = 0.05,
                          .weights = {1.0, 0.0, 1.0, 0.0}});
  b.volume = volume;
  b.area = area;
  Scene s = one_body_scene("variants", b);
  s.integrator = "backward_euler";
  s.dt = 1e-3;
  World<double> probe(s);
  double sum_l2 = 0;
  for (double l : probe.bodies()[0].rest_length()) sum_l2 += l * l;
  s.bodies[0].pressure_n = 1.1 * 0.1 * 200 * sum_l2 / 3.0;
  return s;
}

// Equilibrium size factor s = ∛(V / V0) after `steps` steps (1.5 s settles it).
double equilibrium_scale(Scene s, long long steps) {
  World<double> w(s);
  auto& b = w.bodies()[0];
  (void)run_steps(w, steps);
  return std::cbrt(enclosed_volume<double>(b.x, b.triangles()) / b.rest_volume());
}

World<double> spinning(DampingForm form, bool spin) {
  BodySpec b = blob_body({.kd = 0.5});
  b.damping = form;
  Scene s = one_body_scene("damping", b);
  s.dt = 5e-4;
  World<double> w(s);
  for (auto& body : w.bodies())
    for (std::size_t i = 0; i < body.size(); ++i)
      body.v[i] = spin ? Vec3d(Vec3d(0, 2, 0).cross(body.x[i])) : Vec3d(0.3 * body.x[i].normalized());
  return w;
}

double internal_energy(const World<double>& w) {  // kinetic + spring
  const FrameStats s = w.stats();
  return s[Measure::kinetic_energy] + s[Measure::spring_energy];
}

// One row of the study: a variant's quantity under the consistent form and the seed's.
using Row = std::function<void(const std::string& variant, const std::string& quantity, const std::string& unit,
                               double consistent, double seed, const std::string& expected, const std::string& setup)>;

// SPH pressure: Müller's symmetric (L_i + L_j)/2 against the printed (L_i − L_j). A centrally
// symmetric body hides the difference, so the forces are compared on the default sphere
// after it has hit the floor and lost its symmetry: the net SPH force should be zero.
void sph_form_variant(const Row& row) {
  World<double> w(load_scene("default", std::vector<Override>{{"backend", "grid"}}));
  (void)run_steps(w, 800);  // 0.4 s: it has bounced off the floor
  auto& body = w.bodies()[0];
  const auto imbalance = [&](SphPressureForm form) {
    body.change_settings([form](BodySettings<double>& s) { s.spec.sph_form = form; });
    std::vector<Vec3d> f(body.size(), Vec3d::Zero());
    PhaseTimes unused;
    const ForceTermInfo& fluid = kForceTerms[term_index("fluid")];  // β F_fluid of eq. 3.1, at β = 1
    fluid.pass<double>()({body, body.x, body.v, f, 1.0, w.scene().dt, Vec3d::Zero(), std::nullopt, nullptr, unused});
    Vec3d sum = Vec3d::Zero();
    double total = 0;
    for (const auto& fi : f) sum += fi, total += fi.norm();
    return total > 0 ? sum.norm() / total : 0.0;
  };
  row("sph_pressure_form", "net SPH force / sum of |SPH forces|", "1", imbalance(SphPressureForm::symmetric),
      imbalance(SphPressureForm::seed_difference), "0 (internal forces cancel)",
      "default sphere after 800 steps (it has hit the floor)");
}

// volume: enclosed against bounding box; area: a third against the whole
void volume_variants(const StudyOptions& o, const Row& row) {
  const double analytic = 1.1;
  const long long steps = o.quick ? 200 : 1500;
  const double enclosed = equilibrium_scale(pressurised(VolumeMode::enclosed, AreaMode::third), steps);
  const double bbox = equilibrium_scale(pressurised(VolumeMode::bounding_box, AreaMode::third), steps);
  const double full = equilibrium_scale(pressurised(VolumeMode::enclosed, AreaMode::full), steps);
  const std::string setup =
      "icosphere(3), r = 0.1 m, ks = 200, N for s = 1.1, backward Euler " + num(1e-3 * double(steps)) + " s";
  row("volume_mode", "equilibrium size s = cbrt(V/V0)", "1", enclosed, bbox, num(analytic) + " (ideal-gas balance)",
      setup);
  row("pressure_area", "equilibrium size s = cbrt(V/V0)", "1", enclosed, full, num(analytic) + " (ideal-gas balance)",
      setup);
}

// damping: along the spring (eq. 2.4) against isotropic k_d h (v_j − v_i) (eq. 3.51)
void damping_variants(const StudyOptions& o, const Row& row) {
  const long long steps = o.quick ? 400 : 4000;
  World<double> a = spinning(DampingForm::axial, true), b = spinning(DampingForm::isotropic, true);
  const double la = angular_momentum_y(a), lb = angular_momentum_y(b);
  (void)run_steps(a, steps);
  (void)run_steps(b, steps);
  const std::string t = num(double(steps) * 5e-4);
  row("damping_form", "angular momentum kept after " + t + " s", "1", angular_momentum_y(a) / la,
      angular_momentum_y(b) / lb, "1 (damping must not brake a rigid spin)",
      "icosphere(2) spinning 2 rad/s, ks = 50, kd = 0.5, dt = 5e-4");
  World<double> c = spinning(DampingForm::axial, false), d = spinning(DampingForm::isotropic, false);
  const double ec = internal_energy(c), ed = internal_energy(d);
  (void)run_steps(c, steps);
  (void)run_steps(d, steps);
  row("damping_form", "breathing energy kept after " + t + " s", "1", internal_energy(c) / ec, internal_energy(d) / ed,
      "< 1 (vibration is damped)", "icosphere(2) breathing at 0.3 m/s, ks = 50, kd = 0.5, dt = 5e-4");
}

// colliders: the seed's point glass against the exact one (Table 5-1 A, wine glass)
void collider_variants(const StudyOptions& o, const Row& row) {
  const int frames = o.quick ? 800 : 1500;
  std::size_t leaked[2] = {0, 0}, inside[2] = {0, 0};
  for (int exact = 0; exact < 2; ++exact) {
    World<double> w(load_scene(
        "wine_glass", std::vector<Override>{{"case", "A"}, {"collider_mode", exact ? "triangles" : "points"}}));
    for (int f = 0; f < frames; ++f) {
      w.advance_frame();
      const FrameStats st = w.stats();
      leaked[exact] = std::max(leaked[exact], static_cast<std::size_t>(st[Measure::leaked]));
      inside[exact] = std::max(inside[exact], static_cast<std::size_t>(st[Measure::inside_walls]));
    }
  }
  const std::string setup = "wine_glass case A, " + std::to_string(frames) + " frames, 1,986 points";
  row("collider_mode", "most points leaked through the glass", "points", double(leaked[1]), double(leaked[0]),
      "0 (an exact solid lets nothing through)", setup);
  row("collider_mode", "most points inside the glass wall", "points", double(inside[1]), double(inside[0]), "0", setup);
}

}  // namespace

void variants_study(const StudyOptions& o, std::ostream& log) {
  CsvFile csv = study_csv(o.out / "variants.csv", "variants",
                          "variant,quantity,unit,consistent,seed,seed_minus_consistent,expected,setup");
  log << "variants: the seed's forms against the consistent ones\n";
  const Row row = [&](const std::string& variant, const std::string& quantity, const std::string& unit,
                      double consistent, double seed, const std::string& expected, const std::string& setup) {
    csv.row(join(variant, quantity, unit, num(consistent), num(seed), num(seed - consistent), csv_quoted(expected),
                 csv_quoted(setup)));
    char line[200];
    std::snprintf(line, sizeof line, "  %-22s %-34s consistent %-12.4g seed %-12.4g\n", variant.c_str(),
                  quantity.c_str(), consistent, seed);
    log << line << std::flush;
  };
  sph_form_variant(row);
  volume_variants(o, row);
  damping_variants(o, row);
  collider_variants(o, row);
  log << "  -> " << csv.path().string() << "\n";
}

}  // namespace softlab::lab
