// Sweep expansion (optimize/sweep/Sweep.hpp): grids, lists, ranges, Latin
// hypercubes, products, point ids and seeds.
#include <gtest/gtest.h>

#include <set>

#include "rover/core/Error.hpp"
#include "rover/optimize/sweep/Sweep.hpp"

using namespace rover;
using namespace rover::opt;

TEST(SweepSpace, SplitMix64MatchesThePublishedReferenceStream) {
  // Vigna's splitmix64.c seeded with 0 (also the seeds of xoshiro's examples).
  SplitMix64 rng(0);
  EXPECT_EQ(rng.next(), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(rng.next(), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(rng.next(), 0x06C45D188009454FULL);
}

TEST(SweepSpace, GridIsFullFactorialWithTheLastDimensionFastest) {
  const Sweep s = Sweep::grid({texts("soil", {"A", "B"}), numbers("slip", {0.1, 0.5, 0.9})});
  ASSERT_EQ(s.size(), 6u);
  ASSERT_EQ(s.names(), (std::vector<std::string>{"soil", "slip"}));
  const char* soils[] = {"A", "A", "A", "B", "B", "B"};
  const double slips[] = {0.1, 0.5, 0.9, 0.1, 0.5, 0.9};
  for (std::size_t id = 0; id < s.size(); ++id) {
    const Point p = s.point(id, 7);
    EXPECT_EQ(p.id(), id);
    EXPECT_EQ(p.text("soil"), soils[id]);
    EXPECT_EQ(p.number("slip"), slips[id]);
  }
  // Every combination exactly once.
  std::set<std::pair<std::string, double>> combos;
  for (std::size_t id = 0; id < s.size(); ++id)
    combos.emplace(s.point(id, 0).text("soil"), s.point(id, 0).number("slip"));
  EXPECT_EQ(combos.size(), 6u);
}

TEST(SweepSpace, GridOfNoDimensionIsOnePoint) {
  const Sweep s = Sweep::grid({});
  EXPECT_EQ(s.size(), 1u);
  EXPECT_TRUE(s.names().empty());
}

TEST(SweepSpace, BadDefinitionsAreInputErrors) {
  EXPECT_THROW(Sweep::grid({numbers("a", {})}), InputError);
  EXPECT_THROW(Sweep::grid({numbers("a", {1}), numbers("a", {2})}), InputError);
  EXPECT_THROW(Sweep::list({"a", "b"}, {{1.0, 2.0}, {3.0}}), InputError);
  EXPECT_THROW(linspace("x", 0, 1, 0), InputError);
  EXPECT_THROW(Sweep::latinHypercube({{"x", 1.0, 1.0}}, 5, 1), InputError);
  EXPECT_THROW(Sweep::latinHypercube({{"x", 0.0, 1.0}}, 0, 1), InputError);
}

TEST(SweepSpace, PointAccessorsCheckNamesAndTypes) {
  const Sweep s = Sweep::grid({texts("soil", {"A"}), numbers("slip", {0.3})});
  const Point p = s.point(0, 0);
  EXPECT_THROW(p.number("soil"), Error);
  EXPECT_THROW(p.text("slip"), Error);
  EXPECT_THROW(p.number("load"), Error);
}

TEST(SweepSpace, RangeHasExactEndPointsAndEvenSpacing) {
  const Sweep s = Sweep::range("load_N", 20.0, 600.0, 30);
  ASSERT_EQ(s.size(), 30u);
  EXPECT_EQ(s.point(0, 0).number("load_N"), 20.0);
  EXPECT_EQ(s.point(29, 0).number("load_N"), 600.0);
  for (std::size_t k = 0; k < 30; ++k) EXPECT_NEAR(s.point(k, 0).number("load_N"), 20.0 + 20.0 * k, 1e-12);
  EXPECT_EQ(Sweep::range("x", 3.0, 9.0, 1).point(0, 0).number("x"), 3.0);
}

TEST(SweepSpace, ListKeepsTheGivenPointsInOrder) {
  const Sweep s = Sweep::list({"soil", "load_N"}, {{std::string("B"), 100.0}, {std::string("A"), 50.0}});
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.point(0, 0).text("soil"), "B");
  EXPECT_EQ(s.point(1, 0).number("load_N"), 50.0);
}

TEST(SweepSpace, LatinHypercubeHasOnePointInEveryStratumOfEveryDimension) {
  const std::size_t n = 64;
  const std::vector<Interval> dims{{"k_phi", 8e5, 2e6}, {"c", 0.0, 500.0}, {"n", 0.5, 1.5}};
  const Sweep s = Sweep::latinHypercube(dims, n, 42);
  ASSERT_EQ(s.size(), n);
  for (std::size_t k = 0; k < dims.size(); ++k) {
    std::vector<int> hits(n, 0);
    for (std::size_t id = 0; id < n; ++id) {
      const double x = s.point(id, 0).number(dims[k].name);
      ASSERT_GE(x, dims[k].lower);
      ASSERT_LE(x, dims[k].upper);
      const double u = (x - dims[k].lower) / (dims[k].upper - dims[k].lower);
      ++hits[std::min<std::size_t>(n - 1, static_cast<std::size_t>(u * static_cast<double>(n)))];
    }
    for (std::size_t j = 0; j < n; ++j) EXPECT_EQ(hits[j], 1) << dims[k].name << " stratum " << j;
  }
}

TEST(SweepSpace, LatinHypercubeIsReproducibleFromItsSeed) {
  const std::vector<Interval> dims{{"a", 0.0, 1.0}, {"b", -1.0, 1.0}};
  const Sweep s1 = Sweep::latinHypercube(dims, 20, 7), s2 = Sweep::latinHypercube(dims, 20, 7);
  const Sweep s3 = Sweep::latinHypercube(dims, 20, 8);
  bool differs = false;
  for (std::size_t id = 0; id < 20; ++id) {
    EXPECT_EQ(s1.point(id, 0).number("a"), s2.point(id, 0).number("a"));
    EXPECT_EQ(s1.point(id, 0).number("b"), s2.point(id, 0).number("b"));
    differs = differs || s1.point(id, 0).number("a") != s3.point(id, 0).number("a");
  }
  EXPECT_TRUE(differs);
}

TEST(SweepSpace, ProductCombinesEveryOuterPointWithEveryInnerPoint) {
  const Sweep outer = Sweep::grid({texts("soil", {"A", "B"})});
  const Sweep inner = Sweep::latinHypercube({{"load_N", 50.0, 600.0}}, 3, 1);
  const Sweep s = Sweep::product(outer, inner);
  ASSERT_EQ(s.size(), 6u);
  ASSERT_EQ(s.names(), (std::vector<std::string>{"soil", "load_N"}));
  for (std::size_t id = 0; id < 6; ++id) {
    EXPECT_EQ(s.point(id, 0).text("soil"), id < 3 ? "A" : "B");
    EXPECT_EQ(s.point(id, 0).number("load_N"), inner.point(id % 3, 0).number("load_N"));
  }
  EXPECT_THROW(Sweep::product(outer, outer), InputError);
}

TEST(SweepSpace, PointSeedsAreDistinctAndDependOnlyOnStudySeedAndId) {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t id = 0; id < 100000; ++id) seeds.insert(pointSeed(1, id));
  EXPECT_EQ(seeds.size(), 100000u);  // splitmix64 is a bijection
  const Sweep s = Sweep::range("x", 0, 1, 10);
  EXPECT_EQ(s.point(3, 99).seed(), pointSeed(99, 3));
  EXPECT_NE(pointSeed(1, 3), pointSeed(2, 3));
  EXPECT_EQ(pointSeed(5, 0), splitmix64(splitmix64(5)));
}

