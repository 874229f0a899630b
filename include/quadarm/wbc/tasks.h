#pragma once
// Builders of the whole-body controller's tasks (METHOD.md, "Tasks as values"). Each writes a
// qp::Task over y (VarLayout) whose shape is fixed for the whole run: contacts switch by zero rows
// and bounds, never by resizing. Call the matching `make*Task()` once at setup to get a Task of the
// right shape; the `update*` functions then only overwrite values and allocate nothing.
#include <array>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "quadarm/control/joint_command.h"
#include "quadarm/model/robot_dynamics.h"
#include "quadarm/model/singular_band.h"
#include "quadarm/qp/task.h"
#include "quadarm/wbc/contacts.h"
#include "quadarm/wbc/var_layout.h"

namespace quadarm::wbc {

inline constexpr int kDynamicsRows = 6;
inline constexpr int kContactRows = 3 * control::kNumFeet;  // 12
// The friction polygon's rows per stance foot: the normal-force minimum, up to kMaxFrictionFacets
// facets (FrictionParams::facets; the rows of unused ones are zero), the normal-force maximum.
inline constexpr int kMaxFrictionFacets = 8;
inline constexpr int kFrictionRowsPerFoot = kMaxFrictionFacets + 2;             // 10
inline constexpr int kFrictionRows = kFrictionRowsPerFoot * control::kNumFeet;  // 40
inline constexpr int kTorqueLimitRows = 2 * control::kNumJoints;                // 36
inline constexpr int kJointLimitRows = 2 * control::kNumJoints;                 // 36
inline constexpr int kSwingForceRows = 3 * control::kNumFeet;                   // 12
inline constexpr int kPoseRows = 6;
// Height 2, tilt 4, CoM in the support polygon 4, yaw band 2, tilt rates 4, height rate 2, yaw
// rate 2, capture point 4.
inline constexpr int kSafeSetRows = 24;

// Rows of different units meet in one level only after scaling, so that no choice of units
// decides what gives way inside a level (docs/wbc.md, "Scaling"): each inequality row is divided
// by a physical scale of its own quantity, so its slack is a fraction of that scale.
struct FrictionParams {
  // The controller's friction coefficient of the true (circular) cone, at or below the terrain's.
  // The polygonal cone the QP sees is inscribed in it: `facets` facets of slope
  // mu cos(pi / facets), so even its corners stay inside the cone. Four (a pyramid) give 0.71 mu
  // between the corners, eight 0.92 mu. The trot uses eight: trotting up 20 deg on four, a
  // diagonal pair's lateral forces put both stance feet on a facet, no forward push was left, and
  // the climb lost speed every step. Manipulation keeps four: on eight, manip_abuse's joint speed
  // counter went from 11 to 79 ticks (more tangential force, more aggressive motion).
  double mu = 0.4;
  double f_min_N = 5.0;    // minimum normal force of a stance foot
  double f_max_N = 300.0;  // maximum normal force of a stance foot (also the rows' scale)
  int facets = 4;          // 4 or kMaxFrictionFacets
};

// Slope of each facet of the polygon of `facets` facets inscribed in the cone of coefficient mu:
// mu cos(pi / facets).
double inscribedFacetSlope(double mu, int facets);

struct JointLimitParams {
  double control_dt_s = 0.002;
  double lookahead_k = 4.0;  // the Taylor look-ahead dt = k * control_dt (eq. 13-15)
  // The position bounds use a longer look-ahead of their own: with dt = 8 ms a joint reaching its
  // bound is stopped within a few ticks, a torque step that shakes the whole robot; with 0.1 s it
  // slows down as it approaches (speed about distance / 0.05 s), smoothly. 0: use lookahead_k.
  double position_lookahead_s = 0.1;
  // The controller aims inside the physical limits by these margins, so that tracking error and
  // the discrete look-ahead do not carry a joint onto (or a hair past) its real limit.
  double position_margin_rad = 0.02;
  double speed_fraction = 0.95;  // of each joint's speed limit
  // The legs' joints use a shorter one: they are 25-30 times faster than the arm's, and a swing
  // leg's knee accelerates at about 100 rad/s^2 within a few tenths of a radian of its range;
  // 0.1 s would cut that (the bound is 2 / T^2 of the distance left), and the swing-foot task
  // would then take the missing acceleration from the base (trotting, docs/wbc.md). 0.04 s still
  // brakes a leg joint at 5 rad/s within 0.1 rad. Used only where position_lookahead_s > 0
  // (0 there: every joint uses lookahead_k).
  double leg_position_lookahead_s = 0.04;
  // Extra position bounds per joint (rad; +-inf for none), inside which the joint must stay on
  // top of its range: the side of a kinematic singularity it started on (singularBandBounds).
  std::array<double, control::kNumJoints> band_min_rad = unboundedJoints(-1.0);
  std::array<double, control::kNumJoints> band_max_rad = unboundedJoints(1.0);

