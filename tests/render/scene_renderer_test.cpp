// Offscreen rendering with headless EGL: the robot is drawn where the camera looks, the image
// rows come out top first, the simulation's data is left untouched, and the markers are added
// where MuJoCo's own quantities (the subtree centre of mass) put them.
#include "quadarm/render/scene_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "quadarm/render/egl_context.h"
#include "quadarm/render/follow_camera.h"

namespace {

using quadarm::render::EglContext;
using quadarm::render::FollowCamera;
using quadarm::render::Framebuffer;
using quadarm::render::MarkerSources;
using quadarm::render::SceneRenderer;

const std::string kScene = std::string(QUADARM_MODELS_DIR) + "/scenes/flat.xml";

struct Image {
  int width = 0;
  int height = 0;
  std::vector<unsigned char> rgb;

  double grey(int row, int col) const {
    const unsigned char* p = &rgb[3 * (static_cast<std::size_t>(row) * width + col)];
    return (p[0] + p[1] + p[2]) / 3.0;
  }
  double stddev() const {
    double sum = 0.0, sum2 = 0.0;
    for (unsigned char v : rgb) {
      sum += v;
      sum2 += static_cast<double>(v) * v;
    }
    const double n = static_cast<double>(rgb.size());
    return std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
  }
  // Variance of the grey level along one row: the checkered ground has edges, the sky none.
  double rowVariance(int row) const {
    double sum = 0.0, sum2 = 0.0;
    for (int c = 0; c < width; ++c) {
      sum += grey(row, c);
      sum2 += grey(row, c) * grey(row, c);
    }
    return sum2 / width - (sum / width) * (sum / width);
  }
};

// Mean absolute grey difference over the central third of two images of the same size.
double centreDifference(const Image& a, const Image& b) {
  double sum = 0.0;
  long n = 0;
  for (int r = a.height / 3; r < 2 * a.height / 3; ++r) {
    for (int c = a.width / 3; c < 2 * a.width / 3; ++c, ++n)
      sum += std::abs(a.grey(r, c) - b.grey(r, c));
  }
  return sum / n;
}

class SceneRendererTest : public testing::Test {
 protected:
  SceneRendererTest()
      : model_(quadarm::model::loadMjcf(kScene)), data_(quadarm::model::makeData(model_.get())) {
    mj_resetDataKeyframe(model_.get(), data_.get(), 0);
    mj_forward(model_.get(), data_.get());
    camera_.reset({data_->qpos[0], data_->qpos[1], data_->qpos[2]});
  }

  Image render(SceneRenderer& renderer, const MarkerSources& markers = {}) {
    Image image;
    const mjrRect vp = renderer.offscreenViewport();
    image.width = vp.width;
    image.height = vp.height;
    renderer.render(*data_, camera_.camera(), markers, vp);
    renderer.readPixels(vp, image.rgb);
    return image;
  }

  EglContext gl_;
  quadarm::model::MjModelPtr model_;
  quadarm::model::MjDataPtr data_;
  FollowCamera camera_;
};

TEST_F(SceneRendererTest, DrawsTheRobotWhereTheCameraLooks) {
  SceneRenderer renderer(*model_, Framebuffer::Offscreen, 0);
  const Image with_robot = render(renderer);
  EXPECT_EQ(with_robot.width, model_->vis.global.offwidth);
  EXPECT_EQ(with_robot.height, model_->vis.global.offheight);
  EXPECT_GT(with_robot.stddev(), 20.0);

  data_->qpos[1] += 30.0;  // the robot walks out of the picture; the camera stays
  mj_forward(model_.get(), data_.get());
  const Image without_robot = render(renderer);
  EXPECT_GT(centreDifference(with_robot, without_robot), 5.0);
}

TEST_F(SceneRendererTest, RowsComeOutTopFirst) {
  SceneRenderer renderer(*model_, Framebuffer::Offscreen, 0);
  const Image image = render(renderer);
  // The camera looks down 15 degrees: sky along the top edge, checkered floor along the bottom.
  EXPECT_LT(image.rowVariance(2), 1.0);
  EXPECT_GT(image.rowVariance(image.height - 3), 10.0 * std::max(1.0, image.rowVariance(2)));
}

TEST_F(SceneRendererTest, LeavesTheSimulationDataUntouched) {
  SceneRenderer renderer(*model_, Framebuffer::Offscreen, 0);
  const std::vector<unsigned char> before(
      static_cast<unsigned char*>(data_->buffer),
      static_cast<unsigned char*>(data_->buffer) + data_->nbuffer);
  render(renderer);
  EXPECT_EQ(std::memcmp(before.data(), data_->buffer, before.size()), 0);
}

TEST_F(SceneRendererTest, AddsTheComMarkerBelowMujocosSubtreeCom) {
  SceneRenderer renderer(*model_, Framebuffer::Offscreen, 0);
  MarkerSources markers;
  markers.ground_z_m = 0.0;
  render(renderer, markers);
  const mjvScene& scene = renderer.scene();
  ASSERT_GT(scene.ngeom, 0);
  const mjvGeom& disc = scene.geoms[scene.ngeom - 1];
  EXPECT_NEAR(disc.pos[0], data_->subtree_com[3 + 0], 1e-6);
  EXPECT_NEAR(disc.pos[1], data_->subtree_com[3 + 1], 1e-6);
  EXPECT_NEAR(disc.pos[2], 0.0, 1e-6);
}

TEST_F(SceneRendererTest, AddsTrackingMarkers) {
  SceneRenderer renderer(*model_, Framebuffer::Offscreen, 0);
  render(renderer);
  const int plain = renderer.scene().ngeom;

  quadarm::control::TrackingDiagnostics tracking;
  tracking.ee_ref_pos_m = {0.6, 0.0, 0.9};
  tracking.ee_pos_m = {0.58, 0.0, 0.91};
  tracking.base_ref_pos_m = {0.0, 0.0, 0.42};
  for (int f = 0; f < quadarm::control::kNumFeet; ++f) {
    tracking.foot_pos_m[f] = {f < 2 ? 0.24 : -0.24, f % 2 == 0 ? 0.14 : -0.14, 0.0};
    tracking.foot_force_N[f] = {0.0, 0.0, 75.0};
  }
  MarkerSources markers;
  markers.tracking = &tracking;
  const Image image = render(renderer, markers);
  // EE: target sphere, 3 axes, error line; base: 3 axes, ground disc; per foot: disc, arrow.
  EXPECT_EQ(renderer.scene().ngeom - plain, 1 + 3 + 1 + 3 + 1 + 2 * quadarm::control::kNumFeet);
  EXPECT_GT(image.stddev(), 20.0);
}

}  // namespace
