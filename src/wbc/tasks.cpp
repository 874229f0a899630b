#include "quadarm/wbc/tasks.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace quadarm::wbc {

using L = VarLayout;
using control::kNumFeet;
using control::kNumJoints;

Eigen::Vector3d orientationError(const Eigen::Matrix3d& R_ref, const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R_ref * R.transpose());
  return aa.angle() * aa.axis();
}

Eigen::Matrix<double, 6, 1> poseAcceleration(const PoseReference& ref, const PoseGains& gains,
                                             const Eigen::Vector3d& pos, const Eigen::Matrix3d& R,
                                             const Eigen::Matrix<double, 6, 1>& twist) {
  Eigen::Matrix<double, 6, 1> acc;
  acc.head<3>() = ref.acc_m_s2 + gains.kd_lin * (ref.vel_m_s - twist.head<3>()) +
                  gains.kp_lin * (ref.pos_m - pos);
  acc.tail<3>() = ref.alpha_rad_s2 + gains.kd_ang * (ref.omega_rad_s - twist.tail<3>()) +
                  gains.kp_ang * orientationError(ref.R, R);
  return acc;
}

qp::Task makeTask(const char* name, int equality_rows, int inequality_rows) {
  qp::Task t;
  t.name = name;
  t.A = Eigen::MatrixXd::Zero(equality_rows, L::kSize);
  t.b = Eigen::VectorXd::Zero(equality_rows);
  t.D = Eigen::MatrixXd::Zero(inequality_rows, L::kSize);
  t.f = Eigen::VectorXd::Zero(inequality_rows);
  return t;
}

void updateDynamicsTask(const model::RobotDynamics& dyn, qp::Task& task) {
  task.A.leftCols<L::kNumVdot>() = dyn.M.topRows<kDynamicsRows>();
  for (int f = 0; f < kNumFeet; ++f) {
    task.A.middleCols<3>(L::forceStart(f)) = -dyn.J_foot[f].leftCols<kDynamicsRows>().transpose();
  }
  task.b = -dyn.h.head<kDynamicsRows>();
}

void updateContactTask(const model::RobotDynamics& dyn, const model::VectorV& v,
                       const Contacts& contacts, double velocity_gain_1_s, qp::Task& task) {
  task.A.setZero();
  task.b.setZero();
  for (int f = 0; f < kNumFeet; ++f) {
    if (!contacts.stance[f]) continue;  // swing foot: 0 = 0
    task.A.block<3, L::kNumVdot>(3 * f, L::kVdotStart) = dyn.J_foot[f];
    task.b.segment<3>(3 * f) = -dyn.Jdot_v_foot[f] - velocity_gain_1_s * (dyn.J_foot[f] * v);
  }
}

double inscribedFacetSlope(double mu, int facets) {
  // Facets t_k.f <= s n.f at N evenly spaced tangents t_k: the polygon's corners, between two
  // facets, are at s / cos(pi / N) n.f from the normal, so s = mu cos(pi / N) keeps the whole
  // polygon inside the cone.
  return mu * std::cos(M_PI / facets);
}

