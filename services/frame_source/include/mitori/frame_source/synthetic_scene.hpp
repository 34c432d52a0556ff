// A synthetic depth scene for the frame source: a slightly tilted table plane with a box that
// moves on a circle above it, seen by a pinhole camera looking down. Pure: no DDS, no clock.
#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>

namespace mitori::frame_source {

struct Intrinsics {
  double fx = 0;
  double fy = 0;
  double cx = 0;
  double cy = 0;
};

struct SceneConfig {
  uint32_t width = 280;  // thesis sensor: 280 x 200
  uint32_t height = 200;
  double horizontal_fov_rad = 0.8;  // about 46 degrees
  double table_distance_m = 0.95;   // along the optical axis at the image centre
  double box_size_m = 0.08;
  double box_height_m = 0.12;  // above the table
  double orbit_radius_m = 0.06;
  double orbit_period_s = 4.0;
  double min_valid_m = 0.510;  // thesis sensor valid range
  double max_valid_m = 1.010;
};

class SyntheticScene {
 public:
  // Throws std::invalid_argument on a config that cannot render (zero size, bad range).
  explicit SyntheticScene(const SceneConfig& config);

  const Intrinsics& intrinsics() const { return intrinsics_; }
  const SceneConfig& config() const { return config_; }
  size_t pixel_count() const { return static_cast<size_t>(config_.width) * config_.height; }

  // Renders depth in millimetres at time t_s into `depth_mm` (pixel_count() values, row
  // major); 0 where the depth is outside the valid range.
  void render(double t_s, std::span<uint16_t> depth_mm) const;

 private:
  SceneConfig config_;
  Intrinsics intrinsics_;
};

}  // namespace mitori::frame_source
