// The markers of tracking_markers.h added to an abstract MuJoCo scene (mjvScene: no window, no
// OpenGL): for a trotting stack's diagnostics, a disc at each swing foot's foothold, the support
// polygon of the stance feet as lines along its sides (never its diagonals), and the CoM
// reference as a ball on the ground with a line to the measured CoM. Ground markers are drawn
// kGroundMarkerLift_m above their points. The support polygon is checked
// against the definition of a convex hull: every point on or inside, every vertex an input.
#include "quadarm/render/tracking_markers.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "quadarm/model/mujoco_handles.h"

namespace {

using quadarm::control::kNumFeet;
using quadarm::control::TrackingDiagnostics;
using quadarm::render::addMarkers;
using quadarm::render::kGroundMarkerLift_m;
using quadarm::render::MarkerSources;
using quadarm::render::supportPolygon;
using quadarm::render::SupportPolygon;

const std::string kScene = std::string(QUADARM_MODELS_DIR) + "/scenes/flat.xml";
constexpr double kTol = 1e-6;  // mjvGeom stores floats
constexpr int kFL = 0, kFR = 1, kHL = 2, kHR = 3;

// An abstract scene, freed on destruction.
struct Scene {
  explicit Scene(const mjModel& model) {
    mjv_defaultScene(&scene);
    mjv_makeScene(&model, &scene, 1000);
  }
  ~Scene() { mjv_freeScene(&scene); }
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;
  mjvScene scene;
};

Eigen::Vector3d position(const mjvGeom& g) {
  return {g.pos[0], g.pos[1], g.pos[2]};
}

// Geoms of `type` centred at `p`.
int countAt(const mjvScene& scene, int type, const Eigen::Vector3d& p) {
  int n = 0;
  for (int i = 0; i < scene.ngeom; ++i) {
    n += scene.geoms[i].type == type && (position(scene.geoms[i]) - p).norm() < kTol ? 1 : 0;
  }
  return n;
}

// Capsules from a to b (either way): centred between them, half as long as |b - a|, their axis
// (the geom frame's z, column 2 of the row-major mat) along b - a.
int countLines(const mjvScene& scene, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d mid = 0.5 * (a + b), dir = (b - a).normalized();
  int n = 0;
  for (int i = 0; i < scene.ngeom; ++i) {
    const mjvGeom& g = scene.geoms[i];
    const Eigen::Vector3d axis(g.mat[2], g.mat[5], g.mat[8]);
    n += g.type == mjGEOM_CAPSULE && (position(g) - mid).norm() < kTol &&
                 std::abs(g.size[2] - 0.5 * (b - a).norm()) < kTol &&
                 std::abs(std::abs(axis.dot(dir)) - 1.0) < kTol
             ? 1
             : 0;
  }
  return n;
}

int countType(const mjvScene& scene, int type) {
  int n = 0;
  for (int i = 0; i < scene.ngeom; ++i) n += scene.geoms[i].type == type ? 1 : 0;
  return n;
}

class TrackingMarkersTest : public testing::Test {
 protected:
  TrackingMarkersTest()
      : model_(quadarm::model::loadMjcf(kScene)), data_(quadarm::model::makeData(model_.get())) {
    mj_resetDataKeyframe(model_.get(), data_.get(), 0);
    mj_forward(model_.get(), data_.get());
    // A trotting tick's diagnostics: feet on a 0.48 x 0.28 m rectangle on the ground, the CoM
    // reference 2 cm ahead of the measured CoM.
    t_.loco = true;
    t_.gait_mode = "Trotting";
    t_.base_ref_pos_m = {0.0, 0.0, 0.42};
    t_.base_pos_m = t_.base_ref_pos_m;
    for (int f = 0; f < kNumFeet; ++f) {
      t_.foot_pos_m[f] = {f < 2 ? 0.24 : -0.24, f % 2 == 0 ? 0.14 : -0.14, 0.0};
      t_.foothold_m[f] = t_.foot_pos_m[f];
      t_.foot_ref_pos_m[f] = t_.foot_pos_m[f];
      t_.foot_force_N[f] = {0.0, 0.0, 75.0};
    }
    t_.com_ref_pos_m = {0.05, 0.01, 0.45};
    t_.com_pos_m = {0.03, 0.0, 0.44};
  }

