// Spearman's rank correlation with ties and the per-soil trend agreement of
// the Chapter 3 studies.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rover/core/Error.hpp"
#include "rover/optimize/design/RankCorrelation.hpp"
#include "rover/optimize/design/TrendAgreement.hpp"

using namespace rover;
using namespace rover::opt;

TEST(DesignRankCorrelation, AverageRanksShareTies) {
  const std::vector<double> x = {3.0, 1.0, 2.0, 2.0, 5.0, 2.0};
  const std::vector<double> r = averageRanks(x);
  // Sorted: 1 (rank 1), 2 2 2 (ranks 2, 3, 4 -> 3), 3 (5), 5 (6).
  EXPECT_EQ(r, (std::vector<double>{5.0, 1.0, 3.0, 3.0, 6.0, 3.0}));
}

TEST(DesignRankCorrelation, HandComputedCases) {
  // No ties: d = (-1, 1, -1, 1, 0), rho = 1 - 6 * 4 / (5 * 24) = 0.8.
  EXPECT_NEAR(spearman(std::vector<double>{1, 2, 3, 4, 5}, std::vector<double>{2, 1, 4, 3, 5}), 0.8, 1e-15);
  // Ties on both sides: ranks (1, 2.5, 2.5, 4, 5) and (1, 2, 3.5, 3.5, 5);
  // Pearson of the ranks = 8.75 / sqrt(9.5 * 9.5) = 35/38.
  EXPECT_NEAR(spearman(std::vector<double>{1, 2, 2, 3, 4}, std::vector<double>{10, 20, 30, 30, 50}), 35.0 / 38.0,
              1e-15);
}

TEST(DesignRankCorrelation, MonotoneRelationsGivePlusOrMinusOne) {
  std::vector<double> x, y, z;
  for (int i = 0; i < 20; ++i) {
    x.push_back(0.1 * i);
    y.push_back(std::exp(3.0 * x.back()));  // nonlinear but increasing
    z.push_back(-x.back() * x.back());      // decreasing on x >= 0
  }
  EXPECT_DOUBLE_EQ(spearman(x, y), 1.0);
  EXPECT_DOUBLE_EQ(spearman(x, z), -1.0);
}

TEST(DesignRankCorrelation, UndefinedCasesAndBadInput) {
  EXPECT_TRUE(std::isnan(spearman(std::vector<double>{1, 2, 3}, std::vector<double>{4, 4, 4})));
  EXPECT_TRUE(std::isnan(spearman(std::vector<double>{1}, std::vector<double>{2})));
  EXPECT_THROW(spearman(std::vector<double>{1, 2}, std::vector<double>{1, 2, 3}), InputError);
  EXPECT_THROW(spearman(std::vector<double>{1, NAN}, std::vector<double>{1, 2}), InputError);
}

TEST(DesignTrendAgreement, PerGroupOverOkRowsOnly) {
  const CsvTable t = CsvTable::parse(
      "id,seed,soil,x,status,ind,qty,error,eval_time_s\n"
      "0,1,A,1,ok,1,10,,0\n"
      "1,1,A,2,ok,2,20,,0\n"
      "2,1,A,3,failed,,,boom,0\n"
      "3,1,A,4,ok,3,15,,0\n"
      "4,1,B,1,ok,1,3,,0\n"
      "5,1,B,2,ok,2,2,,0\n"
      "6,1,B,3,ok,3,1,,0\n",
      "t.csv");
  const auto rows = trendAgreement(t, "soil", {{"p", "ind", "qty"}});
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].group, "A");
  EXPECT_EQ(rows[0].points, 3u);
  EXPECT_NEAR(rows[0].spearman, 0.5, 1e-15);  // ranks (1,2,3) vs (1,3,2)
  EXPECT_EQ(rows[1].group, "B");
  EXPECT_DOUBLE_EQ(rows[1].spearman, -1.0);
  const std::string csv = trendAgreementCsv(rows, "soil");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "soil,pair,indicator,quantity,points,spearman");
  EXPECT_THROW(trendAgreement(t, "soil", {{"p", "missing", "qty"}}), InputError);
}
