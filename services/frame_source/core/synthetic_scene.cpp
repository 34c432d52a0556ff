#include "mitori/frame_source/synthetic_scene.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace mitori::frame_source {

SyntheticScene::SyntheticScene(const SceneConfig& config) : config_(config) {
  if (config.width == 0 || config.height == 0) throw std::invalid_argument("frame size must be non-zero");
  if (!(config.min_valid_m > 0 && config.min_valid_m < config.max_valid_m))
    throw std::invalid_argument("valid range must satisfy 0 < min_valid_m < max_valid_m");
  if (!(config.horizontal_fov_rad > 0 && config.horizontal_fov_rad < std::numbers::pi))
    throw std::invalid_argument("horizontal_fov_rad must be in (0, pi)");
  const double f = (config.width / 2.0) / std::tan(config.horizontal_fov_rad / 2.0);
  intrinsics_ = {f, f, (config.width - 1) / 2.0, (config.height - 1) / 2.0};
}

void SyntheticScene::render(double t_s, std::span<uint16_t> depth_mm) const {
  if (depth_mm.size() != pixel_count())
    throw std::invalid_argument("depth buffer holds " + std::to_string(depth_mm.size()) + " values, the frame has " +
                                std::to_string(pixel_count()));
  const auto& c = config_;
  const double phase = 2.0 * std::numbers::pi * t_s / c.orbit_period_s;
  const double box_x = c.orbit_radius_m * std::cos(phase);
  const double box_y = c.orbit_radius_m * std::sin(phase);
  const double box_top_m = c.table_distance_m - c.box_height_m;
  const double half = c.box_size_m / 2.0;
  const double tilt = 0.05;  // the table rises 5 cm per metre to the right
  for (uint32_t v = 0; v < c.height; ++v) {
    for (uint32_t u = 0; u < c.width; ++u) {
      // Ray direction (x/z, y/z) of pixel (u, v).
      const double rx = (u - intrinsics_.cx) / intrinsics_.fx;
      const double ry = (v - intrinsics_.cy) / intrinsics_.fy;
      // Plane z = d - tilt * x with x = rx * z  =>  z = d / (1 + tilt * rx).
      double z = c.table_distance_m / (1.0 + tilt * rx);
      const double x_top = rx * box_top_m;
      const double y_top = ry * box_top_m;
      if (std::abs(x_top - box_x) <= half && std::abs(y_top - box_y) <= half) z = box_top_m;
      const bool valid = z >= c.min_valid_m && z <= c.max_valid_m;
      depth_mm[static_cast<size_t>(v) * c.width + u] =
          valid ? static_cast<uint16_t>(std::lround(z * 1000.0)) : uint16_t{0};
    }
  }
}

}  // namespace mitori::frame_source
