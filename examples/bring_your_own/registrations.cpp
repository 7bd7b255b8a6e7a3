// SPDX-License-Identifier: MIT
// The example's own entries in softlab's tables. Linked into a program, they are there before
// main: scenes and --set name them like the built-in ones.
#include "linear_drag.hpp"
#include "my_grid.hpp"
#include "velocity_verlet.hpp"

#include <solver/forces/added_term.hpp>

namespace {

const softlab::neighbors::RegisterBackend<MyGrid> my_grid("my_grid", "the example's uniform grid in a hash map");
const softlab::RegisterIntegrator<VelocityVerlet> verlet("velocity_verlet", "the example's kick-drift-kick leapfrog");
const softlab::RegisterForceTerm drag("drag", "the example's linear air drag, 0.05 N s/m per point", linear_drag<float>,
                                      linear_drag<double>);

}  // namespace
