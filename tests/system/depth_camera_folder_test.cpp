// mitori-depth-camera playing a folder of recorded 16-bit depth images (source: folder) as a
// process on an isolated domain, observed through a probe subscriber: the frames carry the
// images' depth in millimetres and the file's intrinsics, an unusable image is skipped, the
// end of the folder is reported on health and publishing stops; setup errors exit with 2.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <fstream>
#include <optional>
#include <set>

#include "mitori/mesh/mesh.hpp"
#include "support/process_group.hpp"
#include "support/scratch_dir.hpp"
#include "support/test_env.hpp"

namespace mitori {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

constexpr int kWidth = 16;
constexpr int kHeight = 12;
constexpr int kGoodImages = 5;

class DepthCameraFolder : public ::testing::Test {
 protected:
  DepthCameraFolder() : scratch_("depth_camera_folder"), processes_(scratch_.path() / "logs") {}

  // Image i (counts of 0.5 mm): every pixel 1000 * (i + 1) counts, i.e. 500 * (i + 1) mm.
  void write_recording(const std::filesystem::path& folder) const {
    std::filesystem::create_directories(folder);
    for (int i = 0; i < kGoodImages; ++i) {
      const cv::Mat image(kHeight, kWidth, CV_16UC1, cv::Scalar(1000.0 * (i + 1)));
      ASSERT_TRUE(cv::imwrite((folder / ("frame_" + std::to_string(i) + ".png")).string(), image));
    }
    // Sorted between frame_2 and frame_3; the wrong size, so it is skipped.
    ASSERT_TRUE(
        cv::imwrite((folder / "frame_2_small.png").string(), cv::Mat(kHeight - 1, kWidth, CV_16UC1, cv::Scalar(9))));
    std::ofstream(folder / "intrinsics.yaml") << "width: 16\nheight: 12\nfx: 20\nfy: 21\ncx: 7.5\ncy: 5.5\n";
  }

  pid_t start_camera(const std::string& config_text) {
    const auto config = scratch_.path() / "camera.yaml";
    std::ofstream(config) << config_text;
    return processes_.spawn("camera", {MITORI_DEPTH_CAMERA_BIN, "--domain", std::to_string(testing::test_domain()),
                                       "--name", "camera", "--config", config.string()});
  }