TEST(SweepSpace, BelowIsUniformOverItsRange) {
  // Chi-square over 10 cells with 100000 draws: 9 degrees of freedom, the
  // 99.9 % quantile is 27.9.
  SplitMix64 rng(3);
  std::vector<int> cells(10, 0);
  for (int k = 0; k < 100000; ++k) ++cells[rng.below(10)];
  double chi2 = 0;
  for (int c : cells) chi2 += (c - 10000.0) * (c - 10000.0) / 10000.0;
  EXPECT_LT(chi2, 27.9);
}

namespace {

// The defaults of the studies are decimal grids: the values must print as
// written so that results files and --list-params read like the thesis.
TEST(DecimalSteps, ValuesAreTheDecimalsAsWritten) {
  const auto v = rover::opt::decimalSteps(0.1, 0.1, 9);
  ASSERT_EQ(v.size(), 9u);
  EXPECT_EQ(v[2], 0.3);  // 0.1 + 2 * 0.1 is 0.30000000000000004 unrounded
  EXPECT_EQ(v[6], 0.7);
  EXPECT_EQ(v[8], 0.9);
  const auto loads = rover::opt::decimalSteps(20.0, 20.0, 30);
  EXPECT_EQ(loads.front(), 20.0);
  EXPECT_EQ(loads.back(), 600.0);
  EXPECT_TRUE(rover::opt::decimalSteps(1.0, 1.0, 0).empty());
}

}  // namespace
