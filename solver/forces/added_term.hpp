// SPDX-License-Identifier: MIT
// Force terms a program adds to eq. 3.1 from its own code: F_i = α F_body + β F_fluid + γ F_volume
// + ε F_added + δ F_gravity. A body names one in its scene (`body.added_term = "NAME"`, weighted by
// `body.weights.epsilon`, 1 by default), and the world evaluates it as the table's `added` row
// (force_terms.hpp): a pass after the gas term, timed in the `added` phase, with its own share in
// the force budget. No term is built in; RegisterForceTerm adds one, before main:
//
//   template <class Real> void drag(const softlab::TermCall<Real>& c) {   // f_i += ε (−c v_i)
//     for (std::size_t i = 0; i < c.f.size(); ++i) c.f[i] -= c.weight * Real(0.5) * c.v[i];
//   }
//   const softlab::RegisterForceTerm drag_term("drag", "linear drag, 0.5 N s/m per point",
//                                              drag<float>, drag<double>);
//
// A term adds its weighted force to c.f at the state (c.x, c.v) of c.body, in either precision
// (term_call.hpp). It may run on several threads at once for different bodies, never for one
// body at once. This header is the table alone, so the scene reader may check a name with it
// (tools/check_structure.py TABLES).
#pragma once

#include "core/factory_table.hpp"

#include <string_view>

namespace softlab::inline solver {

template <class Real>
struct TermCall;

struct AddedTermInfo {
  std::string_view name;
  std::string_view doc;
  void (*pass_float)(const TermCall<float>&);
  void (*pass_double)(const TermCall<double>&);
};

// The added terms, in the order they were registered.
[[nodiscard]] const FactoryTable<AddedTermInfo>& added_terms();
const AddedTermInfo& add_force_term(const AddedTermInfo& entry);
// InputError listing the registered ones when `name` is none of them.
[[nodiscard]] const AddedTermInfo& find_added_term(std::string_view name);

// Registers a term when constructed: at namespace scope in a program's own source.
struct RegisterForceTerm {
  const AddedTermInfo& entry;
  RegisterForceTerm(std::string_view name, std::string_view doc, void (*pass_float)(const TermCall<float>&),
                    void (*pass_double)(const TermCall<double>&))
      : entry(add_force_term({name, doc, pass_float, pass_double})) {}
};

// The `added` row's pass: the body's added term (body.added_term), weighted by ε.
template <class Real>
void added_term(const TermCall<Real>& c);

}  // namespace softlab::solver
