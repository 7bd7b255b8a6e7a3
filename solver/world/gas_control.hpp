// SPDX-License-Identifier: MIT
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
//   3. the gas amount becomes the one whose ideal-gas pressure holds the body's springs at V_t:
//      scaling the rest shape by s stretches every spring by (s − 1) l0, and the energy
//      ½ α k_s (s − 1)² Σ l0² − N ln(s³ V0) is stationary where
//        N = α k_s Σ l0² s_t (s_t − 1) / 3,   s_t = ∛(V_t / V0),
//      times (V_t / V)², clamped to [1/4, 4], because a real lung is not a uniformly scaled
//      sphere (its flat face bulges first): the correction pulls the volume onto the curve;
//      approached at most N_inh or N_exh per frame (seed units, times N_unit joules): the
//      phase's air flow. Air rushes in (N_inh = 70k) and seeps out (N_exh = 100).
// The gas force is then weighted by γ as in eq. 3.1, so γ = 1 follows the curve (for a body
// that scales uniformly) and γ > 1 overshoots it; whether the lung is back at its starting
// volume when exhalation ends depends on how much air it must let out (α k_s) through the
// small exhalation flow, and on gravity (δ) and the rib cage.
#pragma once

#include "solver/model/soft_body.hpp"

namespace softlab::inline solver {

// N for body `body_index` at time t (breathing on), or the spec's N (off).
[[nodiscard]] double breathing_gas(const BodySpec::Breathing& b, std::size_t body_index, double t, double fallback);

struct LungState {
  double pressure = 0;  // P of the respiratory system
  double target = 1;    // V_t / V0 of the latest frame
  bool inhaling = true;
};

// Advances the lung of `body` by one frame (frame numbers from 1): updates P, the target and
// body.gas_n. `volume`: the body's enclosed volume now.
template <class Real>
void advance_lung(SoftBody<Real>& body, LungState& state, long long frame, double volume);

}  // namespace softlab::solver
