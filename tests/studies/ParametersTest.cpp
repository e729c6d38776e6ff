// Study parameters (studies/framework Parameters.hpp): --set and TOML config
// parsing, precedence, constraints, error locations, JSON round trip.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <limits>
#include <sstream>

#include "rover/core/Error.hpp"
#include "rover/studies/Parameters.hpp"

using namespace rover;
using namespace rover::study;

namespace {
Parameters wheelParams() {
  Parameters p;
  p.addTexts("soils", {"A", "B"}, "-", "soils");
  p.addNumbers("slips", {0.1, 0.5}, "-", "slip ratios").atLeast(-1).atMost(1);
  p.addNumber("wheel_radius", 0.175, "m", "wheel radius").above(0);
  p.addInteger("passes", 1, "-", "passes").atLeast(1);
  p.addText("model", "wong-reece", "-", "stress model").oneOf({"wong-reece", "literal"});
  return p;
}

/// The message of the InputError `f` throws (empty if none).
template <class F>
std::string inputError(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}
}  // namespace

TEST(StudyParameters, DefaultsAndTypedAccess) {
  const Parameters p = wheelParams();
  EXPECT_EQ(p.texts("soils"), (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(p.numbers("slips"), (std::vector<double>{0.1, 0.5}));
  EXPECT_EQ(p.number("wheel_radius"), 0.175);
  EXPECT_EQ(p.integer("passes"), 1);
  EXPECT_EQ(p.text("model"), "wong-reece");
  EXPECT_THROW(p.number("passes"), Error);  // an integer, not a number
  EXPECT_THROW(p.number("nope"), Error);
  EXPECT_THROW(wheelParams().addNumber("passes", 1, "", ""), Error);  // declared twice
}

TEST(StudyParameters, SetParsesEveryType) {
  Parameters p = wheelParams();
  p.set("soils = A, tableA_1");
  p.set("slips=0.2,0.3,0.9");
  p.set("wheel_radius=2.5e-1");
  p.set("passes=+3");
  p.set("model=literal");
  p.validate();
  EXPECT_EQ(p.texts("soils"), (std::vector<std::string>{"A", "tableA_1"}));
  EXPECT_EQ(p.numbers("slips"), (std::vector<double>{0.2, 0.3, 0.9}));
  EXPECT_EQ(p.number("wheel_radius"), 0.25);
  EXPECT_EQ(p.integer("passes"), 3);
  EXPECT_EQ(p.text("model"), "literal");
  EXPECT_EQ(p.spec("passes").origin(), "--set");
}

TEST(StudyParameters, MalformedSetIsAOneLineInputErrorNamingTheParameter) {
  Parameters p = wheelParams();
  EXPECT_EQ(inputError([&] { p.set("slips"); }), "--set 'slips': expected key=value");
  EXPECT_EQ(inputError([&] { p.set("=3"); }), "--set '=3': the key is empty");
  EXPECT_EQ(inputError([&] { p.set("slip=0.1"); }), "--set: field 'slip': unknown parameter (see --list-params)");
  EXPECT_EQ(inputError([&] { p.set("slips=0.1,,0.3"); }), "--set: field 'slips': empty entry in the list '0.1,,0.3'");
  EXPECT_EQ(inputError([&] { p.set("wheel_radius=big"); }),
            "--set: field 'wheel_radius': 'big' is not a finite number");
  EXPECT_EQ(inputError([&] { p.set("wheel_radius=inf"); }), "--set: field 'wheel_radius': 'inf': must be finite");
  EXPECT_EQ(inputError([&] { p.set("passes=2.5"); }), "--set: field 'passes': '2.5' is not an integer");
}

TEST(StudyParameters, ConstraintsAreCheckedWithTheOriginOfTheValue) {
  Parameters p = wheelParams();
  p.set("slips=0.5,1.5");
  EXPECT_EQ(inputError([&] { p.validate(); }), "--set: field 'slips': 1.5 is out of range: must be >= -1, <= 1");
  p = wheelParams();
  p.set("model=rigid");
  EXPECT_EQ(inputError([&] { p.validate(); }), "--set: field 'model': 'rigid' is not one of: wong-reece, literal");
  p = wheelParams();
  p.loadConfigText("\n\nwheel_radius = -0.1\n", "run.toml");
  EXPECT_EQ(inputError([&] { p.validate(); }), "run.toml:3: field 'wheel_radius': -0.1 is out of range: must be > 0");
}

// A list of fixed choices takes each once (a repeat would run the same points
// twice); a free text list (soil names) may repeat, as may a number list.
TEST(StudyParameters, AListOfFixedChoicesTakesEachChoiceOnce) {
  Parameters p = wheelParams();
  p.addTexts("models", {"quasi_static", "dynamic"}, "-", "models").oneOf({"quasi_static", "dynamic"});
  p.set("models=dynamic,quasi_static");
  EXPECT_EQ(inputError([&] { p.validate(); }), "");
  p.set("models=quasi_static,dynamic,quasi_static");
  EXPECT_EQ(inputError([&] { p.validate(); }), "--set: field 'models': 'quasi_static' is given twice");
  p.set("models=dynamic");
  p.loadConfigText("models = [\"dynamic\", \"dynamic\"]\n", "run.toml");
  EXPECT_EQ(inputError([&] { p.validate(); }), "run.toml:1: field 'models': 'dynamic' is given twice");
  Parameters q = wheelParams();
  q.set("soils=A,A");
  q.set("slips=0.5,0.5");
  EXPECT_EQ(inputError([&] { q.validate(); }), "");
}

TEST(StudyParameters, ConfigFileAcceptsTomlValuesAndTheTextForms) {
  Parameters p = wheelParams();
  p.loadConfigText(R"(# a study configuration
soils = ["B"]
slips = "0.3, 0.7"
wheel_radius = 1        # an integer is a number
passes = 2
model = "literal"
)",
                   "run.toml");
  p.validate();
  EXPECT_EQ(p.texts("soils"), std::vector<std::string>{"B"});
  EXPECT_EQ(p.numbers("slips"), (std::vector<double>{0.3, 0.7}));
  EXPECT_EQ(p.number("wheel_radius"), 1.0);
  EXPECT_EQ(p.integer("passes"), 2);
  EXPECT_EQ(p.spec("passes").origin(), "run.toml:5");
}

TEST(StudyParameters, TablesFlattenToDottedNames) {
  Parameters p;
  p.addNumber("wheel.radius", 0.175, "m", "");
  p.loadConfigText("[wheel]\nradius = 0.2\n", "run.toml");
  EXPECT_EQ(p.number("wheel.radius"), 0.2);
}

TEST(StudyParameters, BadConfigFilesNameFileLineAndFieldAndChangeNothing) {
  Parameters p = wheelParams();
  EXPECT_EQ(inputError([&] { p.loadConfigText("passes = 2\nunknown = 1\n", "c.toml"); }),
            "c.toml:2: field 'unknown': unknown parameter (see --list-params)");
  EXPECT_EQ(p.integer("passes"), 1);  // the good line before the bad one was not applied
  EXPECT_EQ(inputError([&] { p.loadConfigText("passes = 2.5\n", "c.toml"); }),
            "c.toml:1: field 'passes': expected an integer");
  EXPECT_EQ(inputError([&] { p.loadConfigText("slips = [0.1, \"x\"]\n", "c.toml"); }),
            "c.toml:1: field 'slips': expected a number");
  EXPECT_EQ(inputError([&] { p.loadConfigText("slips = []\n", "c.toml"); }),
            "c.toml:1: field 'slips': the list is empty");
  EXPECT_EQ(inputError([&] { p.loadConfigText("model = 3\n", "c.toml"); }),
            "c.toml:1: field 'model': expected a string");
  const std::string syntax = inputError([&] { p.loadConfigText("a = 1\nslips = [0.1,\n", "c.toml"); });
  EXPECT_EQ(syntax.rfind("c.toml:", 0), 0u) << syntax;
  EXPECT_EQ(inputError([&] { p.loadConfig("/nonexistent/run.toml"); }).rfind("/nonexistent/run.toml: cannot open", 0),
            0u);
}

TEST(StudyParameters, SetOverridesConfigWhenAppliedAfterIt) {
  Parameters p = wheelParams();
  p.loadConfigText("passes = 4\nwheel_radius = 0.3\n", "c.toml");
  p.set("passes=5");
  EXPECT_EQ(p.integer("passes"), 5);
  EXPECT_EQ(p.number("wheel_radius"), 0.3);
}

TEST(StudyParameters, JsonRoundTripKeepsEveryValueExactly) {
  Parameters p = wheelParams();
  p.set("slips=0.1,0.30000000000000004,-1");
  p.set("wheel_radius=0.17500000000000002");
  Parameters q = wheelParams();
  q.fromJson(nlohmann::json::parse(p.toJson().dump()), "meta.json");
  EXPECT_EQ(q.canonical(), p.canonical());
  EXPECT_EQ(q.numbers("slips")[1], 0.30000000000000004);
  nlohmann::json bad = nlohmann::json::parse(p.toJson().dump());
  bad["passes"] = "two";
  EXPECT_THROW(q.fromJson(bad, "meta.json"), InputError);
}

TEST(StudyParameters, ListShowsEveryParameterWithDefaultUnitAndMeaning) {
  Parameters p = wheelParams();
  p.set("passes=2");
  std::ostringstream out;
  p.printList(out);
  const std::string text = out.str();
  for (const char* s : {"soils", "A,B", "slips", "0.1,0.5", "wheel_radius", "0.175", " m ", "wheel radius", "[> 0]",
                        "one of: wong-reece, literal", "(now 2, from --set)"})
    EXPECT_NE(text.find(s), std::string::npos) << s << "\n" << text;
}

TEST(StudyParameters, NonFiniteNumbersAreRefusedWhereverTheyComeFromBoundsOrNot) {
  Parameters p;
  p.addNumber("free", 1.0, "-", "no bounds");
  p.addNumbers("list", {1.0}, "-", "no bounds");
  for (const char* bad : {"free=inf", "free=-inf", "free=nan", "free=Infinity", "list=1,NaN"}) {
    Parameters q = p;
    const std::string e = inputError([&] { q.set(bad); });
    EXPECT_NE(e.find("must be finite"), std::string::npos) << bad << ": " << e;
    EXPECT_EQ(e.rfind("--set: field '", 0), 0u) << e;
  }
  EXPECT_NE(inputError([&] { p.set("free=1e309"); }).find("'1e309' is not a finite number"), std::string::npos);
  {
    Parameters q = p;
    const std::string e = inputError([&] { q.loadConfigText("list = [1.0, -inf]\n", "cfg.toml"); });
    EXPECT_NE(e.find("cfg.toml:1: field 'list': -inf: must be finite"), std::string::npos) << e;
  }
  // A default (a study's own mistake) is checked too.
  Parameters d;
  d.addNumber("x", std::numeric_limits<double>::infinity(), "-", "bad default");
  const std::string e = inputError([&] { d.validate(); });
  EXPECT_NE(e.find("field 'x': inf: must be finite (the default)"), std::string::npos) << e;
}

TEST(StudyParameters, BoundedMeansBothEndsOfANumericParameter) {
  Parameters p;
  EXPECT_TRUE(p.addNumber("a", 1, "-", "").atLeast(0).atMost(2).bounded());
  EXPECT_FALSE(p.addNumber("b", 1, "-", "").above(0).bounded());
  EXPECT_FALSE(p.addNumbers("c", {1}, "-", "").below(3).bounded());
  EXPECT_TRUE(p.addInteger("d", 1, "-", "").above(0).below(3).bounded());
  EXPECT_TRUE(p.spec("d").numeric());
  EXPECT_FALSE(p.addText("e", "x", "-", "").numeric());
  // Subnormal and huge values parse, then stop at a plausible range.
  p.addNumber("f", 1, "-", "").atLeast(1e-3).atMost(10);
  p.set("f=1e-320");
  EXPECT_NE(inputError([&] { p.validate(); }).find("field 'f': 1e-320 is out of range: must be >= 0.001, <= 10"),
            std::string::npos);
}
