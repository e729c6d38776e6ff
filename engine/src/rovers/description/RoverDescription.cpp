#include "rover/rovers/description/RoverDescription.hpp"

#include <algorithm>

namespace rover::description {

double TimeShape::value(double t) const {
  switch (kind) {
    case Kind::Constant:
      return 1.0;
    case Kind::Ramp:
      if (t <= t0) return 0.0;
      if (t >= t1) return 1.0;
      return (t - t0) / (t1 - t0);
    case Kind::Steps: {
      double s = 0.0;
      for (std::size_t k = 0; k < times.size() && t >= times[k]; ++k) s = levels[k];
      return s;
    }
    case Kind::PiecewiseLinear: {
      if (t <= times.front()) return levels.front();
      if (t >= times.back()) return levels.back();
      const auto hi = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
      const double w = (t - times[hi - 1]) / (times[hi] - times[hi - 1]);
      return levels[hi - 1] + w * (levels[hi] - levels[hi - 1]);
    }
  }
  return 0.0;
}

double TimeShape::rate(double t) const {
  switch (kind) {
    case Kind::Constant:
    case Kind::Steps:
      return 0.0;
    case Kind::Ramp:
      return (t > t0 && t < t1) ? 1.0 / (t1 - t0) : 0.0;
    case Kind::PiecewiseLinear: {
      if (t <= times.front() || t >= times.back()) return 0.0;
      const auto hi = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
      return (levels[hi] - levels[hi - 1]) / (times[hi] - times[hi - 1]);
    }
  }
  return 0.0;
}

const char* toString(TimeShape::Kind kind) {
  switch (kind) {
    case TimeShape::Kind::Constant: return "constant";
    case TimeShape::Kind::Ramp: return "ramp";
    case TimeShape::Kind::Steps: return "steps";
    case TimeShape::Kind::PiecewiseLinear: return "piecewise_linear";
  }
  return "?";
}

Mat3 BodyShape::solidInertia(double mass) const {
  switch (kind) {
    case Kind::Box: {
      const Vec3 l2 = size.cwiseProduct(size);
      return (mass / 12.0 * Vec3(l2.y() + l2.z(), l2.x() + l2.z(), l2.x() + l2.y())).asDiagonal();
    }
    case Kind::Cylinder: {
      const double axial = 0.5 * mass * radius * radius;
      const double transverse = mass * (3.0 * radius * radius + length * length) / 12.0;
      const Mat3 aa = axis_W * axis_W.transpose();
      return transverse * (Mat3::Identity() - aa) + axial * aa;
    }
    case Kind::None:
      break;
  }
  return Mat3::Zero();
}

const char* toString(JointType type) {
  switch (type) {
    case JointType::Free: return "free";
    case JointType::Fixed: return "fixed";
    case JointType::Revolute: return "revolute";
    case JointType::Prismatic: return "prismatic";
    case JointType::Spherical: return "spherical";
    case JointType::Planar: return "planar";
  }
  return "?";
}

const char* toString(Motor::Kind kind) { return kind == Motor::Kind::Lock ? "lock" : "velocity"; }

const char* toString(ContactModel model) { return model == ContactModel::Soil ? "soil" : "rigid"; }

namespace {
template <class T>
int indexByName(const std::vector<T>& v, const std::string& name) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i].name == name) return static_cast<int>(i);
  return -1;
}
}  // namespace

int RoverDescription::body(const std::string& n) const { return indexByName(bodies, n); }
int RoverDescription::joint(const std::string& n) const { return indexByName(joints, n); }
int RoverDescription::parameter(const std::string& n) const { return indexByName(parameters, n); }
int RoverDescription::configuration(const std::string& n) const { return indexByName(configurations, n); }

double RoverDescription::totalMass() const {
  double m = 0.0;
  for (const Body& b : bodies) m += b.mass;
  for (const Payload& p : payloads) m += p.mass;
  return m;
}

Vec3 RoverDescription::centreOfMass() const {
  Vec3 s = Vec3::Zero();
  for (const Body& b : bodies) s += b.mass * b.com_W;
  for (const Payload& p : payloads) s += p.mass * p.at.point_W;
  return s / totalMass();
}

Vec3 RoverDescription::contactPoint(int w) const {
  const Wheel& wh = wheels[static_cast<std::size_t>(w)];
  return bodies[static_cast<std::size_t>(wh.body)].com_W - wh.radius * Vec3::UnitY();
}

void RoverDescription::resolvePoints() {
  auto resolve = [&](BodyPoint& p) {
    if (p.joint >= 0) p.point_W = joints[static_cast<std::size_t>(p.joint)].point_W + p.offset;
  };
  for (Attachment& a : attachments) resolve(a.at);
  for (Payload& p : payloads) {
    if (p.attachment >= 0) p.at = attachments[static_cast<std::size_t>(p.attachment)].at;
    resolve(p.at);
  }
  for (Actuator& a : actuators) {
    resolve(a.p1);
    resolve(a.p2);
  }
}

std::vector<std::vector<bool>> RoverDescription::subtrees() const {
  const std::size_t n = bodies.size();
  std::vector<std::vector<bool>> in(n, std::vector<bool>(n, false));
  for (std::size_t b = 0; b < n; ++b) {
    // Walk up from b: b belongs to the subtree of each ancestor.
    int cur = static_cast<int>(b);
    while (cur != kGround) {
      in[static_cast<std::size_t>(cur)][b] = true;
      int parent = kGround;
      for (const Joint& j : joints)
        if (j.child == cur) parent = j.parent;
      cur = parent;
    }
  }
  return in;
}

}  // namespace rover::description
