#include "mitori/cell/calibration.hpp"

#include <cmath>
#include <sstream>

#include "yaml_map.hpp"

namespace mitori::cell {

namespace {

const std::vector<std::string> kIntrinsicsKeys = {"width", "height", "fx", "fy", "cx", "cy"};

std::string text_of(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

camera::Intrinsics read_intrinsics(const detail::YamlMap& m, const std::string& file) {
  camera::Intrinsics k;
  k.width = m.size("width");
  k.height = m.size("height");
  k.fx = m.number("fx");
  k.fy = m.number("fy");
  k.cx = m.number("cx");
  k.cy = m.number("cy");
  if (!(k.fx > 0)) m.fail("fx", "must be finite and positive");
  if (!(k.fy > 0)) m.fail("fy", "must be finite and positive");
  // The image covers [-0.5, width - 0.5] x [-0.5, height - 0.5] (pinhole.hpp).
  const auto outside = [](double c, uint32_t size) { return c < -0.5 || c > size - 0.5; };
  if (outside(k.cx, k.width))
    m.fail("cx",
           "must lie inside the image, -0.5 to " + text_of(k.width - 0.5) + " (width " + std::to_string(k.width) + ")");
  if (outside(k.cy, k.height))
    m.fail("cy", "must lie inside the image, -0.5 to " + text_of(k.height - 0.5) + " (height " +
                     std::to_string(k.height) + ")");
  // The checks above are camera::Intrinsics::problem()'s, field by field; a rule added there applies here.
  if (const auto why = k.problem(); !why.empty()) throw FileError(file + ": " + why);
  return k;
}

Eigen::Isometry3d read_pose(const detail::YamlMap& m) {
  const auto q = m.numbers("orientation_xyzw", 4);
  Eigen::Quaterniond rotation(q[3], q[0], q[1], q[2]);
  if (std::abs(rotation.norm() - 1.0) > 1e-3)
    m.fail("orientation_xyzw", "must be a unit quaternion (its length is " + text_of(rotation.norm()) + ")");
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation.normalized().toRotationMatrix();
  pose.translation() = m.point("position_m");
  return pose;
}

}  // namespace

CameraCalibration load_calibration(const std::filesystem::path& file) {
  const YAML::Node root = detail::load_yaml(file, "calibration file");
  const detail::YamlMap m(file.string(), root, "", {"intrinsics", "world_T_camera"});
  CameraCalibration c;
  c.intrinsics = read_intrinsics(m.map("intrinsics", kIntrinsicsKeys), file.string());
  c.world_T_camera = read_pose(m.map("world_T_camera", {"position_m", "orientation_xyzw"}));
  return c;
}

camera::Intrinsics load_intrinsics(const std::filesystem::path& file) {
  const YAML::Node root = detail::load_yaml(file, "intrinsics file");
  return read_intrinsics(detail::YamlMap(file.string(), root, "", kIntrinsicsKeys), file.string());
}

}  // namespace mitori::cell
