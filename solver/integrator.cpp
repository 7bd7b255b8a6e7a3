#include "solver/integrator.hpp"

#include "solver/backward_euler.hpp"
#include "solver/forward_euler.hpp"
#include "solver/kang_desbrun.hpp"
#include "solver/rk4.hpp"
#include "solver/simplified_implicit.hpp"
#include "solver/symplectic_euler.hpp"

namespace softlab {

template <class Real>
std::unique_ptr<Integrator<Real>> make_integrator(IntegratorKind kind, const IntegratorSettings& s) {
  switch (kind) {
    case IntegratorKind::forward_euler: return std::make_unique<ForwardEuler<Real>>();
    case IntegratorKind::symplectic_euler: return std::make_unique<SymplecticEuler<Real>>();
    case IntegratorKind::kang_desbrun: return std::make_unique<KangDesbrun<Real>>();
    case IntegratorKind::simplified_implicit: return std::make_unique<SimplifiedImplicit<Real>>();
    case IntegratorKind::backward_euler: return std::make_unique<BackwardEuler<Real>>(s);
    case IntegratorKind::rk4: return std::make_unique<Rk4<Real>>();
  }
  throw InputError("unknown integrator");
}

template std::unique_ptr<Integrator<float>> make_integrator<float>(IntegratorKind, const IntegratorSettings&);
template std::unique_ptr<Integrator<double>> make_integrator<double>(IntegratorKind, const IntegratorSettings&);

}  // namespace softlab