void updateFrictionTask(const Contacts& contacts, const FrictionParams& params, qp::Task& task) {
  task.D.setZero();
  task.f.setZero();
  const double scale = 1.0 / params.f_max_N;  // rows in fractions of the full normal force
  const int facets = params.facets == kMaxFrictionFacets ? kMaxFrictionFacets : 4;
  for (int f = 0; f < kNumFeet; ++f) {
    if (!contacts.stance[f]) continue;  // swing: zero rows; the force is pinned by equalities
    const double slope =
        inscribedFacetSlope(params.mu * std::clamp(contacts.mu_scale[f], 1e-3, 1.0), facets);
    const int row = kFrictionRowsPerFoot * f;
    const int col = L::forceStart(f);
    const Eigen::Vector3d n = contacts.normal[f].normalized();
    // Corners on the ground's uphill direction u (world x projected on the plane where the ground
    // is level), so that the polygon reaches the full mu up and down the slope: holding still on
    // a slope of angle a needs tan(a) along it, 0.364 on 20 deg. The facets' tangents lie
    // half-way between corners.
    Eigen::Vector3d u = Eigen::Vector3d::UnitZ() - n.z() * n;  // uphill, |u| = sin(a)
    if (u.norm() < 1e-6) u = Eigen::Vector3d::UnitX() - n.x() * n;
    if (u.norm() < 1e-6) u = Eigen::Vector3d::UnitY() - n.y() * n;
    u.normalize();
    const Eigen::Vector3d w = n.cross(u);
    task.D.block<1, 3>(row, col) = -scale * n.transpose();  // -n.f <= -f_min
    for (int k = 0; k < facets; ++k) {
      const double phi = M_PI * (2 * k + 1) / facets;
      const Eigen::Vector3d t = std::cos(phi) * u + std::sin(phi) * w;
      task.D.block<1, 3>(row + 1 + k, col) = scale * (t - slope * n).transpose();
    }
    task.D.block<1, 3>(row + kFrictionRowsPerFoot - 1, col) =
        scale * n.transpose();  // n.f <= f_max
    const double f_max = std::max(params.f_min_N, params.f_max_N * contacts.force_max_scale[f]);
    task.f[row] = -scale * params.f_min_N;
    task.f[row + kFrictionRowsPerFoot - 1] = scale * f_max;
  }
}

void updateSwingForceTask(const Contacts& contacts, qp::Task& task) {
  task.A.setZero();
  task.b.setZero();
  for (int f = 0; f < kNumFeet; ++f) {
    if (contacts.stance[f]) continue;
    task.A.block<3, 3>(3 * f, L::forceStart(f)).setIdentity();
  }
}

void updateTorqueLimitTask(const model::RobotDynamics& dyn,
                           const control::JointCommand::JointVector* tau_last, double step_max_frac,
                           qp::Task& task) {
  // tau = S y + h_j with S = [M_j, -J_cj^T]; row j divided by tau_max_j.
  auto upper = task.D.topRows<kNumJoints>();
  upper.leftCols<L::kNumVdot>() = dyn.M.bottomRows<kNumJoints>();
  for (int f = 0; f < kNumFeet; ++f) {
    upper.middleCols<3>(L::forceStart(f)) = -dyn.J_foot[f].rightCols<kNumJoints>().transpose();
  }
  const model::RobotModel& model = dyn.model();
  for (int j = 0; j < kNumJoints; ++j) {
    const double tau_max = model.limits(j).tau_max_Nm;
    const double h_j = dyn.h[L::kBaseDofs + j];
    double tau_hi = tau_max, tau_lo = -tau_max;
    if (tau_last != nullptr && step_max_frac > 0.0) {
      const double step = step_max_frac * tau_max;
      const double last = std::clamp((*tau_last)[j], -tau_max, tau_max);
      tau_hi = std::min(tau_hi, last + step);
      tau_lo = std::max(tau_lo, last - step);
    }
    upper.row(j) /= tau_max;
    task.f[j] = (tau_hi - h_j) / tau_max;
    task.f[kNumJoints + j] = (h_j - tau_lo) / tau_max;
  }
  task.D.bottomRows<kNumJoints>() = -task.D.topRows<kNumJoints>();
}

