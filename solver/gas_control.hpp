// Controls that set a body's gas amount N (eq. 3.57, P = N / V) over time.
//
// Breathing (seed 5.2, the game's space blobs): every `period` seconds N is re-drawn uniformly
// from [N_min, N_max]. The draw for period k of body b is a pure function of (seed, b, k)
// (SplitMix64), so a run is reproducible and independent of the thread count.
//
// Lungs (seed chapter 6). The seed gives a sigmoid pressure–volume curve and per-phase triples
// {+ΔP, c_inh, N_inh}, {−ΔP, c_exh, N_exh}, and says the volume follows the curve as a
// constraint, without the coupling. Ours, once per frame:
//   1. the respiratory pressure P moves by ±ΔP (ΔP = pressure_range / frames_per_phase):
//      up while inhaling, down while exhaling, the phases alternating every frames_per_phase;
//   2. the curve gives the target volume, relative to the rest volume V0:
//        V_t / V0 = a + b / (1 + e^{−(P − c)/d}),  c = c_inh or c_exh;
//   3. air flows: the gas amount becomes what fills V_t at the gas's present pressure,
//        N ← (N / V) · V_t           (isothermal ideal gas: N ∝ P V),
//      limited per frame to a factor in [1/2, 2], and capped by the phase's N_inh or N_exh
//      (seed units, times N_unit J): the largest amount of air the phase can move.
// So the lung tracks the curve while the cap allows it; during exhalation the small N_exh cap
// binds, and what volume is left is set by the springs (α) against the remaining gas (γ).
#pragma once

#include "solver/soft_body.hpp"

namespace softlab {

// N for body `body_index` at time t (breathing on), or the spec's N (off).
[[nodiscard]] double breathing_gas(const BodySpec::Breathing& b, std::size_t body_index, double t,
                                   double fallback);

struct LungState {
  double pressure = 0;  // P of the respiratory system
  double target = 1;    // V_t / V0 of the latest frame
  bool inhaling = true;
};

// Advances the lung of `body` by one frame (frame numbers from 1): updates P, the target and
// body.spec.pressure_n. `volume` is the body's present enclosed volume.
template <class Real>
void advance_lung(SoftBody<Real>& body, LungState& state, long long frame, double volume);

}  // namespace softlab
