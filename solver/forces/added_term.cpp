// SPDX-License-Identifier: MIT
#include "solver/forces/added_term.hpp"

#include "core/types.hpp"
#include "solver/forces/term_call.hpp"

namespace softlab::inline solver {

namespace {

FactoryTable<AddedTermInfo>& table() {
  static FactoryTable<AddedTermInfo> t({}, "force term");
  return t;
}

}  // namespace

const FactoryTable<AddedTermInfo>& added_terms() { return table(); }

const AddedTermInfo& add_force_term(const AddedTermInfo& entry) { return table().add(entry); }

const AddedTermInfo& find_added_term(std::string_view name) {
  if (table().size() == 0)
    throw InputError("unknown force term '" + std::string(name) +
                     "' (none is registered: a program adds one with RegisterForceTerm, solver/forces/added_term.hpp)");
  return named_entry(table(), name, table().what());
}

template <class Real>
void added_term(const TermCall<Real>& c) {
  const AddedTermInfo& term = find_added_term(c.body.spec().added_term);
  ScopedTimer t(c.times, Phase::added);
  if constexpr (std::is_same_v<Real, float>)
    term.pass_float(c);
  else
    term.pass_double(c);
}

template void added_term<float>(const TermCall<float>&);
template void added_term<double>(const TermCall<double>&);

}  // namespace softlab::solver
