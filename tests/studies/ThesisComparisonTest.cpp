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

}  // namespace
}  // namespace rover::study