void updateJointLimitTask(const model::RobotModel& model, const model::VectorQ& q,
                          const model::VectorV& v, const JointLimitParams& params, qp::Task& task) {
  const double dt = params.lookahead_k * params.control_dt_s;
  task.D.setZero();
  for (int j = 0; j < kNumJoints; ++j) {
    const model::JointLimits& lim = model.limits(j);
    const double qj = q[7 + j];
    const double qdj = v[L::kBaseDofs + j];
    // Speed limits reached within dt.
    const double qd_max = params.speed_fraction * lim.qd_max_rad_s;
    const double upper_speed = (qd_max - qdj) / dt;
    const double lower_speed = (-qd_max - qdj) / dt;
    double upper = upper_speed;
    double lower = lower_speed;
    const bool banded =
        std::isfinite(params.band_min_rad[j]) || std::isfinite(params.band_max_rad[j]);
    if (lim.position_limited || banded) {
      // q + qd dt + qdd dt^2 / 2 stays inside [q_min, q_max] less the margin (eq. 14-15).
      double q_max = params.band_max_rad[j], q_min = params.band_min_rad[j];
      if (lim.position_limited) {
        q_max = std::min(q_max, lim.q_max_rad - params.position_margin_rad);
        q_min = std::max(q_min, lim.q_min_rad + params.position_margin_rad);
      }
      const bool leg = j < control::kFirstArmJoint;
      const double lookahead_s =
          leg && params.position_lookahead_s > 0.0 && params.leg_position_lookahead_s > 0.0
              ? std::min(params.position_lookahead_s, params.leg_position_lookahead_s)
              : params.position_lookahead_s;
      const double T = lookahead_s > 0.0 ? lookahead_s : dt;
      upper = std::min(upper, 2.0 / (T * T) * (q_max - qj - qdj * T));
      lower = std::max(lower, 2.0 / (T * T) * (q_min - qj - qdj * T));
    }
    // Each box alone is never empty; their intersection is when the position bound on one side
    // lies beyond the speed bound on the other (past a limit, or racing toward it). Then return
    // as fast as the speed limit allows: the speed bound on the far side wins.
    if (upper < lower) {
      if (upper < lower_speed)
        upper = lower;  // past q_max: come back at up to -qd_max
      else
        lower = upper;  // past q_min: come back at up to +qd_max
    }
    const double scale = dt / lim.qd_max_rad_s;  // 1 / (qd_max / dt)
    task.D(j, L::jointVdot(j)) = scale;
    task.f[j] = scale * upper;
    task.D(kNumJoints + j, L::jointVdot(j)) = -scale;
    task.f[kNumJoints + j] = -scale * lower;
  }
}

SelfCollisionParams armSelfCollisionParams(const model::RobotModel& model) {
  const mjModel& m = model.mj();
  SelfCollisionParams p;
  // Along the links' capsules of models/quadarm.xml: arm_link2's runs 0.38 m along its -y,
  // arm_link3's from the elbow to arm_link4's origin at (0, 0.2073, -0.0114).
  struct Guard {
    const char* body;
    Eigen::Vector3d local_m;
    double radius_m;
  };
  const Guard guards[kSelfCollisionRows] = {
      {"arm_link2", {0.0, -0.20, 0.0}, 0.035},    {"arm_link3", {0.0, 0.0, 0.0}, 0.04},
      {"arm_link3", {0.0, 0.104, -0.0057}, 0.03}, {"arm_link4", {0.0, 0.0, 0.0}, 0.033},
      {"arm_link5", {0.0, 0.0, 0.0}, 0.033},      {"arm_hand", {0.0, 0.0, 0.0}, 0.045}};
  for (int i = 0; i < kSelfCollisionRows; ++i) {
    p.points[i].body = mj_name2id(&m, mjOBJ_BODY, guards[i].body);
    if (p.points[i].body < 0)
      throw model::ModelError(model.path() + ": body '" + guards[i].body + "' not found");
    p.points[i].local_m = guards[i].local_m;
    p.points[i].radius_m = guards[i].radius_m;
  }
  return p;
}

