// SPDX-License-Identifier: MIT
// A backend added from outside the table, as a program of its own adds one: it is in the table
// after the built-ins, the typed suite of backends_test.cpp runs it against brute force like
// any other, it is found by name (a scene's `backend`), and a second entry of one name is refused.
#include "neighbors/brute.hpp"
#include "neighbors/neighbor_search.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

namespace softlab::neighbors {
namespace {

// Every pair, by the brute-force loop, under a name of its own.
template <class Real>
class OutsideSearch final : public NeighborSearch<Real> {
 public:
  [[nodiscard]] std::string_view name() const override { return "outside"; }
  [[nodiscard]] std::size_t memory_bytes() const override { return 0; }

 protected:
  void do_build() override { inner_.build(this->points_, this->radius_); }
  void do_query_all(Csr& out) const override { inner_.query_all(out); }

 private:
  BruteForce<Real> inner_;
};

const RegisterBackend<OutsideSearch> outside("outside", "a backend registered by the test program");

TEST(Registration, AnOutsideBackendJoinsTheTableAfterTheBuiltIns) {
  ASSERT_GE(backends().size(), 2u);
  EXPECT_EQ(backends()[backends().size() - 1].name, "outside");
  const BackendChoice chosen = "outside";
  EXPECT_EQ(&*chosen, &backends()[backends().size() - 1]);
  auto search = chosen->make<float>({});
  const std::vector<Vec3<float>> points{{0, 0, 0}, {0.5f, 0, 0}, {2, 0, 0}};
  search->build(points, 0.6f);
  Csr lists;
  search->query_all(lists);
  EXPECT_EQ(lists.items, (std::vector<Index>{1, 0}));
}

TEST(Registration, ANameAlreadyInTheTableIsRefused) {
  const std::size_t before = backends().size();
  EXPECT_THROW((RegisterBackend<OutsideSearch>("grid", "a second grid")), InternalError);
  EXPECT_EQ(backends().size(), before);
}

}  // namespace
}  // namespace softlab::neighbors
