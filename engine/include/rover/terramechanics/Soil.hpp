#pragma once
/// \file Soil.hpp
/// Soil parameters of the Bekker / Wong-Reece wheel-soil model, in SI units.
///
/// The thesis tables give k_phi in kN/m^(n+2); inside the code every value is SI
/// (k_phi in N/m^(n+2)). The conversion happens only at the boundary: the soil
/// files of data/soils/ hold SI values with the thesis value in a comment, and
/// kPhiFromThesisUnits() is the one place that multiplies by 1000.

#include <string>

namespace rover::terra {

/// Wong-Reece rear region of the normal stress (Eq. 3.11 extended): the stress
/// peaks at theta_m = (a0 + a1 i) theta_1. See WongReeceWheel.hpp.
///
/// The default pair 0.4 / 0.3 is the one that reproduces the thesis's fitted
/// F_D-vs-F_n curves (README, Terramechanics: within 2.1 % of all thirty
/// polynomial values); it is our choice, not a value the thesis prints.
/// Published values, for what they are: Wong and Reece (1967) a0 = 0.43,
/// a1 = 0.32; public transcriptions of Ishigami et al. (2007) give a1 = 0.15
/// for their sand, so the pair 0.4 / 0.3 is not theirs.
struct StressPeak {
  double a0 = 0.4;  ///< [-] see above
  double a1 = 0.3;  ///< [-] see above
};

/// Senatore-Sandu multipass constants, Eqs. (4.8)-(4.10); defaults Table 4.9/4.11.
struct MultipassConstants {
  double k1 = 0.1178;  ///< [-]
  double k2 = 0.1672;  ///< [-]
  double k3 = 0.0348;  ///< [-]
  /// When true (default) the pressure-sinkage moduli k_c and k_phi are scaled by
  /// the same factor as the density (Eq. 4.8); when false only c and K change.
  bool moduli_follow_density = true;
};

/// One soil. All members SI.
struct Soil {
  std::string name;
  std::string source;
  double n = 1.0;      ///< sinkage exponent [-]
  double c = 0.0;      ///< cohesion [Pa]
  double phi = 0.0;    ///< internal friction angle [rad] (files give phi_deg)
  double k_c = 0.0;    ///< cohesive modulus [N/m^(n+1)]
  double k_phi = 0.0;  ///< frictional modulus [N/m^(n+2)]
  double K = 0.0;      ///< shear deformation modulus [m]
  double c_z = 0.0;    ///< Azimi normal damping [N s/m]; 0 = classical model
  /// Lateral shear deformation modulus of the side shear (Ishigami et al. 2007)
  /// [m]; 0 = unset, the lateral model then uses K (lateralShearModulus()).
  double K_y = 0.0;
  /// Bulk density [kg/m^3], used only by the bulldozing term of the lateral
  /// model. Default: 1600 kg/m^3, the customary bulk density of loose dry sand
  /// (an assumed engineering value; the thesis's soil tables give no density,
  /// THESIS_CH4.md A14). Eq. (4.8) scales it with the passes (Multipass.hpp).
  double density_kg_m3 = 1600.0;
  StressPeak stress_peak;
  MultipassConstants multipass;

  /// Pressure-sinkage stiffness k_c/b + k_phi of Eq. (3.11) for wheel width b [m].
  double pressureModulus(double width) const { return k_c / width + k_phi; }
  /// K_y if set, else K [m].
  double lateralShearModulus() const { return K_y > 0.0 ? K_y : K; }
};

/// k_phi given in kN/m^(n+2), as in the thesis tables, to SI N/m^(n+2).
constexpr double kPhiFromThesisUnits(double k_phi_kN) { return k_phi_kN * 1000.0; }
/// Inverse of kPhiFromThesisUnits().
constexpr double kPhiToThesisUnits(double k_phi_SI) { return k_phi_SI / 1000.0; }

constexpr double kPi = 3.14159265358979323846;
constexpr double degToRad(double deg) { return deg * kPi / 180.0; }
constexpr double radToDeg(double rad) { return rad * 180.0 / kPi; }

/// Plausible ranges of the soil parameters, SI. Generous (two to four orders
/// of magnitude beyond the soils of Wong's tables and the thesis), they catch
/// unit slips and typos such as k_phi = 1e308 at the reader instead of a late
/// failure inside a solver. The README (Conventions, soil files) lists them.
struct SoilRanges {
  double n_min = 0.01;             ///< n in [0.01, 3]: published n are 0.2-1.6; below 0.01 p ~ z^n is a step
  double n_max = 3.0;
  double c_max = 1e6;              ///< c in [0, 1 MPa]
  double k_c_abs_max = 1e11;       ///< k_c in [-1e11, 1e11] N/m^(n+1)
  double k_phi_max = 1e12;         ///< k_phi in [0, 1e12] N/m^(n+2)
  double K_min = 1e-5;             ///< K in [1e-5, 1] m: published K are 1e-3-5e-2 m; 1e-5 m is a unit slip (mm for m)
  double K_max = 1.0;
  double c_z_max = 1e7;            ///< c_z in [0, 1e7] N s/m
  double multipass_max = 10.0;     ///< k1 in (0, 10], k2, k3 in [0, 10]
};

/// Checks physical admissibility; throws InputError naming `source` and the
/// field. Every value must be finite ("must be finite" for inf and nan) and
/// in its SoilRanges range; phi in [0, 90) deg; k_c may be negative (only
/// k_c/b + k_phi matters, Eq. 3.11) when k_phi > 0, and k_c, k_phi are not
/// both zero; K_y >= 0 (0 = same as K); density > 0; a0 in [0, 1] and a0 + a1 in [0, 1], i.e. theta_m/theta_1 =
/// a0 + a1 i in [0, 1] for every driving slip i in [0, 1]. When braking
/// (i < 0) a0 + a1 i may fall below 0; the patch then clamps the ratio to 0
/// (ContactPatch.hpp), the peak at the bottom of the wheel.
void validateSoil(const Soil& soil, const std::string& source = "");

/// The width-dependent part: k_c/b + k_phi > 0 for the wheel width b [m] in
/// use (field "k_c" in the error; it says the smallest admissible width when
/// k_c < 0).
void validateSoilForWidth(const Soil& soil, double width, const std::string& source = "");

}  // namespace rover::terra
