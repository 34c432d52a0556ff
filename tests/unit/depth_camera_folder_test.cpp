// Playback of a folder of real 16-bit depth images (ImageFolder) and the intrinsics file
// (load_intrinsics): name order, values and the unit conversion to the frame's millimetres,
// unusable images skipped and counted while playback goes on, looping, and setup errors that
// name the file, field and value.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <vector>

#include "mitori/depth_camera/image_folder.hpp"
#include "support/scratch_dir.hpp"

namespace mitori::depth_camera {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using Kind = FolderStep::Kind;

constexpr uint32_t kWidth = 6;
constexpr uint32_t kHeight = 4;

// A CV_16UC1 image whose pixel (u, v) holds first + v * width + u.
cv::Mat ramp(uint16_t first, uint32_t width = kWidth, uint32_t height = kHeight) {
  cv::Mat image(static_cast<int>(height), static_cast<int>(width), CV_16UC1);
  for (int v = 0; v < image.rows; ++v)
    for (int u = 0; u < image.cols; ++u) image.at<uint16_t>(v, u) = static_cast<uint16_t>(first + v * image.cols + u);
  return image;
}

std::string intrinsics_text(const std::string& fx = "5.0", const std::string& cx = "2.5") {
  return "width: 6\nheight: 4\nfx: " + fx + "\nfy: 5.5\ncx: " + cx + "\ncy: 1.5\n";
}

// Returns the message of the FolderError that f throws (a failure if it throws none).
std::string folder_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const FolderError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no FolderError";
  return {};
}

class ImageFolderTest : public ::testing::Test {
 protected:
  ImageFolderTest() : scratch_("image_folder") {}

  std::filesystem::path dir() const { return scratch_.path(); }
  void write_png(const std::string& name, const cv::Mat& image) const {
    ASSERT_TRUE(cv::imwrite((dir() / name).string(), image)) << name;
  }
  void write_text(const std::string& name, const std::string& text) const { std::ofstream(dir() / name) << text; }
  std::filesystem::path intrinsics_file(const std::string& text) const {
    write_text("intrinsics.yaml", text);
    return dir() / "intrinsics.yaml";
  }
  camera::Intrinsics intrinsics() const { return load_intrinsics(intrinsics_file(intrinsics_text())); }
  ImageFolder folder(double depth_unit_m = 0.001, bool loop = false) const {
    return ImageFolder({dir(), depth_unit_m, loop}, intrinsics());
  }

  testing::ScratchDir scratch_;
  std::vector<uint16_t> depth_mm_ = std::vector<uint16_t>(kWidth * kHeight);
};

// ---------------------------------------------------------------------------------------------
// Playback

TEST_F(ImageFolderTest, PlaysThePngFilesInNameOrderWithTheirValuesThenFinishes) {
  write_png("frame_0002.png", ramp(2000));
  write_png("frame_0000.png", ramp(500));
  write_png("frame_0001.png", ramp(1000));
  write_text("notes.txt", "not an image");
  auto f = folder();

  ASSERT_EQ(f.files().size(), 3u);
  EXPECT_EQ(f.files()[0].filename(), "frame_0000.png");
  EXPECT_EQ(f.files()[1].filename(), "frame_0001.png");
  EXPECT_EQ(f.files()[2].filename(), "frame_0002.png");
  for (const uint16_t first : std::array<uint16_t, 3>{500, 1000, 2000}) {
    const FolderStep step = f.next(depth_mm_);
    ASSERT_EQ(step.kind, Kind::kFrame) << step.problem;
    EXPECT_TRUE(step.problem.empty());
    for (size_t i = 0; i < depth_mm_.size(); ++i) ASSERT_EQ(depth_mm_[i], first + i) << step.file << " pixel " << i;
  }
  EXPECT_TRUE(f.finished());
  EXPECT_EQ(f.next(depth_mm_).kind, Kind::kFinished);
  EXPECT_EQ(f.next(depth_mm_).kind, Kind::kFinished);
  EXPECT_EQ(f.frames_read(), 3u);
  EXPECT_EQ(f.skipped(), 0u);
  EXPECT_EQ(f.completed_passes(), 1u);
}

TEST_F(ImageFolderTest, CountsAreConvertedToMillimetres) {
  // 0.1 mm a count: 12344 -> 1234.4 -> 1234 mm; 12346 -> 1235 mm; 0 (no measurement) stays 0.
  cv::Mat image = ramp(0);
  image.at<uint16_t>(0, 0) = 0;
  image.at<uint16_t>(0, 1) = 12344;
  image.at<uint16_t>(0, 2) = 12346;
  image.at<uint16_t>(0, 3) = 65534;
  write_png("a.png", image);
  auto tenth_mm = folder(0.0001);
  ASSERT_EQ(tenth_mm.next(depth_mm_).kind, Kind::kFrame);
  EXPECT_EQ(depth_mm_[0], 0);
  EXPECT_EQ(depth_mm_[1], 1234);
  EXPECT_EQ(depth_mm_[2], 1235);
  EXPECT_EQ(depth_mm_[3], 6553);

  // 2 mm a count: beyond 65535 mm is no measurement (0), as in DepthRenderer::render_mm.
  auto two_mm = folder(0.002);
  ASSERT_EQ(two_mm.next(depth_mm_).kind, Kind::kFrame);
  EXPECT_EQ(depth_mm_[1], 24688);
  EXPECT_EQ(two_mm.to_mm(12344), 24688);
  EXPECT_EQ(two_mm.to_mm(32767), 65534);
  EXPECT_EQ(two_mm.to_mm(32768), 0);
  EXPECT_EQ(depth_mm_[3], 0);

  // Millimetres already: the values as they are, the whole range.
  auto mm = folder(0.001);
  for (uint32_t count = 0; count <= 65535; ++count) ASSERT_EQ(mm.to_mm(static_cast<uint16_t>(count)), count);
}

