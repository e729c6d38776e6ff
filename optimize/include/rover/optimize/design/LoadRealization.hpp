#pragma once
/// \file LoadRealization.hpp
/// The design that realizes a target normal-load split (issue 17, item 1).
/// The multipass optimum of Section 4.12 (Eq. 4.11, optimize/loads) is a
/// split of the weight over the wheels, not a design; which designs of a
/// described rover (payload position and mass, side-bogie torque, ...) give
/// it is asked here of the quasi-static 3-D model (solveQuasiStatic).
///
/// Problem (documented choices where the thesis and the issue are silent):
///   minimize  sum_w (F_n,w(x) - T_w)^2    over the named design parameters x
///                                          in their box (each parameter's own
///                                          min/max or tighter)
/// with F_n,w the quasi-static steady-state normal force of wheel w on flat
/// `soil` at the operating slip of the target (body velocity prescribed at
/// (1 - slip) x the motors' mean rim speed, ruts by position: the multipass
/// state the target was computed for) and T_w the target of w's axle (axles =
/// wheels grouped by their centre's x, front first = pass 1) or of w itself.
/// A design without a steady state (a wheel lifting off, no convergence) is a
/// penalty (1e12 N^2 + the distance from the box centre, so BOBYQA steps back).
/// Solver: NLopt BOBYQA (BoundedSearch.hpp) from the default design and
/// `starts - 1` seeded Latin-hypercube points; the best end point is the
/// answer (least squares with bounds, no derivatives of the model needed).
///
/// Reachability: the split is reached when the root-mean-square residual is
/// below `tolerance_N`. Otherwise a design parameter at a bound whose
/// objective rises when it moves back inside binds (the KKT sign test, by a
/// step of 1e-3 of its range), and a wheel within `liftoff_margin_N` of zero
/// load binds as lift-off; the result names them. Not reached with nothing
/// binding means the search stopped short (raise the evaluation budget) or
/// the parameters cannot span the split.

#include <cstdint>
#include <string>
#include <vector>

#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RoverDescription.hpp"
#include "rover/terramechanics/Soil.hpp"

namespace rover::opt {

struct RealizationVariable {
  std::string name;  ///< design parameter of the description
  double lo = 0.0, hi = 0.0;
};

struct RealizationOptions {
  double slip = 0.5;            ///< operating slip of the target [-], in [0, 1)
  int starts = 4;               ///< default design + starts - 1 Latin-hypercube points
  std::uint64_t seed = 1;
  int evaluations_per_start = 80;
  double tolerance_N = 1.0;     ///< RMS residual below which the split counts as reached [N]
  double liftoff_margin_N = 1.0;
  double gravity = 9.81;
};

/// One design's quasi-static state at the operating point.
struct RealizedState {
  bool steady = false;
  std::vector<double> normal_N;  ///< per wheel, description order
  std::vector<double> axle_normal_N;  ///< mean over each axle's wheels, front first
  double drawbar_pull_N = 0.0;   ///< rover drawbar pull at the prescribed velocity [N]
  double residual_rms_N = 0.0;   ///< sqrt(mean over wheels of (F_n - T)^2)
  std::string error;             ///< why there is no steady state
};

struct Realization {
  std::vector<std::string> names;
  std::vector<double> design;          ///< best design, order of names
  std::vector<double> default_design;  ///< the description's defaults (clamped into the box)
  std::vector<double> target_per_wheel;
  RealizedState reached, at_default;
  bool reachable = false;
  /// What keeps the residual from zero: "payload_x_m at upper bound 0.55", "lift-off of wheel_front_port", ...
  std::vector<std::string> binding;
  int evaluations = 0;
  double time_s = 0.0;
};

/// Axles of a description: wheel indices grouped by the x of their centre
/// (within 1 mm), front (largest x) first.
std::vector<std::vector<int>> axlesOf(const description::RoverDescription& d);

/// The quasi-static state of `d` at the operating slip on flat soil, with
/// its residual against `target_per_wheel` (empty: residual 0).
RealizedState realizedState(const description::RoverDescription& d, const terra::Soil& soil,
                            const std::vector<double>& target_per_wheel, const RealizationOptions& options);

/// Expands a target given per axle (one value per axle, front first) or per
/// wheel (one per wheel, description order) to per wheel. InputError for
/// another count or a value that is not finite and positive.
std::vector<double> targetPerWheel(const description::RoverDescription& d, const std::vector<double>& target);

/// Solves the problem of the file comment. InputError for unknown variables,
/// bounds outside a parameter's range, bad options or target.
Realization realizeLoads(const description::RoverDescription& base, const terra::Soil& soil,
                         const std::vector<double>& target, const std::vector<RealizationVariable>& variables,
                         const RealizationOptions& options);

/// Variables from texts "name" (the parameter's own range) or "name:min:max".
std::vector<RealizationVariable> parseRealizationVariables(const description::RoverDescription& d,
                                                           const std::vector<std::string>& texts);

/// The time-stepped check: the design driven on flat soil at the operating
/// slip (body velocity prescribed as above) for `duration_s`, as rover_sim
/// runs it (Azimi damping 600 N s/m for the start-up when the soil has none).
struct DynamicDrawbarPull {
  bool steady = false;
  double drawbar_pull_N = 0.0;        ///< steady-state mean
  std::vector<double> axle_normal_N;  ///< steady-state means per axle
  std::string error;
};
DynamicDrawbarPull dynamicDrawbarPull(const description::RoverDescription& d, const terra::Soil& soil, double slip,
                                      double duration_s);

}  // namespace rover::opt
