// The stereo measurement model: depth noise that grows with z^2 as stereo geometry says,
// disparity quantisation, invalid pixels at edges and outside the valid range, determinism.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <vector>

#include "depth_camera_test_support.hpp"
#include "mitori/depth_camera/stereo_noise.hpp"

namespace mitori::depth_camera {
namespace {

using ::testing::HasSubstr;
using V = Eigen::Vector3d;

struct Stats {
  double mean = 0;
  double sd = 0;
  size_t n = 0;
};

// Mean and standard deviation of the valid (non-zero) measurements of several frames of a
// fronto-parallel plane at z_m.
template <typename Pixel>
Stats plane_stats(StereoNoise& noise, double z_m, int frames, double scale) {
  const std::vector<float> truth(noise.intrinsics().pixel_count(), static_cast<float>(z_m));
  std::vector<Pixel> measured(truth.size());
  double sum = 0, sum2 = 0;
  size_t n = 0;
  for (int f = 0; f < frames; ++f) {
    noise.apply(truth, std::span<Pixel>(measured));
    for (Pixel m : measured) {
      if (m == 0) continue;
      const double e = static_cast<double>(m) * scale - z_m;
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  Stats s;
  s.n = n;
  s.mean = z_m + sum / static_cast<double>(n);
  s.sd = std::sqrt(sum2 / static_cast<double>(n) - (sum / static_cast<double>(n)) * (sum / static_cast<double>(n)));
  return s;
}

TEST(StereoNoiseConfig, DefaultsAreTheThesisSensorAndValid) {
  const StereoNoiseConfig c;
  EXPECT_EQ(c.problem(), "");
  EXPECT_EQ(c.min_valid_m, 0.510);
  EXPECT_EQ(c.max_valid_m, 1.010);
  const StereoNoise noise(test::thesis_intrinsics(), c, 1);
  // f * b = 331 px * 0.1 m; the valid range is a window of 32 disparities; sigma_d = 0.05 px.
  EXPECT_NEAR(noise.focal_baseline_px_m(), 33.1, 0.05);
  EXPECT_NEAR(noise.focal_baseline_px_m() * (1 / c.min_valid_m - 1 / c.max_valid_m), 32.1, 0.1);
  EXPECT_NEAR(noise.sigma_disparity_px(), 0.05, 0.001);
  EXPECT_NEAR(noise.sigma_m(1.0), 0.0015, 1e-12);
  EXPECT_NEAR(noise.sigma_m(0.7), 0.0015 * 0.49, 1e-12);
  EXPECT_NEAR(noise.depth_step_m(1.0), 1.0 / (33.1 * 16), 1e-5);
}

TEST(StereoNoiseConfig, ProblemNamesTheFieldAtFault) {
  auto with = [](auto change) {
    StereoNoiseConfig c;
    change(c);
    return c.problem();
  };
  EXPECT_THAT(with([](StereoNoiseConfig& c) { c.baseline_m = 0; }), HasSubstr("baseline_m"));
  EXPECT_THAT(with([](StereoNoiseConfig& c) { c.baseline_m = std::nan(""); }), HasSubstr("baseline_m"));
  EXPECT_THAT(with([](StereoNoiseConfig& c) { c.sigma_at_1m_m = -0.001; }), HasSubstr("sigma_at_1m_m"));
  EXPECT_THAT(with([](StereoNoiseConfig& c) { c.sigma_at_1m_m = std::nan(""); }), HasSubstr("sigma_at_1m_m"));
  EXPECT_THAT(with([](StereoNoiseConfig& c) { c.disparity_subpixel = -1; }), HasSubstr("disparity_subpixel"));
  EXPECT_THAT(with([](StereoNoiseConfig& c) { c.edge_threshold_m = 0; }), HasSubstr("edge_threshold_m"));
  EXPECT_THAT(with([](StereoNoiseConfig& c) { c.edge_width_px = -2; }), HasSubstr("edge_width_px"));
  EXPECT_THAT(with([](StereoNoiseConfig& c) { c.min_valid_m = 1.1; }), HasSubstr("valid range"));
  EXPECT_THAT(with([](StereoNoiseConfig& c) { c.min_valid_m = 0; }), HasSubstr("valid range"));
  EXPECT_THAT(with([](StereoNoiseConfig& c) { c.max_valid_m = 70; }), HasSubstr("16-bit"));
  EXPECT_EQ(with([](StereoNoiseConfig& c) {
              c.sigma_at_1m_m = 0;
              c.disparity_subpixel = 0;
              c.edge_width_px = 0;
            }),
            "");
  StereoNoiseConfig bad;
  bad.baseline_m = -1;
  EXPECT_THROW(StereoNoise(test::thesis_intrinsics(), bad, 1), std::invalid_argument);
  camera::Intrinsics k = test::thesis_intrinsics();
  k.fx = 0;
  EXPECT_THROW(StereoNoise(k, StereoNoiseConfig{}, 1), std::invalid_argument);
}

TEST(StereoNoise, NoiseGrowsWithTheSquareOfDepth) {
  // The Gaussian part alone (no quantisation, metres out): sigma(z) = sigma_at_1m * z^2.
  StereoNoiseConfig c;
  c.disparity_subpixel = 0;
  StereoNoise noise(test::thesis_intrinsics(), c, 42);
  for (double z : {0.7, 1.0}) {
    const Stats s = plane_stats<float>(noise, z, 4, 1.0);
    SCOPED_TRACE(z);
    EXPECT_EQ(s.n, 4 * noise.intrinsics().pixel_count());  // a plane inside the range: all valid
    EXPECT_NEAR(s.sd, noise.sigma_m(z), 0.15 * noise.sigma_m(z));
    EXPECT_NEAR(s.sd, noise.sigma_m(z), 0.03 * noise.sigma_m(z));  // 224000 samples: tighter
    EXPECT_NEAR(s.mean, z, 0.05 * noise.sigma_m(z));               // unbiased
    std::printf("[ info     ] z = %.1f m: sd %.4f mm, sigma(z) %.4f mm\n", z, s.sd * 1e3, noise.sigma_m(z) * 1e3);
  }
}

TEST(StereoNoise, TheFullModelMatchesSigmaPlusItsQuantisation) {
  // The default model: the Gaussian plus the rounding to disparity steps (1/16 px: 0.93 mm at
  // 0.7 m, 1.9 mm at 1 m) and, in the 16-bit output, to millimetres; each rounding adds
  // step^2 / 12 of variance (Sheppard).
  StereoNoise noise(test::thesis_intrinsics(), StereoNoiseConfig{}, 7);
  for (double z : {0.7, 1.0}) {
    SCOPED_TRACE(z);
    const double sigma = noise.sigma_m(z);
    const double step = noise.depth_step_m(z);
    const Stats metres = plane_stats<float>(noise, z, 4, 1.0);
    const double expected_m = std::sqrt(sigma * sigma + step * step / 12);
    EXPECT_NEAR(metres.sd, sigma, 0.15 * sigma);
    EXPECT_NEAR(metres.sd, expected_m, 0.05 * expected_m);
    const Stats mm = plane_stats<uint16_t>(noise, z, 4, 1e-3);
    const double expected_mm = std::sqrt(sigma * sigma + step * step / 12 + 1e-6 / 12);
    EXPECT_NEAR(mm.sd, expected_mm, 0.05 * expected_mm);
    EXPECT_NEAR(mm.mean, z, 0.5e-3);
    std::printf(
        "[ info     ] z = %.1f m, default model: sd %.4f mm (metres out), %.4f mm (mm out); "
        "sigma(z) %.4f mm, with roundings %.4f / %.4f mm\n",
        z, metres.sd * 1e3, mm.sd * 1e3, sigma * 1e3, expected_m * 1e3, expected_mm * 1e3);
  }
}

TEST(StereoNoise, DepthIsQuantisedToDisparitySteps) {
  StereoNoiseConfig c;
  c.sigma_at_1m_m = 0;  // quantisation alone
  c.edge_width_px = 0;  // the ramp below jumps at the end of each row
  const camera::Intrinsics k = test::thesis_intrinsics();
  StereoNoise noise(k, c, 1);
  std::vector<float> truth(k.pixel_count());
  for (size_t i = 0; i < truth.size(); ++i)  // a ramp 0.52 .. 1.0 m
    truth[i] = static_cast<float>(0.52 + 0.48 * static_cast<double>(i) / static_cast<double>(truth.size()));
  std::vector<float> measured(truth.size());
  noise.apply(truth, std::span<float>(measured));
  std::set<float> levels;
  const double fb = noise.focal_baseline_px_m();
  for (size_t i = 0; i < truth.size(); ++i) {
    ASSERT_GT(measured[i], 0.0f);
    const double disparity_steps = fb / measured[i] * c.disparity_subpixel;
    ASSERT_NEAR(disparity_steps, std::round(disparity_steps), 2e-3) << i;
    ASSERT_LE(std::abs(measured[i] - truth[i]), noise.depth_step_m(truth[i]) * 0.51 + 1e-6) << i;
    levels.insert(measured[i]);
  }
  // 33.1 * (1/0.52 - 1/1.0) * 16 = 489 disparity steps over the ramp.
  EXPECT_NEAR(static_cast<double>(levels.size()), fb * (1 / 0.52 - 1 / 1.0) * 16, 3);
}

TEST(StereoNoise, SameSeedSameFramesAnotherSeedDiffers) {
  const camera::Intrinsics k = test::thesis_intrinsics();
  DepthRenderer renderer(k);
  test::add_experiment(renderer);
  std::vector<float> truth(k.pixel_count());
  renderer.render(test::experiment_camera(), truth);
  StereoNoise a(k, StereoNoiseConfig{}, 1234);
  StereoNoise b(k, StereoNoiseConfig{}, 1234);
  StereoNoise other(k, StereoNoiseConfig{}, 1235);
  std::vector<uint16_t> fa(k.pixel_count()), fb(k.pixel_count()), fo(k.pixel_count()), first(k.pixel_count());
  for (int frame = 0; frame < 3; ++frame) {
    a.apply(truth, std::span<uint16_t>(fa));
    b.apply(truth, std::span<uint16_t>(fb));
    other.apply(truth, std::span<uint16_t>(fo));
    EXPECT_EQ(fa, fb) << "frame " << frame;
    size_t differ = 0, valid = 0;
    for (size_t i = 0; i < fa.size(); ++i) {
      valid += fa[i] != 0;
      differ += fa[i] != fo[i];
    }
    EXPECT_GT(valid, fa.size() / 2);
    EXPECT_GT(differ, valid / 3) << "frame " << frame;
    if (frame == 0)
      first = fa;
    else
      EXPECT_NE(fa, first);  // fresh noise every frame
  }
  a.reseed(1234);
  a.apply(truth, std::span<uint16_t>(fa));
  EXPECT_EQ(fa, first);
  // In place gives the same frame.
  a.reseed(1234);
  std::vector<float> in_place = truth, separate(truth.size());
  a.apply(in_place, std::span<float>(in_place));
  a.reseed(1234);
  a.apply(truth, std::span<float>(separate));
  EXPECT_EQ(in_place, separate);
}

TEST(StereoNoise, OutOfRangeAndNoReturnAreZero) {
  const camera::Intrinsics k = test::thesis_intrinsics();
  StereoNoise noise(k, StereoNoiseConfig{}, 3);
  std::vector<uint16_t> mm(k.pixel_count());
  for (double z : {0.3, 0.45, 0.50, 1.02, 1.1, 3.0}) {
    const std::vector<float> truth(k.pixel_count(), static_cast<float>(z));
    noise.apply(truth, std::span<uint16_t>(mm));
    EXPECT_EQ(std::count(mm.begin(), mm.end(), uint16_t{0}), static_cast<std::ptrdiff_t>(mm.size())) << z;
  }
  for (double z : {0.53, 0.75, 0.99}) {
    const std::vector<float> truth(k.pixel_count(), static_cast<float>(z));
    noise.apply(truth, std::span<uint16_t>(mm));
    EXPECT_EQ(std::count(mm.begin(), mm.end(), uint16_t{0}), 0) << z;
    const auto [lo, hi] = std::minmax_element(mm.begin(), mm.end());
    EXPECT_GE(*lo, 510);
    EXPECT_LE(*hi, 1010);
  }
  // No return and a NaN stay invalid (and, as discontinuities, take their neighbours along).
  std::vector<float> truth(k.pixel_count(), 0.8f);
  truth[100 * k.width + 100] = 0;
  truth[50 * k.width + 50] = std::nanf("");
  noise.apply(truth, std::span<uint16_t>(mm));
  EXPECT_EQ(mm[100 * k.width + 100], 0);
  EXPECT_EQ(mm[100 * k.width + 101], 0);
  EXPECT_EQ(mm[101 * k.width + 99], 0);
  EXPECT_EQ(mm[50 * k.width + 50], 0);
  EXPECT_NE(mm[100 * k.width + 102], 0);
  std::vector<uint16_t> small(10);
  EXPECT_THROW(noise.apply(truth, std::span<uint16_t>(small)), std::invalid_argument);
}

TEST(StereoNoise, DepthDiscontinuitiesAreInvalidated) {
  const camera::Intrinsics k = test::thesis_intrinsics();
  // A vertical step at column 140: 0.7 m on the left, 0.9 m on the right; and a 10 mm step
  // (below the 15 mm threshold) at column 60 that must stay valid.
  std::vector<float> truth(k.pixel_count());
  for (uint32_t v = 0; v < k.height; ++v)
    for (uint32_t u = 0; u < k.width; ++u) truth[v * k.width + u] = u < 60 ? 0.69f : u < 140 ? 0.7f : 0.9f;
  for (int width : {1, 2, 3}) {
    StereoNoiseConfig c;
    c.edge_width_px = width;
    StereoNoise noise(k, c, 5);
    std::vector<uint16_t> mm(k.pixel_count());
    noise.apply(truth, std::span<uint16_t>(mm));
    for (uint32_t v = 0; v < k.height; ++v) {
      for (uint32_t u = 0; u < k.width; ++u) {
        const bool on_edge = static_cast<int>(u) >= 140 - width && static_cast<int>(u) < 140 + width;
        ASSERT_EQ(mm[v * k.width + u] == 0, on_edge) << "u " << u << " v " << v << " width " << width;
      }
    }
  }
  // A steeply tilted plane is smooth, not an edge: seen 40 degrees from above, the table's
  // normal is 50 degrees off the central ray and 63 degrees off the top row's.
  DepthRenderer renderer(k);
  renderer.add_object(make_box(4, 4, 0.05, "table"), test::at(0, 0, -0.05));
  renderer.render(camera::look_at(V(0, -0.4, 0.45), V(0, 0.366, -0.193), V::UnitZ()), truth);
  StereoNoiseConfig wide;
  wide.min_valid_m = 0.1;
  wide.max_valid_m = 5;
  StereoNoise noise(k, wide, 5);
  std::vector<uint16_t> mm(k.pixel_count());
  noise.apply(truth, std::span<uint16_t>(mm));
  EXPECT_EQ(std::count(mm.begin(), mm.end(), uint16_t{0}), 0);
  const auto [lo, hi] = std::minmax_element(truth.begin(), truth.end());
  EXPECT_GT(*hi - *lo, 0.3f);  // really steep
}

TEST(StereoNoise, MeasuredSceneHasHolesAtObjectBordersAndTruthElsewhere) {
  const camera::Intrinsics k = test::thesis_intrinsics();
  DepthRenderer renderer(k);
  const test::ExperimentScene scene = test::add_experiment(renderer);
  std::vector<float> truth(k.pixel_count());
  std::vector<int32_t> ids(k.pixel_count());
  renderer.render(test::experiment_camera(), truth, ids);
  StereoNoise noise(k, StereoNoiseConfig{}, 11);
  std::vector<uint16_t> mm(k.pixel_count());
  noise.apply(truth, std::span<uint16_t>(mm));
  int steps = 0, peg_valid = 0;
  for (uint32_t v = 0; v + 1 < k.height; ++v) {
    for (uint32_t u = 0; u + 1 < k.width; ++u) {
      const size_t i = v * k.width + u;
      for (size_t j : {i + 1, i + k.width}) {
        if (std::abs(truth[i] - truth[j]) > 0.015f) {
          ++steps;
          ASSERT_EQ(mm[i], 0) << "u " << u << " v " << v;
          ASSERT_EQ(mm[j], 0) << "u " << u << " v " << v;
        }
      }
      if (mm[i] != 0) {
        // 5 sigma plus the two roundings.
        const double z = truth[i];
        ASSERT_NEAR(mm[i] * 1e-3, z, 5 * noise.sigma_m(z) + noise.depth_step_m(z) + 0.5e-3);
        peg_valid += ids[i] == scene.peg;
      }
    }
  }
  EXPECT_GT(steps, 100);      // the peg's and the block's outlines, the hole
  EXPECT_GT(peg_valid, 150);  // the peg's faces survive
}

TEST(StereoNoise, ApplyTimes) {
  for (const camera::Intrinsics& k : {test::thesis_intrinsics(), test::vga_intrinsics()}) {
    DepthRenderer renderer(k);
    test::add_experiment(renderer);
    std::vector<float> truth(k.pixel_count());
    renderer.render(test::experiment_camera(), truth);
    StereoNoise noise(k, StereoNoiseConfig{}, 1);
    std::vector<uint16_t> mm(k.pixel_count());
    constexpr int kFrames = 50;
    double total_ms = 0;
    size_t valid = 0;
    for (int f = 0; f < kFrames; ++f) {
      const auto t0 = std::chrono::steady_clock::now();
      noise.apply(truth, std::span<uint16_t>(mm));
      total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      valid = static_cast<size_t>(std::count_if(mm.begin(), mm.end(), [](uint16_t d) { return d != 0; }));
    }
    std::printf("[ info     ] stereo noise %ux%u: mean %.3f ms, %zu valid pixels\n", k.width, k.height,
                total_ms / kFrames, valid);
    EXPECT_GT(valid, k.pixel_count() / 4);
  }
}

}  // namespace
}  // namespace mitori::depth_camera
