// The lab cell's shared files: the camera calibration (intrinsics and a full pose, roll
// included) and the cell geometry, each read by one loader whose errors name the file, line,
// field and value; the shipped files are the thesis cell.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>

#include "mitori/cell/calibration.hpp"
#include "mitori/cell/geometry.hpp"
#include "support/scratch_dir.hpp"

namespace mitori::cell {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

const std::string kIntrinsics = "intrinsics: {width: 6, height: 4, fx: 5, fy: 5.5, cx: 2.5, cy: 1.5}\n";

class CellFiles : public ::testing::Test {
 protected:
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto path = scratch_.path() / name;
    std::ofstream(path) << text;
    return path;
  }
  // The message of the FileError that f throws (a failure if it throws none).
  static std::string error_of(const std::function<void()>& f) {
    try {
      f();
    } catch (const FileError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no FileError";
    return {};
  }
  std::string calibration_error(const std::string& text) const {
    const auto file = write("calibration.yaml", text);
    return error_of([&] { load_calibration(file); });
  }
  std::string cell_error(const std::string& text) const {
    const auto file = write("cell.yaml", text);
    return error_of([&] { load_cell_geometry(file); });
  }

  testing::ScratchDir scratch_{"cell"};
};

TEST_F(CellFiles, TheShippedCalibrationIsTheThesisCameraLookingAtTheBlock) {
  const CameraCalibration c = load_calibration(shipped_config(kCalibrationFile));

  const auto expected = camera::Intrinsics::from_fov(280, 200, 0.7);
  EXPECT_EQ(c.intrinsics.width, 280u);
  EXPECT_EQ(c.intrinsics.height, 200u);
  EXPECT_NEAR(c.intrinsics.fx, expected.fx, 1e-5);
  EXPECT_NEAR(c.intrinsics.cy, expected.cy, 1e-9);
  // Above a corner of the cell, 0.70 m from the block, looking at (0, 0, 0.04) with the image upright.
  const Eigen::Isometry3d look = camera::look_at({0.22, -0.36, 0.60}, {0.0, 0.0, 0.04}, Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(c.world_T_camera.isApprox(look, 1e-6)) << c.world_T_camera.matrix() << "\n" << look.matrix();
}

TEST_F(CellFiles, ACalibrationKeepsTheFullOrientationRollIncluded) {
  // Looking straight down, turned 90 degrees about the optical axis.
  const Eigen::Quaterniond q(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const auto file = write("calibration.yaml", kIntrinsics +
                                                  "world_T_camera:\n  position_m: [0.1, 0.2, 0.9]\n"
                                                  "  orientation_xyzw: [" +
                                                  std::to_string(q.x()) + ", " + std::to_string(q.y()) + ", " +
                                                  std::to_string(q.z()) + ", " + std::to_string(q.w()) + "]\n");

  const CameraCalibration c = load_calibration(file);

  EXPECT_TRUE(c.world_T_camera.translation().isApprox(Eigen::Vector3d(0.1, 0.2, 0.9)));
  EXPECT_TRUE(c.world_T_camera.linear().isApprox(q.toRotationMatrix(), 1e-5));
  // The image's x axis (right) points against the world's y: a roll an eye and a target cannot say.
  EXPECT_NEAR((c.world_T_camera.linear() * Eigen::Vector3d::UnitX()).y(), -1.0, 1e-5);
  EXPECT_EQ(c.intrinsics.width, 6u);
  EXPECT_DOUBLE_EQ(c.intrinsics.fy, 5.5);
}

TEST_F(CellFiles, CalibrationErrorsNameTheFileLineFieldAndValue) {
  const std::string pose = "world_T_camera:\n  position_m: [0, 0, 1]\n  orientation_xyzw: [0, 0, 0, 1]\n";
  EXPECT_THAT(
      calibration_error(kIntrinsics + "world_T_camera:\n  position_m: [0, 0, 1]\n  orientation_xyzw: [0, 0, 0, 2]\n"),
      AllOf(HasSubstr("calibration.yaml:4: field 'world_T_camera.orientation_xyzw', value '[0, 0, 0, 2]'"),
            HasSubstr("unit quaternion")));
  EXPECT_THAT(
      calibration_error(kIntrinsics + "world_T_camera:\n  position_m: [0, 1]\n  orientation_xyzw: [0, 0, 0, 1]\n"),
      HasSubstr(":3: field 'world_T_camera.position_m', value '[0, 1]': expected a list of 3 numbers"));
  EXPECT_THAT(calibration_error("intrinsics: {width: 6, height: 4, fx: 5, fy: 0, cx: 2.5, cy: 1.5}\n" + pose),
              HasSubstr(":1: field 'intrinsics.fy', value '0': must be finite and positive"));
  EXPECT_THAT(calibration_error(kIntrinsics + "world_T_camera:\n  position_m: [0, 0, 1]\n"),
              HasSubstr("field 'world_T_camera.orientation_xyzw' is missing"));
  EXPECT_THAT(calibration_error(kIntrinsics + pose + "eye_x: 0.2\n"),
              HasSubstr(":5: field 'eye_x': unknown field (known: intrinsics, world_T_camera)"));
  EXPECT_THAT(calibration_error(pose), HasSubstr("field 'intrinsics' is missing"));
  EXPECT_THAT(error_of([&] { load_calibration(scratch_.path() / "none.yaml"); }),
              HasSubstr("none.yaml: cannot open the calibration file"));
}

TEST_F(CellFiles, TheShippedCellIsTheThesisCell) {
  const CellGeometry g = load_cell_geometry(shipped_config(kCellFile));

  EXPECT_TRUE(g.world_p_arm_base_m.isApprox(Eigen::Vector3d(-0.55, 0, 0)));
  EXPECT_TRUE(g.world_T_environment().isApprox(Eigen::Isometry3d::Identity()));
}

TEST_F(CellFiles, TheEnvironmentPoseIsItsPositionTurnedByItsYaw) {
  const auto file = write("cell.yaml",
                          "arm_base_m: [-0.5, 0.1, 0]\nenvironment:\n  position_m: [0.02, -0.01, 0]\n"
                          "  yaw_rad: 0.3\n");

  const CellGeometry g = load_cell_geometry(file);

  EXPECT_TRUE(g.world_p_arm_base_m.isApprox(Eigen::Vector3d(-0.5, 0.1, 0)));
  const Eigen::Isometry3d expected =
      Eigen::Translation3d(0.02, -0.01, 0) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(g.world_T_environment().isApprox(expected));
}

TEST_F(CellFiles, CellErrorsNameTheFileLineFieldAndValue) {
  const std::string environment = "environment:\n  position_m: [0, 0, 0]\n  yaw_rad: 0\n";
  EXPECT_THAT(cell_error("arm_base_m: [-550, 0, 0]\n" + environment),
              AllOf(HasSubstr("cell.yaml:1: field 'arm_base_m', value '[-550, 0, 0]'"), HasSubstr("within 10 m")));
  EXPECT_THAT(cell_error("arm_base_m: [-0.55, 0, 0]\nenvironment:\n  position_m: [0, 0, 0]\n  yaw_rad: 4\n"),
              HasSubstr(":4: field 'environment.yaw_rad', value '4': must be between -pi and pi"));
  EXPECT_THAT(cell_error("arm_base_m: [-0.55, 0, 0]\n" + environment + "arm_base_x: 1\n"),
              HasSubstr(":5: field 'arm_base_x': unknown field"));
  EXPECT_THAT(cell_error("arm_base_m: [-0.55, 0, 0]\narm_base_m: [0, 0, 0]\n" + environment),
              HasSubstr(":2: field 'arm_base_m': given twice"));
  EXPECT_THAT(cell_error(environment), HasSubstr("field 'arm_base_m' is missing"));
  EXPECT_THAT(cell_error("arm_base_m: [-0.55, 0, 0\n"), HasSubstr("not valid YAML"));
}

}  // namespace
}  // namespace mitori::cell
