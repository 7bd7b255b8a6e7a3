// SPDX-License-Identifier: MIT
#include "solver/world/gas_control.hpp"

#include <algorithm>
#include <cmath>

namespace softlab::inline solver {

namespace {

std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

double breathing_gas(const BodySpec::Breathing& b, std::size_t body_index, double t, double fallback) {
  if (!(b.period > 0)) return fallback;
  const auto k = static_cast<std::uint64_t>(std::floor(t / b.period));
  const std::uint64_t r = splitmix64(splitmix64(splitmix64(b.seed) ^ body_index) ^ k);
  const double u = static_cast<double>(r >> 11) * 0x1.0p-53;  // uniform in [0, 1)
  return b.n_min + (b.n_max - b.n_min) * u;
}

template <class Real>
void advance_lung(SoftBody<Real>& body, LungState& s, long long frame, double volume) {
  const BodySpec::Lung& l = body.spec().lung;
  s.inhaling = ((frame - 1) / l.frames_per_phase) % 2 == 0;
  const double dp = l.pressure_range / l.frames_per_phase;
  s.pressure = std::clamp(s.pressure + (s.inhaling ? dp : -dp), 0.0, l.pressure_range);
  const double c = s.inhaling ? l.c_inh : l.c_exh;
  s.target = l.a + l.b / (1.0 + std::exp(-(s.pressure - c) / l.d));
  double sum_l2 = 0;
  for (Real l0 : body.rest_length()) sum_l2 += static_cast<double>(l0) * static_cast<double>(l0);
  const double st = std::cbrt(std::max(s.target, 0.0));
  const double feedforward = body.spec().weights.alpha * body.spec().ks * sum_l2 * st * std::max(st - 1.0, 0.0) / 3.0;
  // The body is not a uniformly scaled sphere: correct by how far its volume is off the target.
  const double ratio = volume > 0 ? s.target * static_cast<double>(body.rest_volume()) / volume : 1.0;
  const double needed = feedforward * std::clamp(ratio * ratio, 0.25, 4.0);
  const double flow = (s.inhaling ? l.n_inh : l.n_exh) * l.n_unit;  // most N per frame
  const double n = body.gas_n;
  body.gas_n = std::clamp(needed, n - flow, n + flow);
}

template void advance_lung<float>(SoftBody<float>&, LungState&, long long, double);
template void advance_lung<double>(SoftBody<double>&, LungState&, long long, double);

}  // namespace softlab::solver
