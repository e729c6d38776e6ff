#include "rover/terramechanics/Soil.hpp"

#include <cmath>

#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"

namespace rover::terra {

namespace {

/// Finite first ("must be finite" for inf and nan, whatever the range), then
/// the range [lo, hi] (lo excluded when lo_open).
void requireInRange(double v, const std::string& source, const char* field, double lo, double hi, bool lo_open,
                    const char* what) {
  if (!std::isfinite(v)) throw InputError(source, 0, field, std::string(what) + " must be finite, got " + formatNumber(v));
  const bool ok = (lo_open ? v > lo : v >= lo) && v <= hi;
  if (!ok)
    throw InputError(source, 0, field,
                     std::string(what) + " must be in " + (lo_open ? "(" : "[") + formatNumber(lo) + ", " +
                         formatNumber(hi) + "], got " + formatNumber(v));
}

}  // namespace

void validateSoil(const Soil& s, const std::string& source) {
  const SoilRanges R;
  requireInRange(s.n, source, "n", R.n_min, R.n_max, false, "sinkage exponent");
  requireInRange(s.c, source, "c", 0.0, R.c_max, false, "cohesion");
  if (!std::isfinite(s.phi)) throw InputError(source, 0, "phi_deg", "friction angle must be finite");
  if (!(s.phi >= 0.0 && s.phi < kPi / 2))
    throw InputError(source, 0, "phi_deg", "friction angle must be in [0, 90) deg, got " + formatNumber(radToDeg(s.phi)));
  requireInRange(s.k_c, source, "k_c", -R.k_c_abs_max, R.k_c_abs_max, false, "cohesive modulus");
  requireInRange(s.k_phi, source, "k_phi", 0.0, R.k_phi_max, false, "frictional modulus");
  // Only k_c/b + k_phi (Eq. 3.11) matters: a negative k_c (common in
  // least-squares pressure-sinkage fits) is admissible as long as some width
  // b > -k_c/k_phi gives a positive stiffness. The check for the width in
  // use is validateSoilForWidth().
  if (s.k_c < 0.0 && !(s.k_phi > 0.0))
    throw InputError(source, 0, "k_c",
                     "a negative k_c needs k_phi > 0 (k_c/b + k_phi > 0 must hold for some width b), got k_c = " +
                         formatNumber(s.k_c) + ", k_phi = " + formatNumber(s.k_phi));
  if (!(s.k_c > 0.0 || s.k_phi > 0.0)) throw InputError(source, 0, "k_phi", "k_c and k_phi cannot both be zero");
  requireInRange(s.K, source, "K", R.K_min, R.K_max, false, "shear deformation modulus");
  requireInRange(s.c_z, source, "c_z", 0.0, R.c_z_max, false, "damping");
  // No lower bound beyond > 0 for K_y: K_y -> 0 is the saturated (Coulomb)
  // side-shear limit, a model limit the lateral closed-form test uses.
  requireInRange(s.K_y, source, "K_y", 0.0, R.K_max, false, "lateral shear modulus (0 = same as K)");
  requireInRange(s.density_kg_m3, source, "density_kg_m3", 0.0, 1e5, true, "density");
  const auto& p = s.stress_peak;
  requireInRange(p.a0, source, "stress_peak.a0", 0.0, 1.0, false, "a0");
  if (!std::isfinite(p.a1)) throw InputError(source, 0, "stress_peak.a1", "a1 must be finite, got " + formatNumber(p.a1));
  if (!(p.a0 + p.a1 >= 0.0 && p.a0 + p.a1 <= 1.0))
    throw InputError(source, 0, "stress_peak.a1",
                     "a0 + a1 must be in [0, 1] so that theta_m stays inside the contact when driving, got " +
                         formatNumber(p.a0 + p.a1));
  const auto& m = s.multipass;
  requireInRange(m.k1, source, "multipass.k1", 0.0, R.multipass_max, true, "k1");
  requireInRange(m.k2, source, "multipass.k2", 0.0, R.multipass_max, false, "k2");
  requireInRange(m.k3, source, "multipass.k3", 0.0, R.multipass_max, false, "k3");
}

void validateSoilForWidth(const Soil& s, double width, const std::string& source) {
  if (!(width > 0.0) || !std::isfinite(width))
    throw InputError(source, 0, "width", "wheel width must be positive and finite, got " + formatNumber(width));
  const double k = s.pressureModulus(width);
  if (!(k > 0.0)) {
    std::string why = "k_c/b + k_phi = " + formatNumber(k) + " <= 0 for the wheel width b = " + formatNumber(width) +
                      " m, so the soil carries no load (Eq. 3.11)";
    if (s.k_c < 0.0 && s.k_phi > 0.0) why += "; with k_c < 0 it needs b > -k_c/k_phi = " + formatNumber(-s.k_c / s.k_phi) + " m";
    throw InputError(source, 0, "k_c", why);
  }
}

}  // namespace rover::terra
