#include "rover/rovers/PlanarRoverFile.hpp"

#include <cmath>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Error.hpp"
#include "rover/core/TomlFields.hpp"

namespace rover::rovers {

PlanarRoverParameters RoverDescription::roverWithPayloadAt(double x) const {
  Payload p = payload;
  p.x = x;
  return withPayload(base, p);
}

SoilContact RoverDescription::contact(const terra::Soil& soil) const {
  SoilContact c;
  c.soil = soil;
  c.soil.c_z = predictive.c_z;
  c.model.speed_regularization = predictive.speed_regularization;
  return c;
}

RoverDescription parseRover(std::string_view text, const std::string& source) {
  const toml::table root = parseTomlText(text, source);
  const TomlFields r(source);
  r.rejectUnknown(root, "", {"name", "source", "gravity", "body", "wheels", "geometry", "payload", "predictive"});
  RoverDescription d;
  d.source = source;
  PlanarRoverParameters& p = d.base;
  p.name = r.text(root, "", "name", true, 1);
  d.origin = r.text(root, "", "source", false, 1);
  p.gravity = r.finiteNumber(root, "", "gravity", false, 9.81, 1);
  r.require(p.gravity > 0.0, root, "", "gravity", "must be > 0");

  auto positive = [&](const toml::table& t, const char* tbl, const char* key, int line) {
    const std::string prefix = std::string(tbl) + ".";
    const double x = r.finiteNumber(t, prefix, key, true, 0.0, line);
    r.require(x > 0.0, t, prefix, key, "must be > 0");
    return x;
  };

  int line = 1;
  const toml::table& body = *r.section(root, "body", true, {"mass", "inertia"}, line);
  p.body_mass = positive(body, "body", "mass", line);
  p.body_inertia = positive(body, "body", "inertia", line);

  const toml::table& wh = *r.section(root, "wheels", true, {"per_axle", "mass", "inertia", "radius", "width"}, line);
  {
    const double n = r.finiteNumber(wh, "wheels.", "per_axle", false, 1.0, line);
    r.require(n >= 1.0 && n == std::floor(n) && n <= 16, wh, "wheels.", "per_axle", "must be an integer in [1, 16]");
    p.wheels_per_axle = static_cast<int>(n);
  }
  p.wheel_mass = p.wheels_per_axle * positive(wh, "wheels", "mass", line);
  p.wheel_inertia = p.wheels_per_axle * positive(wh, "wheels", "inertia", line);
  p.wheel_radius = positive(wh, "wheels", "radius", line);
  p.wheel_width = positive(wh, "wheels", "width", line);

  const toml::table& geo = *r.section(root, "geometry", true, {"b1", "b2", "h"}, line);
  p.b1 = r.finiteNumber(geo, "geometry.", "b1", true, 0.0, line);
  p.b2 = r.finiteNumber(geo, "geometry.", "b2", true, 0.0, line);
  p.h = r.finiteNumber(geo, "geometry.", "h", true, 0.0, line);
  r.require(p.b1 + p.b2 > 0.0, geo, "geometry.", "b2", "the wheelbase b1 + b2 must be > 0");

  if (const toml::table* pl = r.section(root, "payload", false, {"mass", "x", "y", "inertia"}, line)) {
    d.payload.mass = r.finiteNumber(*pl, "payload.", "mass", true, 0.0, line);
    r.require(d.payload.mass >= 0.0, *pl, "payload.", "mass", "must be >= 0");
    d.payload.x = r.finiteNumber(*pl, "payload.", "x", true, 0.0, line);
    d.payload.y = r.finiteNumber(*pl, "payload.", "y", false, 0.0, line);
    d.payload.inertia = r.finiteNumber(*pl, "payload.", "inertia", false, 0.0, line);
    r.require(d.payload.inertia >= 0.0, *pl, "payload.", "inertia", "must be >= 0");
  }
  if (const toml::table* pr = r.section(root, "predictive", false, {"c_z", "speed_regularization"}, line)) {
    d.predictive.c_z = r.finiteNumber(*pr, "predictive.", "c_z", false, 0.0, line);
    r.require(d.predictive.c_z >= 0.0, *pr, "predictive.", "c_z", "must be >= 0");
    d.predictive.speed_regularization =
        r.finiteNumber(*pr, "predictive.", "speed_regularization", false, d.predictive.speed_regularization, line);
    r.require(d.predictive.speed_regularization > 0.0, *pr, "predictive.", "speed_regularization", "must be > 0");
  }
  // The combined rover must be physical too (e.g. the payload does not put G
  // behind the rear axle).
  const PlanarRoverParameters combined = d.rover();
  if (combined.b1 < 0.0 || combined.b2 < 0.0)
    throw InputError(source, line, "payload.x",
                     "puts the centre of mass outside the wheelbase (b1 = " + std::to_string(combined.b1) +
                         ", b2 = " + std::to_string(combined.b2) + ")");
  return d;
}

RoverDescription loadRover(const std::filesystem::path& path) {
  return parseRover(readTextFile(path), path.string());
}

}  // namespace rover::rovers