TEST_F(ImageFolderTest, UnusableImagesAreSkippedCountedAndNamedAndPlaybackGoesOn) {
  write_png("0_good.png", ramp(100));
  write_png("1_small.png", ramp(100, kWidth - 1, kHeight));
  write_png("2_eight_bit.png", cv::Mat(static_cast<int>(kHeight), static_cast<int>(kWidth), CV_8UC1, cv::Scalar(7)));
  write_png("3_colour.png",
            cv::Mat(static_cast<int>(kHeight), static_cast<int>(kWidth), CV_16UC3, cv::Scalar(1, 2, 3)));
  write_text("4_damaged.png", "this is not a PNG");
  write_png("5_good.png", ramp(300));
  auto f = folder();

  FolderStep step = f.next(depth_mm_);
  EXPECT_EQ(step.kind, Kind::kFrame);
  step = f.next(depth_mm_);
  EXPECT_EQ(step.kind, Kind::kSkipped);
  EXPECT_EQ(step.file.filename(), "1_small.png");
  EXPECT_THAT(step.problem, AllOf(HasSubstr("5 x 4"), HasSubstr("6 x 4")));
  step = f.next(depth_mm_);
  EXPECT_EQ(step.kind, Kind::kSkipped);
  EXPECT_THAT(step.problem, AllOf(HasSubstr("CV_8UC1"), HasSubstr("CV_16UC1")));
  step = f.next(depth_mm_);
  EXPECT_EQ(step.kind, Kind::kSkipped);
  EXPECT_THAT(step.problem, HasSubstr("CV_16UC3")) << "a colour image must not pass as grey depth";
  step = f.next(depth_mm_);
  EXPECT_EQ(step.kind, Kind::kSkipped);
  EXPECT_EQ(step.file.filename(), "4_damaged.png");
  EXPECT_THAT(step.problem, HasSubstr("cannot be read"));
  EXPECT_EQ(f.skipped(), 4u);

  step = f.next(depth_mm_);
  ASSERT_EQ(step.kind, Kind::kFrame) << step.problem;
  EXPECT_EQ(step.file.filename(), "5_good.png");
  EXPECT_EQ(depth_mm_[0], 300);
  EXPECT_EQ(f.frames_read(), 2u);
  EXPECT_TRUE(f.finished());
}

TEST_F(ImageFolderTest, AnImageRemovedAfterTheListingIsSkipped) {
  write_png("a.png", ramp(1));
  write_png("b.png", ramp(2));
  auto f = folder();
  std::filesystem::remove(dir() / "a.png");
  const FolderStep step = f.next(depth_mm_);
  EXPECT_EQ(step.kind, Kind::kSkipped);
  EXPECT_THAT(step.problem, HasSubstr("is gone"));
  EXPECT_EQ(f.next(depth_mm_).kind, Kind::kFrame);
  EXPECT_EQ(depth_mm_[0], 2);
}

TEST_F(ImageFolderTest, LoopStartsAgainWithTheFirstImage) {
  write_png("a.png", ramp(10));
  write_png("b.png", ramp(20));
  auto f = folder(0.001, /*loop=*/true);
  std::vector<uint16_t> firsts;
  for (int i = 0; i < 5; ++i) {
    ASSERT_EQ(f.next(depth_mm_).kind, Kind::kFrame);
    firsts.push_back(depth_mm_[0]);
  }
  EXPECT_EQ(firsts, (std::vector<uint16_t>{10, 20, 10, 20, 10}));
  EXPECT_FALSE(f.finished());
  EXPECT_EQ(f.completed_passes(), 2u);
}

