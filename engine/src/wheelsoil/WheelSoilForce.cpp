#include "rover/wheelsoil/WheelSoilForce.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "rover/core/Error.hpp"
#include "rover/multibody/Rotation.hpp"
#include "rover/terramechanics/Multipass.hpp"

namespace rover::wheelsoil {

using mbd::Mat3;
using mbd::Vec3;

WheelSoilForce::WheelSoilForce(std::string name, std::shared_ptr<const terrain::Terrain> terrain,
                               const terra::WheelModelOptions& options)
    : ForceElement(std::move(name)),
      terrain_(std::move(terrain)),
      options_(options),
      lateral_(options.lateral != terra::LateralModel::None) {
  if (!terrain_) throw InputError("wheel-soil force '" + this->name() + "': no terrain given");
}

int WheelSoilForce::addWheel(const WheelSpec& spec) {
  if (!(spec.axis_B.norm() > 0.0)) throw InputError("wheel '" + spec.name + "': zero axis");
  terra::validateSoil(spec.soil, spec.name);
  WheelSpec s = spec;
  s.axis_B.normalize();
  wheels_.push_back(s);
  slots_.push_back(Slot{terra::WongReeceWheel(s.wheel, s.soil, options_), -1, 1});
  recomputeOrder();
  return numWheels() - 1;
}

void WheelSoilForce::recomputeOrder() {
  const int n = numWheels();
  // Pass numbers by following leaders; a cycle would never reach a first pass.
  for (int k = 0; k < n; ++k) {
    int p = 1, cur = k;
    while (slots_[cur].leader >= 0) {
      cur = slots_[cur].leader;
      if (++p > n) throw InputError("wheel-soil force '" + name() + "': the rut order has a cycle");
    }
    slots_[k].pass = p;
  }
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0);
  std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) { return slots_[a].pass < slots_[b].pass; });
  // Validate every pass's soil now, so that apply() cannot fail on K <= 0 for
  // a slip in [0, 1] (the worst case is full slip).
  for (int k = 0; k < n; ++k) terra::multipassSoil(wheels_[k].soil, slots_[k].pass - 1, 1.0);
}

void WheelSoilForce::followIn(int follower, int leader) {
  const int n = numWheels();
  if (follower < 0 || follower >= n || leader < -1 || leader >= n || follower == leader)
    throw InputError("wheel-soil force '" + name() + "': bad rut order " + std::to_string(follower) + " after " +
                     std::to_string(leader));
  const int old = slots_[follower].leader;
  slots_[follower].leader = leader;
  try {
    recomputeOrder();
  } catch (...) {
    slots_[follower].leader = old;
    recomputeOrder();
    throw;
  }
}

void WheelSoilForce::assignRutsByPosition(std::span<const mbd::BodyKinematics> kin, const Vec3& heading_W,
                                          double lateral_tolerance) {
  const int n = numWheels();
  const Vec3 up = terrain_->up();
  Vec3 h = heading_W - heading_W.dot(up) * up;
  if (!(h.norm() > 0.0)) throw InputError("wheel-soil force: the heading must not be vertical");
  h.normalize();
  const Vec3 side = up.cross(h);
  std::vector<double> along(n), across(n);
  for (int k = 0; k < n; ++k) {
    const mbd::BodyIndex b = wheels_[k].body;
    if (b.isGround() || b.value() >= static_cast<int>(kin.size()))
      throw InputError("wheel-soil force '" + name() + "': wheel '" + wheels_[k].name + "' on " + b.describe() +
                       ", not a body of the " + std::to_string(kin.size()) + " given");
    const auto& kb = kin[b.slot()];
    const Vec3 c = kb.pointPosition(wheels_[k].center_B);
    along[k] = c.dot(h);
    across[k] = c.dot(side);
  }
  for (auto& s : slots_) s.leader = -1;
  // The nearest wheel ahead within the lateral tolerance leads.
  for (int k = 0; k < n; ++k) {
    int best = -1;
    for (int j = 0; j < n; ++j) {
      if (j == k || std::abs(across[j] - across[k]) > lateral_tolerance || !(along[j] > along[k])) continue;
      if (best < 0 || along[j] < along[best]) best = j;
    }
    slots_[k].leader = best;
  }
  recomputeOrder();
}

