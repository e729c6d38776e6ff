#include <gtest/gtest.h>

#include <string>

#include "rover/core/Error.hpp"
#include "rover/identify/Experiment.hpp"

using namespace rover;
using namespace rover::ident;

namespace {
// Parses `text` and returns the InputError it must raise.
InputError faultOf(const std::string& text, const GeometryDefaults& defaults = {}) {
  try {
    parseExperiments(text, "exp.csv", defaults);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return InputError("none");
}

const std::string kHeader = "slip,drawbar_pull_N,normal_load_N,wheel_radius_m,wheel_width_m\n";
}  // namespace

TEST(ExperimentCsv, ReadsEveryColumnAndSkipsComments) {
  const std::string text =
      "# SYNTHETIC\n"
      "\n"
      "slip,drawbar_pull_N,normal_load_N,sinkage_m,wheel_radius_m,wheel_width_m,weight,pass\n"
      "0.1,5.5,150,0.015,0.175,0.15,1,1\n"
      "# a comment between rows\n"
      "-0.5,-20,200,,0.2,0.16,2.5,3\n";
  const ExperimentSet set = parseExperiments(text, "exp.csv");
  ASSERT_EQ(set.rows.size(), 2u);
  const Measurement& a = set.rows[0];
  EXPECT_EQ(a.line, 4);
  EXPECT_EQ(a.slip, 0.1);
  EXPECT_EQ(a.drawbar_pull, 5.5);
  EXPECT_EQ(a.normal_load, 150.0);
  ASSERT_TRUE(a.sinkage.has_value());
  EXPECT_EQ(*a.sinkage, 0.015);
  EXPECT_EQ(a.radius, 0.175);
  EXPECT_EQ(a.width, 0.15);
  const Measurement& b = set.rows[1];
  EXPECT_EQ(b.line, 6);
  EXPECT_FALSE(b.sinkage.has_value());  // empty cell: not measured
  EXPECT_EQ(b.weight, 2.5);
  EXPECT_EQ(b.pass, 3);
  EXPECT_EQ(set.sinkageCount(), 1);
  EXPECT_EQ(set.distinctWidths(), 2);
}

TEST(ExperimentCsv, GeometryFromDefaultsWhenColumnsAbsent) {
  GeometryDefaults g;
  g.radius = 0.25;
  g.width = 0.2;
  const ExperimentSet set = parseExperiments("slip,drawbar_pull_N,normal_load_N\n0.3,10,100\n", "x.csv", g);
  ASSERT_EQ(set.rows.size(), 1u);
  EXPECT_EQ(set.rows[0].radius, 0.25);
  EXPECT_EQ(set.rows[0].width, 0.2);
  // A column wins over the default.
  const ExperimentSet col = parseExperiments("slip,drawbar_pull_N,normal_load_N,wheel_width_m\n0.3,10,100,0.1\n", "x.csv", g);
  EXPECT_EQ(col.rows[0].width, 0.1);
}

TEST(ExperimentCsv, FormatRoundTrips) {
  ExperimentSet set;
  set.source = "mem";
  Measurement m;
  m.slip = 0.123456789012345;
  m.drawbar_pull = -3.0000000000000004;
  m.normal_load = 201.5;
  m.radius = 0.175;
  m.width = 0.15;
  m.sinkage = 0.0211;
  set.rows.push_back(m);
  m.sinkage.reset();
  m.weight = 0.5;
  m.pass = 2;
  set.rows.push_back(m);
  const ExperimentSet back = parseExperiments(formatExperiments(set, "two lines\nof comment"), "mem");
  ASSERT_EQ(back.rows.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(back.rows[k].slip, set.rows[k].slip);
    EXPECT_EQ(back.rows[k].drawbar_pull, set.rows[k].drawbar_pull);
    EXPECT_EQ(back.rows[k].normal_load, set.rows[k].normal_load);
    EXPECT_EQ(back.rows[k].sinkage, set.rows[k].sinkage);
    EXPECT_EQ(back.rows[k].weight, set.rows[k].weight);
    EXPECT_EQ(back.rows[k].pass, set.rows[k].pass);
  }
}

TEST(ExperimentCsv, MissingRequiredColumnNamesIt) {
  const auto e = faultOf("# c\nslip,normal_load_N,wheel_radius_m,wheel_width_m\n0.1,100,0.2,0.1\n");
  EXPECT_EQ(e.file(), "exp.csv");
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.field(), "drawbar_pull_N");
  EXPECT_NE(std::string(e.what()).find("exp.csv:2: field 'drawbar_pull_N': missing column"), std::string::npos)
      << e.what();
}

