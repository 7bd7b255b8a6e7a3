// SPDX-License-Identifier: MIT
// One line of a table of things made by name in float and in double (the backends, the
// integrators): {name, one-line doc, a factory per precision}. entry<Concrete>() fills one in,
// constructing Concrete<Real>(options) when it takes the options and Concrete<Real>() otherwise.
#pragma once

#include "core/errors.hpp"

#include <deque>
#include <memory>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

namespace softlab {

template <template <class> class Product, class Options>
struct FactoryEntry {
  std::string_view name;
  std::string_view doc;
  std::unique_ptr<Product<float>> (*make_float)(const Options&);
  std::unique_ptr<Product<double>> (*make_double)(const Options&);

  template <class Real>
  [[nodiscard]] std::unique_ptr<Product<Real>> make(const Options& options) const {
    if constexpr (std::is_same_v<Real, float>)
      return make_float(options);
    else
      return make_double(options);
  }
};

template <template <class> class Product, template <class> class Concrete, class Real, class Options>
std::unique_ptr<Product<Real>> make_concrete(const Options& options) {
  if constexpr (std::is_constructible_v<Concrete<Real>, const Options&>)
    return std::make_unique<Concrete<Real>>(options);
  else
    return std::make_unique<Concrete<Real>>();
}

template <template <class> class Product, class Options, template <class> class Concrete>
constexpr FactoryEntry<Product, Options> entry(std::string_view name, std::string_view doc) {
  return {name, doc, make_concrete<Product, Concrete, float, Options>,
          make_concrete<Product, Concrete, double, Options>};
}

// A table of entries made by name: the built-in ones, in order, then those a program adds
// (RegisterBackend, RegisterIntegrator: a registration object at namespace scope, so before
// main). Entries never move once added, so a Chosen entry stays valid; adding is not safe while
// another thread reads the table. A name already in the table is refused.
template <class Entry>
class FactoryTable {
 public:
  explicit FactoryTable(std::span<const Entry> builtin, std::string_view what)
      : entries_(builtin.begin(), builtin.end()), what_(what) {}

  const Entry& add(const Entry& entry) {
    for (const Entry& e : entries_)
      if (e.name == entry.name)
        throw InternalError("a " + std::string(what_) + " called '" + std::string(entry.name) +
                            "' is already in the table");
    return entries_.emplace_back(entry);
  }
  [[nodiscard]] auto begin() const { return entries_.begin(); }
  [[nodiscard]] auto end() const { return entries_.end(); }
  [[nodiscard]] std::size_t size() const { return entries_.size(); }
  [[nodiscard]] const Entry& operator[](std::size_t i) const { return entries_[i]; }
  [[nodiscard]] std::string_view what() const { return what_; }  // "integrator": for messages

 private:
  std::deque<Entry> entries_;
  std::string_view what_;
};

// An entry of a table chosen by name where the name comes in (a scene file, --set, a study's
// code). It holds the entry, so the name is looked up once, there, and an unknown one is refused
// there with Find's InputError; whatever reads it later makes the entry's product directly.
template <class Entry, const Entry& (*Find)(std::string_view)>
class Chosen {
 public:
  Chosen(std::string_view name) : entry_(&Find(name)) {}  // NOLINT: implicit, as a name is
  Chosen(const char* name) : Chosen(std::string_view(name)) {}
  Chosen(const std::string& name) : Chosen(std::string_view(name)) {}

  [[nodiscard]] const Entry& operator*() const { return *entry_; }
  [[nodiscard]] const Entry* operator->() const { return entry_; }
  [[nodiscard]] std::string_view name() const { return entry_->name; }
  [[nodiscard]] std::string str() const { return std::string(entry_->name); }

  friend bool operator==(const Chosen& a, std::string_view name) { return a.name() == name; }
  friend std::ostream& operator<<(std::ostream& os, const Chosen& c) { return os << c.name(); }

 private:
  const Entry* entry_;
};

template <class T>
inline constexpr bool is_chosen_v = false;
template <class Entry, const Entry& (*Find)(std::string_view)>
inline constexpr bool is_chosen_v<Chosen<Entry, Find>> = true;

}  // namespace softlab
