// SPDX-License-Identifier: MIT
// float against double: the same cases, the same integrator and step, both precisions.
#include "lab/cases.hpp"
#include "lab/reference.hpp"
#include "lab/run_util.hpp"
#include "lab/studies.hpp"
#include "run/csv.hpp"

#include <cstdio>
#include <ostream>

namespace softlab::lab {

namespace {

// Best of `repeats` timed runs (the state of the last is kept in `positions_out`).
template <class Real>
Outcome timed(const Case& c, double dt, int repeats, std::vector<Vec3d>& positions_out) {
  Outcome best;
  for (int r = 0; r < repeats; ++r) {
    World<Real> w = make_case_world<Real>(c, "symplectic_euler", dt);
    const Outcome o = run_steps(w, steps_for(c.duration, dt));
    if (r == 0 || o.seconds < best.seconds) best = o;
    positions_out = positions(w);
  }
  return best;
}

}  // namespace

void precision_study(const StudyOptions& o, std::ostream& log) {
  const int repeats = o.quick ? 1 : 3;
  CsvFile csv = study_csv(o.out / "precision.csv", "precision",
                          "case,integrator,dt,precision,status,rms_error_m,max_error_m,float_minus_double_rms_m,"
                          "ms_per_step,speedup_over_double",
                          {{"timing", "best of " + std::to_string(repeats) + " runs, all cores"},
                           {"error", "against the double RK4 reference of the error study"}});
  log << "precision: symplectic Euler, float against double\n";
  for (const Case& c : error_cases(o.quick)) {
    const Reference& ref = reference_for(c, o.quick, log);
    std::vector<Vec3d> xd, xf;
    const Outcome d = timed<double>(c, c.default_dt, repeats, xd);
    const Outcome f = timed<float>(c, c.default_dt, repeats, xf);
    const auto row = [&](std::string_view precision, const Outcome& out, const std::vector<Vec3d>& x) {
      const PositionError e =
          out.blew_up ? PositionError{std::nan(""), std::nan("")} : position_error(x, ref.positions);
      const double vs_double = d.blew_up || out.blew_up ? std::nan("") : position_error(x, xd).rms;
      csv.row(join(c.name, "symplectic_euler", num(c.default_dt), std::string(precision), out.status(), num(e.rms),
                   num(e.max), num(vs_double), num(out.ms_per_advance()),
                   num(d.ms_per_advance() / out.ms_per_advance())));
      char line[200];
      std::snprintf(line, sizeof line, "  %-20s %-6s rms error %-10.3g vs double %-10.3g %.4f ms/step\n",
                    c.name.c_str(), std::string(precision).c_str(), e.rms, vs_double, out.ms_per_advance());
      log << line << std::flush;
    };
    row("double", d, xd);
    row("float", f, xf);
  }
  log << "  -> " << csv.path().string() << "\n";
}

}  // namespace softlab::lab
