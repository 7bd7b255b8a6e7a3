// SPDX-License-Identifier: MIT
// The example's own entries in softlab's tables. Linked into a program, they are there before
// main: scenes and --set name them like the built-in ones.
#include "my_grid.hpp"
#include "velocity_verlet.hpp"

namespace {

const softlab::neighbors::RegisterBackend<MyGrid> my_grid("my_grid", "the example's uniform grid in a hash map");
const softlab::RegisterIntegrator<VelocityVerlet> verlet("velocity_verlet", "the example's kick-drift-kick leapfrog");

}  // namespace
