#pragma once
/// \file PlanarRoverFile.hpp
/// Rover parameter files of data/rovers/ (TOML, SI units) for the planar
/// rover of Fig. 3.2 (PlanarRover.hpp):
///
///     name = "small rover"
///     source = "chosen for Section 3.4"
///     gravity = 9.81        # optional, magnitude [m/s^2]
///     [body]                # the main body without payload
///     mass = 14.0           # m_b [kg]
///     inertia = 0.47        # I_b about its CoM G [kg m^2]
///     [wheels]
///     per_axle = 1          # optional: physical wheels side by side per axle
///     mass = 2.0            # ONE physical wheel [kg]; m_w = per_axle x mass
///     inertia = 0.04        # ONE physical wheel about its axle [kg m^2]
///     radius = 0.2          # r [m]
///     width = 0.15          # [m]
///     [geometry]            # from G of the body (without payload)
///     b1 = 0.25             # G to the front axle [m]
///     b2 = 0.25             # G to the rear axle [m]
///     h = 0.1               # G above the axles [m]
///     [payload]             # optional movable mass (Section 3.5)
///     mass = 111.4          # [kg]
///     x = 1.2               # forward of the body's G [m]
///     y = 0.0               # above the body's G [m]
///     inertia = 0.0         # about its own CoM [kg m^2]
///     [predictive]          # optional settings of the predictive model
///     c_z = 250.0           # Azimi normal damping per physical wheel [N s/m]
///     speed_regularization = 0.001   # v_eps of WongReeceWheel [m/s]
///
/// Unknown keys are rejected; a bad value is an InputError naming the file,
/// the line and the field.

#include <filesystem>
#include <string>
#include <string_view>

#include "rover/rovers/PlanarRover.hpp"

namespace rover::rovers {

/// Settings of the predictive model read from a rover file.
struct PredictiveSettings {
  /// Azimi et al.'s normal damping c_z of Eq. (3.9) per physical wheel. The
  /// thesis gives no value with Table 3.1; the predictive model sets the
  /// soil's c_z to this (see RoverDescription::contact) [N s/m].
  double c_z = 0.0;
  double speed_regularization = 1e-3;  ///< v_eps [m/s], WongReeceWheel.hpp
};

/// What a rover file describes.
struct RoverDescription {
  std::string source;          ///< the file (for messages)
  std::string origin;          ///< its `source` field
  PlanarRoverParameters base;  ///< main body without payload
  Payload payload;             ///< mass 0 when absent
  PredictiveSettings predictive;

  /// The planar rover: base plus payload at its file position.
  PlanarRoverParameters rover() const { return withPayload(base, payload); }
  /// The planar rover with the payload moved to x (body frame of the base).
  PlanarRoverParameters roverWithPayloadAt(double x) const;
  /// The soil contact of the predictive model on `soil` (c_z and v_eps from [predictive]).
  SoilContact contact(const terra::Soil& soil) const;
};

RoverDescription loadRover(const std::filesystem::path& path);
RoverDescription parseRover(std::string_view toml_text, const std::string& source);

}  // namespace rover::rovers