void updateSelfCollisionTask(const model::RobotDynamics& dyn, const model::VectorV& v,
                             const SelfCollisionParams& params, qp::Task& task) {
  task.D.setZero();
  task.f.setZero();
  const mjModel& m = dyn.model().mj();
  const mjData& d = dyn.mjdata();
  Eigen::Matrix<double, 3, L::kNumVdot, Eigen::RowMajor> jacp;
  const double T = params.lookahead_s;
  const double k = 2.0 / (T * T);
  for (int i = 0; i < kSelfCollisionRows; ++i) {
    const ArmPointGuard& g = params.points[i];
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> body_R(d.xmat +
                                                                                9 * g.body);
    const Eigen::Vector3d p_world = Eigen::Vector3d(d.xpos + 3 * g.body) + body_R * g.local_m;
    const Eigen::Vector3d p = dyn.base_R.transpose() * (p_world - dyn.base_pos_m);  // base frame
    const Eigen::Vector3d closest = p.cwiseMax(params.box_min_m).cwiseMin(params.box_max_m);
    const Eigen::Vector3d away = p - closest;
    const double gap = away.norm() - g.radius_m;
    if (gap > params.activation_m || away.norm() < 1e-9) continue;  // far away (or inside)
    // Relative motion of the point and the trunk in the base frame: only the joints move the
    // point relative to the box (the base's columns move both); Jdot v is neglected within the
    // margin.
    mj_jac(&m, &d, jacp.data(), nullptr, p_world.data(), g.body);
    const Eigen::Vector3d n = dyn.base_R * (away / away.norm());  // world
    Eigen::Matrix<double, 1, L::kNumVdot> row = n.transpose() * jacp;
    row.head<L::kBaseDofs>().setZero();
    const double gap_rate = row.dot(v);
    // gap + gap_rate T + gap_acc T^2 / 2 >= margin  <=>  -gap_acc <= k (gap + gap_rate T - margin).
    // Divided by k margin, so the row's slack is in margins, like the joint limits' fractions.
    const double scale = 1.0 / (k * params.margin_m);
    task.D.block<1, L::kNumVdot>(i, 0) = -scale * row;
    task.f[i] = scale * k * (gap + gap_rate * T - params.margin_m);
  }
}

std::vector<SingularBand> armSingularBands() {
  return {model::kArmSingularBands.begin(), model::kArmSingularBands.end()};
}

void singularBandBounds(const std::vector<SingularBand>& bands, const model::VectorQ& q,
                        JointLimitParams& params) {
  params.band_min_rad = JointLimitParams::unboundedJoints(-1.0);
  params.band_max_rad = JointLimitParams::unboundedJoints(1.0);
  for (const SingularBand& b : bands) {
    const model::JointInterval side = model::bandSide(b, q[7 + b.joint]);
    params.band_min_rad[b.joint] = side.min_rad;
    params.band_max_rad[b.joint] = side.max_rad;
  }
}

namespace {

// The safe set's measures of the trunk, shared by its rows and its room: the height of the trunk
// origin above the mean stance-foot contact point along the height axis (above the world's origin
// with no stance foot: a fuzzed or airborne state), the tilts about world x and y, and the rows
// that turn a world angular rate into the tilts' rates (see updateBaseSafeSetTask).
struct TrunkMeasures {
  int stance = 0;
  Eigen::Vector3d feet_centre_m = Eigen::Vector3d::Zero();  // the stance feet's mean (world)
  double height_m = 0.0;
  double theta[2] = {0.0, 0.0};
  Eigen::RowVector3d rate_row[2];
};

TrunkMeasures measureTrunk(const model::RobotDynamics& dyn, const Contacts& contacts,
                           const SafeSetParams& params) {
  TrunkMeasures m;
  Eigen::Vector3d ground = Eigen::Vector3d::Zero();
  for (int f = 0; f < kNumFeet; ++f) {
    if (!contacts.stance[f]) continue;
    ground += dyn.foot_pos_m[f];
    ++m.stance;
  }
  if (m.stance > 0) ground /= m.stance;
  m.feet_centre_m = ground;
  m.height_m = params.height_axis.dot(dyn.base_pos_m - ground);
  const Eigen::Vector3d z_b = dyn.base_R.col(2);
  m.theta[0] = std::asin(std::clamp(-z_b.y(), -1.0, 1.0));
  m.theta[1] = std::asin(std::clamp(z_b.x(), -1.0, 1.0));
  m.rate_row[0] = Eigen::RowVector3d(z_b.z(), 0.0, -z_b.x()) / std::max(0.1, std::cos(m.theta[0]));
  m.rate_row[1] = Eigen::RowVector3d(0.0, z_b.z(), -z_b.y()) / std::max(0.1, std::cos(m.theta[1]));
  return m;
}

}  // namespace

