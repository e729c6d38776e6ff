#pragma once
/// \file Multipass.hpp
/// Soil compaction by the wheels ahead in the same rut (Section 4.12.1,
/// Senatore and Sandu's model, Eqs. 4.8-4.10). Called before the force model,
/// which itself stays unchanged.
///
///   f = 1 + (1 - exp(-i_s0 / k1)) k2 + k3 n_p
///   c   -> f c          (Eq. 4.9)
///   K   -> (2 - f) K    (Eq. 4.10)
///   density -> f density (Eq. 4.8); the longitudinal model has no density, so
///   with moduli_follow_density (default) k_c and k_phi follow it: -> f k_c, f k_phi.
///   The density itself (used by the lateral bulldozing term) is scaled by f,
///   and the lateral shear modulus K_y, when set, by 2 - f like K.
///
/// Choices (documented in the README):
///   - the corrections are always applied to the untouched soil, never compounded;
///   - n_p = 0 (the first wheel of a train) returns the untouched soil;
///   - a negative previous slip (a braked or towed pass, i_s0 < 0) is taken as
///     0: the exponential fitted to driven passes would otherwise soften the
///     soil, whereas Holm's experiments show towed passes change it only slightly;
///   - K must stay positive: f >= 2 is rejected with an InputError.

#include "rover/terramechanics/Soil.hpp"

namespace rover::terra {

/// Compaction factor f of Eqs. (4.8)-(4.10) for n_p previous passes, the last
/// of them at slip i_s0.
double multipassFactor(const MultipassConstants& constants, int previous_passes, double previous_slip);

/// The soil seen by a wheel after `previous_passes` passes over the untouched
/// soil `untouched`, the last at slip `previous_slip`. Throws InputError when
/// previous_passes < 0 or K would become zero or negative, ComputationError
/// when previous_slip is not finite (it comes from a computation).
Soil multipassSoil(const Soil& untouched, int previous_passes, double previous_slip);

/// The same into `out`, touching only the numeric parameters (no allocation:
/// for the force element, which updates the soil at every solver iteration).
/// `out` must start as a copy of `untouched`.
void multipassSoil(const Soil& untouched, int previous_passes, double previous_slip, Soil& out);

}  // namespace rover::terra
