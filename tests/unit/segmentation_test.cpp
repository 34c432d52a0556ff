// Background subtraction and the grasped / environment split (thesis 3.1, 3.2) on synthetic
// depth frames: a table, a fixed block, and a peg that moves over both, pauses, and leaves.
#include <gtest/gtest.h>

#include <random>

#include "mitori/perception/segmentation.hpp"

namespace mitori::perception {
namespace {

constexpr int kW = 160, kH = 120;

struct Rect {
  int u0, v0, u1, v1;
  bool contains(int u, int v) const { return u >= u0 && u < u1 && v >= v0 && v < v1; }
};

// Table at 900 mm, block at 840 mm, the peg (if any) at 790 mm, with noise and a few holes.
std::vector<uint16_t> frame(const Rect* block, const Rect* peg, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, 1.5);
  std::uniform_real_distribution<double> hole(0.0, 1.0);
  std::vector<uint16_t> f(static_cast<size_t>(kW * kH));
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u) {
      double d = 900;
      if (block != nullptr && block->contains(u, v)) d = 840;
      if (peg != nullptr && peg->contains(u, v)) d = 790;
      f[static_cast<size_t>(v * kW + u)] = hole(rng) < 0.01 ? 0 : static_cast<uint16_t>(d + noise(rng));
    }
  return f;
}

struct Score {
  double grasped_recall, environment_recall, false_grasped;
};

Score score(const std::vector<PixelClass>& out, const Rect& block, const Rect* peg) {
  int peg_px = 0, peg_hit = 0, env_px = 0, env_hit = 0, other = 0, other_grasped = 0;
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u) {
      const PixelClass c = out[static_cast<size_t>(v * kW + u)];
      if (c == PixelClass::kInvalid) continue;
      if (peg != nullptr && peg->contains(u, v)) {
        ++peg_px;
        peg_hit += c == PixelClass::kGrasped;
      } else if (block.contains(u, v)) {
        ++env_px;
        env_hit += c == PixelClass::kEnvironment;
      } else {
        ++other;
        other_grasped += c == PixelClass::kGrasped;
      }
    }
  return {peg_px ? static_cast<double>(peg_hit) / peg_px : 1.0, env_px ? static_cast<double>(env_hit) / env_px : 1.0,
          other ? static_cast<double>(other_grasped) / other : 0.0};
}

const Rect kBlock{50, 40, 110, 90};

// A segmenter that has learnt the empty table.
Segmenter with_background(std::mt19937_64& rng) {
  Segmenter s(kW, kH);
  for (int i = 0; i < 5; ++i) s.add_background_frame(frame(nullptr, nullptr, rng));
  s.finish_background();
  return s;
}

TEST(Segmentation, TheMovingPegIsGraspedAndTheBlockIsEnvironment) {
  std::mt19937_64 rng(1);
  Segmenter s = with_background(rng);
  const Rect& block = kBlock;
  std::vector<PixelClass> out(static_cast<size_t>(kW * kH));
  // Warm-up: the block alone.
  for (int i = 0; i < 30; ++i) {
    s.classify(frame(&block, nullptr, rng), out);
    EXPECT_EQ(std::count(out.begin(), out.end(), PixelClass::kGrasped), 0);
  }
  EXPECT_TRUE(s.ready());
  // The peg comes in from the left, passes over the block, pauses on it for 20 frames, leaves.
  std::vector<int> positions;
  for (int u = 0; u <= 70; u += 2) positions.push_back(u);
  for (int i = 0; i < 20; ++i) positions.push_back(70);
  for (int u = 70; u <= 140; u += 2) positions.push_back(u);
  for (const int u : positions) {
    const Rect peg{u, 50, u + 15, 65};
    const auto counts = s.classify(frame(&block, &peg, rng), out);
    const Score sc = score(out, block, &peg);
    SCOPED_TRACE("peg at u=" + std::to_string(u));
    EXPECT_GT(sc.grasped_recall, 0.9);
    EXPECT_GT(sc.environment_recall, 0.9);
    EXPECT_LT(sc.false_grasped, 0.002);
    EXPECT_GT(counts.grasped, 0);
  }
  // The peg gone: no grasped pixels are left behind where it paused.
  s.classify(frame(&block, nullptr, rng), out);
  EXPECT_LT(std::count(out.begin(), out.end(), PixelClass::kGrasped), 10);
  EXPECT_GT(score(out, block, nullptr).environment_recall, 0.9);
}

// The hand and the peg hover over the same part of the block for longer than the block was seen
// alone there (aligning over the hole, going down into it): each of those pixels shows the peg
// in most frames, but it moves, so it never holds one at one depth for long. It stays the
// grasped object; left still on the block, it becomes environment after as many frames as the
// block had been seen there.
TEST(Segmentation, APegHoveringOverTheBlockStaysGraspedUntilItRestsThere) {
  std::mt19937_64 rng(2);
  Segmenter s = with_background(rng);
  const Rect& block = kBlock;
  std::vector<PixelClass> out(static_cast<size_t>(kW * kH));
  for (int i = 0; i < 30; ++i) s.classify(frame(&block, nullptr, rng), out);
  // 90 frames (three times the warm-up) swaying 4 pixels either way over u = 70..85 and bobbing
  // 2 cm up and down: the middle of it is the peg's in every frame, never long at one depth.
  for (int i = 0; i < 90; ++i) {
    const int u = 70 + (i % 9) - 4;
    const Rect peg{u, 50, u + 15, 65};
    auto f = frame(&block, &peg, rng);
    for (int v = peg.v0; v < peg.v1; ++v)
      for (int x = peg.u0; x < peg.u1; ++x) {
        auto& d = f[static_cast<size_t>(v * kW + x)];
        if (d != 0) d = static_cast<uint16_t>(d - 4 * (i % 6));
      }
    s.classify(f, out);
    SCOPED_TRACE("frame " + std::to_string(i));
    ASSERT_GT(score(out, block, &peg).grasped_recall, 0.9);
  }
  // Set down at u = 70 and left: the block was seen there for about 30 frames.
  const Rect resting{70, 50, 85, 65};
  int frames_to_environment = 0;
  for (int i = 0; i < 200 && score(out, block, &resting).grasped_recall > 0.5; ++i, ++frames_to_environment)
    s.classify(frame(&block, &resting, rng), out);
  EXPECT_GT(frames_to_environment, 10);
  EXPECT_LT(frames_to_environment, 200) << "a part at rest becomes environment";
}

TEST(Segmentation, RejectsWrongSizesAndOrder) {
  Segmenter s(kW, kH);
  std::vector<uint16_t> small(10);
  std::vector<PixelClass> out(static_cast<size_t>(kW * kH));
  EXPECT_THROW(s.add_background_frame(small), std::invalid_argument);
  std::vector<uint16_t> ok(static_cast<size_t>(kW * kH), 900);
  EXPECT_THROW(s.classify(ok, out), std::logic_error);  // no background yet
  EXPECT_THROW(Segmenter(0, 10), std::invalid_argument);
  SegmentationConfig bad;
  bad.max_votes = 1;
  EXPECT_THROW(Segmenter(kW, kH, bad), std::invalid_argument);
}

}  // namespace
}  // namespace mitori::perception