TEST(ExperimentCsv, MissingGeometryWithoutDefault) {
  const auto e = faultOf("slip,drawbar_pull_N,normal_load_N,wheel_width_m\n0.1,5,100,0.1\n");
  EXPECT_EQ(e.line(), 1);
  EXPECT_EQ(e.field(), "wheel_radius_m");
  GeometryDefaults g;
  g.radius = 0.2;
  const auto w = faultOf("slip,drawbar_pull_N,normal_load_N\n0.1,5,100\n", g);
  EXPECT_EQ(w.field(), "wheel_width_m");
}

TEST(ExperimentCsv, NonNumberNamesLineAndColumn) {
  const auto e = faultOf(kHeader + "0.1,5,150,0.175,0.15\n0.2,abc,150,0.175,0.15\n");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.field(), "drawbar_pull_N");
  const auto inf = faultOf(kHeader + "0.1,5,inf,0.175,0.15\n");
  EXPECT_EQ(inf.line(), 2);
  EXPECT_EQ(inf.field(), "normal_load_N");
}

TEST(ExperimentCsv, SlipOutsideRange) {
  const auto e = faultOf(kHeader + "0.1,5,150,0.175,0.15\n1.5,5,150,0.175,0.15\n");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.field(), "slip");
  EXPECT_NE(e.problem().find("outside [-1, 1]"), std::string::npos);
  EXPECT_EQ(faultOf(kHeader + "-1.01,5,150,0.175,0.15\n").field(), "slip");
  // The limits themselves are valid.
  EXPECT_NO_THROW(parseExperiments(kHeader + "-1,5,150,0.175,0.15\n1,5,150,0.175,0.15\n", "ok.csv"));
}

TEST(ExperimentCsv, NonPositiveLoad) {
  for (const char* load : {"-10", "0"}) {
    const auto e = faultOf(kHeader + "0.1,5," + load + ",0.175,0.15\n");
    EXPECT_EQ(e.line(), 2) << load;
    EXPECT_EQ(e.field(), "normal_load_N") << load;
  }
}

TEST(ExperimentCsv, OtherFieldFaults) {
  const std::string sink = "slip,drawbar_pull_N,normal_load_N,sinkage_m,wheel_radius_m,wheel_width_m\n";
  EXPECT_EQ(faultOf(sink + "0.1,5,150,-0.001,0.175,0.15\n").field(), "sinkage_m");
  EXPECT_EQ(faultOf(sink + "0.1,5,150,0.2,0.175,0.15\n").field(), "sinkage_m");  // deeper than the radius
  EXPECT_EQ(faultOf(kHeader + "0.1,5,150,0,0.15\n").field(), "wheel_radius_m");
  EXPECT_EQ(faultOf(kHeader + "0.1,5,150,0.175,-0.15\n").field(), "wheel_width_m");
  const std::string w = "slip,drawbar_pull_N,normal_load_N,wheel_radius_m,wheel_width_m,weight\n";
  EXPECT_EQ(faultOf(w + "0.1,5,150,0.175,0.15,0\n").field(), "weight");
  const std::string p = "slip,drawbar_pull_N,normal_load_N,wheel_radius_m,wheel_width_m,pass\n";
  EXPECT_EQ(faultOf(p + "0.1,5,150,0.175,0.15,0\n").field(), "pass");
  EXPECT_EQ(faultOf(p + "0.1,5,150,0.175,0.15,1.5\n").field(), "pass");
}

TEST(ExperimentCsv, StructuralFaults) {
  const auto unknown = faultOf("slip,drawbar_pull_N,normal_load_N,sinkage_mm,wheel_radius_m,wheel_width_m\n");
  EXPECT_EQ(unknown.line(), 1);
  EXPECT_EQ(unknown.field(), "sinkage_mm");
  EXPECT_EQ(faultOf("slip,slip,drawbar_pull_N,normal_load_N,wheel_radius_m,wheel_width_m\n").field(), "slip");
  const auto count = faultOf(kHeader + "0.1,5,150,0.175\n");
  EXPECT_EQ(count.line(), 2);
  const auto empty = faultOf("# only a header\n" + kHeader);
  EXPECT_EQ(empty.line(), 2);
  EXPECT_NE(empty.problem().find("no measurements"), std::string::npos);
  EXPECT_EQ(faultOf("# nothing\n").problem(), "no header row");
}

TEST(ExperimentCsv, MissingFileIsInputError) {
  EXPECT_THROW(readExperiments("/nonexistent/exp.csv"), InputError);
}