void updateBaseSafeSetTask(const model::RobotDynamics& dyn, const model::VectorV& v,
                           const Contacts& contacts, const SafeSetParams& params, qp::Task& task) {
  task.D.setZero();
  task.f.setZero();
  const double T = params.lookahead_s;
  const double k = 2.0 / (T * T);  // x + xd T + xdd T^2 / 2 <= x_max  <=>  xdd <= k (...)
  // Height of the trunk origin above the mean stance-foot contact point, along the height axis
  // (v's linear part is the base's world velocity).
  const TrunkMeasures trunk = measureTrunk(dyn, contacts, params);
  const int stance = trunk.stance;
  const Eigen::Vector3d& axis = params.height_axis;
  const double z = trunk.height_m;
  const double zd = axis.dot(v.head<3>());
  task.D.block<1, 3>(0, 0) = axis.transpose();
  task.f[0] = k * (params.height_max_m - z - zd * T);
  task.D.block<1, 3>(1, 0) = -axis.transpose();
  task.f[1] = -k * (params.height_min_m - z - zd * T);

  // Tilt about world x and y: the trunk's z axis z_b gives theta_x = asin(-z_b.y), theta_y =
  // asin(z_b.x). Their rates follow from dz_b/dt = w x z_b (w in the world frame):
  //   dtheta_x/dt = (w_x z_b.z - w_z z_b.x) / cos(theta_x),
  //   dtheta_y/dt = (w_y z_b.z - w_z z_b.y) / cos(theta_y),
  // and their accelerations the same in wdot, neglecting the terms in w^2. The small-tilt
  // version (the rates as w_x and w_y) missed the yaw term: a trunk tilted 0.35 rad and yawing
  // at 0.9 rad/s looked to be tilting back at 0.3 rad/s while it tilted on (manip_soak seed 3
  // passed its pitch limit with the level's slack at 0, and fell).
  const Eigen::Vector3d w_world = dyn.base_R * v.segment<3>(3);
  const double* theta = trunk.theta;
  const double center[2] = {params.tilt_center_x_rad, params.tilt_center_y_rad};
  const Eigen::RowVector3d* rate_row = trunk.rate_row;
  for (int axis = 0; axis < 2; ++axis) {
    // The tilt's acceleration in the base-frame wdot of y (wdot_world = R wdot_base).
    const Eigen::RowVector3d row = rate_row[axis] * dyn.base_R;
    const double rate = rate_row[axis].dot(w_world);
    const double predicted = theta[axis] - center[axis] + rate * T;
    task.D.block<1, 3>(2 + 2 * axis, 3) = row;
    task.f[2 + 2 * axis] = k * (params.tilt_max_rad - predicted);
    task.D.block<1, 3>(3 + 2 * axis, 3) = -row;
    task.f[3 + 2 * axis] = k * (params.tilt_max_rad + predicted);
    if (params.tilt_rate_max_rad_s > 0.0) {
      const double Tr = params.rate_lookahead_s;
      task.D.block<1, 3>(12 + 2 * axis, 3) = row;
      task.f[12 + 2 * axis] = (params.tilt_rate_max_rad_s - rate) / Tr;
      task.D.block<1, 3>(13 + 2 * axis, 3) = -row;
      task.f[13 + 2 * axis] = (params.tilt_rate_max_rad_s + rate) / Tr;
    }
  }
  if (params.height_rate_max_m_s > 0.0) {
    const double Tr = params.rate_lookahead_s;
    task.D.block<1, 3>(16, 0) = axis.transpose();
    task.f[16] = (params.height_rate_max_m_s - zd) / Tr;
    task.D.block<1, 3>(17, 0) = -axis.transpose();
    task.f[17] = (params.height_rate_max_m_s + zd) / Tr;
  }
  if (params.yaw_rate_max_rad_s > 0.0) {
    const double Tr = params.rate_lookahead_s;
    const double yaw_rate = (dyn.base_R * v.segment<3>(3)).z();
    const Eigen::RowVector3d row = dyn.base_R.row(2);
    task.D.block<1, 3>(18, 3) = row;
    task.f[18] = (params.yaw_rate_max_rad_s - yaw_rate) / Tr;
    task.D.block<1, 3>(19, 3) = -row;
    task.f[19] = (params.yaw_rate_max_rad_s + yaw_rate) / Tr;
  }

  // Yaw band: yaw = atan2(R10, R00), its rate and acceleration the world z of w and wdot (the
  // tilts are bounded, and a tilted trunk's yaw rate differs from w_z by a fraction of them).
  if (params.yaw_max_rad > 0.0) {
    const double yaw = std::atan2(dyn.base_R(1, 0), dyn.base_R(0, 0));
    const double off = std::remainder(yaw - params.yaw_center_rad, 2.0 * M_PI);
    const double predicted = off + w_world.z() * T;
    const Eigen::RowVector3d row = dyn.base_R.row(2);
    task.D.block<1, 3>(10, 3) = row;
    task.f[10] = k * (params.yaw_max_rad - predicted);
    task.D.block<1, 3>(11, 3) = -row;
    task.f[11] = k * (params.yaw_max_rad + predicted);
  }

  const double inv_m = 1.0 / dyn.mass_kg;
  const Eigen::Vector2d p = dyn.com_pos_m.head<2>();
  const Eigen::Vector2d pd = dyn.com_vel_m_s.head<2>();
  // Capture point: along each heading axis u, +-u.(xi + xid T - centre) <= xi_max with
  // xid = pd + pdd / omega, so +-u.pdd <= omega ((xi_max -+ u.(xi - centre)) / T -+ u.pd).
  const double omega = params.capture_omega_1_s;
  if (omega > 0.0 && stance > 0) {
    const Eigen::Vector2d xi = p + pd / omega - trunk.feet_centre_m.head<2>();
    const double c = std::cos(params.capture_yaw_rad), s = std::sin(params.capture_yaw_rad);
    const Eigen::Vector2d axes[2] = {{c, s}, {-s, c}};
    for (int i = 0; i < 2; ++i) {
      if (!(params.capture_max_m[i] > 0.0)) continue;
      const Eigen::Vector2d& u = axes[i];
      const Eigen::Matrix<double, 1, L::kNumVdot> row =
          inv_m * u.transpose() * dyn.A_G.topRows<2>();
      const double bias = inv_m * u.dot(dyn.Adot_G_v.head<2>());
      const double max = params.capture_max_m[i];
      task.D.block<1, L::kNumVdot>(20 + 2 * i, 0) = row;
      task.f[20 + 2 * i] = omega * ((max - u.dot(xi)) / T - u.dot(pd)) - bias;
      task.D.block<1, L::kNumVdot>(21 + 2 * i, 0) = -row;
      task.f[21 + 2 * i] = omega * ((max + u.dot(xi)) / T + u.dot(pd)) + bias;
    }
  }

  // CoM projection inside the support polygon of four stance feet, edges counter-clockwise
  // FL -> HL -> HR -> FR, each with its inward normal n: n.(p + pd T + pdd T^2/2 - c) >= margin.
  if (stance < kNumFeet || !params.com_over_support) return;
  constexpr int kCcw[kNumFeet] = {0, 2, 3, 1};
  for (int e = 0; e < kNumFeet; ++e) {
    const Eigen::Vector2d a = dyn.foot_pos_m[kCcw[e]].head<2>();
    const Eigen::Vector2d b = dyn.foot_pos_m[kCcw[(e + 1) % kNumFeet]].head<2>();
    const Eigen::Vector2d d = (b - a).normalized();
    const Eigen::Vector2d n(-d.y(), d.x());
    // pdd = (A_G,lin vdot + Adot_G,lin v) / m, so -n.pdd <= k (n.(p + pd T - a) - margin).
    const int row = 6 + e;
    task.D.block<1, L::kNumVdot>(row, 0) = -inv_m * n.transpose() * dyn.A_G.topRows<2>();
    task.f[row] =
        k * (n.dot(p + pd * T - a) - params.com_margin_m) + inv_m * n.dot(dyn.Adot_G_v.head<2>());
  }
}

