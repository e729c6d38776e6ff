// The shipped Table 4.6 measurements read back as printed in the thesis.
#include <gtest/gtest.h>

#include "rover/core/Csv.hpp"

TEST(ExperimentData, Table46AsPrinted) {
  const auto t = rover::CsvTable::read(ROVER_SOURCE_DIR "/data/experiments/table4_6_rcp_dbp_vs_nfd.csv");
  ASSERT_EQ(t.rows().size(), 7u);
  const double nfd[] = {69.0, 82.3, 85.9, 97.3, 111.3, 113.2, 139.4};
  const double dbp[] = {322.9, 313.9, 307.9, 306.8, 281.8, 272.6, 268.2};
  const auto c_nfd = t.column("nfd_N"), c_dbp = t.column("drawbar_pull_N");
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_DOUBLE_EQ(t.number(t.rows()[i], c_nfd), nfd[i]);
    EXPECT_DOUBLE_EQ(t.number(t.rows()[i], c_dbp), dbp[i]);
  }
  // The thesis's observation: lower NFD, more drawbar pull (monotone in these data).
  for (std::size_t i = 1; i < 7; ++i) EXPECT_LT(dbp[i], dbp[i - 1]);
}