  testing::ScratchDir scratch_;
  testing::ProcessGroup processes_;
};

TEST_F(DepthCameraFolder, PlaysTheImagesOnceSkipsABadOneAndReportsTheEnd) {
  const auto folder = scratch_.path() / "recording";
  write_recording(folder);
  mesh::Participant participant(testing::test_domain(), testing::shipped_qos());
  mesh::Reader<mitori_sensing_DepthFrame> frames(participant, "depth_frames");
  mesh::Reader<mitori_system_Health> health(participant, "health");
  // Slow enough that the probe is matched before the last images are played.
  const pid_t camera = start_camera("source: folder\nfolder: " + folder.string() +
                                    "\ndepth_unit_m: 0.0005\nrate_hz: 4\ncamera_id: rec0\n");

  std::set<uint16_t> seen_mm;
  std::optional<mitori_system_Health> last_health;
  uint64_t last_seq = 0;
  auto drain = [&] {
    for (const auto& s : frames.take(20ms)) {
      if (!s.valid()) continue;
      const auto& f = s.data;
      EXPECT_STREQ(f.camera_id, "rec0");
      EXPECT_EQ(f.width, 16u);
      EXPECT_EQ(f.height, 12u);
      EXPECT_DOUBLE_EQ(f.intrinsics.fx, 20.0);
      EXPECT_DOUBLE_EQ(f.intrinsics.fy, 21.0);
      EXPECT_DOUBLE_EQ(f.intrinsics.cx, 7.5);
      EXPECT_DOUBLE_EQ(f.intrinsics.cy, 5.5);
      EXPECT_FLOAT_EQ(f.depth_unit_m, 0.001f);
      EXPECT_GT(f.header.seq, last_seq) << "frames in order";
      last_seq = f.header.seq;
      ASSERT_EQ(f.depth._length, 16u * 12u);
      const uint16_t first = f.depth._buffer[0];
      for (uint32_t i = 0; i < f.depth._length; ++i) ASSERT_EQ(f.depth._buffer[i], first) << "pixel " << i;
      seen_mm.insert(first);
    }
    for (const auto& s : health.take(0ms))
      if (s.valid() && std::string(s.data.service) == "camera") last_health = s.data;
  };
  const auto finished = [&] {
    return last_health && std::string(last_health->detail).find("end of the folder") != std::string::npos;
  };
  ASSERT_TRUE(mesh::wait_until(
      [&] {
        drain();
        return finished();
      },
      20s))
      << processes_.log_of("camera");

  // The last images at least came through (the first may go before the probe is matched), each
  // in millimetres: 1000 * (i + 1) counts of 0.5 mm; the bad image never.
  EXPECT_GE(seen_mm.size(), 2u);
  for (const uint16_t mm : seen_mm) EXPECT_TRUE(mm % 500 == 0 && mm >= 500 && mm <= 2500) << mm;
  EXPECT_TRUE(seen_mm.contains(2500)) << "the last image";
  EXPECT_EQ(last_health->state, mitori_system_SERVICE_DEGRADED) << last_health->detail;
  EXPECT_THAT(std::string(last_health->detail), HasSubstr("5 frames written from 6 images, 1 skipped"));
  EXPECT_THAT(std::string(last_health->detail), HasSubstr("frame_2_small.png"));
  EXPECT_THAT(processes_.log_of("camera"), HasSubstr("frame_2_small.png"));

  // Nothing more after the end, and the service runs on until told to stop.
  const uint64_t seq_at_end = last_seq;
  for (const auto deadline = std::chrono::steady_clock::now() + 1s; std::chrono::steady_clock::now() < deadline;)
    drain();
  EXPECT_EQ(last_seq, seq_at_end);
  EXPECT_TRUE(processes_.running(camera));
  processes_.signal(camera, SIGINT);
  EXPECT_EQ(processes_.wait_exit(camera, 5s), 0) << processes_.log_of("camera");
}

TEST_F(DepthCameraFolder, LoopPlaysTheFolderAgain) {
  const auto folder = scratch_.path() / "recording";
  write_recording(folder);
  mesh::Participant participant(testing::test_domain(), testing::shipped_qos());
  mesh::Reader<mitori_sensing_DepthFrame> frames(participant, "depth_frames");
  const pid_t camera = start_camera("source: folder\nfolder: " + folder.string() + "\nloop: true\nrate_hz: 30\n");
  // More frames than the folder holds, the first image among the later ones.
  uint64_t max_seq = 0;
  bool first_after_a_pass = false;
  ASSERT_TRUE(mesh::wait_until(
      [&] {
        for (const auto& s : frames.take(20ms)) {
          if (!s.valid()) continue;
          max_seq = std::max(max_seq, s.data.header.seq);
          // depth_unit_m defaults to 0.001: counts are millimetres.
          if (s.data.header.seq > kGoodImages && s.data.depth._buffer[0] == 1000) first_after_a_pass = true;
        }
        return first_after_a_pass && max_seq > 2 * kGoodImages;
      },
      20s))
      << processes_.log_of("camera");
  processes_.signal(camera, SIGTERM);
  EXPECT_EQ(processes_.wait_exit(camera, 5s), 0) << processes_.log_of("camera");
}

TEST_F(DepthCameraFolder, SetupErrorsExitWithTwoAndNameTheFieldAndValue) {
  const auto folder = scratch_.path() / "recording";
  write_recording(folder);
  const auto expect_setup_error = [&](const std::string& config, const std::string& says) {
    const pid_t camera = start_camera(config);
    EXPECT_EQ(processes_.wait_exit(camera, 10s), 2) << config;
    EXPECT_THAT(processes_.log_of("camera"), HasSubstr(says)) << config;
  };
  expect_setup_error("source: video\n", "field 'source', value 'video'");
  expect_setup_error("source: folder\n", "field 'folder' is missing");
  expect_setup_error("folder: " + folder.string() + "\n", "only used with source: folder");
  expect_setup_error("source: folder\nfolder: " + (scratch_.path() / "nowhere").string() + "\n", "no such directory");
  std::filesystem::create_directories(scratch_.path() / "empty");
  expect_setup_error("source: folder\nfolder: " + (scratch_.path() / "empty").string() + "\n", "no *.png images");
  std::ofstream(scratch_.path() / "bad_intrinsics.yaml") << "width: 16\nheight: 12\nfx: 0\nfy: 21\ncx: 7.5\ncy: 5.5\n";
  expect_setup_error("source: folder\nfolder: " + folder.string() +
                         "\nintrinsics_file: " + (scratch_.path() / "bad_intrinsics.yaml").string() + "\n",
                     "bad_intrinsics.yaml:3: field 'fx', value '0'");
  // The calibration it renders with comes from the shared file its config names; the keys that
  // copied it into this config are gone.
  std::ofstream(scratch_.path() / "calibration.yaml")
      << "intrinsics: {width: 16, height: 12, fx: 20, fy: 20, cx: 7.5, cy: 5.5}\n"
         "world_T_camera:\n  position_m: [0, 0, 1]\n  orientation_xyzw: [0, 0, 0.5, 0.5]\n";
  expect_setup_error("calibration: calibration.yaml\n",
                     "calibration.yaml:4: field 'world_T_camera.orientation_xyzw', value '[0, 0, 0.5, 0.5]'");
  expect_setup_error("eye_x: 0.3\n", "camera.yaml:1: field 'eye_x': unknown field");
}

}  // namespace
}  // namespace mitori
