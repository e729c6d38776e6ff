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

TEST(Csv, QuotedFieldsAndErrorsWithLocation) {
  const auto t = CsvTable::parse("# comment\na,b\n1,\"x, \"\"y\"\"\"\n\n2,3\n", "mem.csv");
  ASSERT_EQ(t.rows().size(), 2u);
  EXPECT_EQ(t.rows()[0].fields[1], "x, \"y\"");
  EXPECT_EQ(t.rows()[1].line, 5);
  try {
    t.number(t.rows()[0], 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "b");
  }
  EXPECT_THROW(CsvTable::parse("a,b\n1\n", "m"), InputError);
  EXPECT_THROW(t.column("zz"), InputError);
  EXPECT_EQ(csvField("a,b"), "\"a,b\"");
  EXPECT_EQ(parseNumberList("0.1, 0.2,3", "--x"), (std::vector<double>{0.1, 0.2, 3}));
  EXPECT_THROW(parseNumberList("0.1,,3", "--x"), InputError);
}