std::unique_ptr<mbd::ForceElementData> WheelSoilForce::makeData() const {
  auto d = std::make_unique<WheelSoilData>();
  d->wheels_.reserve(slots_.size());
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    WheelReading rd;
    rd.pass = slots_[k].pass;
    d->wheels_.push_back(WheelSoilData::Wheel{slots_[k].model, wheels_[k].soil, rd});
  }
  return d;
}

std::vector<mbd::BodyIndex> WheelSoilForce::bodies() const {
  std::vector<mbd::BodyIndex> b;
  for (const auto& w : wheels_) b.push_back(w.body);
  return b;
}

void WheelSoilForce::apply(const mbd::ForceInput& in, mbd::ForceElementData* data, mbd::WrenchSink& out) const {
  auto& d = static_cast<WheelSoilData&>(*data);
  for (int k : order_) {
    if (!evaluateWheel(k, in, d, nullptr)) continue;
    const WheelReading& rd = d.wheels_[static_cast<std::size_t>(k)].reading;
    out.addForceAtPoint(wheels_[k].body, rd.force_W, rd.center_W);
    out.addTorque(wheels_[k].body, rd.torque_W);
  }
}

bool WheelSoilForce::evaluateWheel(int k, const mbd::ForceInput& in, WheelSoilData& data, Geometry* geo) const {
  const WheelSpec& spec = wheels_[k];
  const Slot& slot = slots_[k];
  WheelSoilData::Wheel& w = data.wheels_[static_cast<std::size_t>(k)];
  WheelReading& rd = w.reading;
  rd.pass = slot.pass;
  if (slot.pass > 1) {
    // Soil compacted by the wheels ahead, Eqs. (4.8)-(4.10), with the slip of
    // the wheel immediately ahead in this same evaluation: the slip its contact
    // patches see (WheelForces::contact_slip), continuous at rest.
    const double lead_slip = data.wheels_[static_cast<std::size_t>(slot.leader)].reading.forces.contact_slip;
    terra::multipassSoil(spec.soil, slot.pass - 1, lead_slip, w.current);
    w.model.setSoil(w.current);
  }
  const auto& kb = in.body(spec.body);
  const double r = spec.wheel.effectiveRadius();
  const Vec3 G = kb.pointPosition(spec.center_B);
  const Vec3 vG = kb.pointVelocity(spec.center_B);
  const Vec3 u = kb.R_WB * spec.axis_B;

  double s_norm = 0.0;
  auto contactFrame = [&](const terrain::GroundPoint& g, Vec3& n_p) {
    n_p = g.n_W - g.n_W.dot(u) * u;
    s_norm = n_p.norm();
    if (s_norm < 1e-9) return false;  // wheel lying flat on the ground: no planar model
    n_p /= s_norm;
    return true;
  };
  terrain::GroundPoint g = terrain_->below(G);
  Vec3 n_p;
  bool ok = contactFrame(g, n_p);
  if (ok) {
    // Refine with the ground below the contact point (slopes, height fields).
    g = terrain_->below(G - r * n_p);
    ok = contactFrame(g, n_p);
  }
  rd.center_W = G;
  rd.u_W = u;
  rd.n_W = g.n_W;
  if (!ok) {
    rd.state = {};
    rd.forces = {};
    rd.force_W.setZero();
    rd.torque_W.setZero();
    return false;
  }
  const Vec3 t = u.cross(n_p);
  const Vec3 P = G - r * n_p;
  rd.t_W = t;
  rd.np_W = n_p;
  rd.contact_W = P;
  rd.state.z = g.n_W.dot(g.p_W - P);
  rd.state.z_dot = -g.n_W.dot(vG);
  rd.state.v_t = t.dot(vG);
  rd.state.omega = u.dot(kb.omega_W);
  // Lateral velocity of the centre along the axis, like v_t (the planar model
  // and Ishigami et al. both use the centre's velocity; the contact point's
  // would add r t . omega_W, the wheel's roll rate, which is not a side slip).
  if (lateral_) rd.state.v_y = u.dot(vG);
  if (geo) {
    *geo = Geometry{kb.R_WB * spec.center_B, u, g.n_W, n_p, t, vG, kb.omega_W, s_norm, r};
    return true;  // the caller evaluates the model (with its derivatives)
  }
  rd.forces = w.model.evaluate(rd.state);
  mapForces(rd, r);
  return true;
}

