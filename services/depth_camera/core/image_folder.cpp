// ImageFolder (image_folder.hpp): the only file of the depth camera that includes OpenCV.
#include "mitori/depth_camera/image_folder.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <system_error>

namespace mitori::depth_camera {

std::string ImageFolderConfig::problem() const {
  if (std::isfinite(depth_unit_m) && depth_unit_m > 0) return {};
  std::ostringstream why;
  why << "depth_unit_m = " << depth_unit_m << " must be finite and positive";
  return why.str();
}

std::vector<std::filesystem::path> list_images(const std::filesystem::path& folder) {
  const std::string where = "folder '" + folder.string() + "'";
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec))
    throw FolderError(where + ": " + (std::filesystem::exists(folder, ec) ? "not a directory" : "no such directory"));
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec))
    if (entry.path().extension() == ".png" && entry.is_regular_file(ec)) files.push_back(entry.path());
  if (ec) throw FolderError(where + ": cannot be listed: " + ec.message());
  if (files.empty()) throw FolderError(where + ": holds no *.png images");
  std::sort(files.begin(), files.end(),
            [](const auto& a, const auto& b) { return a.filename().string() < b.filename().string(); });
  return files;
}

ImageFolder::ImageFolder(ImageFolderConfig config, const camera::Intrinsics& intrinsics)
    : config_(std::move(config)), intrinsics_(intrinsics), to_mm_(65536) {
  if (const auto why = config_.problem(); !why.empty()) throw FolderError("image folder: " + why);
  if (const auto why = intrinsics_.problem(); !why.empty()) throw FolderError("image folder intrinsics: " + why);
  files_ = list_images(config_.folder);
  // One count is depth_unit_m; the frame's unit is kFrameUnitM.
  const double mm_per_count = config_.depth_unit_m / kFrameUnitM;
  for (size_t count = 0; count < to_mm_.size(); ++count) {
    const double mm = std::round(static_cast<double>(count) * mm_per_count);
    to_mm_[count] = mm <= 65535.0 ? static_cast<uint16_t>(mm) : uint16_t{0};
  }
}

std::string ImageFolder::read(const std::filesystem::path& file, std::span<uint16_t> depth_mm) const {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return "is gone (removed after the folder was listed)";
  cv::Mat image;
  try {
    // ANYCOLOR as well as ANYDEPTH: without it a 16-bit colour image would be averaged to grey
    // and pass as depth.
    image = cv::imread(file.string(), cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  } catch (const cv::Exception& e) {
    return std::string("cannot be read: ") + e.what();
  }
  if (image.empty()) return "cannot be read as an image (missing, not a PNG or damaged)";
  if (image.type() != CV_16UC1)
    return "is " + cv::typeToString(image.type()) + ", expected 16-bit single-channel (CV_16UC1)";
  if (static_cast<uint32_t>(image.cols) != intrinsics_.width || static_cast<uint32_t>(image.rows) != intrinsics_.height)
    return "is " + std::to_string(image.cols) + " x " + std::to_string(image.rows) + ", the intrinsics say " +
           std::to_string(intrinsics_.width) + " x " + std::to_string(intrinsics_.height);
  const size_t width = intrinsics_.width;
  for (int v = 0; v < image.rows; ++v) {
    const uint16_t* row = image.ptr<uint16_t>(v);
    uint16_t* out = depth_mm.data() + static_cast<size_t>(v) * width;
    for (size_t u = 0; u < width; ++u) out[u] = to_mm_[row[u]];
  }
  return {};
}

FolderStep ImageFolder::next(std::span<uint16_t> depth_mm) {
  if (depth_mm.size() != pixel_count())
    throw std::invalid_argument("ImageFolder::next: buffer of " + std::to_string(depth_mm.size()) + " values for " +
                                std::to_string(pixel_count()) + " pixels");
  if (finished_) return {};
  FolderStep step;
  step.file = files_[next_index_];
  step.problem = read(step.file, depth_mm);
  if (step.problem.empty()) {
    step.kind = FolderStep::Kind::kFrame;
    ++frames_read_;
  } else {
    step.kind = FolderStep::Kind::kSkipped;
    ++skipped_;
  }
  if (++next_index_ == files_.size()) {
    next_index_ = 0;
    ++passes_;
    finished_ = !config_.loop;
  }
  return step;
}

}  // namespace mitori::depth_camera
