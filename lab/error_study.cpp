// SPDX-License-Identifier: MIT
// Error against cost per integrator and time step (the Pareto front of each case).
#include "lab/cases.hpp"
#include "lab/reference.hpp"
#include "lab/run_util.hpp"
#include "lab/studies.hpp"
#include "run/csv.hpp"

#include <cstdio>
#include <ostream>

namespace softlab::lab {

namespace {

struct Variant {
  std::string kind;
  double cg_tolerance;  // backward Euler only
  [[nodiscard]] std::string label() const {
    if (kind != "backward_euler") return std::string(kind);
    char buf[48];
    std::snprintf(buf, sizeof buf, "backward_euler_cg%.0e", cg_tolerance);
    return buf;
  }
};

std::vector<Variant> variants(bool quick) {
  std::vector<Variant> v;
  for (const std::string& k : integrator_names()) {
    if (k != "backward_euler") {
      v.push_back({k, 0});
      continue;
    }
    for (double tol : quick ? std::vector<double>{1e-6} : std::vector<double>{1e-2, 1e-4, 1e-6, 1e-8})
      v.push_back({k, tol});
  }
  return v;
}

}  // namespace

void error_study(const StudyOptions& o, std::ostream& log) {
  for (const Case& c : error_cases(o.quick)) {
    log << "error: case " << c.name << " (" << c.duration << " s simulated)\n";
    const Reference& ref = reference_for(c, o.quick, log);
    CsvFile csv = study_csv(o.out / ("error_" + c.name + ".csv"), "error",
                            "case,integrator,cg_tolerance,dt,steps,status,rms_error_m,max_error_m,ms_per_step,"
                            "ms_per_simulated_second,steps_done,message",
                            {{"case", c.name},
                             {"duration_s", num(c.duration)},
                             {"reference", "rk4, dt = " + num(ref.dt) + " s"},
                             {"error", "distance to the reference positions at the end, over every point"}});
    for (const Variant& var : variants(o.quick)) {
      for (double dt : c.dts) {
        World<double> w = make_case_world<double>(c, var.kind, dt, var.cg_tolerance);
        const long long steps = steps_for(c.duration, dt);
        const Outcome out = run_steps(w, steps);
        PositionError err{std::nan(""), std::nan("")};
        if (!out.blew_up) err = position_error(positions(w), ref.positions);
        csv.row(join(c.name, var.label(), var.kind == "backward_euler" ? num(var.cg_tolerance) : "", num(dt),
                     std::to_string(steps), out.status(), num(err.rms), num(err.max), num(out.ms_per_advance()),
                     num(out.ms_per_advance() / dt), std::to_string(out.done), csv_quoted(out.error)));
        char line[160];
        std::snprintf(line, sizeof line, "  %-26s dt %-9.3g %-9s rms %-10.3g %.4f ms/step\n", var.label().c_str(), dt,
                      out.status().c_str(), err.rms, out.ms_per_advance());
        log << line << std::flush;
      }
    }
    log << "  -> " << csv.path().string() << "\n";
  }
}

}  // namespace softlab::lab
