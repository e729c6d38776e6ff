#pragma once
/// \file MultibodySystem.hpp
/// The assembled multibody system of Appendix B: bodies with 7 coordinates
/// and 6 velocities each (Eqs. B.1, B.2), constraints (Constraint.hpp) and
/// force elements (ForceElement.hpp), implementing DynamicSystem:
///   M   = diag(m_i I, J_Wi),  J_Wi = R_i J0_i R_i^T        (Eqs. B.8, B.9, B.14)
///   c_i = [0; omega_i x J_Wi omega_i]  (gyroscopic term)   (Eq. B.8)
///   f_a = sum of the force elements' wrenches               (Section B.4.3)
///   A, b, gamma, phi stacked constraint by constraint       (Eqs. B.15-B.17)
///
/// Life cycle: add bodies (with their initial pose and twist), constraints and
/// force elements; finalize() fixes the layout (one row block per constraint,
/// in the order added); then evaluate/integrate any number of times without
/// allocation. Constraints can be released and activated during a run
/// (release flag of Section B.4.1); the layout does not change, the released
/// rows are zero (DynamicSystem.hpp).
///
/// Euler parameters: integrate() rotates them with the exponential map and
/// normalizes them after every update, so |p_i| = 1 holds by projection; the
/// norm condition is not a constraint row.
///
/// Builders (addRevolute, ...) take joint geometry in the world frame and
/// convert it to body frames with the initial poses given to addBody().
///
/// Cost of evaluate(): O(bodies + equations), one virtual call per constraint
/// and force element (28-body, 183-equation rover-like tree: ~3 us for all
/// terms, ~2 us for the constraint terms alone).

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "rover/multibody/Constraint.hpp"
#include "rover/multibody/Constraints.hpp"
#include "rover/multibody/DynamicSystem.hpp"
#include "rover/multibody/ForceElement.hpp"

namespace rover::mbd {

class MultibodySystem final : public DynamicSystem {
 public:
  MultibodySystem() = default;
  MultibodySystem(const MultibodySystem&) = delete;
  MultibodySystem& operator=(const MultibodySystem&) = delete;

  // ------------------------------------------------------------ building
  /// Adds a body with its initial pose and twist; returns its index.
  int addBody(Body body, const Vec3& p_WG, const Mat3& R_WB = Mat3::Identity(),
              const Vec3& v_WG = Vec3::Zero(), const Vec3& omega_W = Vec3::Zero());
  /// Adds any constraint (predefined or user-defined); returns its index.
  int addConstraint(std::unique_ptr<Constraint> constraint);
  /// Adds a force element; returns its index.
  int addForce(std::unique_ptr<ForceElement> force);

  /// Joint frames for bodies i, j (kGround allowed) from a world point, axis
  /// and reference direction (normal to the axis; any if zero) at the initial
  /// configuration. The joint angle is zero there.
  JointAxes jointAxes(int body_i, int body_j, const Vec3& point_W, const Vec3& axis_W,
                      const Vec3& reference_W = Vec3::Zero()) const;
  int addSpherical(std::string name, int body_i, int body_j, const Vec3& point_W);
  int addRevolute(std::string name, int body_i, int body_j, const Vec3& point_W,
                  const Vec3& axis_W, const Vec3& reference_W = Vec3::Zero());
  int addPrismatic(std::string name, int body_i, int body_j, const Vec3& point_W,
                   const Vec3& axis_W, const Vec3& reference_W = Vec3::Zero());
  /// Lock with prescribed rate on the revolute joint of index `revolute`.
  int addRevoluteLock(std::string name, int revolute, MotionProfile profile);
  /// Differential: angle of a about axis_W = mean of the angles of b1, b2.
  int addDifferential(std::string name, int body_a, int body_b1, int body_b2, const Vec3& axis_W);
  /// Rigid wheel-ground contact with the plane (point, unit normal) for a
  /// wheel whose axis is axis_W at the initial configuration.
  int addWheelContact(std::string name, int wheel, const Vec3& axis_W, double radius,
                      const Vec3& plane_point_W, const Vec3& plane_normal_W, bool no_tilt = false);
  /// A virtual pin joint on `body`, created released (activatePin places it).
  int addPin(std::string name, int body, bool with_axis = false,
             const Vec3& axis_W = Vec3::UnitZ());

