#include "rover/rovers/PlanarRoverFile.hpp"

#include <cmath>
#include <set>
#include <toml++/toml.h>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Error.hpp"

namespace rover::rovers {
namespace {

int lineOf(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  const toml::table* table(const toml::table& root, const char* key, bool required) const {
    const toml::node* node = root.get(key);
    if (!node) {
      if (required) throw InputError(source_, 1, key, "missing table [" + std::string(key) + "] (required)");
      return nullptr;
    }
    if (auto t = node->as_table()) return t;
    throw InputError(source_, lineOf(*node), key, "expected a table [" + std::string(key) + "]");
  }

  double number(const toml::table& t, const std::string& prefix, const char* key, bool required, double fallback,
                int table_line) const {
    const toml::node* node = t.get(key);
    const std::string field = prefix + key;
    if (!node) {
      if (required) throw InputError(source_, table_line, field, "missing (required)");
      return fallback;
    }
    double x = 0.0;
    if (auto v = node->as_floating_point())
      x = v->get();
    else if (auto i = node->as_integer())
      x = static_cast<double>(i->get());
    else
      throw InputError(source_, lineOf(*node), field, "expected a number");
    if (!std::isfinite(x)) throw InputError(source_, lineOf(*node), field, "must be finite");
    return x;
  }

  // Checks a value read by number(): condition, else the message at the value's line.
  void require(bool ok, const toml::table& t, const std::string& prefix, const char* key,
               const std::string& problem) const {
    if (ok) return;
    const toml::node* node = t.get(key);
    throw InputError(source_, node ? lineOf(*node) : 1, prefix + key, problem);
  }

  std::string text(const toml::table& t, const char* key, bool required) const {
    const toml::node* node = t.get(key);
    if (!node) {
      if (required) throw InputError(source_, 1, key, "missing (required)");
      return "";
    }
    if (auto v = node->as_string()) return v->get();
    throw InputError(source_, lineOf(*node), key, "expected a string");
  }

  void rejectUnknown(const toml::table& t, const std::string& prefix, const std::set<std::string>& known) const {
    for (auto&& [key, node] : t) {
      const std::string k(key.str());
      if (!known.count(k)) throw InputError(source_, lineOf(node), prefix + k, "unknown key");
    }
  }

 private:
  std::string source_;
};

}  // namespace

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
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(source, static_cast<int>(e.source().begin.line), "",
                     "TOML syntax error: " + std::string(e.description()));
  }
  Reader r(source);
  r.rejectUnknown(root, "", {"name", "source", "gravity", "body", "wheels", "geometry", "payload", "predictive"});
  RoverDescription d;
  d.source = source;
  PlanarRoverParameters& p = d.base;
  p.name = r.text(root, "name", true);
  d.origin = r.text(root, "source", false);
  p.gravity = r.number(root, "", "gravity", false, 9.81, 1);
  r.require(p.gravity > 0.0, root, "", "gravity", "must be > 0");

  auto section = [&](const char* key, bool required, const std::set<std::string>& known,
                     int& line) -> const toml::table* {
    const toml::table* t = r.table(root, key, required);
    if (t) {
      line = lineOf(*root.get(key));
      r.rejectUnknown(*t, std::string(key) + ".", known);
    }
    return t;
  };
  auto positive = [&](const toml::table& t, const char* tbl, const char* key, int line) {
    const std::string prefix = std::string(tbl) + ".";
    const double x = r.number(t, prefix, key, true, 0.0, line);
    r.require(x > 0.0, t, prefix, key, "must be > 0");
    return x;
  };

  int line = 1;
  const toml::table& body = *section("body", true, {"mass", "inertia"}, line);
  p.body_mass = positive(body, "body", "mass", line);
  p.body_inertia = positive(body, "body", "inertia", line);

  const toml::table& wh = *section("wheels", true, {"per_axle", "mass", "inertia", "radius", "width"}, line);
  {
    const double n = r.number(wh, "wheels.", "per_axle", false, 1.0, line);
    r.require(n >= 1.0 && n == std::floor(n) && n <= 16, wh, "wheels.", "per_axle", "must be an integer in [1, 16]");
    p.wheels_per_axle = static_cast<int>(n);
  }
  p.wheel_mass = p.wheels_per_axle * positive(wh, "wheels", "mass", line);
  p.wheel_inertia = p.wheels_per_axle * positive(wh, "wheels", "inertia", line);
  p.wheel_radius = positive(wh, "wheels", "radius", line);
  p.wheel_width = positive(wh, "wheels", "width", line);

  const toml::table& geo = *section("geometry", true, {"b1", "b2", "h"}, line);
  p.b1 = r.number(geo, "geometry.", "b1", true, 0.0, line);
  p.b2 = r.number(geo, "geometry.", "b2", true, 0.0, line);
  p.h = r.number(geo, "geometry.", "h", true, 0.0, line);
  r.require(p.b1 + p.b2 > 0.0, geo, "geometry.", "b2", "the wheelbase b1 + b2 must be > 0");

  if (const toml::table* pl = section("payload", false, {"mass", "x", "y", "inertia"}, line)) {
    d.payload.mass = r.number(*pl, "payload.", "mass", true, 0.0, line);
    r.require(d.payload.mass >= 0.0, *pl, "payload.", "mass", "must be >= 0");
    d.payload.x = r.number(*pl, "payload.", "x", true, 0.0, line);
    d.payload.y = r.number(*pl, "payload.", "y", false, 0.0, line);
    d.payload.inertia = r.number(*pl, "payload.", "inertia", false, 0.0, line);
    r.require(d.payload.inertia >= 0.0, *pl, "payload.", "inertia", "must be >= 0");
  }
  if (const toml::table* pr = section("predictive", false, {"c_z", "speed_regularization"}, line)) {
    d.predictive.c_z = r.number(*pr, "predictive.", "c_z", false, 0.0, line);
    r.require(d.predictive.c_z >= 0.0, *pr, "predictive.", "c_z", "must be >= 0");
    d.predictive.speed_regularization =
        r.number(*pr, "predictive.", "speed_regularization", false, d.predictive.speed_regularization, line);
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
