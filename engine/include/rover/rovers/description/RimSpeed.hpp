#pragma once
/// \file RimSpeed.hpp
/// The no-slip speed of a described rover: the mean rim speed omega r of its
/// wheel motors at the end of their time shapes (t -> inf). The rover slip of
/// RoverSimulation.hpp is measured against it, so a drawbar-pull scenario at
/// slip i prescribes the body velocity V = (1 - i) x meanRimSpeed (Section
/// 4.9: 0.027 m/s at 0.4 rad/s and r = 0.175 m is about 60 %).

#include "rover/rovers/description/RoverDescription.hpp"

namespace rover::description {

/// Mean of |omega shape(inf)| r over the wheels that have a motor on their
/// joint (a lock motor's rate or a velocity motor's omega_ref) [m/s].
/// InputError naming the rover when no wheel has a motor.
double meanRimSpeed(const RoverDescription& d);

}  // namespace rover::description
