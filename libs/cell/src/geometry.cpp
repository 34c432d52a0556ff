#include "mitori/cell/geometry.hpp"

#include <cmath>

#include "yaml_map.hpp"

namespace mitori::cell {

namespace {

constexpr double kMaxReachM = 10.0;  // a cell, not a building: a larger value is a typo (mm for m)

Eigen::Vector3d position(const detail::YamlMap& m, const std::string& key) {
  const Eigen::Vector3d p = m.point(key);
  if (p.cwiseAbs().maxCoeff() > kMaxReachM) m.fail(key, "must lie within 10 m of the world's origin (metres)");
  return p;
}

}  // namespace

CellGeometry load_cell_geometry(const std::filesystem::path& file) {
  const YAML::Node root = detail::load_yaml(file, "cell file");
  const detail::YamlMap m(file.string(), root, "", {"arm_base_m", "environment"});
  CellGeometry g;
  g.world_p_arm_base_m = position(m, "arm_base_m");
  const auto environment = m.map("environment", {"position_m", "yaw_rad"});
  g.world_p_environment_m = position(environment, "position_m");
  g.environment_yaw_rad = environment.number("yaw_rad");
  if (std::abs(g.environment_yaw_rad) > M_PI) environment.fail("yaw_rad", "must be between -pi and pi");
  return g;
}

}  // namespace mitori::cell
