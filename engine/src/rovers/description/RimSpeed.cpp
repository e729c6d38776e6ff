#include "rover/rovers/description/RimSpeed.hpp"

#include <cmath>

#include "rover/core/Error.hpp"

namespace rover::description {

double meanRimSpeed(const RoverDescription& d) {
  double sum = 0.0;
  int n = 0;
  for (const auto& w : d.wheels)
    for (const auto& m : d.motors)
      if (m.joint == w.joint) {
        sum += std::abs(m.omega * m.shape.value(1e30)) * w.radius;
        ++n;
      }
  if (n == 0) throw InputError("rover '" + d.name + "' has no wheel motor: no rim speed to slip against");
  return sum / n;
}

}  // namespace rover::description
