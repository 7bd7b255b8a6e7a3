// SPDX-License-Identifier: MIT
// Whole-scene measures of one instant (sums over bodies), as one list: the CSV's columns, the
// sweep's summary and `softlab list --columns` are generated from kMeasures.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

namespace softlab::inline solver {

enum class Measure {
  time,
  kinetic_energy,
  spring_energy,
  enclosed_volume,
  bbox_volume,
  com_x,
  com_y,
  com_z,
  lowest_y,
  contacts,
  roughness,
  inside_walls,
  leaked,
  gas_N,
  target_volume,
  shape_change,
  undulation,
  wavelength,
  solver_iterations,
};
inline constexpr std::size_t kMeasureCount = 19;

// How a measure is printed: %.9g, %.6g, or a count.
enum class Format { g9, g6, count };

struct MeasureInfo {
  std::string_view name;
  Format format;
  std::string_view doc;
};

// In Measure order.
inline constexpr std::array<MeasureInfo, kMeasureCount> kMeasures{{
    {"time", Format::g9, "simulated time, s"},
    {"kinetic_energy", Format::g9, "sum of 1/2 m v^2, J"},
    {"spring_energy", Format::g9, "sum of 1/2 k_s (l - l0)^2, J"},
    {"enclosed_volume", Format::g9, "divergence-theorem volume summed over bodies (open meshes with their caps), m^3"},
    {"bbox_volume", Format::g9, "bounding-box volume summed over bodies, m^3"},
    {"com_x", Format::g9, "centre of mass, m"},
    {"com_y", Format::g9, "centre of mass, m"},
    {"com_z", Format::g9, "centre of mass, m"},
    {"lowest_y", Format::g9, "smallest y of any point (y is up), m"},
    {"contacts", Format::count, "points touching a collider or another body in the last step"},
    {"roughness", Format::g6,
     "spread of each point's distance to its spring neighbours' mean over the mean spring length"},
    {"inside_walls", Format::count, "points inside a mesh collider's solid (exact distance)"},
    {"leaked", Format::count, "points with the collider's surface two or more times above them"},
    {"gas_N", Format::g9, "the gas amount N of eq. 3.57, J"},
    {"target_volume", Format::g9, "the lungs' pressure-volume target, m^3"},
    {"shape_change", Format::g6, "RMS distance from the rest shape after centring, over its RMS radius"},
    {"undulation", Format::g6,
     "RMS radial change from rest above spherical-harmonic degree 2, over the mean radius "
     "(solver/measures/measures.hpp)"},
    {"wavelength", Format::g6, "mean spacing of those waves from their zero crossings along the springs, m (0: none)"},
    {"solver_iterations", Format::count,
     "iterations of the last step's solve (CG, constraints, local/global), summed over bodies; 0: explicit"},
}};

struct FrameStats {
  std::array<double, kMeasureCount> values{};

  double& operator[](Measure m) { return values[static_cast<std::size_t>(m)]; }
  double operator[](Measure m) const { return values[static_cast<std::size_t>(m)]; }
};

}  // namespace softlab::solver
