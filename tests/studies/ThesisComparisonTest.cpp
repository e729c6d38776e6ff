#include "rover/studies/ThesisComparison.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "rover/core/Csv.hpp"
#include "TestTempDir.hpp"

namespace rover::study {
namespace {

TEST(ThesisComparison, RelativeDifferenceIsSignedAndUndefinedAtZero) {
  EXPECT_DOUBLE_EQ(relativeDifference(158.1, 158.1), 0.0);
  EXPECT_DOUBLE_EQ(relativeDifference(10.0, 12.0), 0.2);
  EXPECT_DOUBLE_EQ(relativeDifference(-10.0, -12.0), -0.2);
  EXPECT_TRUE(std::isnan(relativeDifference(0.0, 1.0)));
  EXPECT_TRUE(std::isnan(relativeDifference(1.0, std::nan(""))));
}

TEST(ThesisComparison, WritesTheSixColumnsAndMarksTrendsAndTargets) {
  const test::TestTempDir dir("thesis_comparison");
  const auto file = dir / "thesis_comparison.csv";
  writeThesisComparison(file, {{"max slope", 14.5, 13.0, "deg", "thesis L1234"},
                               trendRow("lower NFD, lower slip", false, "Spearman rho of slip vs NFD > 0"),
                               calibrationRow("default NFD", 158.1, 158.0, "N", "")});
  const CsvTable t = CsvTable::read(file);
  ASSERT_EQ(t.rows().size(), 3u);
  EXPECT_EQ(t.columns(), (std::vector<std::string>{"item", "thesis_value", "our_value", "unit",
                                                   "relative_difference", "note"}));
  const auto rel = t.column("relative_difference"), note = t.column("note");
  EXPECT_NEAR(t.number(t.rows()[0], rel), (13.0 - 14.5) / 14.5, 1e-9);
  EXPECT_EQ(t.number(t.rows()[1], t.column("thesis_value")), 1.0);
  EXPECT_EQ(t.number(t.rows()[1], t.column("our_value")), 0.0);
  EXPECT_EQ(t.rows()[1].fields[note].rfind("trend:", 0), 0u);
  EXPECT_NE(t.rows()[2].fields[note].find("calibration target"), std::string::npos);
}

// The one reader gives back what the writer wrote (text fields with commas
// and quotes, nan, a trend); a trend is what trendRow makes, whatever the
// unit says: a number in unit "-" is not a trend.
TEST(ThesisComparison, ReaderRoundTripsAndIsTrendFollowsTheNote) {
  const test::TestTempDir dir("thesis_comparison");
  const auto file = dir / "thesis_comparison.csv";
  const std::vector<ThesisComparisonRow> rows{
      {"NFD, \"default\", flat", 158.1, 170.25, "N", "thesis L1070, Fig. 4.20a"},
      {"ratio", 2.0, std::nan(""), "-", "a dimensionless number"},
      trendRow("lower NFD, lower slip", true, "Spearman rho > 0"),
      calibrationRow("max slope", 11.0, 12.4, "deg", "thesis L1070")};
  writeThesisComparison(file, rows);
  const auto back = readThesisComparison(file);
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(back[k].item, rows[k].item);
    EXPECT_EQ(back[k].unit, rows[k].unit);
    EXPECT_EQ(back[k].note, rows[k].note);
    EXPECT_DOUBLE_EQ(back[k].thesis_value, rows[k].thesis_value);
    if (std::isnan(rows[k].our_value))
      EXPECT_TRUE(std::isnan(back[k].our_value));
    else
      EXPECT_DOUBLE_EQ(back[k].our_value, rows[k].our_value);
  }
  EXPECT_FALSE(isTrend(back[0]));
  EXPECT_FALSE(isTrend(back[1]));
  EXPECT_TRUE(isTrend(back[2]));
  EXPECT_FALSE(isTrend(back[3]));
}

}  // namespace
}  // namespace rover::study
