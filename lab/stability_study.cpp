// SPDX-License-Identifier: MIT
// The largest stable time step against spring stiffness, per integrator.
//
// The body: the 162-point icosphere (the seed's space blob, r = 0.5 m, 1 kg) with springs,
// gas pressure and gravity, dropped 0.1 m onto a floor. A step is stable when 0.5 s of
// simulated time (at least 100 and at most 100,000 steps) pass without the blow-up detector firing (a NaN, or a
// point faster than 20 m/s; the fall reaches 1.4 m/s). The largest stable step is found by
// bisection on log(dt) between 1e-7 s and 0.1 s, assuming stability is monotone in dt; a step of
// 0.1 s that is stable is reported as "≥ 0.1".
#include "lab/cases.hpp"
#include "lab/run_util.hpp"
#include "lab/studies.hpp"
#include "run/csv.hpp"

#include <cmath>
#include <cstdio>
#include <ostream>

namespace softlab::lab {

namespace {

Scene blob_scene(double ks, std::string kind, double dt) {
  Scene s;  // with gravity, on a floor
  s.name = "stability";
  BodySpec b = blob_body({.ks = ks, .kd = 0.05, .pressure_n = 5.0, .weights = {1.0, 0.0, 1.0, 1.0}});
  b.translate = {0, 0.6, 0};
  s.bodies.push_back(b);
  ColliderSpec floor;
  floor.restitution = 0.2;
  floor.friction = 0.4;
  s.colliders.push_back(floor);
  s.dt = dt;
  s.integrator = kind;
  s.max_speed = 20.0;
  return s;
}

struct Trial {
  bool stable;
  long long steps;
};

Trial stable_at(double ks, std::string kind, double dt, double duration) {
  const long long steps = std::min<long long>(100000, std::max<long long>(100, std::llround(duration / dt)));
  World<double> w(blob_scene(ks, kind, dt));
  return {!run_steps(w, steps).blew_up, steps};
}

}  // namespace

void stability_study(const StudyOptions& o, std::ostream& log) {
  const double duration = o.quick ? 0.05 : 0.5;
  const int iterations = o.quick ? 4 : 10;  // 10 halvings of log(1e6): within 1.4 % of the limit
  std::vector<double> stiffness;
  if (o.quick)
    stiffness = {1e2, 1e6};
  else
    for (int e = 1; e <= 9; ++e) stiffness.push_back(std::pow(10.0, e));
  std::vector<std::string> kinds;
  for (const std::string& k : integrator_names())
    if (!o.quick || k == "symplectic_euler" || k == "backward_euler") kinds.push_back(k);

  CsvFile csv =
      study_csv(o.out / "stability.csv", "stability",
                "integrator,ks,max_stable_dt,capped,first_unstable_dt,trials,explicit_estimate_dt",
                {{"body", "icosphere(2), 162 points, r = 0.5 m, 1 kg, kd = 0.05, N = 5, gravity, floor"},
                 {"stable", "no blow-up in " + num(duration) +
                                " s simulated (at least 100, at most 100000 steps), max_speed 20 m/s"},
                 {"search", "bisection on log(dt) in [1e-7, 0.1] s, " + std::to_string(iterations) + " halvings"},
                 {"explicit_estimate_dt", "2 / sqrt(ks * max valence / point mass), the undamped explicit limit"}});
  log << "stability: largest stable dt (s) against k_s (N/m)\n";
  for (std::string kind : kinds) {
    for (double ks : stiffness) {
      const double lo_limit = 1e-7, hi_limit = 0.1;
      double lo = lo_limit, hi = hi_limit;
      int trials = 1;
      const bool capped = stable_at(ks, kind, hi_limit, duration).stable;
      if (!capped) {
        for (int it = 0; it < iterations; ++it, ++trials) {
          const double mid = std::sqrt(lo * hi);
          (stable_at(ks, kind, mid, duration).stable ? lo : hi) = mid;
        }
      }
      const double result = capped ? hi_limit : lo;
      // For reference: the explicit limit of the stiffest point, 2/ω with ω² = k·valence/m.
      const double estimate = 2.0 / std::sqrt(ks * 6.0 / (1.0 / 162.0));
      csv.row(join(std::string(kind), num(ks), num(result), capped ? "yes" : "no", capped ? "" : num(hi),
                   std::to_string(trials), num(estimate)));
      char line[128];
      std::snprintf(line, sizeof line, "  %-20s ks %-8.0e max stable dt %s%.3g\n", std::string(kind).c_str(), ks,
                    capped ? ">= " : "", result);
      log << line << std::flush;
    }
  }
  log << "  -> " << csv.path().string() << "\n";
}

}  // namespace softlab::lab
