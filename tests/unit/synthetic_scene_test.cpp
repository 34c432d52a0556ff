#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "mitori/frame_source/synthetic_scene.hpp"

namespace mitori::frame_source {
namespace {

TEST(SyntheticScene, RendersTableAndBoxInsideTheValidRange) {
  const SyntheticScene scene(SceneConfig{});
  std::vector<uint16_t> depth(scene.pixel_count());
  scene.render(0.0, depth);
  const auto [lo, hi] = std::minmax_element(depth.begin(), depth.end());
  // The box top is at 0.83 m, the table around 0.95 m; all within 510..1010 mm.
  EXPECT_EQ(*lo, 830);
  EXPECT_GE(*hi, 940);
  EXPECT_LE(*hi, 1010);
}

TEST(SyntheticScene, TheBoxMoves) {
  const SyntheticScene scene(SceneConfig{});
  std::vector<uint16_t> a(scene.pixel_count());
  std::vector<uint16_t> b(scene.pixel_count());
  scene.render(0.0, a);
  scene.render(1.0, b);
  EXPECT_NE(a, b);
}

TEST(SyntheticScene, OutOfRangeDepthIsZero) {
  SceneConfig c;
  c.max_valid_m = 0.9;  // the table is beyond this
  const SyntheticScene scene(c);
  std::vector<uint16_t> depth(scene.pixel_count());
  scene.render(0.0, depth);
  EXPECT_GT(std::count(depth.begin(), depth.end(), uint16_t{0}), 0);
  EXPECT_EQ(*std::max_element(depth.begin(), depth.end()), 830);
}

TEST(SyntheticScene, RejectsBadConfigAndBuffers) {
  SceneConfig zero;
  zero.width = 0;
  EXPECT_THROW(SyntheticScene{zero}, std::invalid_argument);
  SceneConfig range;
  range.min_valid_m = 2.0;
  EXPECT_THROW(SyntheticScene{range}, std::invalid_argument);
  const SyntheticScene scene(SceneConfig{});
  std::vector<uint16_t> small(10);
  EXPECT_THROW(scene.render(0.0, small), std::invalid_argument);
}

}  // namespace
}  // namespace mitori::frame_source
