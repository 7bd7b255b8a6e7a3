// SPDX-License-Identifier: MIT
// The table of integrators by name, apart from the schemes themselves: what the scene reader
// and `softlab list` need (a name, a doc, the settings a scheme is made with). The interface is
// integrator.hpp; integrator.cpp fills the table. Rooms below integrators/ may include this file
// and no other of this room (tools/check_structure.py).
#pragma once

#include "core/factory_table.hpp"

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace softlab::inline solver {

template <class Real>
class Integrator;

enum class CgPreconditioner { none, jacobi, block_jacobi, incomplete_cholesky };  // backward Euler's CG

struct IntegratorSettings {
  double cg_tolerance = 1e-6;  // backward Euler: relative residual of the CG solve
  int cg_max_iterations = 200;
  CgPreconditioner cg_preconditioner = CgPreconditioner::block_jacobi;
  bool cg_warm_start = true;  // backward Euler: CG starts from the previous step's Δv
  int iterations = 4;         // xpbd, fast_mass_spring: solver iterations per step
};

// The integrators, in the order `softlab list` shows them: {name, one-line doc, factories}.
// Adding one is its file pair and one line of this table (solver/integrators/integrator.cpp).
using IntegratorInfo = FactoryEntry<Integrator, IntegratorSettings>;
[[nodiscard]] const FactoryTable<IntegratorInfo>& integrators();
// Adds an integrator to the table (before main: see RegisterIntegrator); returns the stored entry.
const IntegratorInfo& add_integrator(const IntegratorInfo& entry);
[[nodiscard]] std::vector<std::string> integrator_names();
// The integrator called `name`; throws InputError naming the known ones otherwise.
[[nodiscard]] const IntegratorInfo& find_integrator(std::string_view name);
// An integrator chosen by name (a scene's `integrator`): looked up once, where the name comes in.
using IntegratorChoice = Chosen<IntegratorInfo, &find_integrator>;

// Registers Scheme<Real> (an Integrator<Real> constructible from IntegratorSettings or from
// nothing) for float and double when constructed. At namespace scope in a program's own source:
//   static const softlab::RegisterIntegrator<VelocityVerlet> verlet("velocity_verlet", "one line");
// and scenes, --set integrator=..., the CLI and sweeps see it. Name and doc: string literals.
template <template <class> class Scheme>
struct RegisterIntegrator {
  RegisterIntegrator(std::string_view name, std::string_view doc) {
    add_integrator(entry<Integrator, IntegratorSettings, Scheme>(name, doc));
  }
};

}  // namespace softlab::solver
