#include "solver/gas_control.hpp"

#include <algorithm>
#include <cmath>

namespace softlab {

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
  const BodySpec::Lung& l = body.spec.lung;
  s.inhaling = ((frame - 1) / l.frames_per_phase) % 2 == 0;
  const double dp = l.pressure_range / l.frames_per_phase;
  s.pressure = std::clamp(s.pressure + (s.inhaling ? dp : -dp), 0.0, l.pressure_range);
  const double c = s.inhaling ? l.c_inh : l.c_exh;
  s.target = l.a + l.b / (1.0 + std::exp(-(s.pressure - c) / l.d));
  const double v0 = static_cast<double>(body.rest_volume);
  const double cap = (s.inhaling ? l.n_inh : l.n_exh) * l.n_unit;
  const double n = std::max(body.spec.pressure_n, 1e-9 * std::max(cap, 1e-300));
  const double factor = std::clamp(s.target * v0 / std::max(volume, 1e-300), 0.5, 2.0);
  body.spec.pressure_n = std::min(n * factor, cap);
}

template void advance_lung<float>(SoftBody<float>&, LungState&, long long, double);
template void advance_lung<double>(SoftBody<double>&, LungState&, long long, double);

}  // namespace softlab