  static std::array<double, control::kNumJoints> unboundedJoints(double sign) {
    std::array<double, control::kNumJoints> a{};
    a.fill(sign * std::numeric_limits<double>::infinity());
    return a;
  }
};

// The arm's links kept off the robot's body: points along the arm (each with the radius of the
// link around it) stay at least `margin_m` from a box fixed to the trunk, by a look-ahead bound on
// their acceleration along the direction away from the box's closest point (base frame). A point
// further than `activation_m` from the box has a zero row. The box holds the trunk, the hips and
// the thighs' upper part: a folded arm laid its forearm (arm_link4) on the trunk in manip_soak
// seed 5 and its elbow on a hind hip in seed 3, with only the trunk's own box and three points
// guarded. The hand's end-effector point is kept away by the reference governor's keep-out boxes
// too. One row per point (in margins).
inline constexpr int kSelfCollisionRows = 6;
struct ArmPointGuard {
  int body = -1;                                      // the arm body the point is fixed to
  Eigen::Vector3d local_m = Eigen::Vector3d::Zero();  // in that body's frame
  double radius_m = 0.04;                             // of the link around it
};
struct SelfCollisionParams {
  double margin_m = 0.03;
  double activation_m = 0.15;
  double lookahead_s = 0.06;
  // Base frame: the trunk box (0.3235 x 0.075 x 0.056 half extents) grown to the hips (at x
  // +-0.24, their housings to |y| 0.12) and the thighs (to |y| 0.155, reaching 0.25 m below).
  Eigen::Vector3d box_min_m{-0.34, -0.16, -0.25};
  Eigen::Vector3d box_max_m{0.34, 0.16, 0.056};
  std::array<ArmPointGuard, kSelfCollisionRows> points{};
};
// The guards along the arm, from the model: the upper arm's middle, the elbow (arm_link3
// housing), the forearm's middle, the wrist's two joints (arm_link4, arm_link5) and the hand
// (arm_hand, where link 6 meets the palm). The hand's: trotting with a hand target held low in
// front of the trunk, the trunk's sway brought the palm and link 6 onto it (locomanip_soak seed
// 4, 1100 ticks), past the governor's keep-out, which guards the end-effector point only.
SelfCollisionParams armSelfCollisionParams(const model::RobotModel& model);
void updateSelfCollisionTask(const model::RobotDynamics& dyn, const model::VectorV& v,
                             const SelfCollisionParams& params, qp::Task& task);

// The arm's kinematic singularities: one definition, in model/singular_band.h.
using model::SingularBand;
// The Jaco-2 arm's: elbow stretched (j3 = pi) and wrist axes j4, j6 aligned (j5 = 0 mod 2 pi).
std::vector<SingularBand> armSingularBands();
// Writes into params the bounds that keep each band's joint on its current side.
void singularBandBounds(const std::vector<SingularBand>& bands, const model::VectorQ& q,
                        JointLimitParams& params);

// A pose and its derivatives, all in the world frame.
struct PoseReference {
  Eigen::Vector3d pos_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d vel_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d alpha_rad_s2 = Eigen::Vector3d::Zero();
};

struct PoseGains {
  double kp_lin = 400.0;  // 1/s^2
  double kd_lin = 40.0;   // 1/s
  double kp_ang = 400.0;  // 1/s^2
  double kd_ang = 40.0;   // 1/s
};

// Orientation error as a rotation vector, world frame: log(R_ref R^T).
Eigen::Vector3d orientationError(const Eigen::Matrix3d& R_ref, const Eigen::Matrix3d& R);

// Eq. (17) for a pose: [linear; angular] commanded acceleration, world frame.
Eigen::Matrix<double, 6, 1> poseAcceleration(const PoseReference& ref, const PoseGains& gains,
                                             const Eigen::Vector3d& pos, const Eigen::Matrix3d& R,
                                             const Eigen::Matrix<double, 6, 1>& twist);

qp::Task makeTask(const char* name, int equality_rows, int inequality_rows);

// Floating-base dynamics (4): [M_b, -J_cb^T] y = -h_b. 6 equality rows.
void updateDynamicsTask(const model::RobotDynamics& dyn, qp::Task& task);
// No contact motion (3): [J_c, 0] y = -Jdot_c v - K J_c v for stance feet (K = velocity_gain_1_s:
// a foot that touched down moving, or slides, is brought to rest at that rate instead of being
// carried on at its velocity); zero rows for swing feet. 12 rows.
void updateContactTask(const model::RobotDynamics& dyn, const model::VectorV& v,
                       const Contacts& contacts, double velocity_gain_1_s, qp::Task& task);
// Friction polygons with normal-force bounds, kFrictionRowsPerFoot rows per stance foot (rows
// divided by f_max_N):
//   f_min <= n.f <= f_max * force_max_scale,  t_k.f <= mu cos(pi / N) n.f for N facets.
// A swing foot's rows are zero (0 <= 0): its force is pinned by updateSwingForceTask instead.
void updateFrictionTask(const Contacts& contacts, const FrictionParams& params, qp::Task& task);
// Swing feet carry no force: lambda_f = 0 as 3 equality rows per swing foot, zero rows for stance
// feet. Equalities, not +-I inequality pairs, so the QP's active set never has to find them.
void updateSwingForceTask(const Contacts& contacts, qp::Task& task);
// Torque limits through eq. (8): -tau_max <= M_j vdot + h_j - J_cj^T lambda <= tau_max, each row
// divided by its tau_max (slack in fractions of the limit). 36 rows. With tau_last (the torque
// the controller sent on the last tick, inside the limits) and step_max_frac > 0, each joint's
// box is also narrowed to tau_last +- step_max_frac * tau_max: a slew-rate bound. It never empties
// the box (tau_last lies in both), and the physics level stays feasible with it: tau = tau_last
// with any feasible forces, the accelerations solved from the whole dynamics.
void updateTorqueLimitTask(const model::RobotDynamics& dyn,
                           const control::JointCommand::JointVector* tau_last, double step_max_frac,
                           qp::Task& task);
// Joint position limits by the Taylor look-ahead (13-15) intersected with the speed limits, as
// bounds on the joint accelerations; each row divided by qd_max / dt (the acceleration that
// reaches the speed limit from rest within the look-ahead). The box [lower, upper] never inverts:
// a joint past its position limit or over its speed gets the bound that brings it back fastest
// without exceeding the speed limit the other way. 36 rows.
void updateJointLimitTask(const model::RobotModel& model, const model::VectorQ& q,
                          const model::VectorV& v, const JointLimitParams& params, qp::Task& task);

// The base's safe set in manipulation mode, as look-ahead bounds on accelerations (like the joint
// limits): trunk height within a band, tilt (roll and pitch of the trunk's z axis) within a limit,
// and the CoM's ground projection inside the stance feet's support polygon shrunk by a margin.
// Rows: height 2 (scale 1 m/s^2), tilt 4 (1 rad/s^2), CoM 4 (1 m/s^2), yaw band 2, tilt rates 4,
// height rate 2, yaw rate 2, capture point 4 (1 m/s^2) (zero rows where a band is off). The CoM
// rows need four stance feet and com_over_support; the capture point's rows need a stance foot.
struct SafeSetParams {
  double height_min_m = 0.30;  // trunk origin above the mean stance-foot height
  double height_max_m = 0.47;
  double tilt_max_rad = 0.35;  // about 20 deg
  double com_margin_m = 0.08;  // inside the support polygon's edges (the arm and the torso's
                               // own accelerations move the CoP beyond the CoM)
  double lookahead_s = 0.10;   // the Taylor look-ahead of the bounds
  // The tilt band's centre about world x and y (rad): level ground is 0; on a slope the trot
  // centres it on the trunk's terrain-following reference, so that a 20 deg ramp does not put a
  // trunk parallel to it at the band's edge.
  double tilt_center_x_rad = 0.0;
  double tilt_center_y_rad = 0.0;
  // A yaw band, |yaw - yaw_center| <= yaw_max (rad; 0: none). In manipulation the hand's task
  // outranks the base's pose and took the trunk's yaw when the arm's j1 was at its speed limit:
  // the trunk turned 1.0 rad, the feet's friction use reached the pyramid's edge and all four
  // slid (manip_soak seeds 3 and 5 fell this way).
  double yaw_max_rad = 0.0;
  double yaw_center_rad = 0.0;
  // The unit direction the height band is measured along (world): up on level ground; the trot
  // sets its ground's normal, so that a trunk the same height above a 20 deg ramp as above the
  // floor reads the same (measured vertically it reads 1 / cos(20 deg) = 6 % higher, and the band's
  // top pulled it down, hard enough to unload its feet).
  Eigen::Vector3d height_axis = Eigen::Vector3d::UnitZ();
  // Rate bands (0: none): |d tilt / dt| about world x and y (rad/s) and |d height / dt| (m/s),
  // reached within rate_lookahead_s. The position bands alone let the trunk race toward them: in
  // manipulation the hand's task took the trunk's pitch at 0.9 rad/s once the arm could not
  // follow its reference, and the sudden stop at the tilt band drove the shoulder 66 % past its
  // speed limit (manip_soak seed 2).
  // The yaw's rate likewise (rad/s, world z): a trunk yawing at 0.6 rad/s stopped at its yaw band
  // within 10 ms, and the arm's j1, turning the other way under the hand, ran 10 % past its
  // speed limit (seed 2).
  double tilt_rate_max_rad_s = 0.0;
  double height_rate_max_m_s = 0.0;
  double yaw_rate_max_rad_s = 0.0;
  double rate_lookahead_s = 0.05;
  // The CoM over the support polygon when all four feet stand. The trot turns it off while it
  // steps: its four-foot overlaps (30 ticks a step) are no stance to balance on, and after a
  // push the rows forced the CoM back over the four feet within a tenth of a second; the trunk
  // heaved up 4 cm, a knee reached its stop and the stance feet slid 2-3 cm (trot_soak seed 4).
  bool com_over_support = true;
  // The capture point xi = c + cd / omega (horizontal; omega = sqrt(g / h) of the LIP) within
  // capture_max_m of the stance feet's centroid along the axes of the heading capture_yaw_rad,
  // reached within lookahead_s: |u.(xi + xid T - centre)| <= xi_max, xid = cd + cdd / omega. A
  // capture point further than the next step can move the ZMP is out of the next footholds' reach:
  // the trot uses the MPC's step bound. 0: none.
  Eigen::Vector2d capture_max_m = Eigen::Vector2d::Zero();
  double capture_omega_1_s = 0.0;
  double capture_yaw_rad = 0.0;
};
void updateBaseSafeSetTask(const model::RobotDynamics& dyn, const model::VectorV& v,
                           const Contacts& contacts, const SafeSetParams& params, qp::Task& task);
// The room left inside that safe set along each of the base's six coordinates in v (linear
// world m, angular base frame rad), toward the negative and the positive side; +infinity where the
// set has no bound (x and y on fewer than four stance feet or without com_over_support, yaw
// without a band; the capture point's rows are not counted), 0 where the base
// is already at or past one. x and y are the CoM's distance to the support polygon less its margin,
// along that axis (the CoM taken to move with the base); the tilts' room about the base's x and y
// axes is the tightest of the two world tilt bands along the direction that rotation turns them
// (a tilted trunk's roll also turns its heading a little, and moves its CoM: neither is counted
// there; the governor's margins and the safe set's own rows take that up).
struct SafeSetRoom {
  Eigen::Matrix<double, 6, 1> neg;
  Eigen::Matrix<double, 6, 1> pos;
};
SafeSetRoom baseSafeSetRoom(const model::RobotDynamics& dyn, const Contacts& contacts,
                            const SafeSetParams& params);
// End-effector pose (17, 19): [J_e, 0] y = xdd_cmd - Jdot_e v. 6 rows. The angular rows are
// multiplied by kEeAngularScale_m, so a rad/s^2 of the hand's rotation weighs like the linear
// acceleration of a point that far from the hand's centre (the fingertips). `extra_acc` is added
// to the command (the integral action on the hand; zero when not used).
inline constexpr double kEeAngularScale_m = 0.16;
void updateEndEffectorTask(const model::RobotDynamics& dyn, const model::VectorV& v,
                           const PoseReference& ref, const PoseGains& gains,
                           const Eigen::Matrix<double, 6, 1>& extra_acc, qp::Task& task);
// Base pose (21) with J_b = [I_6 0]: the rows are v's own base coordinates (linear world, angular
// base frame), so the angular command is rotated into the base frame. 6 rows.
void updateBasePoseTask(const model::RobotDynamics& dyn, const model::VectorV& v,
                        const PoseReference& ref, const PoseGains& gains, qp::Task& task);
// Lowest level, so the solution is unique: small base accelerations and contact forces, and joint
// accelerations that pull the joints gently back to a posture (a joint-space PD). The posture
// matters where the tasks above leave freedom, such as a stretched arm at a singularity: without
// it the arm may leave a singular pose on another inverse-kinematics branch (elbow flipped).
// 36 rows, weighted.
struct RegularisationWeights {
  double vdot = 1e-3;        // per (m/s^2 or rad/s^2)
  double force = 1e-2;       // per N
  double posture_kp = 25.0;  // 1/s^2
  double posture_kd = 10.0;  // 1/s
  // Force continuity: the forces are pulled toward the last tick's instead of toward zero:
  // where the tasks leave the distribution of the forces free (more feet than a task needs, as
  // around a trot's touchdowns), it then changes smoothly rather than jumping with the contact
  // set (measured on a trot: torque steps above 10 % of a limit from 26 a run to 0).
  // The pull is toward this fraction of the last forces (0: off, the plain "small forces"), so
  // that the distribution still relaxes toward the even one, with a time constant of
  // control_dt / (1 - fraction) (0.1 s at 0.98): kept exactly at 1, a trot's diagonal loading
  // outlived the trot, the robot standing on one diagonal pair with 16 N on the others.
  double force_continuity = 0.0;
};
// last: the last tick's solution, whose forces force_continuity pulls toward (nullptr: none yet).
void updateRegularisationTask(const RegularisationWeights& weights, const model::VectorQ& q,
                              const model::VectorV& v, const model::VectorQ& posture,
                              const VectorY* last, qp::Task& task);

// The arm's joint accelerations, weighted: weight * qdd_arm = 0, 6 rows. Beside the base pose
// below the hand (manipulation), it is the damped-least-squares term of the split between the
// base and the arm: with the hand's rows above fixing the arm given the base, holding the base's
// acceleration exactly costs arm accelerations of 1/sigma times the base's (sigma: the arm
// Jacobian's smallest singular value), so near a singular arm the base gives a little instead.
void updateArmAccelerationDampingTask(double weight, qp::Task& task);

// Copies the rows of `parts` into `level`, whose shape must be the sum of theirs (make it once
// with qp::stackTasks). No allocation, unlike qp::stackTasks.
void copyRowsInto(std::initializer_list<const qp::Task*> parts, qp::Task& level);

}  // namespace quadarm::wbc