SafeSetRoom baseSafeSetRoom(const model::RobotDynamics& dyn, const Contacts& contacts,
                            const SafeSetParams& params) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  SafeSetRoom room{Eigen::Matrix<double, 6, 1>::Constant(kInf),
                   Eigen::Matrix<double, 6, 1>::Constant(kInf)};
  // The room along a unit direction u of a band lo <= c.x <= hi whose value is c.x now: the
  // distance to the face u moves toward.
  const auto along = [](double value, double rate_per_unit, double lo, double hi) {
    if (rate_per_unit > 1e-9) return std::max(0.0, (hi - value) / rate_per_unit);
    if (rate_per_unit < -1e-9) return std::max(0.0, (value - lo) / -rate_per_unit);
    return kInf;
  };
  const TrunkMeasures trunk = measureTrunk(dyn, contacts, params);
  const int stance = trunk.stance;
  // Height, as the safe set measures it, moved by the base's world linear coordinates.
  const Eigen::Vector3d& axis = params.height_axis;
  const double z = trunk.height_m;
  for (int i = 0; i < 3; ++i) {
    room.pos[i] = along(z, axis[i], params.height_min_m, params.height_max_m);
    room.neg[i] = along(z, -axis[i], params.height_min_m, params.height_max_m);
  }
  // Tilts about world x and y (as in updateBaseSafeSetTask), turned by a rotation about the base's
  // own x or y axis at the rates of its rate rows.
  const double* theta = trunk.theta;
  const double center[2] = {params.tilt_center_x_rad, params.tilt_center_y_rad};
  const Eigen::RowVector3d* rate_row = trunk.rate_row;
  for (int j = 0; j < 2; ++j) {
    const Eigen::Vector3d w_world = dyn.base_R.col(j);  // a unit rate about the base's axis j
    room.pos[3 + j] = room.neg[3 + j] = kInf;
    for (int a = 0; a < 2; ++a) {
      const double rate = rate_row[a].dot(w_world);
      const double lo = center[a] - params.tilt_max_rad, hi = center[a] + params.tilt_max_rad;
      room.pos[3 + j] = std::min(room.pos[3 + j], along(theta[a], rate, lo, hi));
      room.neg[3 + j] = std::min(room.neg[3 + j], along(theta[a], -rate, lo, hi));
    }
  }
  if (params.yaw_max_rad > 0.0) {
    const double yaw = std::atan2(dyn.base_R(1, 0), dyn.base_R(0, 0));
    const double off = std::remainder(yaw - params.yaw_center_rad, 2.0 * M_PI);
    const double rate = dyn.base_R(2, 2);  // world z of a unit rate about the base's z
    room.pos[5] = along(off, rate, -params.yaw_max_rad, params.yaw_max_rad);
    room.neg[5] = along(off, -rate, -params.yaw_max_rad, params.yaw_max_rad);
  }
  // The CoM inside the support polygon of four stance feet, less the margin. (The capture point's
  // rows are not counted: the trot has them, and the governor's room serves manipulation.)
  if (stance < kNumFeet || !params.com_over_support) return room;
  constexpr int kCcw[kNumFeet] = {0, 2, 3, 1};
  const Eigen::Vector2d p = dyn.com_pos_m.head<2>();
  for (int i = 0; i < 2; ++i) {
    // (Along a tilted height axis x and y already have a height room: the tighter one holds.)
    for (int e = 0; e < kNumFeet; ++e) {
      const Eigen::Vector2d a = dyn.foot_pos_m[kCcw[e]].head<2>();
      const Eigen::Vector2d b = dyn.foot_pos_m[kCcw[(e + 1) % kNumFeet]].head<2>();
      const Eigen::Vector2d d = (b - a).normalized();
      const Eigen::Vector2d n(-d.y(), d.x());  // inward
      const double inside = n.dot(p - a) - params.com_margin_m;
      // Moving along +e_i changes n.(p - a) at n_i per metre; the edge is met where it is 0.
      room.pos[i] = std::min(room.pos[i], along(-inside, -n[i], -kInf, 0.0));
      room.neg[i] = std::min(room.neg[i], along(-inside, n[i], -kInf, 0.0));
    }
  }
  return room;
}

