// SPDX-License-Identifier: MIT
// The table of integrators. Adding one: its file pair in this folder, its #include and its
// line here (the typed tests and `softlab list` read this table).
#include "solver/integrators/integrator.hpp"

#include "solver/integrators/backward_euler.hpp"
#include "solver/integrators/fast_mass_spring.hpp"
#include "solver/integrators/forward_euler.hpp"
#include "solver/integrators/kang_desbrun.hpp"
#include "solver/integrators/rk4.hpp"
#include "solver/integrators/simplified_implicit.hpp"
#include "solver/integrators/symplectic_euler.hpp"
#include "solver/integrators/xpbd.hpp"

#include <array>

namespace softlab::inline solver {

namespace {

template <template <class> class Scheme>
constexpr IntegratorInfo scheme(std::string_view name, std::string_view doc) {
  return entry<Integrator, IntegratorSettings, Scheme>(name, doc);
}

constexpr std::array kIntegrators{
    scheme<ForwardEuler>("forward_euler", "explicit (forward) Euler: position and velocity from the old state"),
    scheme<SymplecticEuler>("symplectic_euler", "semi-implicit Euler, the seed's explicit scheme (Fig. 4-20)"),
    scheme<KangDesbrun>("kang_desbrun", "the seed's implicit approximation (eq. 3.70)"),
    scheme<SimplifiedImplicit>("simplified_implicit", "the seed's simplified implicit scheme (eq. 3.74)"),
    scheme<BackwardEuler>("backward_euler", "linearised backward Euler (Baraff-Witkin), conjugate gradient"),
    scheme<Rk4>("rk4", "classical Runge-Kutta, the accuracy reference"),
    scheme<Xpbd>("xpbd", "extended position-based dynamics (Macklin 2016): springs as compliant constraints"),
    scheme<FastMassSpring>("fast_mass_spring",
                           "implicit Euler by local/global steps, one factor per topology (Liu 2013)"),
};

FactoryTable<IntegratorInfo>& table() {
  static FactoryTable<IntegratorInfo> t(kIntegrators, "integrator");
  return t;
}

}  // namespace

const FactoryTable<IntegratorInfo>& integrators() { return table(); }
const IntegratorInfo& add_integrator(const IntegratorInfo& entry) { return table().add(entry); }

std::vector<std::string> integrator_names() {
  std::vector<std::string> names;
  for (const IntegratorInfo& i : integrators()) names.emplace_back(i.name);
  return names;
}

const IntegratorInfo& find_integrator(std::string_view name) {
  return named_entry(integrators(), name, integrators().what());
}

template <class Real>
std::unique_ptr<Integrator<Real>> make_integrator(std::string_view name, const IntegratorSettings& s) {
  return find_integrator(name).make<Real>(s);
}

template std::unique_ptr<Integrator<float>> make_integrator<float>(std::string_view, const IntegratorSettings&);
template std::unique_ptr<Integrator<double>> make_integrator<double>(std::string_view, const IntegratorSettings&);

}  // namespace softlab::solver
