// Multipass compaction, Eqs. (4.8)-(4.10).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "rover/core/Error.hpp"
#include "rover/terramechanics/Multipass.hpp"
#include "rover/terramechanics/SoilFile.hpp"

using namespace rover::terra;

namespace {
Soil table411() { return loadSoil(ROVER_SOURCE_DIR "/data/soils/table4_11.toml"); }
}

TEST(Multipass, FirstWheelSeesTheUntouchedSoil) {
  const Soil s = table411();
  const Soil m = multipassSoil(s, 0, 0.7);
  EXPECT_EQ(m.c, s.c);
  EXPECT_EQ(m.K, s.K);
  EXPECT_EQ(m.k_phi, s.k_phi);
  EXPECT_EQ(multipassFactor(s.multipass, 0, 0.7), 1.0);
}

TEST(Multipass, FactorAndUpdatedParametersFollowEquations48To410) {
  const Soil s = table411();
  for (int np : {1, 2, 5})
    for (double slip : {0.0, 0.1, 0.5, 0.9}) {
      const double f = 1.0 + (1.0 - std::exp(-slip / 0.1178)) * 0.1672 + 0.0348 * np;  // Eq. (4.8)
      EXPECT_NEAR(multipassFactor(s.multipass, np, slip), f, 1e-15);
      const Soil m = multipassSoil(s, np, slip);
      EXPECT_NEAR(m.c, 220.0 * f, 1e-12);                   // Eq. (4.9)
      EXPECT_NEAR(m.K, 0.015 * (2.0 - f), 1e-15);           // Eq. (4.10)
      EXPECT_NEAR(m.k_phi, 820e3 * f, 1e-6);                // moduli follow the density
      EXPECT_NEAR(m.k_c, 1400.0 * f, 1e-9);
      EXPECT_EQ(m.n, s.n);
      EXPECT_EQ(m.phi, s.phi);
    }
}

// The corrections come from the untouched soil: pass 3 is not pass 2 applied twice.
TEST(Multipass, NotCompounded) {
  const Soil s = table411();
  const Soil third = multipassSoil(s, 2, 0.5);
  const Soil twice = multipassSoil(multipassSoil(s, 1, 0.5), 1, 0.5);
  const double f2 = multipassFactor(s.multipass, 2, 0.5);
  EXPECT_NEAR(third.c, s.c * f2, 1e-12);
  EXPECT_GT(std::abs(twice.c - third.c), 1.0);
}

TEST(Multipass, ModuliFollowDensityCanBeSwitchedOff) {
  Soil s = table411();
  s.multipass.moduli_follow_density = false;
  const Soil m = multipassSoil(s, 2, 0.5);
  EXPECT_EQ(m.k_phi, s.k_phi);
  EXPECT_EQ(m.k_c, s.k_c);
  EXPECT_GT(m.c, s.c);
}

// A towed or braked previous pass (negative slip) compacts like a zero-slip pass.
TEST(Multipass, NegativePreviousSlipCountsAsZero) {
  const Soil s = table411();
  EXPECT_EQ(multipassFactor(s.multipass, 1, -0.3), multipassFactor(s.multipass, 1, 0.0));
  EXPECT_NEAR(multipassFactor(s.multipass, 1, 0.0), 1.0348, 1e-15);
}

// Eq. (4.10) shrinks K with every pass; a pass count that would make it vanish is refused.
TEST(Multipass, RejectsNonPositiveK) {
  const Soil s = table411();
  // f >= 2 when 1 + (1 - e^{-1/k1}) k2 + k3 n_p >= 2, i.e. n_p >= 24 at full slip.
  EXPECT_NO_THROW(multipassSoil(s, 23, 1.0));
  EXPECT_THROW(multipassSoil(s, 24, 1.0), rover::InputError);
  EXPECT_THROW(multipassSoil(s, -1, 0.5), rover::InputError);
}

// The previous pass's slip is computed: NaN or inf there is a failed
// computation (ComputationError, exit 1), not bad input (InputError, exit 2).
// The first pass does not read it.
TEST(Multipass, NonFinitePreviousSlipIsAComputationError) {
  const Soil s = table411();
  EXPECT_THROW(multipassSoil(s, 1, std::nan("")), rover::ComputationError);
  EXPECT_THROW(multipassSoil(s, 2, std::numeric_limits<double>::infinity()), rover::ComputationError);
  EXPECT_NO_THROW(multipassSoil(s, 0, std::nan("")));
}