  // The diagonal pair FR, HL swinging toward footholds 0.1 m ahead; FL, HR carry the robot.
  void swingFrAndHl() {
    for (int f : {kFR, kHL}) {
      t_.stance[f] = false;
      t_.foot_force_N[f].setZero();
      t_.foot_pos_m[f].z() = 0.05;
      t_.foothold_m[f] = t_.foot_pos_m[f] + Eigen::Vector3d(0.1, 0.0, -0.05);
    }
  }

  const mjvScene& draw() {
    MarkerSources sources;
    sources.tracking = &t_;
    sources.ground_z_m = 0.0;
    addMarkers(*model_, *data_, sources, scene_.scene);
    return scene_.scene;
  }

  Eigen::Vector3d ground(const Eigen::Vector3d& p) const { return {p.x(), p.y(), 0.0}; }
  // Where the marker of a point on the ground (a foot, a foothold) is drawn.
  Eigen::Vector3d lifted(const Eigen::Vector3d& p) const {
    return p + Eigen::Vector3d(0.0, 0.0, kGroundMarkerLift_m);
  }
  // The CoM reference's ball rests on the ground: its centre one radius up.
  int countComReference(const mjvScene& s) const {
    int n = 0;
    for (int i = 0; i < s.ngeom; ++i) {
      const mjvGeom& g = s.geoms[i];
      n += g.type == mjGEOM_SPHERE &&
                   (position(g) - ground(t_.com_ref_pos_m) - Eigen::Vector3d(0, 0, g.size[0]))
                           .norm() < kTol
               ? 1
               : 0;
    }
    return n;
  }

