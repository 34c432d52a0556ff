// The measurement model of the thesis's depth sensor (a Komatsu 9-eye multi-baseline stereo
// camera, thesis 4.1.1) applied to ground-truth depth: what the simulated camera reports.
// Pure: no clock, no global random state; deterministic for a seed.
//
// Per pixel with true depth z (README.md derives the numbers):
//  1. disparity d = f * b / z (f = fx in pixels, b = baseline in metres);
//  2. matching noise: d' = d + N(0, sigma_d), with sigma_d = sigma_at_1m * f * b, so that
//     sigma_z = z^2 * sigma_d / (f * b) = sigma_at_1m * z^2;
//  3. quantisation to 1/disparity_subpixel pixel steps: d'' = round(d' * s) / s;
//  4. measured depth z' = f * b / d'';
//  5. invalid (0) at discontinuities of the true depth (stereo occlusion and mismatch at
//     object borders): a pixel is on an edge if one of its 8 neighbours has no return or a
//     true depth differing by more than edge_threshold_m; every pixel within
//     edge_width_px - 1 (Chebyshev distance) of an edge pixel is invalid, so a step leaves a
//     band of 2 * edge_width_px invalid pixels;
//  6. invalid (0) where z' lies outside [min_valid_m, max_valid_m] or nothing was hit.
#pragma once

#include "mitori/camera/pinhole.hpp"

#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace mitori::depth_camera {

struct StereoNoiseConfig {
  // Effective baseline of the longest pair. With f = 330 px (280 px over 0.8 rad) f*b = 33
  // px*m: the 510..1010 mm window is a search range of 32 disparities.
  double baseline_m = 0.10;
  // Depth noise at 1 m, from sigma_d = 0.05 px of subpixel matching: 0.05 / 33 = 1.5 mm.
  double sigma_at_1m_m = 0.0015;
  // Disparity resolution: 1/16 px (1.9 mm at 1 m, 0.5 mm at 0.51 m with f*b = 33). 0 = none.
  int disparity_subpixel = 16;
  // Discontinuity invalidation (step 5 above). 15 mm lets a plane tilted by up to ~74 degrees
  // at 1 m through (diagonal neighbours differ by up to sqrt(2) * z / f * tan(tilt)) and
  // catches every step between the parts (>= 20 mm). edge_width_px = 0 turns this off.
  double edge_threshold_m = 0.015;
  int edge_width_px = 1;
  // The thesis sensor's valid range.
  double min_valid_m = 0.510;
  double max_valid_m = 1.010;

  // Empty if usable; otherwise the field at fault and why.
  std::string problem() const;
};

class StereoNoise {
 public:
  // The focal length is intrinsics.fx (a horizontal baseline). Throws std::invalid_argument
  // naming the problem of intrinsics or config.
  StereoNoise(const camera::Intrinsics& intrinsics, const StereoNoiseConfig& config, uint64_t seed);

  // Restarts the random sequence: the frames that follow repeat those after construction
  // with the same seed.
  void reseed(uint64_t seed);

  // One measured frame from true depth (metres, 0 = no return, pixel_count() values, row
  // major) into metres (0 = invalid). Every call draws fresh noise. measured_m may be the same
  // buffer as true_m. Throws std::invalid_argument on a buffer of the wrong size.
  void apply(std::span<const float> true_m, std::span<float> measured_m);
  // The same, rounded to whole millimetres (the DepthFrame unit; 0 = invalid).
  void apply(std::span<const float> true_m, std::span<uint16_t> measured_mm);

  double sigma_m(double z_m) const { return config_.sigma_at_1m_m * z_m * z_m; }
  double focal_baseline_px_m() const { return focal_baseline_; }  // f * b
  double sigma_disparity_px() const { return sigma_disparity_; }
  // Depth step of one disparity quantum at z (0 without quantisation): z^2 / (f b s).
  double depth_step_m(double z_m) const;
  const StereoNoiseConfig& config() const { return config_; }
  const camera::Intrinsics& intrinsics() const { return intrinsics_; }

 private:
  void check_sizes(size_t in, size_t out) const;
  void mark_edges(std::span<const float> true_m);  // fills edge_
  double normal();                                 // N(0, 1), polar method on rng_
  double measure(float true_z);                    // one pixel off an edge; 0 = invalid

  camera::Intrinsics intrinsics_;
  StereoNoiseConfig config_;
  double focal_baseline_ = 0;
  double sigma_disparity_ = 0;
  std::mt19937_64 rng_;
  bool have_spare_ = false;
  double spare_ = 0;
  // Scratch, kept to avoid allocating in steady state.
  std::vector<uint8_t> edge_;  // 1: on or near a discontinuity
  std::vector<uint8_t> dilated_;
};

}  // namespace mitori::depth_camera