void WheelSoilForce::mapForces(WheelReading& rd, double r) const {
  const auto& f = rd.forces;
  const Vec3& u = rd.u_W;
  const Vec3& t = rd.t_W;
  const Vec3& n_p = rd.np_W;
  // Eqs. (3.7)-(3.10) resolve F_t, R_c, F_n and T_r at the centre.
  rd.force_W = (f.traction - f.resistance) * t + f.normal * n_p;
  rd.torque_W = -f.resisting_torque * u;
  if (lateral_) {
    // The side shear and the side-wall bulldozing act on the rim and the side
    // wall in the patch, below the centre: applied at the contact point P as
    // Ishigami et al. (2007) do, which adds the overturning moment
    // (P - G) x F_y u = r F_y t about the centre.
    rd.force_W += f.lateral * u;
    rd.torque_W += (r * f.lateral) * t;
  }
}

// ---------------------------------------------------------------- Jacobian
//
// x = [dp_WG; dtheta_W], v = [v_WG; omega_W] of the wheel body (ForceElement.hpp).
// With s = R c_B (centre offset), S = [s]x:
//   dG = dp - S dtheta, du = -[u]x dtheta, dv_G = dv - S domega - [omega]x S dtheta.
// The terrain is its tangent plane at the contact (n fixed; exact on planes):
//   m = n - (n.u) u, n_p = m/|m|: dn_p = (I - n_p n_p^T)/|m| (-(u n^T + (n.u) I)) du
//   t = u x n_p: dt = -[n_p]x du + [u]x dn_p;  P = G - r n_p
//   z = n.(p_g - P): dz = -n.dP;  dz/dt = -n.v_G;  v_t = t.v_G;  omega = u.omega_W;  v_y = u.v_G
// The model's partials in (z, dz/dt, v_t, omega, v_y) are exact (dual numbers,
// WongReeceWheel::evaluate with a direction); the wrench f = [F; s x F + T_c]
// with F = (F_t - R_c) t + F_n n_p + F_y u, T_c = -T_r u + r F_y t is then
// differentiated by the product rule. A follower's soil depends on its
// leader's contact slip i_L (multipass): f(i_L) of Eq. (4.8) moves c, K, K_y,
// the density and (moduli_follow_density) k_c, k_phi, which gives the block of
// the follower's wrench with respect to the leader's body through
// di_L/d(v_t, omega), from the leader's dual-number evaluation.
namespace {
using Mat3x12 = Eigen::Matrix<double, 3, 12>;
using mbd::skew;
}  // namespace

