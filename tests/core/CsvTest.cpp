#include <gtest/gtest.h>

#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"

using namespace rover;

TEST(Csv, NumbersRoundTrip) {
  for (double x : {0.1, 1.0 / 3.0, -2.5e-300, 6.02214076e23, 1424.7}) {
    double y = 0;
    ASSERT_TRUE(parseNumber(formatNumber(x), y));
    EXPECT_EQ(x, y);
  }
  EXPECT_EQ(formatNumber(0.5), "0.5");
}
