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

Soil multipassSoil(const Soil& untouched, int previous_passes, double previous_slip) {
  if (previous_passes < 0)
    throw InputError("multipass: the number of previous passes must be >= 0, got " + std::to_string(previous_passes));
  if (previous_passes == 0) return untouched;
  const double f = multipassFactor(untouched.multipass, previous_passes, previous_slip);
  if (!(2.0 - f > 0.0))
    throw InputError(untouched.source, 0, "multipass",
                     "soil '" + untouched.name + "': after " + std::to_string(previous_passes) +
                         " passes the compaction factor f = " + formatNumber(f) +
                         " makes K (2 - f) <= 0 (Eq. 4.10); the multipass constants do not extend this far");
  Soil s = untouched;
  s.c *= f;          // Eq. (4.9)
  s.K *= 2.0 - f;    // Eq. (4.10)
  if (untouched.multipass.moduli_follow_density) {
    s.k_c *= f;      // moduli follow the density, Eq. (4.8)
    s.k_phi *= f;
  }
  return s;
}

}  // namespace rover::terra