TEST_F(ImageFolderTest, ABufferOfTheWrongSizeIsRefused) {
  write_png("a.png", ramp(1));
  auto f = folder();
  std::vector<uint16_t> small(kWidth * kHeight - 1);
  EXPECT_THROW(static_cast<void>(f.next(small)), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Setup errors

TEST_F(ImageFolderTest, AFolderThatIsMissingOrEmptyOrAFileIsASetupError) {
  const camera::Intrinsics k = intrinsics();
  EXPECT_THAT(folder_error([&] { ImageFolder({dir() / "nowhere"}, k); }),
              AllOf(HasSubstr("nowhere"), HasSubstr("no such directory")));
  write_text("frames.txt", "x");
  EXPECT_THAT(folder_error([&] { ImageFolder({dir() / "frames.txt"}, k); }), HasSubstr("not a directory"));
  std::filesystem::create_directories(dir() / "empty");
  write_text("empty/frame.PNG.txt", "x");
  EXPECT_THAT(folder_error([&] { ImageFolder({dir() / "empty"}, k); }),
              AllOf(HasSubstr("empty"), HasSubstr("no *.png")));
}

TEST_F(ImageFolderTest, ABadDepthUnitOrIntrinsicsAreSetupErrors) {
  write_png("a.png", ramp(1));
  const camera::Intrinsics k = intrinsics();
  for (const double unit : {0.0, -0.001, std::numeric_limits<double>::quiet_NaN()})
    EXPECT_THAT(folder_error([&] { ImageFolder({dir(), unit}, k); }), HasSubstr("depth_unit_m")) << unit;
  camera::Intrinsics bad = k;
  bad.fx = 0;
  EXPECT_THAT(folder_error([&] { ImageFolder({dir()}, bad); }), HasSubstr("fx"));
}

TEST_F(ImageFolderTest, TheIntrinsicsFileIsRead) {
  const camera::Intrinsics k =
      load_intrinsics(intrinsics_file("# a comment\nwidth: 6\nheight: 4\nfx: 5\nfy: 5.5\ncx: 2.5\ncy: 1.5\n"));
  EXPECT_EQ(k.width, 6u);
  EXPECT_EQ(k.height, 4u);
  EXPECT_DOUBLE_EQ(k.fx, 5.0);
  EXPECT_DOUBLE_EQ(k.fy, 5.5);
  EXPECT_DOUBLE_EQ(k.cx, 2.5);
  EXPECT_DOUBLE_EQ(k.cy, 1.5);
}

TEST_F(ImageFolderTest, BadIntrinsicsNameTheFileLineFieldAndValue) {
  const auto error_of = [&](const std::string& text) {
    const auto path = intrinsics_file(text);
    return folder_error([&] { load_intrinsics(path); });
  };
  const std::string file = (dir() / "intrinsics.yaml").string();
  // fx is on line 3, cx on line 5 of intrinsics_text().
  EXPECT_THAT(error_of(intrinsics_text("0")),
              AllOf(HasSubstr(file + ":3:"), HasSubstr("field 'fx', value '0'"), HasSubstr("positive")));
  EXPECT_THAT(error_of(intrinsics_text("-5")), HasSubstr("field 'fx', value '-5'"));
  EXPECT_THAT(error_of(intrinsics_text("nan")), HasSubstr("field 'fx', value 'nan'"));
  EXPECT_THAT(error_of(intrinsics_text("five")), AllOf(HasSubstr("field 'fx', value 'five'"), HasSubstr("number")));
  EXPECT_THAT(error_of(intrinsics_text("5", "6.5")),
              AllOf(HasSubstr(file + ":5:"), HasSubstr("field 'cx', value '6.5'"), HasSubstr("inside the image")));
  EXPECT_THAT(error_of(intrinsics_text("5", "-0.6")), HasSubstr("field 'cx', value '-0.6'"));
  EXPECT_THAT(error_of("width: 6\nheight: 4\nfx: 5\nfy: 5\ncx: 2\ncy: 4\n"), HasSubstr("field 'cy', value '4'"));
  EXPECT_THAT(error_of("width: 6\nheight: 4\nfx: 5\nfy: 0\ncx: 2\ncy: 1\n"), HasSubstr("field 'fy', value '0'"));
  EXPECT_THAT(error_of("width: 0\nheight: 4\nfx: 5\nfy: 5\ncx: 2\ncy: 1\n"), HasSubstr("field 'width', value '0'"));
  EXPECT_THAT(error_of("width: 6.5\nheight: 4\nfx: 5\nfy: 5\ncx: 2\ncy: 1\n"), HasSubstr("field 'width', value '6.5'"));
  EXPECT_THAT(error_of("width: 6\nheight: 4\nfx: 5\nfy: 5\ncx: 2\n"), HasSubstr("field 'cy' is missing"));
  EXPECT_THAT(error_of(intrinsics_text() + "fz: 3\n"),
              AllOf(HasSubstr(file + ":7:"), HasSubstr("field 'fz': unknown")));
  EXPECT_THAT(error_of(intrinsics_text() + "fx: 3\n"), HasSubstr("field 'fx': given twice"));
  EXPECT_THAT(error_of("width: [6\n"), HasSubstr("not valid YAML"));
  EXPECT_THAT(error_of("- 6\n- 4\n"), HasSubstr("a map of width, height, fx, fy, cx, cy"));
  EXPECT_THAT(error_of(""), HasSubstr("a map of"));
  EXPECT_THAT(folder_error([&] { load_intrinsics(dir() / "missing.yaml"); }),
              AllOf(HasSubstr("missing.yaml"), HasSubstr("cannot open")));
}

}  // namespace
}  // namespace mitori::depth_camera
