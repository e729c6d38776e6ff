#pragma once
/// \file Terrain.hpp
/// Terrain surfaces for the wheel-soil coupling (Section 4.3): the height and
/// the unit normal of the ground at a point.
///
/// Frames. A terrain is described in its own frame T with z_T up: the surface
/// is z_T = h(x_T, y_T). T is placed in the world W by a rotation R_WT (and no
/// offset), so the same surfaces serve a z-up world and the thesis's y-up
/// convention (x longitudinal, y vertical, z lateral: R_WT = yUpWorld()).
/// Queries take and return world-frame quantities.
///
/// Soft terrain carries a soil (data/soils/*.toml) used by the wheel-soil force
/// element; rigid terrain is handled by the engine's kinematic contact
/// constraints instead (WheelGroundContact, PinJoint).

#include <filesystem>
#include <memory>
#include <vector>

#include <Eigen/Core>

namespace rover::terrain {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// The ground below a point.
struct GroundPoint {
  Vec3 p_W;   ///< surface point vertically below (or above) the query point [m]
  Vec3 n_W;   ///< unit outward normal of the surface there
};

/// R_WT for a world whose vertical is +y (the thesis's planar convention):
/// x_T -> x_W, y_T -> -z_W, z_T (up) -> y_W.
Mat3 yUpWorld();

/// A terrain surface. Implementations are immutable after construction and
/// safe to query from several threads.
class Terrain {
 public:
  explicit Terrain(const Mat3& R_WT = Mat3::Identity()) : R_WT_(R_WT) {}
  virtual ~Terrain() = default;

  /// The surface point with the same horizontal coordinates as p_W, and the
  /// normal there.
  GroundPoint below(const Vec3& p_W) const;
  /// World-frame up direction of the terrain frame.
  Vec3 up() const { return R_WT_.col(2); }
  const Mat3& frame() const { return R_WT_; }

  /// Height h(x, y) and its gradient, in the terrain frame [m], [-].
  virtual double height(double x, double y) const = 0;
  virtual Eigen::Vector2d gradient(double x, double y) const = 0;

 private:
  Mat3 R_WT_;
};

/// z_T = h0.
class FlatTerrain final : public Terrain {
 public:
  explicit FlatTerrain(double h0 = 0.0, const Mat3& R_WT = Mat3::Identity()) : Terrain(R_WT), h0_(h0) {}
  double height(double, double) const override { return h0_; }
  Eigen::Vector2d gradient(double, double) const override { return Eigen::Vector2d::Zero(); }

 private:
  double h0_;
};

/// A plane rising at `slope` [rad] along the horizontal unit direction
/// `uphill` (in T, z component ignored), through height h0 at the origin.
class InclinedPlane final : public Terrain {
 public:
  InclinedPlane(double slope, const Eigen::Vector2d& uphill, double h0 = 0.0,
                const Mat3& R_WT = Mat3::Identity());
  double height(double x, double y) const override;
  Eigen::Vector2d gradient(double, double) const override { return grad_; }

 private:
  Eigen::Vector2d grad_;
  double h0_;
};

/// A step obstacle: height 0 before the edge and `step_height` beyond it; the
/// edge is the line through `edge_point` normal to the horizontal direction
/// `towards_step` (in T). The vertical face has no single normal: below()
/// returns the horizontal plane on each side; climbing the face on rigid
/// ground is modelled with the engine's PinJoint at the corner (Fig. 4.39).
class StepTerrain final : public Terrain {
 public:
  StepTerrain(double step_height, const Eigen::Vector2d& edge_point, const Eigen::Vector2d& towards_step,
              const Mat3& R_WT = Mat3::Identity());
  double height(double x, double y) const override;
  Eigen::Vector2d gradient(double, double) const override { return Eigen::Vector2d::Zero(); }
  /// Signed horizontal distance of (x, y) past the edge [m] (> 0 on the step).
  double distancePastEdge(double x, double y) const;
  double stepHeight() const { return h_; }

 private:
  double h_;
  Eigen::Vector2d p_, d_;
};

/// A height field on a regular grid, bilinear between nodes, clamped to the
/// border outside the grid.
class HeightField final : public Terrain {
 public:
  /// heights[j * nx + i] is the height at (x0 + i dx, y0 + j dy).
  HeightField(double x0, double y0, double dx, double dy, int nx, int ny, std::vector<double> heights,
              const Mat3& R_WT = Mat3::Identity());
  double height(double x, double y) const override;
  Eigen::Vector2d gradient(double x, double y) const override;
  int nx() const { return nx_; }
  int ny() const { return ny_; }

 private:
  void cell(double x, double y, int& i, int& j, double& tx, double& ty) const;
  double at(int i, int j) const { return h_[static_cast<std::size_t>(j) * nx_ + i]; }
  double x0_, y0_, dx_, dy_;
  int nx_, ny_;
  std::vector<double> h_;
};

/// Reads a height field file:
///
///     # comments start with '#'
///     x0_m,y0_m,dx_m,dy_m,nx,ny
///     0.0,0.0,0.1,0.1,4,3
///     h(0,0),h(1,0),h(2,0),h(3,0)      <- ny rows of nx heights [m], y increasing
///     ...
///
/// Throws InputError naming the file, line and field for anything wrong.
std::unique_ptr<HeightField> loadHeightField(const std::filesystem::path& path, const Mat3& R_WT = Mat3::Identity());

}  // namespace rover::terrain
