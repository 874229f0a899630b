#include "quadarm/model/robot_dynamics.h"

#include <Eigen/Geometry>

namespace quadarm::model {
namespace {

Eigen::Map<const Eigen::Vector3d> vec3(const mjtNum* p) {
  return Eigen::Map<const Eigen::Vector3d>(p);
}

Eigen::Matrix3d mat3(const mjtNum* p) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(p);
}

}  // namespace

RobotDynamics::RobotDynamics(const RobotModel& model)
    : model_(model), data_(makeData(&model.mj())) {
  M.setZero();
  h.setZero();
  mass_kg = model.totalMass_kg();
}

void RobotDynamics::pointMotion(int body, const Eigen::Vector3d& point, Eigen::Vector3d& vel,
                                Eigen::Vector3d& acc) const {
  const mjModel& m = model_.mj();
  const mjData& d = *data_;
  // MuJoCo's c-vectors are spatial [angular; linear], at the root body's subtree CoM, world axes.
  const Eigen::Vector3d offset = point - vec3(d.subtree_com + 3 * m.body_rootid[body]);
  const Eigen::Vector3d w = vec3(d.cvel + 6 * body);
  const Eigen::Vector3d alpha = vec3(d.cacc + 6 * body);
  vel = vec3(d.cvel + 6 * body + 3) + w.cross(offset);
  // Spatial to classical: add w x v. mj_rnePostConstraint starts from a world acceleration of
  // -gravity, so adding gravity back leaves the pure velocity-product term.
  acc = vec3(d.cacc + 6 * body + 3) + alpha.cross(offset) + w.cross(vel) + vec3(m.opt.gravity);
}

void RobotDynamics::update(const VectorQ& q, const VectorV& v) {
  const mjModel& m = model_.mj();
  mjData* d = data_.get();
  mju_copy(d->qpos, q.data(), kNq);
  mju_copy(d->qvel, v.data(), kNv);
  mju_zero(d->qacc, kNv);
  mju_zero(d->ctrl, m.nu);
  mju_zero(d->qfrc_applied, kNv);
  mju_zero(d->xfrc_applied, 6 * m.nbody);
  mass_kg =
      model_.totalMass_kg();  // every quantity is the model's again (a load may have been added)

  mj_fwdPosition(&m, d);        // kinematics, CoM frames, composite inertia, M
  mj_fwdVelocity(&m, d);        // velocities, cdof_dot, passive forces, qfrc_bias
  mj_rnePostConstraint(&m, d);  // body accelerations cacc for qacc = 0 (velocity-product terms)

  mj_fullM(&m, M_row_.data(), d->qM);
  M = M_row_;
  for (int i = 0; i < kNv; ++i) h[i] = d->qfrc_bias[i] - d->qfrc_passive[i];

  const Eigen::Vector3d down(0.0, 0.0, -model_.footRadius_m());
  for (int f = 0; f < kNumFeet; ++f) {
    const int site = model_.footSite(f);
    const int body = m.site_bodyid[site];
    foot_pos_m[f] = vec3(d->site_xpos + 3 * site) + down;
    mj_jac(&m, d, jacp_.data(), nullptr, foot_pos_m[f].data(), body);
    J_foot[f] = jacp_;
    Eigen::Vector3d vel;
    pointMotion(body, foot_pos_m[f], vel, Jdot_v_foot[f]);
  }

  const int ee = model_.eeSite();
  const int ee_body = m.site_bodyid[ee];
  ee_pos_m = vec3(d->site_xpos + 3 * ee);
  ee_R = mat3(d->site_xmat + 9 * ee);
  mj_jacSite(&m, d, jacp_.data(), jacr_.data(), ee);
  J_ee.topRows<3>() = jacp_;
  J_ee.bottomRows<3>() = jacr_;
  Eigen::Vector3d ee_vel, ee_acc;
  pointMotion(ee_body, ee_pos_m, ee_vel, ee_acc);
  Jdot_v_ee.head<3>() = ee_acc;
  Jdot_v_ee.tail<3>() = vec3(d->cacc + 6 * ee_body);

  const int trunk = model_.trunkBody();
  base_pos_m = vec3(d->xpos + 3 * trunk);
  base_R = mat3(d->xmat + 9 * trunk);
  mj_jacBody(&m, d, jacp_.data(), jacr_.data(), trunk);
  J_base.topRows<3>() = jacp_;
  J_base.bottomRows<3>() = jacr_;

  computeCentroidal();
}

void RobotDynamics::computeCentroidal() {
  const mjModel& m = model_.mj();
  const mjData& d = *data_;
  com_pos_m = vec3(d.subtree_com + 3 * model_.trunkBody());
  A_G.setZero();
  Adot_G_v.setZero();
  for (int b = 1; b < m.nbody; ++b) {
    const double mass = m.body_mass[b];
    const Eigen::Vector3d c = vec3(d.xipos + 3 * b);
    const Eigen::Matrix3d R = mat3(d.ximat + 9 * b);
    const Eigen::Matrix3d inertia = R * vec3(m.body_inertia + 3 * b).asDiagonal() * R.transpose();
    const Eigen::Vector3d r = c - com_pos_m;

    mj_jacBodyCom(&m, &d, jacp_.data(), jacr_.data(), b);
    A_G.topRows<3>() += mass * jacp_;
    // r x (m Jp) row by row: the cross-product matrix of r times m Jp.
    Eigen::Matrix3d r_cross;
    r_cross << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    A_G.bottomRows<3>() += mass * r_cross * jacp_ + inertia * jacr_;

    Eigen::Vector3d vel, acc;
    pointMotion(b, c, vel, acc);
    const Eigen::Vector3d w = vec3(d.cvel + 6 * b);
    const Eigen::Vector3d alpha = vec3(d.cacc + 6 * b);
    Adot_G_v.head<3>() += mass * acc;
    // d/dt (r x m v + I w) with the CoM moving: the v_com x m v terms sum to zero.
    Adot_G_v.tail<3>() += mass * r.cross(acc) + inertia * alpha + w.cross(inertia * w);
  }
  com_vel_m_s = A_G.topRows<3>() * Eigen::Map<const VectorV>(d.qvel) / mass_kg;
}

}  // namespace quadarm::model