void updateEndEffectorTask(const model::RobotDynamics& dyn, const model::VectorV& v,
                           const PoseReference& ref, const PoseGains& gains,
                           const Eigen::Matrix<double, 6, 1>& extra_acc, qp::Task& task) {
  const Eigen::Matrix<double, 6, 1> twist = dyn.J_ee * v;
  task.A.leftCols<L::kNumVdot>() = dyn.J_ee;
  task.b = poseAcceleration(ref, gains, dyn.ee_pos_m, dyn.ee_R, twist) + extra_acc - dyn.Jdot_v_ee;
  task.A.bottomRows<3>() *= kEeAngularScale_m;
  task.b.tail<3>() *= kEeAngularScale_m;
}

void updateBasePoseTask(const model::RobotDynamics& dyn, const model::VectorV& v,
                        const PoseReference& ref, const PoseGains& gains, qp::Task& task) {
  Eigen::Matrix<double, 6, 1> twist;  // world frame
  twist.head<3>() = v.head<3>();
  twist.tail<3>() = dyn.base_R * v.segment<3>(3);
  const Eigen::Matrix<double, 6, 1> acc =
      poseAcceleration(ref, gains, dyn.base_pos_m, dyn.base_R, twist);
  task.A.setZero();
  task.A.leftCols<6>().setIdentity();
  task.b.head<3>() = acc.head<3>();
  // d/dt (R^T w_world) = R^T wdot_world: the angular command in base axes.
  task.b.tail<3>() = dyn.base_R.transpose() * acc.tail<3>();
}

