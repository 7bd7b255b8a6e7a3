// SPDX-License-Identifier: MIT
// Energy and volume drift of an undamped closed body over 100,000 steps, per integrator.
//
// The body: the 162-point icosphere (r = 0.5 m, 1 kg), k_s = 50 N/m, k_d = 0, gas pressure
// N = 2 J, no gravity, no collider, released at its rest shape with every point moving outward
// at 0.3 m/s and the whole body spinning at 1 rad/s about y. The forces then conserve
// E = Σ ½ m v² + α Σ ½ k_s (l − l0)² − γ N ln V (lab/cases.hpp); a scheme that conserves it
// keeps E, and the breathing body's mean volume, where they started.
#include "lab/cases.hpp"
#include "lab/run_util.hpp"
#include "lab/studies.hpp"
#include "run/csv.hpp"
#include "solver/forces/pressure_force.hpp"

#include <cmath>
#include <cstdio>
#include <ostream>

namespace softlab::lab {

namespace {

World<double> breathing_body(std::string kind, double dt) {
  Scene s = one_body_scene("drift", blob_body({.pressure_n = 2.0, .weights = {1.0, 0.0, 1.0, 0.0}}));
  s.dt = dt;
  s.integrator = kind;
  s.max_speed = 100.0;
  World<double> w(s);
  for (auto& body : w.bodies())
    for (std::size_t i = 0; i < body.size(); ++i) {
      const Vec3d& p = body.x[i];
      body.v[i] = 0.3 * p.normalized() + Vec3d(0, 1, 0).cross(p);
    }
  return w;
}

}  // namespace

void drift_study(const StudyOptions& o, std::ostream& log) {
  const double dt = 1e-3;
  const long long steps = o.quick ? 2000 : 100000;
  const long long every = o.quick ? 100 : 1000;
  const std::vector<std::pair<std::string, std::string>> context{
      {"body", "icosphere(2), 162 points, r = 0.5 m, 1 kg, ks = 50, kd = 0, N = 2, no gravity"},
      {"initial", "rest shape, 0.3 m/s outward, spinning 1 rad/s about y"},
      {"dt_s", num(dt)},
      {"energy", "kinetic + spring - gamma N ln V"}};
  CsvFile series =
      study_csv(o.out / "drift_series.csv", "drift",
                "integrator,step,time,energy,relative_energy_change,enclosed_volume,relative_volume", context);
  CsvFile summary =
      study_csv(o.out / "drift.csv", "drift",
                "integrator,dt,steps,status,steps_done,energy_start,energy_end,max_relative_energy_change,"
                "end_relative_energy_change,mean_volume_first_tenth,mean_volume_last_tenth,"
                "volume_drift,ms_per_step,message",
                context);
  log << "drift: " << steps << " steps of " << dt << " s, undamped breathing body\n";
  for (const std::string& kind : integrator_names()) {
    World<double> w = breathing_body(kind, dt);
    const auto& body = w.bodies()[0];
    const double e0 = mechanical_energy(w);
    const double v0 = body.rest_volume();
    double max_change = 0, e_end = e0;
    bool sampled = false;  // a run that blows up before the first sample has no energy to report
    double first_sum = 0, last_sum = 0;
    long long first_n = 0, last_n = 0;
    const long long tenth = steps / 10;
    series.row(join(std::string(kind), "0", "0", num(e0), "0", num(v0), "1"));
    const Outcome out = run_steps(w, steps, [&](long long s) {
      if (s % 10 != 0 && s % every != 0) return;
      const double v = enclosed_volume<double>(body.x, body.triangles());
      if (s <= tenth) first_sum += v, ++first_n;
      if (s > steps - tenth) last_sum += v, ++last_n;
      if (s % every != 0) return;
      const double e = mechanical_energy(w);
      e_end = e;
      sampled = true;
      max_change = std::max(max_change, std::abs(e - e0) / e0);
      series.row(
          join(std::string(kind), std::to_string(s), num(w.time()), num(e), num((e - e0) / e0), num(v), num(v / v0)));
    });
    const double first = first_n ? first_sum / double(first_n) : std::nan("");
    const double last = !out.blew_up && last_n ? last_sum / double(last_n) : std::nan("");
    summary.row(join(std::string(kind), num(dt), std::to_string(steps), out.status(), std::to_string(out.done), num(e0),
                     num(out.blew_up ? std::nan("") : e_end), num(sampled ? max_change : std::nan("")),
                     num(out.blew_up ? std::nan("") : (e_end - e0) / e0), num(first), num(last),
                     num((last - first) / first), num(out.ms_per_advance()), csv_quoted(out.error)));
    char line[200];
    std::snprintf(line, sizeof line,
                  "  %-20s %-9s after %lld steps: energy %+.3e (max |dE/E| %.3e), mean volume %+.3e\n",
                  std::string(kind).c_str(), out.status().c_str(), out.done, (e_end - e0) / e0, max_change,
                  (last - first) / first);
    log << line << std::flush;
  }
  log << "  -> " << summary.path().string() << ", " << series.path().string() << "\n";
}

}  // namespace softlab::lab
