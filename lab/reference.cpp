// SPDX-License-Identifier: MIT
#include "lab/reference.hpp"

#include "lab/run_util.hpp"

#include <algorithm>
#include <map>
#include <ostream>

namespace softlab::lab {

const Reference& reference_for(const Case& c, bool quick, std::ostream& log) {
  static std::map<std::string, Reference> cache;
  const double dt = *std::min_element(c.dts.begin(), c.dts.end()) / (quick ? 8.0 : 64.0);
  const std::string key = c.name + "@" + std::to_string(dt) + "@" + std::to_string(c.duration);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  log << "  reference for " << c.name << ": rk4, dt = " << dt << " s, " << steps_for(c.duration, dt) << " steps ..."
      << std::flush;
  World<double> w = make_case_world<double>(c, "rk4", dt);
  const Outcome o = run_steps(w, steps_for(c.duration, dt));
  if (o.blew_up) throw SimulationError("the reference run of case '" + c.name + "' blew up: " + o.error);
  log << " " << o.seconds << " s\n";
  Reference& r = cache[key];
  r.dt = dt;
  r.positions = positions(w);
  r.seconds = o.seconds;
  return r;
}

}  // namespace softlab::lab