void updateRegularisationTask(const RegularisationWeights& weights, const model::VectorQ& q,
                              const model::VectorV& v, const model::VectorQ& posture,
                              const VectorY* last, qp::Task& task) {
  task.A.setZero();
  task.A.diagonal().head<L::kNumVdot>().setConstant(weights.vdot);
  task.A.diagonal().tail<L::kNumForces>().setConstant(weights.force);
  task.b.setZero();
  if (weights.force_continuity > 0.0 && last != nullptr) {
    L::forces(task.b) = weights.force * weights.force_continuity * L::forces(*last);
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const double qdd =
        weights.posture_kp * (posture[7 + j] - q[7 + j]) - weights.posture_kd * v[L::kBaseDofs + j];
    task.b[L::jointVdot(j)] = weights.vdot * qdd;
  }
}

void updateArmAccelerationDampingTask(double weight, qp::Task& task) {
  task.A.setZero();
  task.b.setZero();
  for (int a = 0; a < control::kNumArmJoints; ++a) {
    task.A(a, L::jointVdot(control::kFirstArmJoint + a)) = weight;
  }
}

void copyRowsInto(std::initializer_list<const qp::Task*> parts, qp::Task& level) {
  int eq = 0, ineq = 0;
  for (const qp::Task* t : parts) {
    level.A.middleRows(eq, t->A.rows()) = t->A;
    level.b.segment(eq, t->b.size()) = t->b;
    level.D.middleRows(ineq, t->D.rows()) = t->D;
    level.f.segment(ineq, t->f.size()) = t->f;
    eq += static_cast<int>(t->A.rows());
    ineq += static_cast<int>(t->D.rows());
  }
}

}  // namespace quadarm::wbc
