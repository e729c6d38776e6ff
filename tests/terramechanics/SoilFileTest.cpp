// Every shipped soil against the thesis tables, in the thesis units (k_phi in
// kN/m^(n+2)), so that a unit slip in a data file cannot pass; and the error
// messages for bad soil files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "TestTempDir.hpp"
#include "rover/core/Error.hpp"
#include "rover/terramechanics/SoilFile.hpp"

using namespace rover;
using namespace rover::terra;

namespace {
struct ThesisSoil {
  const char* file;
  const char* table;
  double n, c, phi_deg, k_c, k_phi_kN, K;
};
const ThesisSoil kThesis[] = {
    {"table3_1.toml", "Table 3.1", 1, 800, 37.2, 1370, 814, 0.025},
    {"A.toml", "Table 4.1", 1, 220, 33.1, 1400, 2000, 0.015},
    {"B.toml", "Table 4.1", 1, 220, 33.1, 1400, 820, 0.015},
    {"table4_4_case1.toml", "Table 4.4", 1, 220, 33.1, 1400, 820, 0.015},
    {"table4_4_case2.toml", "Table 4.4", 1, 220, 34.1, 1400, 1410, 0.015},
    {"table4_4_case3.toml", "Table 4.4", 1, 220, 36.1, 1400, 2000, 0.015},
    {"table4_8_slope1.toml", "Table 4.8", 1, 220, 33.1, 1400, 2000, 0.015},
    {"table4_8_slope2.toml", "Table 4.8", 1, 220, 33.1, 1400, 1410, 0.015},
    {"table4_8_slope3.toml", "Table 4.8", 1, 220, 33.1, 1400, 820, 0.015},
    {"table4_10_senatore_sandu.toml", "Table 4.10", 0.7, 1150, 31.1, 22131, 441, 0.015},
    {"table4_11.toml", "Table 4.11", 1, 220, 33.1, 1400, 820, 0.015},
    {"tableA_1.toml", "Table A.1", 1, 220, 33.1, 1400, 2000, 0.015},
};
std::string dataDir() { return ROVER_SOURCE_DIR "/data/soils/"; }

std::string writeTemp(const rover::test::TestTempDir& dir, const std::string& name, const std::string& text) {
  auto p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

const char* kGood = R"(name = "X"
source = "test"
n = 1.0
c = 220.0
phi_deg = 33.1
k_c = 1400.0
k_phi = 820000.0
K = 0.015
)";

// Replaces the line starting with `key` by `replacement` (or deletes it).
std::string edit(const std::string& key, const std::string& replacement) {
  std::string out, line;
  std::istringstream in(kGood);
  while (std::getline(in, line)) {
    if (line.rfind(key + " ", 0) == 0) {
      if (!replacement.empty()) out += replacement + "\n";
    } else {
      out += line + "\n";
    }
  }
  return out;
}

void expectInputError(const std::string& text, int line, const std::string& field, const std::string& message = "",
                      std::vector<double> widths = {}) {
  const rover::test::TestTempDir dir("soil_file");
  const auto path = writeTemp(dir, "bad.toml", text);
  try {
    loadSoil(path, widths);
    FAIL() << "expected InputError for field " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(SoilFiles, EveryShippedSoilMatchesTheThesisInThesisUnits) {
  for (const auto& t : kThesis) {
    const Soil s = loadSoil(dataDir() + t.file);
    EXPECT_EQ(s.source, t.table) << t.file;
    EXPECT_DOUBLE_EQ(s.n, t.n) << t.file;
    EXPECT_DOUBLE_EQ(s.c, t.c) << t.file;
    EXPECT_NEAR(radToDeg(s.phi), t.phi_deg, 1e-12) << t.file;
    EXPECT_DOUBLE_EQ(s.k_c, t.k_c) << t.file;
    EXPECT_NEAR(kPhiToThesisUnits(s.k_phi), t.k_phi_kN, 1e-9) << t.file;  // kN/m^(n+2)
    EXPECT_DOUBLE_EQ(s.K, t.K) << t.file;
  }
  // Table 4.9 / 4.11 multipass constants.
  const Soil s411 = loadSoil(dataDir() + "table4_11.toml");
  EXPECT_DOUBLE_EQ(s411.multipass.k1, 0.1178);
  EXPECT_DOUBLE_EQ(s411.multipass.k2, 0.1672);
  EXPECT_DOUBLE_EQ(s411.multipass.k3, 0.0348);
}

TEST(SoilFiles, UnitConversionAtTheBoundary) {
  EXPECT_DOUBLE_EQ(kPhiFromThesisUnits(820.0), 820000.0);
  EXPECT_DOUBLE_EQ(kPhiToThesisUnits(2.0e6), 2000.0);
}

TEST(SoilFiles, OptionalTablesTakeDefaults) {
  const Soil s = parseSoil(kGood, "inline");
  EXPECT_EQ(s.c_z, 0.0);
  EXPECT_EQ(s.stress_peak.a0, 0.4);
  EXPECT_EQ(s.stress_peak.a1, 0.3);
  EXPECT_EQ(s.multipass.k1, 0.1178);
  EXPECT_TRUE(s.multipass.moduli_follow_density);
  EXPECT_EQ(s.K_y, 0.0);  // unset: the lateral model uses K
  EXPECT_EQ(s.lateralShearModulus(), s.K);
  EXPECT_EQ(s.density_kg_m3, 1600.0);
}

TEST(SoilFiles, LateralFieldsParseAndRoundTrip) {
  const Soil s = parseSoil(std::string(kGood) + "K_y = 0.025\ndensity_kg_m3 = 1450.0\n", "inline");
  EXPECT_EQ(s.K_y, 0.025);
  EXPECT_EQ(s.lateralShearModulus(), 0.025);
  EXPECT_EQ(s.density_kg_m3, 1450.0);
  const Soil back = parseSoil(formatSoil(s), "formatted");
  EXPECT_EQ(back.K_y, s.K_y);
  EXPECT_EQ(back.density_kg_m3, s.density_kg_m3);
  const Soil unset = parseSoil(formatSoil(parseSoil(kGood, "inline")), "formatted");
  EXPECT_EQ(unset.K_y, 0.0);  // an unset K_y is not written: it keeps following K
}

TEST(SoilFiles, FormatRoundTrips) {
  for (const auto& t : kThesis) {
    const Soil s = loadSoil(dataDir() + t.file);
    const Soil back = parseSoil(formatSoil(s, "round trip"), "formatted");
    EXPECT_EQ(back.name, s.name);
    EXPECT_EQ(back.n, s.n);
    EXPECT_EQ(back.c, s.c);
    EXPECT_EQ(back.phi, s.phi);
    EXPECT_EQ(back.k_c, s.k_c);
    EXPECT_EQ(back.k_phi, s.k_phi);
    EXPECT_EQ(back.K, s.K);
    EXPECT_EQ(back.multipass.k2, s.multipass.k2);
  }
}

TEST(SoilFiles, BadFilesNameFileLineAndField) {
  expectInputError(edit("k_phi", ""), 1, "k_phi");                        // missing field
  expectInputError(edit("k_phi", "k_phi = \"soft\""), 7, "k_phi");        // not a number
  expectInputError(edit("k_phi", "k_phi = -820000.0"), 7, "k_phi");       // negative modulus
  // A negative k_c is admissible only with k_phi > 0 (k_c/b + k_phi > 0 for some b).
  std::string negative_kc = edit("k_phi", "k_phi = 0.0");
  negative_kc.replace(negative_kc.find("k_c = 1400.0"), 12, "k_c = -1.0");
  expectInputError(negative_kc, 6, "k_c", "needs k_phi > 0");
  expectInputError(edit("K", "K = 0.0"), 8, "K");
  expectInputError(edit("n", "n = 1.0\nkphi = 3.0"), 4, "kphi");          // misspelt key
  expectInputError(std::string(kGood) + "[multipass]\nk1 = \"x\"\n", 10, "multipass.k1");
  expectInputError(edit("c", "c = 220.0 extra"), 4, "");                  // TOML syntax error
  expectInputError(std::string(kGood) + "K_y = 0.0\n", 9, "K_y");         // K_y given must be positive
  expectInputError(std::string(kGood) + "K_y = -0.01\n", 9, "K_y");
  expectInputError(std::string(kGood) + "K_y = \"soft\"\n", 9, "K_y");
  expectInputError(std::string(kGood) + "density_kg_m3 = -1600.0\n", 9, "density_kg_m3");
  expectInputError(std::string(kGood) + "density_kg_m3 = 0.0\n", 9, "density_kg_m3");
  expectInputError(std::string(kGood) + "density_kg_m3 = nan\n", 9, "density_kg_m3");
  expectInputError(std::string(kGood) + "density = 1600.0\n", 9, "density");  // misspelt key
}

// Non-finite numbers say so, whatever the field's range; finite ones outside
// the plausible range (SoilRanges) are rejected where they are read.
TEST(SoilFiles, NonFiniteAndImplausibleValuesAreRejectedWhereRead) {
  for (const char* v : {"nan", "inf", "-inf"}) {
    expectInputError(edit("k_phi", std::string("k_phi = ") + v), 7, "k_phi", "must be finite");
    expectInputError(edit("k_c", std::string("k_c = ") + v), 6, "k_c", "must be finite");
    expectInputError(edit("n", std::string("n = ") + v), 3, "n", "must be finite");
    expectInputError(edit("K", std::string("K = ") + v), 8, "K", "must be finite");
    expectInputError(std::string(kGood) + "[stress_peak]\na0 = " + v + "\n", 10, "stress_peak.a0", "must be finite");
  }
  expectInputError(edit("k_phi", "k_phi = 1e308"), 7, "k_phi", "must be in [0, 1e+12]");
  expectInputError(edit("k_c", "k_c = -1e300"), 6, "k_c", "must be in [-1e+11, 1e+11]");
  expectInputError(edit("n", "n = 7.0"), 3, "n", "must be in [0.01, 3]");
  // Lower bounds catch unit slips (K in mm written as m reads 1e3 too large;
  // in um as mm, 1e-6): a vanishing K or n is not a soil.
  expectInputError(edit("n", "n = 1e-300"), 3, "n", "must be in [0.01, 3]");
  expectInputError(edit("K", "K = 1e-300"), 8, "K", "must be in [1e-05, 1]");
  expectInputError(edit("c", "c = 5e6"), 4, "c", "must be in [0, 1e+06]");
  expectInputError(edit("K", "K = 2.0"), 8, "K", "must be in [1e-05, 1]");
  expectInputError(std::string(kGood) + "[multipass]\nk3 = 50.0\n", 10, "multipass.k3", "must be in [0, 10]");
  // The largest values of the ranges themselves are accepted.
  EXPECT_NO_THROW(parseSoil(edit("k_phi", "k_phi = 1e12"), "inline"));
  EXPECT_NO_THROW(parseSoil(edit("n", "n = 3.0"), "inline"));
  EXPECT_NO_THROW(parseSoil(edit("K", "K = 1e-5"), "inline"));
  EXPECT_NO_THROW(parseSoil(edit("n", "n = 0.01"), "inline"));
}

// A negative k_c (as least-squares pressure-sinkage fits give) is accepted
// when k_c/b + k_phi > 0 for the wheel width in use, rejected with the file,
// the line of k_c and the smallest admissible width otherwise.
TEST(SoilFiles, NegativeKcIsCheckedAgainstTheWheelWidth) {
  const std::string text = edit("k_c", "k_c = -100000.0");  // -k_c/k_phi = 0.122 m
  const Soil s = parseSoil(text, "inline");
  EXPECT_EQ(s.k_c, -100000.0);
  EXPECT_NO_THROW(parseSoil(text, "inline", std::vector<double>{0.15, 0.3}));
  EXPECT_NEAR(s.pressureModulus(0.15), -100000.0 / 0.15 + 820000.0, 1e-6);
  expectInputError(text, 6, "k_c", "b > -k_c/k_phi = 0.12195", {0.15, 0.1});
  expectInputError(text, 6, "k_c", "k_c/b + k_phi = -180000 <= 0", {0.1});
  // Positive k_c: every width works.
  EXPECT_NO_THROW(parseSoil(kGood, "inline", std::vector<double>{1e-3, 10.0}));
}

// The a0/a1 limits of Soil.hpp are the ones checked: a0 in [0, 1] and
// a0 + a1 in [0, 1]; a0 - a1 < 0 (braking side, clamped by the patch) is allowed.
TEST(SoilFiles, StressPeakLimitsMatchTheHeader) {
  auto withPeak = [](const std::string& a0, const std::string& a1) {
    return std::string(kGood) + "[stress_peak]\na0 = " + a0 + "\na1 = " + a1 + "\n";
  };
  EXPECT_NO_THROW(parseSoil(withPeak("0.2", "0.5"), "inline"));
  EXPECT_NO_THROW(parseSoil(withPeak("0.0", "1.0"), "inline"));
  EXPECT_NO_THROW(parseSoil(withPeak("0.43", "0.32"), "inline"));  // Wong and Reece
  expectInputError(withPeak("0.5", "0.6"), 11, "stress_peak.a1", "a0 + a1 must be in [0, 1]");
  expectInputError(withPeak("0.2", "-0.3"), 11, "stress_peak.a1", "a0 + a1 must be in [0, 1]");
  expectInputError(withPeak("1.1", "-0.5"), 10, "stress_peak.a0", "must be in [0, 1]");
}

TEST(SoilFiles, MissingFileIsAnInputError) {
  EXPECT_THROW(loadSoil("/nonexistent/soil.toml"), InputError);
}