  /// Fixes the layout. Must be called after the last add and before use.
  void finalize();
  bool finalized() const { return finalized_; }

  /// The initial state given to addBody (t = 0).
  State initialState() const;

  // ------------------------------------------------------------ run time
  void release(int constraint);
  void activate(int constraint);
  bool released(int constraint) const { return released_[static_cast<std::size_t>(constraint)] != 0; }
  /// Places the pin constraint `pin` at the material point of its body that
  /// is at world point p_W in state s (and its axis along the body's current
  /// axis), then activates it.
  void activatePin(int pin, const State& s, const Vec3& p_W);

  // ------------------------------------------------------------ access
  int numBodies() const { return static_cast<int>(bodies_.size()); }
  const Body& body(int i) const { return bodies_[static_cast<std::size_t>(i)]; }
  std::span<const Body> bodies() const { return bodies_; }
  int numConstraints() const { return static_cast<int>(constraints_.size()); }
  Constraint& constraint(int i) { return *constraints_[static_cast<std::size_t>(i)]; }
  const Constraint& constraint(int i) const { return *constraints_[static_cast<std::size_t>(i)]; }
  template <class C>
  C& constraintAs(int i) {
    return dynamic_cast<C&>(*constraints_[static_cast<std::size_t>(i)]);
  }
  int numForces() const { return static_cast<int>(forces_.size()); }
  ForceElement& force(int i) { return *forces_[static_cast<std::size_t>(i)]; }
  template <class F>
  F& forceAs(int i) {
    return dynamic_cast<F&>(*forces_[static_cast<std::size_t>(i)]);
  }
  /// Index by name, or -1.
  int findBody(const std::string& name) const;
  int findConstraint(const std::string& name) const;
  int findForce(const std::string& name) const;
  /// First row of constraint c in A, b, gamma, phi and lambda (after finalize()).
  int constraintRow(int c) const { return layout_.row_blocks[static_cast<std::size_t>(c)].row; }
  /// Kinematics of every body at the last evaluation (or computeKinematics).
  std::span<const BodyKinematics> kinematics() const { return kin_; }
  const BodyKinematics& kinematics(int i) const { return kin_[static_cast<std::size_t>(i)]; }
  /// Inertia tensor J_W = R J0 R^T of body i at the last evaluation (Eq. B.9).
  Mat3 inertiaWorld(int i) const;
  /// Fills kinematics() for a state without evaluating any term.
  void computeKinematics(const State& s);

  // ------------------------------------------------------------ DynamicSystem
  const BlockLayout& layout() const override { return layout_; }
  void evaluate(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, unsigned what,
                Terms& terms) override;
  void integrate(const Eigen::VectorXd& q, const Eigen::VectorXd& dx,
                 Eigen::VectorXd& q_out) const override;
  void difference(const Eigen::VectorXd& q_a, const Eigen::VectorXd& q_b,
                  Eigen::VectorXd& dx) const override;
  double potentialEnergy(double t, const Eigen::VectorXd& q) override;
  std::uint64_t topologyVersion() const override { return topology_version_; }

 private:
  std::vector<Body> bodies_;
  std::vector<BodyKinematics> initial_;
  std::vector<std::unique_ptr<Constraint>> constraints_;
  std::vector<std::unique_ptr<ForceElement>> forces_;
  std::vector<unsigned char> released_;
  bool finalized_ = false;
  std::uint64_t topology_version_ = 0;

  BlockLayout layout_;
  // Per constraint slot: body (or kGround) and layout slot (or -1).
  std::vector<int> cslot_begin_;
  std::vector<int> cslot_body_;
  std::vector<int> cslot_layout_;
  std::vector<const BodyKinematics*> kin_ptr_;
  std::vector<double*> jac_ptr_;
  std::vector<double> scratch_;
  std::vector<BodyKinematics> kin_;
  std::vector<BodyKinematics> kin_pe_;  // for potentialEnergy (does not clobber kin_)
  BodyKinematics ground_;
  Eigen::VectorXd zero_v_;

  void requireFinalized() const;
  void requireBody(int i, bool allow_ground) const;
  const BodyKinematics& initialPose(int i) const;
  void fillKinematics(const Eigen::VectorXd& q, const Eigen::VectorXd* v,
                      std::vector<BodyKinematics>& kin) const;
};

}  // namespace rover::mbd
