#include "rover/terramechanics/Multipass.hpp"

#include <algorithm>
#include <cmath>

#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"

namespace rover::terra {

double multipassFactor(const MultipassConstants& m, int previous_passes, double previous_slip) {
  if (previous_passes <= 0) return 1.0;
  const double i = std::clamp(previous_slip, 0.0, 1.0);
  return 1.0 + (1.0 - std::exp(-i / m.k1)) * m.k2 + m.k3 * previous_passes;  // Eq. (4.8)
}

void multipassSoil(const Soil& untouched, int previous_passes, double previous_slip, Soil& out) {
  if (previous_passes < 0)
    throw InputError("multipass: the number of previous passes must be >= 0, got " + std::to_string(previous_passes));
  // The previous pass's slip comes from a computation (the leading wheel's
  // state), not from a file: a NaN there is a failed computation, not bad input.
  if (previous_passes > 0 && !std::isfinite(previous_slip))
    throw ComputationError("multipass: the slip of the previous pass is not a finite number (" +
                           formatNumber(previous_slip) + "): the computation of the leading wheel failed");
  const double f = multipassFactor(untouched.multipass, previous_passes, previous_slip);
  if (!(2.0 - f > 0.0))
    throw InputError(untouched.source, 0, "multipass",
                     "soil '" + untouched.name + "': after " + std::to_string(previous_passes) +
                         " passes the compaction factor f = " + formatNumber(f) +
                         " makes K (2 - f) <= 0 (Eq. 4.10); the multipass constants do not extend this far");
  const bool moduli = untouched.multipass.moduli_follow_density;
  out.c = untouched.c * f;              // Eq. (4.9)
  out.K = untouched.K * (2.0 - f);      // Eq. (4.10)
  // The lateral modulus is the same soil property measured across the wheel:
  // it follows K (0, "unset", stays 0 and so keeps following K).
  out.K_y = untouched.K_y * (2.0 - f);
  out.density_kg_m3 = untouched.density_kg_m3 * f;  // Eq. (4.8): the density itself
  out.k_c = moduli ? untouched.k_c * f : untouched.k_c;  // moduli follow the density, Eq. (4.8)
  out.k_phi = moduli ? untouched.k_phi * f : untouched.k_phi;
  out.n = untouched.n;
  out.phi = untouched.phi;
  out.c_z = untouched.c_z;
  out.stress_peak = untouched.stress_peak;
  out.multipass = untouched.multipass;
}

Soil multipassSoil(const Soil& untouched, int previous_passes, double previous_slip) {
  Soil s = untouched;
  multipassSoil(untouched, previous_passes, previous_slip, s);
  return s;
}

}  // namespace rover::terra
