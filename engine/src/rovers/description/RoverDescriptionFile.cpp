#include "rover/rovers/description/RoverDescriptionFile.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <tuple>

#include "Targets.hpp"
#include "rover/core/AtomicFile.hpp"
#include "rover/core/Error.hpp"
#include "rover/core/TomlFields.hpp"

namespace rover::description {
namespace {

std::string num(double x) {
  std::ostringstream s;
  s.precision(12);
  s << x;
  return s.str();
}

// Tolerances of the geometric checks: axes are direction cosines written with
// a few digits (1e-6), design-pose coincidences are exact arithmetic on the
// written numbers (1e-9 m).
constexpr double kUnitTol = 1e-6;
constexpr double kPointTol = 1e-9;

bool validName(const std::string& n) {
  if (n.empty() || n == "ground" || n == "*") return false;
  for (char c : n)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

// The reader of one description file: the TomlFields conventions plus
// vectors, inertias, names, shapes and arrays of tables.
class Reader {
 public:
  explicit Reader(const std::string& source) : f_(source), src_(source) {}
  const TomlFields& f() const { return f_; }
  const std::string& src() const { return src_; }

  [[noreturn]] void fail(int line, const std::string& field, const std::string& problem) const {
    throw InputError(src_, line, field, problem);
  }
  int lineOf(const toml::table& t, const char* key, int fallback) const {
    const toml::node* n = t.get(key);
    return n ? tomlLine(*n) : fallback;
  }

  // The entries of [[key]] (empty when absent).
  std::vector<const toml::table*> entries(const toml::table& root, const char* key) const {
    std::vector<const toml::table*> out;
    const toml::node* node = root.get(key);
    if (!node) return out;
    const toml::array* arr = node->as_array();
    if (!arr) fail(tomlLine(*node), key, "expected an array of tables [[" + std::string(key) + "]]");
    for (const toml::node& e : *arr) {
      const toml::table* t = e.as_table();
      if (!t) fail(tomlLine(e), key, "expected an array of tables [[" + std::string(key) + "]]");
      out.push_back(t);
    }
    return out;
  }

  // Visits every [[section]] entry with its line, its name (checked for form
  // and uniqueness in `seen`) and its field prefix "section.name.".
  template <class Fn>
  void forEachEntry(const toml::table& root, const char* section, std::set<std::string>& seen, Fn&& fn) const {
    const auto list = entries(root, section);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const toml::table& t = *list[i];
      const int line = tomlLine(t);
      const std::string n = name(t, section, i, line, seen);
      fn(t, line, n, std::string(section) + "." + n + ".");
    }
  }

  // name of an entry, checked for form and uniqueness in `seen`.
  std::string name(const toml::table& t, const std::string& section, std::size_t index, int line,
                   std::set<std::string>& seen) const {
    const std::string where = section + "[" + std::to_string(index) + "].";
    const std::string n = f_.text(t, where, "name", true, line);
    f_.require(validName(n), t, where, "name",
               "'" + n + "' is not a valid name (letters, digits, '_', '-'; not 'ground')");
    f_.require(seen.insert(n).second, t, where, "name", "duplicate name '" + n + "'");
    return n;
  }

  double number(const toml::table& t, const std::string& prefix, const char* key, int line) const {
    return f_.finiteNumber(t, prefix, key, true, 0.0, line);
  }
  double optNumber(const toml::table& t, const std::string& prefix, const char* key, double fallback) const {
    return f_.finiteNumber(t, prefix, key, false, fallback, 1);
  }
  double positive(const toml::table& t, const std::string& prefix, const char* key, int line) const {
    const double x = number(t, prefix, key, line);
    f_.require(x > 0.0, t, prefix, key, "must be > 0, got " + num(x));
    return x;
  }

  std::vector<double> numbers(const toml::table& t, const std::string& prefix, const char* key, int line,
                              std::size_t n_exact) const {
    const toml::node* node = t.get(key);
    if (!node) fail(line, prefix + key, "missing (required)");
    const toml::array* a = node->as_array();
    const std::string what =
        n_exact ? "expected an array of " + std::to_string(n_exact) + " numbers" : "expected an array of numbers";
    if (!a || (n_exact && a->size() != n_exact) || a->empty()) fail(tomlLine(*node), prefix + key, what);
    std::vector<double> v;
    for (const toml::node& e : *a) {
      double x;
      if (auto d = e.as_floating_point())
        x = d->get();
      else if (auto i = e.as_integer())
        x = static_cast<double>(i->get());
      else
        fail(tomlLine(*node), prefix + key, what);
      if (!std::isfinite(x)) fail(tomlLine(*node), prefix + key, "must be finite");
      v.push_back(x);
    }
    return v;
  }

  Vec3 vec3(const toml::table& t, const std::string& prefix, const char* key, int line) const {
    const auto v = numbers(t, prefix, key, line, 3);
    return Vec3(v[0], v[1], v[2]);
  }

  Vec3 unitAxis(const toml::table& t, const std::string& prefix, const char* key, int line) const {
    const Vec3 a = vec3(t, prefix, key, line);
    f_.require(a.norm() > 0.0, t, prefix, key, "must not be the zero vector");
    f_.require(std::abs(a.norm() - 1.0) <= kUnitTol, t, prefix, key,
               "must be a unit vector (norm 1 within 1e-6), got norm " + num(a.norm()));
    return a;
  }

  // inertia = [Ixx, Iyy, Izz], inertia_products = [Jxy, Jxz, Jyz] (tensor
  // entries); SPD (or PSD when allow_zero) and the triangle inequality.
  Mat3 inertia(const toml::table& t, const std::string& prefix, int line, bool allow_zero) const {
    const Vec3 d = vec3(t, prefix, "inertia", line);
    Mat3 J = d.asDiagonal();
    if (t.get("inertia_products")) {
      const Vec3 p = vec3(t, prefix, "inertia_products", line);
      J(0, 1) = J(1, 0) = p.x();
      J(0, 2) = J(2, 0) = p.y();
      J(1, 2) = J(2, 1) = p.z();
    }
    checkInertia(J, t, prefix, "inertia", allow_zero);
    return J;
  }

  void checkInertia(const Mat3& J, const toml::table& t, const std::string& prefix, const char* key,
                    bool allow_zero) const {
    const Eigen::SelfAdjointEigenSolver<Mat3> es(J);
    const Vec3 l = es.eigenvalues();  // ascending
    const double scale = std::max(l.cwiseAbs().maxCoeff(), 1e-300);
    if (allow_zero && l.cwiseAbs().maxCoeff() == 0.0) return;
    if (allow_zero) {
      f_.require(l(0) >= -1e-12 * scale, t, prefix, key,
                 "must be positive semi-definite (principal moments " + num(l(0)) + ", " + num(l(1)) + ", " +
                     num(l(2)) + ")");
    } else {
      f_.require(l(0) > 1e-12 * scale, t, prefix, key,
                 "must be positive definite (principal moments " + num(l(0)) + ", " + num(l(1)) + ", " +
                     num(l(2)) + ")");
    }
    // A rigid body's largest principal moment is at most the sum of the other
    // two (equality for a lamina).
    f_.require(l(2) <= (l(0) + l(1)) * (1.0 + 1e-9), t, prefix, key,
               "violates the triangle inequality: largest principal moment " + num(l(2)) +
                   " > sum of the other two " + num(l(0) + l(1)));
  }

  TimeShape timeShape(const toml::table& t, const std::string& prefix) const {
    TimeShape s;
    const toml::node* node = t.get("shape");
    if (!node) return s;
    const std::string p = prefix + "shape.";
    const toml::table* st = node->as_table();
    if (!st) fail(tomlLine(*node), prefix + "shape", "expected a table {type = ...}");
    const int line = tomlLine(*node);
    const std::string type = f_.text(*st, p, "type", true, line);
    if (type == "constant") {
      f_.rejectUnknown(*st, p, {"type"});
    } else if (type == "ramp") {
      f_.rejectUnknown(*st, p, {"type", "t0", "t1"});
      s.kind = TimeShape::Kind::Ramp;
      s.t0 = number(*st, p, "t0", line);
      s.t1 = number(*st, p, "t1", line);
      f_.require(s.t1 > s.t0, *st, p, "t1", "must be > t0");
    } else if (type == "steps" || type == "piecewise_linear") {
      f_.rejectUnknown(*st, p, {"type", "times", "levels"});
      s.kind = type == "steps" ? TimeShape::Kind::Steps : TimeShape::Kind::PiecewiseLinear;
      s.times = numbers(*st, p, "times", line, 0);
      s.levels = numbers(*st, p, "levels", line, 0);
      f_.require(s.levels.size() == s.times.size(), *st, p, "levels", "must have as many entries as times");
      for (std::size_t k = 1; k < s.times.size(); ++k)
        f_.require(s.times[k] > s.times[k - 1], *st, p, "times", "must be strictly increasing");
    } else {
      f_.require(false, *st, p, "type", "'" + type + "' is not one of: constant, ramp, steps, piecewise_linear");
    }
    return s;
  }

  BodyShape bodyShape(const toml::table& t, const std::string& prefix, const Vec3& com) const {
    BodyShape s;
    s.center_W = com;
    const toml::node* node = t.get("shape");
    if (!node) return s;
    const std::string p = prefix + "shape.";
    const toml::table* st = node->as_table();
    if (!st) fail(tomlLine(*node), prefix + "shape", "expected a table {type = ...}");
    const int line = tomlLine(*node);
    const std::string type = f_.text(*st, p, "type", true, line);
    if (type == "box") {
      f_.rejectUnknown(*st, p, {"type", "size", "center"});
      s.kind = BodyShape::Kind::Box;
      s.size = vec3(*st, p, "size", line);
      f_.require(s.size.minCoeff() > 0.0, *st, p, "size", "every edge must be > 0");
    } else if (type == "cylinder") {
      f_.rejectUnknown(*st, p, {"type", "radius", "length", "axis", "center"});
      s.kind = BodyShape::Kind::Cylinder;
      s.radius = positive(*st, p, "radius", line);
      s.length = positive(*st, p, "length", line);
      s.axis_W = unitAxis(*st, p, "axis", line);
    } else {
      f_.require(false, *st, p, "type", "'" + type + "' is not one of: box, cylinder");
    }
    if (st->get("center")) s.center_W = vec3(*st, p, "center", line);
    return s;
  }

 private:
  TomlFields f_;
  std::string src_;
};

int bodyRef(const Reader& r, const RoverDescription& d, const toml::table& t, const std::string& prefix,
            const char* key, int line, bool allow_ground) {
  const std::string n = r.f().text(t, prefix, key, true, line);
  if (allow_ground && n == "ground") return kGround;
  const int b = d.body(n);
  r.f().require(b >= 0, t, prefix, key, "no body named '" + n + "'");
  return b;
}

int jointRef(const Reader& r, const RoverDescription& d, const toml::table& t, const std::string& prefix,
             const char* key, int line) {
  const std::string n = r.f().text(t, prefix, key, true, line);
  const int j = d.joint(n);
  r.f().require(j >= 0, t, prefix, key, "no joint named '" + n + "'");
  return j;
}

// A point on a body: body<sfx> and point<sfx> = [..] (world), or
// joint<sfx> + offset<sfx> (anchored to a joint's point).
BodyPoint bodyPoint(const Reader& r, const RoverDescription& d, const toml::table& t, const std::string& prefix,
                    const std::string& sfx, int line) {
  BodyPoint p;
  const std::string kb = "body" + sfx, kp = "point" + sfx, kj = "joint" + sfx, ko = "offset" + sfx;
  p.body = bodyRef(r, d, t, prefix, kb.c_str(), line, false);
  const bool has_point = t.get(kp) != nullptr, has_joint = t.get(kj) != nullptr;
  if (has_point == has_joint)
    r.fail(has_point ? r.lineOf(t, kj.c_str(), line) : line, prefix + (has_point ? kj : kp),
           "give either " + kp + " = [x, y, z] or " + kj + " = \"name\" with " + ko);
  if (has_point) {
    p.point_W = r.vec3(t, prefix, kp.c_str(), line);
  } else {
    p.joint = jointRef(r, d, t, prefix, kj.c_str(), line);
    p.offset = t.get(ko) ? r.vec3(t, prefix, ko.c_str(), line) : Vec3::Zero();
    p.point_W = d.joints[static_cast<std::size_t>(p.joint)].point_W + p.offset;
  }
  return p;
}

void readBodies(const Reader& r, const toml::table& root, RoverDescription& d, std::set<std::string>& names) {
  r.forEachEntry(root, "bodies", names, [&](const toml::table& t, int line, const std::string& name, const std::string& p) {
    Body b;
    b.line = line;
    b.name = name;
    r.f().rejectUnknown(t, p, {"name", "mass", "com", "inertia", "inertia_products", "shape"});
    b.mass = r.positive(t, p, "mass", line);
    b.com_W = r.vec3(t, p, "com", line);
    b.shape = r.bodyShape(t, p, b.com_W);
    if (t.get("inertia")) {
      b.inertia_W = r.inertia(t, p, line, false);
    } else {
      r.f().require(b.shape.kind != BodyShape::Kind::None, t, p, "inertia",
                    "missing (required without a shape to derive it from)");
      b.inertia_W = b.shape.solidInertia(b.mass);
      b.inertia_from_shape = true;
      // Finite edges and mass can still overflow m (a^2 + b^2) / 12 (found by
      // tests/fuzz: a 1e308 m box).
      r.f().require(b.inertia_W.allFinite(), t, p, "shape",
                    "the inertia of this shape and mass is not finite (edges or mass far too large)");
    }
    d.bodies.push_back(std::move(b));
  });
}

void readWheels(const Reader& r, const toml::table& root, RoverDescription& d, std::set<std::string>& names) {
  r.forEachEntry(root, "wheels", names, [&](const toml::table& t, int line, const std::string& name, const std::string& p) {
    Wheel w;
    w.line = line;
    w.name = name;
    r.f().rejectUnknown(t, p,
                        {"name", "center", "axis", "radius", "width", "mass", "inertia", "inertia_products", "contact"});
    Body b;
    b.name = w.name;
    b.line = line;
    b.com_W = r.vec3(t, p, "center", line);
    w.axis_W = r.unitAxis(t, p, "axis", line);
    r.f().require(std::abs(w.axis_W.y()) <= kUnitTol, t, p, "axis", "must be horizontal at the design pose");
    w.radius = r.positive(t, p, "radius", line);
    w.width = r.positive(t, p, "width", line);
    b.mass = r.positive(t, p, "mass", line);
    r.f().require(std::abs(b.com_W.y() - w.radius) <= kPointTol, t, p, "center",
                  "the wheel must touch the ground plane y = 0 at the design pose (centre y = radius = " +
                      num(w.radius) + "), got y = " + num(b.com_W.y()));
    b.shape.kind = BodyShape::Kind::Cylinder;
    b.shape.radius = w.radius;
    b.shape.length = w.width;
    b.shape.axis_W = w.axis_W;
    b.shape.center_W = b.com_W;
    if (t.get("inertia")) {
      b.inertia_W = r.inertia(t, p, line, false);
    } else {
      b.inertia_W = b.shape.solidInertia(b.mass);
      b.inertia_from_shape = true;
      r.f().require(b.inertia_W.allFinite(), t, p, "radius",
                    "the inertia of this wheel's radius, width and mass is not finite (far too large)");
    }
    const std::string contact = r.f().text(t, p, "contact", false, line);
    if (contact == "rigid")
      w.contact = ContactModel::Rigid;
    else
      r.f().require(contact.empty() || contact == "soil", t, p, "contact", "must be \"soil\" or \"rigid\"");
    w.body = static_cast<int>(d.bodies.size());
    b.wheel = static_cast<int>(d.wheels.size());
    d.bodies.push_back(std::move(b));
    d.wheels.push_back(std::move(w));
  });
}

// Angle stops on a revolute joint: limits_deg = [lo, hi] (degrees, the
// angle of the child relative to the parent, zero at the design pose),
// stop_stiffness [N m/rad] > 0 with it, stop_damping [N m s/rad^2] >= 0
// (optional, 0). The design pose (angle 0) must lie in [lo, hi]; |lo|, |hi|
// < 180 (the engine's angle is wrapped to (-180, 180]).
void readJointStop(const Reader& r, const toml::table& t, const std::string& p, int line, Joint& j) {
  const bool any = t.get("limits_deg") || t.get("stop_stiffness") || t.get("stop_damping");
  if (!any) return;
  const char* first = t.get("limits_deg") ? "limits_deg" : t.get("stop_stiffness") ? "stop_stiffness" : "stop_damping";
  r.f().require(j.type == JointType::Revolute, t, p, first, "angle stops need a revolute joint");
  const auto lim = r.numbers(t, p, "limits_deg", line, 2);
  r.f().require(lim[0] < lim[1], t, p, "limits_deg",
                "lower limit must be < upper limit, got [" + num(lim[0]) + ", " + num(lim[1]) + "]");
  r.f().require(lim[0] > -180.0 && lim[1] < 180.0, t, p, "limits_deg", "limits must lie within (-180, 180) deg");
  r.f().require(lim[0] <= 0.0 && lim[1] >= 0.0, t, p, "limits_deg",
                "the design pose (angle 0) must lie within the limits, got [" + num(lim[0]) + ", " + num(lim[1]) +
                    "]");
  JointStop s;
  s.lower = lim[0] * std::numbers::pi / 180.0;
  s.upper = lim[1] * std::numbers::pi / 180.0;
  s.stiffness = r.positive(t, p, "stop_stiffness", line);
  s.damping = r.optNumber(t, p, "stop_damping", 0.0);
  r.f().require(s.damping >= 0.0, t, p, "stop_damping", "must be >= 0, got " + num(s.damping));
  j.stop = s;
}

void readJoints(const Reader& r, const toml::table& root, RoverDescription& d) {
  std::set<std::string> names;
  const auto entries = r.entries(root, "joints");
  static const std::map<std::string, JointType> kTypes = {
      {"free", JointType::Free},           {"fixed", JointType::Fixed},
      {"revolute", JointType::Revolute},   {"prismatic", JointType::Prismatic},
      {"spherical", JointType::Spherical}, {"planar", JointType::Planar}};
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const toml::table& t = *entries[i];
    const int line = tomlLine(t);
    Joint j;
    j.line = line;
    j.name = r.name(t, "joints", i, line, names);
    const std::string p = "joints." + j.name + ".";
    const std::string type = r.f().text(t, p, "type", true, line);
    const auto it = kTypes.find(type);
    r.f().require(it != kTypes.end(), t, p, "type",
                  "'" + type + "' is not one of: free, fixed, revolute, prismatic, spherical, planar");
    j.type = it->second;
    const bool has_axis = j.type == JointType::Revolute || j.type == JointType::Prismatic ||
                          j.type == JointType::Planar;
    const bool has_point = j.type != JointType::Free;
    std::set<std::string> known = {"name", "type", "parent", "child"};
    if (has_point) known.insert("point");
    if (has_axis) known.insert("axis");
    known.insert({"limits_deg", "stop_stiffness", "stop_damping"});  // checked below: revolute only
    r.f().rejectUnknown(t, p, known);
    j.parent = bodyRef(r, d, t, p, "parent", line, true);
    j.child = bodyRef(r, d, t, p, "child", line, false);
    r.f().require(j.parent != j.child, t, p, "child", "must differ from the parent");
    if (j.type == JointType::Free)
      r.f().require(j.parent == kGround, t, p, "parent", "a free joint joins a body to the ground");
    if (has_point) j.point_W = r.vec3(t, p, "point", line);
    if (has_axis) j.axis_W = r.unitAxis(t, p, "axis", line);
    readJointStop(r, t, p, line, j);
    d.joints.push_back(std::move(j));
  }
}

// One tree rooted at the ground: every body the child of exactly one joint,
// exactly one joint on the ground, every body reached from it.
void checkTree(const Reader& r, const toml::table& root, const RoverDescription& d) {
  if (d.bodies.empty()) r.fail(1, "bodies", "a rover needs at least one body");
  std::vector<int> parent_joint(d.bodies.size(), -1);
  int root_joint = -1;
  for (std::size_t j = 0; j < d.joints.size(); ++j) {
    const Joint& jt = d.joints[j];
    const std::string p = "joints." + jt.name + ".";
    const toml::table& t = *r.entries(root, "joints")[j];
    r.f().require(parent_joint[static_cast<std::size_t>(jt.child)] < 0, t, p, "child",
                  "body '" + d.bodies[static_cast<std::size_t>(jt.child)].name + "' is already the child of joint '" +
                      (parent_joint[static_cast<std::size_t>(jt.child)] >= 0
                           ? d.joints[static_cast<std::size_t>(parent_joint[static_cast<std::size_t>(jt.child)])].name
                           : std::string()) +
                      "' (the joints must form a tree; close loops with a differential)");
    parent_joint[static_cast<std::size_t>(jt.child)] = static_cast<int>(j);
    if (jt.parent == kGround) {
      r.f().require(root_joint < 0, t, p, "parent",
                    "a second joint on the ground (a rover has exactly one root; the first is '" +
                        (root_joint >= 0 ? d.joints[static_cast<std::size_t>(root_joint)].name : std::string()) + "')");
      root_joint = static_cast<int>(j);
    }
  }
  if (root_joint < 0) r.fail(1, "joints", "no joint on the ground: give the root body a free (or fixed) joint");
  // Reachability from the ground.
  std::vector<bool> reached(d.bodies.size(), false);
  bool grew = true;
  while (grew) {
    grew = false;
    for (const Joint& jt : d.joints) {
      const bool parent_ok = jt.parent == kGround || reached[static_cast<std::size_t>(jt.parent)];
      if (parent_ok && !reached[static_cast<std::size_t>(jt.child)]) reached[static_cast<std::size_t>(jt.child)] = grew = true;
    }
  }
  for (std::size_t b = 0; b < d.bodies.size(); ++b) {
    if (reached[b]) continue;
    const Body& body = d.bodies[b];
    const std::string field = (body.wheel >= 0 ? "wheels." : "bodies.") + body.name;
    r.fail(body.line, field,
           parent_joint[b] < 0 ? "disconnected: not the child of any joint"
                               : "disconnected: its chain of joints does not reach the ground");
  }
}

void checkWheelJoints(const Reader& r, const toml::table& root, RoverDescription& d) {
  const auto entries = r.entries(root, "wheels");
  for (std::size_t w = 0; w < d.wheels.size(); ++w) {
    Wheel& wh = d.wheels[w];
    const toml::table& t = *entries[w];
    const std::string p = "wheels." + wh.name + ".";
    for (std::size_t j = 0; j < d.joints.size(); ++j)
      if (d.joints[j].child == wh.body) wh.joint = static_cast<int>(j);
    const Joint& jt = d.joints[static_cast<std::size_t>(wh.joint)];
    const Vec3 c = d.bodies[static_cast<std::size_t>(wh.body)].com_W;
    r.f().require(jt.type == JointType::Revolute, t, p, "name",
                  "a wheel must be the child of a revolute joint ('" + jt.name + "' is " + toString(jt.type) + ")");
    r.f().require(jt.axis_W.cross(wh.axis_W).norm() <= kUnitTol, t, p, "axis",
                  "must be parallel to the axis of its joint '" + jt.name + "'");
    r.f().require((jt.point_W - c).cross(wh.axis_W).norm() <= kPointTol, t, p, "center",
                  "the point of its joint '" + jt.name + "' must lie on the wheel's axis");
  }
}

// Locks and motors: on existing joints of the right kind, one per joint.
void readLocksAndMotors(const Reader& r, const toml::table& root, RoverDescription& d) {
  std::vector<std::string> driver(d.joints.size());
  auto claim = [&](const toml::table& t, const std::string& p, int j, const std::string& who) {
    auto& slot = driver[static_cast<std::size_t>(j)];
    r.f().require(slot.empty(), t, p, "joint",
                  "joint '" + d.joints[static_cast<std::size_t>(j)].name + "' already has '" + slot +
                      "' (at most one lock or motor per joint)");
    slot = who;
  };
  std::set<std::string> names;
  r.forEachEntry(root, "locks", names, [&](const toml::table& t, int line, const std::string& name, const std::string& p) {
    Lock l;
    l.line = line;
    l.name = name;
    r.f().rejectUnknown(t, p, {"name", "joint", "rate", "shape"});
    l.joint = jointRef(r, d, t, p, "joint", line);
    const JointType type = d.joints[static_cast<std::size_t>(l.joint)].type;
    r.f().require(type == JointType::Revolute || type == JointType::Prismatic, t, p, "joint",
                  "a lock acts on a revolute or prismatic joint, not " + std::string(toString(type)));
    l.rate = r.number(t, p, "rate", line);
    l.shape = r.timeShape(t, p);
    claim(t, p, l.joint, "locks." + l.name);
    d.locks.push_back(std::move(l));
  });
  names.clear();
  r.forEachEntry(root, "motors", names, [&](const toml::table& t, int line, const std::string& name, const std::string& p) {
    Motor m;
    m.line = line;
    m.name = name;
    const std::string type = r.f().text(t, p, "type", true, line);
    if (type == "lock") {
      r.f().rejectUnknown(t, p, {"name", "type", "joint", "omega", "shape"});
      m.kind = Motor::Kind::Lock;
      m.omega = r.number(t, p, "omega", line);
    } else if (type == "velocity") {
      r.f().rejectUnknown(t, p, {"name", "type", "joint", "omega_ref", "k", "T_lim", "shape"});
      m.kind = Motor::Kind::Velocity;
      m.omega = r.number(t, p, "omega_ref", line);
      m.k = r.positive(t, p, "k", line);
      m.T_lim = r.positive(t, p, "T_lim", line);
    } else {
      r.f().require(false, t, p, "type", "'" + type + "' is not one of: lock, velocity");
    }
    m.joint = jointRef(r, d, t, p, "joint", line);
    const JointType jt = d.joints[static_cast<std::size_t>(m.joint)].type;
    r.f().require(jt == JointType::Revolute, t, p, "joint",
                  "a motor acts on a revolute joint, not " + std::string(toString(jt)));
    m.shape = r.timeShape(t, p);
    claim(t, p, m.joint, "motors." + m.name);
    d.motors.push_back(std::move(m));
  });
}

void readDifferentials(const Reader& r, const toml::table& root, RoverDescription& d) {
  std::set<std::string> names;
  r.forEachEntry(root, "differentials", names, [&](const toml::table& t, int line, const std::string& name, const std::string& p) {
    Differential df;
    df.line = line;
    df.name = name;
    r.f().rejectUnknown(t, p, {"name", "body", "left", "right", "axis"});
    df.body = bodyRef(r, d, t, p, "body", line, false);
    df.left = bodyRef(r, d, t, p, "left", line, false);
    df.right = bodyRef(r, d, t, p, "right", line, false);
    r.f().require(df.left != df.right && df.left != df.body && df.right != df.body, t, p, "right",
                  "body, left and right must be three different bodies");
    df.axis_W = r.unitAxis(t, p, "axis", line);
    for (const auto& [side, key, out] : {std::tuple{df.left, "left", &df.left_joint},
                                         std::tuple{df.right, "right", &df.right_joint}}) {
      int found = -1;
      for (std::size_t j = 0; j < d.joints.size(); ++j) {
        const Joint& jt = d.joints[j];
        if (jt.child == side && jt.parent == df.body) found = static_cast<int>(j);
      }
      r.f().require(found >= 0, t, p, key,
                    "must be joined to '" + d.bodies[static_cast<std::size_t>(df.body)].name + "' by a revolute joint");
      const Joint& jt = d.joints[static_cast<std::size_t>(found)];
      r.f().require(jt.type == JointType::Revolute && jt.axis_W.cross(df.axis_W).norm() <= kUnitTol, t, p, key,
                    "its joint '" + jt.name + "' must be revolute about the differential's axis");
      *out = found;
    }
    d.differentials.push_back(std::move(df));
  });
}

void readPoints(const Reader& r, const toml::table& root, RoverDescription& d) {
  std::set<std::string> names;
  r.forEachEntry(root, "attachments", names, [&](const toml::table& t, int line, const std::string& name, const std::string& p) {
    Attachment a;
    a.line = line;
    a.name = name;
    r.f().rejectUnknown(t, p, {"name", "body", "point", "joint", "offset"});
    a.at = bodyPoint(r, d, t, p, "", line);
    d.attachments.push_back(std::move(a));
  });
  names.clear();
  r.forEachEntry(root, "payloads", names, [&](const toml::table& t, int line, const std::string& name, const std::string& p) {
    Payload pl;
    pl.line = line;
    pl.name = name;
    r.f().rejectUnknown(t, p,
                        {"name", "mass", "attachment", "body", "point", "joint", "offset", "inertia", "inertia_products"});
    pl.mass = r.number(t, p, "mass", line);
    r.f().require(pl.mass >= 0.0, t, p, "mass", "must be >= 0, got " + num(pl.mass));
    if (t.get("attachment")) {
      for (const char* k : {"body", "point", "joint", "offset"})
        r.f().require(!t.get(k), t, p, k, "not used with an attachment (the attachment gives body and point)");
      const std::string n = r.f().text(t, p, "attachment", true, line);
      int a = -1;
      for (std::size_t k = 0; k < d.attachments.size(); ++k)
        if (d.attachments[k].name == n) a = static_cast<int>(k);
      r.f().require(a >= 0, t, p, "attachment", "no attachment named '" + n + "'");
      pl.attachment = a;
      pl.at = d.attachments[static_cast<std::size_t>(a)].at;
    } else {
      pl.at = bodyPoint(r, d, t, p, "", line);
    }
    if (t.get("inertia")) pl.inertia_W = r.inertia(t, p, line, true);
    d.payloads.push_back(std::move(pl));
  });
}

void readForces(const Reader& r, const toml::table& root, RoverDescription& d) {
  std::set<std::string> names;
  r.forEachEntry(root, "internal_torques", names, [&](const toml::table& t, int line, const std::string& name, const std::string& p) {
    InternalTorque it;
    it.line = line;
    it.name = name;
    r.f().rejectUnknown(t, p, {"name", "body_1", "body_2", "axis", "torque", "shape"});
    it.body_1 = bodyRef(r, d, t, p, "body_1", line, false);
    it.body_2 = bodyRef(r, d, t, p, "body_2", line, false);
    r.f().require(it.body_1 != it.body_2, t, p, "body_2", "must differ from body_1");
    it.axis_W = r.unitAxis(t, p, "axis", line);
    it.torque = r.number(t, p, "torque", line);
    it.shape = r.timeShape(t, p);
    d.internal_torques.push_back(std::move(it));
  });
  names.clear();
  r.forEachEntry(root, "actuators", names, [&](const toml::table& t, int line, const std::string& name, const std::string& p) {
    Actuator a;
    a.line = line;
    a.name = name;
    r.f().rejectUnknown(t, p,
                        {"name", "body_1", "point_1", "joint_1", "offset_1", "body_2", "point_2", "joint_2",
                         "offset_2", "force", "force_max", "min_length", "max_length", "bore", "shape"});
    a.p1 = bodyPoint(r, d, t, p, "_1", line);
    a.p2 = bodyPoint(r, d, t, p, "_2", line);
    r.f().require(a.p1.body != a.p2.body, t, p, "body_2", "must differ from body_1");
    a.force = r.number(t, p, "force", line);
    a.force_max = r.optNumber(t, p, "force_max", 0.0);
    r.f().require(a.force_max >= 0.0, t, p, "force_max", "must be >= 0");
    if (a.force_max > 0.0)
      r.f().require(std::abs(a.force) <= a.force_max, t, p, "force", "|force| must be <= force_max");
    a.min_length = r.positive(t, p, "min_length", line);
    a.max_length = r.number(t, p, "max_length", line);
    r.f().require(a.max_length > a.min_length, t, p, "max_length", "must be > min_length");
    a.bore = r.optNumber(t, p, "bore", 0.0);
    r.f().require(a.bore >= 0.0, t, p, "bore", "must be >= 0");
    a.shape = r.timeShape(t, p);
    const double L = (a.p2.point_W - a.p1.point_W).norm();
    r.f().require(L >= a.min_length && L <= a.max_length, t, p, "max_length",
                  "the design-pose length " + num(L) + " m is outside [min_length, max_length] = [" +
                      num(a.min_length) + ", " + num(a.max_length) + "]");
    d.actuators.push_back(std::move(a));
  });
}

void readParameters(const Reader& r, const toml::table& root, RoverDescription& d) {
  std::set<std::string> names;
  r.forEachEntry(root, "parameters", names, [&](const toml::table& t, int line, const std::string& name, const std::string& p) {
    DesignParameter dp;
    dp.line = line;
    dp.name = name;
    r.f().rejectUnknown(t, p, {"name", "unit", "default", "min", "max", "description", "drives"});
    dp.unit = r.f().text(t, p, "unit", true, line);
    dp.description = r.f().text(t, p, "description", true, line);
    dp.default_value = dp.value = r.number(t, p, "default", line);
    dp.min = r.number(t, p, "min", line);
    dp.max = r.number(t, p, "max", line);
    r.f().require(dp.max > dp.min, t, p, "max", "must be > min");
    r.f().require(dp.default_value >= dp.min && dp.default_value <= dp.max, t, p, "default",
                  num(dp.default_value) + " is outside [min, max] = [" + num(dp.min) + ", " + num(dp.max) + "]");
    const toml::node* dn = t.get("drives");
    if (!dn) r.fail(line, p + "drives", "missing (required)");
    const toml::array* arr = dn->as_array();
    if (!arr || arr->empty()) r.fail(tomlLine(*dn), p + "drives", "expected a non-empty array of strings");
    for (const toml::node& e : *arr) {
      const auto s = e.as_string();
      if (!s) r.fail(tomlLine(*dn), p + "drives", "expected a non-empty array of strings");
      const std::string target = s->get();
      detail::Target tg;
      try {
        tg = detail::parseTarget(d, target);
      } catch (const detail::TargetError& err) {
        r.fail(tomlLine(*dn), p + "drives", "'" + target + "': " + err.what());
      }
      const detail::Domain dom = domainOf(d, tg);
      const bool lo_ok = dom.strict ? dp.min > dom.lo : dp.min >= dom.lo;
      if (!lo_ok || dp.max > dom.hi)
        r.fail(r.lineOf(t, lo_ok ? "max" : "min", line), p + (lo_ok ? "max" : "min"),
               "'" + target + "' must be " + dom.what + ", so the range [" + num(dp.min) + ", " + num(dp.max) +
                   "] is not allowed");
      for (int el : tg.elements) {
        const double written = detail::readTarget(d, tg, el);
        if (std::abs(written - dp.default_value) > 1e-12 * std::max(1.0, std::abs(written)))
          r.fail(r.lineOf(t, "default", line), p + "default",
                 num(dp.default_value) + " differs from the value " + num(written) + " written for '" + target +
                     "': write the same value in both places");
      }
      for (const DesignParameter& other : d.parameters)
        for (const std::string& o : other.drives)
          if (o == target)
            r.fail(tomlLine(*dn), p + "drives", "'" + target + "' is already driven by '" + other.name + "'");
      dp.drives.push_back(target);
    }
    d.parameters.push_back(std::move(dp));
  });
  names.clear();
  r.forEachEntry(root, "configurations", names, [&](const toml::table& t, int line, const std::string& name, const std::string& p) {
    Configuration c;
    c.line = line;
    c.name = name;
    r.f().rejectUnknown(t, p, {"name", "description", "values"});
    c.description = r.f().text(t, p, "description", false, line);
    const toml::table* vals = r.f().table(t, "values", true);
    for (auto&& [key, node] : *vals) {
      const std::string k(key.str());
      const int pi = d.parameter(k);
      if (pi < 0) r.fail(tomlLine(node), p + "values." + k, "no design parameter named '" + k + "'");
      const double v = r.number(*vals, p + "values.", k.c_str(), line);
      const DesignParameter& dp = d.parameters[static_cast<std::size_t>(pi)];
      if (v < dp.min || v > dp.max)
        r.fail(tomlLine(node), p + "values." + k,
               num(v) + " is outside [min, max] = [" + num(dp.min) + ", " + num(dp.max) + "]");
      c.values.emplace_back(k, v);
    }
    d.configurations.push_back(std::move(c));
  });
}

void readScenario(const Reader& r, const toml::table& root, RoverDescription& d,
                  const std::filesystem::path& base_dir) {
  int line = 1;
  const toml::table* s = r.f().section(root, "scenario", false, {"gravity", "ground", "soil"}, line);
  if (!s) return;
  d.scenario.gravity = r.optNumber(*s, "scenario.", "gravity", 9.81);
  r.f().require(d.scenario.gravity > 0.0, *s, "scenario.", "gravity", "must be > 0");
  const std::string ground = r.f().text(*s, "scenario.", "ground", false, line);
  if (ground == "rigid")
    d.scenario.ground = ContactModel::Rigid;
  else
    r.f().require(ground.empty() || ground == "soil", *s, "scenario.", "ground", "must be \"soil\" or \"rigid\"");
  const std::string soil = r.f().text(*s, "scenario.", "soil", false, line);
  if (!soil.empty()) {
    const std::filesystem::path path =
        std::filesystem::path(soil).is_absolute() ? std::filesystem::path(soil) : base_dir / soil;
    r.f().require(std::filesystem::is_regular_file(path), *s, "scenario.", "soil",
                  "no soil file '" + path.string() + "'");
    d.scenario.soil = path.lexically_normal().string();
  }
}

}  // namespace

RoverDescription parseRoverDescription(std::string_view text, const std::string& source,
                                       const std::filesystem::path& base_dir) {
  const toml::table root = parseTomlText(text, source);
  const Reader r(source);
  r.f().rejectUnknown(root, "",
                      {"name", "source", "bodies", "wheels", "joints", "locks", "motors", "differentials",
                       "attachments", "payloads", "internal_torques", "actuators", "parameters", "configurations",
                       "scenario"});
  RoverDescription d;
  d.file = source;
  d.name = r.f().text(root, "", "name", true, 1);
  d.origin = r.f().text(root, "", "source", false, 1);
  std::set<std::string> body_names;
  readBodies(r, root, d, body_names);
  readWheels(r, root, d, body_names);
  readJoints(r, root, d);
  checkTree(r, root, d);
  checkWheelJoints(r, root, d);
  readLocksAndMotors(r, root, d);
  readDifferentials(r, root, d);
  readPoints(r, root, d);
  readForces(r, root, d);
  readScenario(r, root, d, base_dir);
  readParameters(r, root, d);
  return d;
}

RoverDescription readRoverDescription(const std::filesystem::path& path) {
  return parseRoverDescription(readTextFile(path), path.string(), path.parent_path());
}

}  // namespace rover::description