bool WheelSoilForce::jacobian(const mbd::ForceInput& in, mbd::ForceElementData* data,
                              mbd::ForceJacobianSink& out) const {
  auto& d = static_cast<WheelSoilData&>(*data);
  for (int k : order_) {
    WheelSoilData::Wheel& w = d.wheels_[static_cast<std::size_t>(k)];
    WheelReading& rd = w.reading;
    w.dslip.setZero();
    Geometry geo;
    if (!evaluateWheel(k, in, d, &geo)) continue;
    const mbd::BodyIndex body = wheels_[k].body;

    // Derivatives of the geometry (3 x 12 and 1 x 12, columns [x | v]).
    const Mat3 I = Mat3::Identity();
    const Mat3 S = skew(geo.s);
    Mat3x12 dG = Mat3x12::Zero(), du = Mat3x12::Zero(), dvG = Mat3x12::Zero(), dw = Mat3x12::Zero();
    dG.block<3, 3>(0, 0) = I;
    dG.block<3, 3>(0, 3) = -S;
    du.block<3, 3>(0, 3) = -skew(geo.u);
    dvG.block<3, 3>(0, 3) = -skew(geo.omega) * S;
    dvG.block<3, 3>(0, 6) = I;
    dvG.block<3, 3>(0, 9) = -S;
    dw.block<3, 3>(0, 9) = I;
    const double nu = geo.n.dot(geo.u);
    const Mat3x12 dnp = ((I - geo.n_p * geo.n_p.transpose()) / geo.m_norm) *
                        (-(geo.u * geo.n.transpose() + nu * I)) * du;
    const Mat3x12 dt = -skew(geo.n_p) * du + skew(geo.u) * dnp;
    const Mat3x12 dP = dG - geo.r * dnp;
    Eigen::Matrix<double, 5, 12> dq;
    dq.row(0) = -geo.n.transpose() * dP;                                   // z
    dq.row(1) = -geo.n.transpose() * dvG;                                  // dz/dt
    dq.row(2) = geo.vG.transpose() * dt + geo.t.transpose() * dvG;         // v_t
    dq.row(3) = geo.omega.transpose() * du + geo.u.transpose() * dw;       // omega
    dq.row(4) = geo.vG.transpose() * du + geo.u.transpose() * dvG;         // v_y

    // The model's partials: columns (z, dz/dt, v_t, omega, v_y), rows
    // (F_t - R_c, F_n, T_r, F_y).
    Eigen::Matrix<double, 4, 5> dm = Eigen::Matrix<double, 4, 5>::Zero();
    const int nq = lateral_ ? 5 : 4;
    terra::WheelForces df;
    double dslip_dvt = 0.0, dslip_domega = 0.0;  // of contact_slip, for the followers
    for (int j = 0; j < nq; ++j) {
      terra::WheelState ds;
      (j == 0 ? ds.z : j == 1 ? ds.z_dot : j == 2 ? ds.v_t : j == 3 ? ds.omega : ds.v_y) = 1.0;
      rd.forces = w.model.evaluate(rd.state, ds, terra::SoilTangent{}, df);
      dm.col(j) << df.drawbar_pull, df.normal, df.resisting_torque, df.lateral;
      if (j == 2) dslip_dvt = df.contact_slip;
      if (j == 3) dslip_domega = df.contact_slip;
    }
    // The reading as apply() leaves it (the dual evaluation's values may
    // differ in the last bits: pow is exp(n log x) on duals).
    rd.forces = w.model.evaluate(rd.state);
    mapForces(rd, geo.r);
    const auto& f = rd.forces;
    const Eigen::Matrix<double, 4, 12> dQ = dm * dq;

    // Wrench: F = D t + F_n n_p + F_y u, torque about G: s x F + T_c.
    auto wrenchOfQuantities = [&](const Eigen::Matrix<double, 4, 12>& q, Mat3x12& dF, Mat3x12& dT) {
      dF = geo.t * q.row(0) + geo.n_p * q.row(1) + geo.u * q.row(3);
      dT = S * dF - geo.u * q.row(2) + (geo.r * geo.t) * q.row(3);
    };
    Mat3x12 dF, dT;
    wrenchOfQuantities(dQ, dF, dT);
    const double D = f.traction - f.resistance;
    dF += D * dt + f.normal * dnp + f.lateral * du;
    dT += S * (D * dt + f.normal * dnp + f.lateral * du) - f.resisting_torque * du + (geo.r * f.lateral) * dt;
    dT.block<3, 3>(0, 3) += skew(rd.force_W) * S;  // ds x F, ds = -S dtheta
    mbd::Mat6 Jx, Jv;
    Jx << dF.leftCols<6>(), dT.leftCols<6>();
    Jv << dF.rightCols<6>(), dT.rightCols<6>();
    out.add(body, body, Jx, Jv);

    // This wheel's contact slip as seen by a follower (it depends on v_t and
    // omega only).
    w.dslip = dslip_dvt * dq.row(2) + dslip_domega * dq.row(3);
    // Multipass: the block of this wheel's wrench with respect to its leader's body.
    const Slot& slot = slots_[k];
    if (slot.pass > 1) {
      const auto& lead = d.wheels_[static_cast<std::size_t>(slot.leader)];
      const double i_L = lead.reading.forces.contact_slip;
      const auto& mp = wheels_[k].soil.multipass;
      // Eq. (4.8): f = 1 + (1 - exp(-i/k1)) k2 + k3 n_p, i clamped to [0, 1].
      const double df_di = (i_L > 0.0 && i_L < 1.0) ? mp.k2 * std::exp(-i_L / mp.k1) / mp.k1 : 0.0;
      if (df_di != 0.0 && !lead.dslip.isZero(0.0)) {
        const terra::Soil& s0 = wheels_[k].soil;
        terra::SoilTangent ts;  // d(soil)/df, Eqs. (4.8)-(4.10)
        ts.c = s0.c;
        ts.K = -s0.K;
        ts.K_y = -(s0.K_y > 0.0 ? s0.K_y : s0.K);
        ts.density = s0.density_kg_m3;
        ts.k_c = mp.moduli_follow_density ? s0.k_c : 0.0;
        ts.k_phi = mp.moduli_follow_density ? s0.k_phi : 0.0;
        w.model.evaluate(rd.state, terra::WheelState{}, ts, df);
        Eigen::Matrix<double, 4, 1> dfq;
        dfq << df.drawbar_pull, df.normal, df.resisting_torque, df.lateral;
        const Eigen::Matrix<double, 4, 12> dQL = (df_di * dfq) * lead.dslip;
        Mat3x12 dFL, dTL;
        wrenchOfQuantities(dQL, dFL, dTL);
        mbd::Mat6 JxL, JvL;
        JxL << dFL.leftCols<6>(), dTL.leftCols<6>();
        JvL << dFL.rightCols<6>(), dTL.rightCols<6>();
        out.add(body, wheels_[slot.leader].body, JxL, JvL);
      }
    }
  }
  return true;
}