  quadarm::model::MjModelPtr model_;
  quadarm::model::MjDataPtr data_;
  Scene scene_{*model_};
  TrackingDiagnostics t_;
};

TEST_F(TrackingMarkersTest, ADiagonalPairGivesFootholdsAndOneSupportLine) {
  swingFrAndHl();
  const mjvScene& s = draw();
  for (int f : {kFR, kHL}) {
    EXPECT_EQ(countAt(s, mjGEOM_CYLINDER, lifted(t_.foothold_m[f])), 1) << f;
  }
  // The support polygon of two feet is the line between them.
  EXPECT_EQ(countLines(s, lifted(t_.foot_pos_m[kFL]), lifted(t_.foot_pos_m[kHR])), 1);
  EXPECT_EQ(countLines(s, lifted(t_.foot_pos_m[kFR]), lifted(t_.foot_pos_m[kHL])), 0);
  EXPECT_EQ(countComReference(s), 1);
  EXPECT_EQ(countLines(s, ground(t_.com_pos_m), ground(t_.com_ref_pos_m)), 1);
  // No end-effector target (the trot reports none: the one ball is the CoM reference) and no
  // base reference disc.
  EXPECT_EQ(countType(s, mjGEOM_SPHERE), 1);
  EXPECT_EQ(countAt(s, mjGEOM_CYLINDER, ground(t_.base_ref_pos_m)), 0);
  // CoM disc; base frame (3); a disc per foot, an arrow per stance foot (2); footholds (2);
  // the support line; the CoM reference disc and its line.
  EXPECT_EQ(s.ngeom, 1 + 3 + kNumFeet + 2 + 2 + 1 + 2);
}

TEST_F(TrackingMarkersTest, FourStanceFeetGiveTheFourSidesNotTheDiagonals) {
  const mjvScene& s = draw();
  std::array<Eigen::Vector3d, kNumFeet> p;
  for (int f = 0; f < kNumFeet; ++f) p[f] = lifted(t_.foot_pos_m[f]);
  EXPECT_EQ(countLines(s, p[kFL], p[kFR]), 1);
  EXPECT_EQ(countLines(s, p[kFR], p[kHR]), 1);
  EXPECT_EQ(countLines(s, p[kHR], p[kHL]), 1);
  EXPECT_EQ(countLines(s, p[kHL], p[kFL]), 1);
  EXPECT_EQ(countLines(s, p[kFL], p[kHR]), 0);
  EXPECT_EQ(countLines(s, p[kFR], p[kHL]), 0);
  // No footholds: the cylinders are the CoM disc, the base frame's axes and the four feet.
  EXPECT_EQ(countType(s, mjGEOM_CYLINDER), 1 + 3 + kNumFeet);
  EXPECT_EQ(countComReference(s), 1);
  EXPECT_EQ(s.ngeom, 1 + 3 + 2 * kNumFeet + 4 + 2);
}

TEST_F(TrackingMarkersTest, ThreeStanceFeetGiveATriangle) {
  t_.stance[kHL] = false;
  t_.foot_force_N[kHL].setZero();
  t_.foothold_m[kHL] = t_.foot_pos_m[kHL] + Eigen::Vector3d(0.1, 0.0, 0.0);
  const mjvScene& s = draw();
  std::array<Eigen::Vector3d, kNumFeet> p;
  for (int f = 0; f < kNumFeet; ++f) p[f] = lifted(t_.foot_pos_m[f]);
  EXPECT_EQ(countLines(s, p[kFL], p[kFR]), 1);
  EXPECT_EQ(countLines(s, p[kFR], p[kHR]), 1);
  EXPECT_EQ(countLines(s, p[kHR], p[kFL]), 1);
  EXPECT_EQ(countAt(s, mjGEOM_CYLINDER, lifted(t_.foothold_m[kHL])), 1);
  EXPECT_EQ(s.ngeom, 1 + 3 + kNumFeet + 3 + 1 + 3 + 2);
}

TEST_F(TrackingMarkersTest, OtherModesShowNoTrottingMarkers) {
  swingFrAndHl();
  t_.loco = false;
  const mjvScene& s = draw();
  EXPECT_EQ(countLines(s, lifted(t_.foot_pos_m[kFL]), lifted(t_.foot_pos_m[kHR])), 0);
  for (int f : {kFR, kHL}) EXPECT_EQ(countAt(s, mjGEOM_CYLINDER, lifted(t_.foothold_m[f])), 0);
  EXPECT_EQ(countComReference(s), 0);
  EXPECT_EQ(countType(s, mjGEOM_SPHERE), 1);  // the end-effector target
  EXPECT_EQ(countAt(s, mjGEOM_CYLINDER, ground(t_.base_ref_pos_m)), 1);
}

TEST_F(TrackingMarkersTest, MarkersThatDoNotFitAreDropped) {
  scene_.scene.ngeom = scene_.scene.maxgeom - 2;
  const mjvScene& s = draw();
  EXPECT_EQ(s.ngeom, s.maxgeom);
}

// Signed area of the triangle (o, a, b) in x, y: > 0 when b is left of o -> a.
double cross(const Eigen::Vector3d& o, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Three or four random feet (in general position): a polygon whose vertices are input points and
// which holds every input point on or left of each of its edges, i.e. their convex hull.
TEST(SupportPolygonTest, IsTheConvexHullOfRandomFeet) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 3 + trial % 2;
    std::vector<Eigen::Vector3d> points(n);
    for (auto& p : points) p = {u(rng), u(rng), u(rng)};
    const SupportPolygon hull = supportPolygon(points);
    ASSERT_GE(hull.size, 3);
    ASSERT_LE(hull.size, n);
    for (int i = 0; i < hull.size; ++i) {
      int matches = 0;
      for (const auto& p : points) matches += (p - hull.vertices[i]).norm() == 0.0 ? 1 : 0;
      ASSERT_GE(matches, 1) << "trial " << trial << ": a vertex that is no input point";
    }
    for (int i = 0; i < hull.size; ++i) {
      const Eigen::Vector3d& a = hull.vertices[i];
      const Eigen::Vector3d& b = hull.vertices[(i + 1) % hull.size];
      // Counter-clockwise, convex: every input point on or left of every edge.
      for (const auto& p : points) ASSERT_GE(cross(a, b, p), -1e-12) << "trial " << trial;
    }
  }
}

TEST(SupportPolygonTest, KeepsTheDistinctPointsOfSmallSets) {
  const Eigen::Vector3d a(0.2, 0.1, 0.0), b(-0.2, -0.1, 0.01);
  EXPECT_EQ(supportPolygon({}).size, 0);
  const std::vector<Eigen::Vector3d> one = {a};
  EXPECT_EQ(supportPolygon(one).size, 1);
  const std::vector<Eigen::Vector3d> two = {a, b};
  const SupportPolygon line = supportPolygon(two);
  ASSERT_EQ(line.size, 2);
  EXPECT_TRUE((line.vertices[0] == a && line.vertices[1] == b) ||
              (line.vertices[0] == b && line.vertices[1] == a));
  // Three points on a line: the middle one is no vertex; a foot repeated counts once.
  const std::vector<Eigen::Vector3d> collinear = {a, b, 0.5 * (a + b)};
  EXPECT_EQ(supportPolygon(collinear).size, 2);
  const Eigen::Vector3d c(0.2, -0.1, 0.0);
  const std::vector<Eigen::Vector3d> repeated = {a, b, c, a};
  EXPECT_EQ(supportPolygon(repeated).size, 3);
}

}  // namespace