// Planar channels first (kPlanarChannels per wheel, the indices they always
// had), then the lateral ones (kLateralChannels per wheel) when a lateral model
// is selected: with LateralModel::None the recorded output is unchanged.
std::string WheelSoilForce::channelName(int k) const {
  static const char* planar[kPlanarChannels] = {"slip",         "sinkage_m",  "sinkage_rate_m_s", "v_t_m_s",
                                                "omega_rad_s",  "traction_N", "resistance_N",     "normal_N",
                                                "torque_Nm",    "drawbar_pull_N", "pass",         "regime"};
  static const char* lateral[kLateralChannels] = {"v_y_m_s", "lateral_N", "side_shear_N", "bulldozing_N",
                                                  "slip_angle_rad"};
  const int np = kPlanarChannels * numWheels();
  if (k < np) return wheels_[static_cast<std::size_t>(k / kPlanarChannels)].name + "." + planar[k % kPlanarChannels];
  k -= np;
  return wheels_[static_cast<std::size_t>(k / kLateralChannels)].name + "." + lateral[k % kLateralChannels];
}

double WheelSoilForce::channelValue(const mbd::ForceElementData* data, int k) const {
  const auto& d = static_cast<const WheelSoilData&>(*data);
  const int np = kPlanarChannels * numWheels();
  if (k >= np) {
    k -= np;
    const auto& rd = d.reading(k / kLateralChannels);
    switch (k % kLateralChannels) {
      case 0: return rd.state.v_y;
      case 1: return rd.forces.lateral;
      case 2: return rd.forces.side_shear;
      case 3: return rd.forces.bulldozing;
      default: return rd.forces.slip_angle;
    }
  }
  const auto& rd = d.reading(k / kPlanarChannels);
  const auto& f = rd.forces;
  switch (k % kPlanarChannels) {
    case 0: return f.slip;
    case 1: return rd.state.z;
    case 2: return rd.state.z_dot;
    case 3: return rd.state.v_t;
    case 4: return rd.state.omega;
    case 5: return f.traction;
    case 6: return f.resistance;
    case 7: return f.normal;
    case 8: return f.resisting_torque;
    case 9: return f.drawbar_pull;
    case 10: return rd.pass;
    default: return static_cast<double>(static_cast<int>(f.regime));
  }
}

}  // namespace rover::wheelsoil
