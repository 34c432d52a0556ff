// Playback of a real depth sensor's captures: a folder of 16-bit single-channel PNG images, one
// frame a file, played in the order of their names, and the camera's intrinsics file (YAML:
// width, height, fx, fy, cx, cy; camera.hpp has the pixel conventions). Pure: no DDS, no
// clock, no logging; OpenCV (imgcodecs) and yaml-cpp only inside the .cpp files, so including
// this header costs nothing.
//
// Errors:
//  - setup (a folder that is not there or holds no *.png, a bad intrinsics file or unit):
//    FolderError, naming the file or folder, the field and the value;
//  - steady state (an image that cannot be read, is not 16-bit single-channel or has another
//    size than the intrinsics): next() reports it with the file and what was wrong, counts it
//    and moves on to the following image.
#pragma once

#include "mitori/camera/pinhole.hpp"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace mitori::depth_camera {

class FolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads an intrinsics file: a YAML map of exactly the keys width, height (pixels, whole
// numbers 1 to 65535), fx, fy (focal lengths, pixels) and cx, cy (principal point, pixels).
// Throws FolderError "<file>:<line>: field 'fx', value '-3': must be finite and positive" for
// an unreadable file, invalid YAML, a missing, unknown or repeated key, a value that is not a
// number, a zero/negative/NaN/infinite focal length or a principal point outside the image.
camera::Intrinsics load_intrinsics(const std::filesystem::path& file);

// The folder's *.png files (regular files, the extension in lower case), sorted by name.
// Throws FolderError if the folder is not a directory or holds no *.png file.
std::vector<std::filesystem::path> list_images(const std::filesystem::path& folder);

struct ImageFolderConfig {
  std::filesystem::path folder;
  double depth_unit_m = 0.001;  // metres per count of the images (0.001: millimetres)
  bool loop = false;            // after the last image, start again with the first

  // Empty if usable; otherwise why not (depth_unit_m must be finite and positive).
  std::string problem() const;
};

// What one step of playback did.
struct FolderStep {
  enum class Kind {
    kFrame,     // an image was read into the caller's buffer
    kSkipped,   // an image was unusable (problem says why); the buffer holds garbage
    kFinished,  // the last image was played and loop is off: nothing more comes
  };
  Kind kind = Kind::kFinished;
  std::filesystem::path file;  // the image read or skipped; empty when finished
  std::string problem;         // why it was skipped
};

class ImageFolder {
 public:
  // The unit of DepthFrame.depth and of next()'s output: millimetres.
  static constexpr double kFrameUnitM = 0.001;

  // Lists the folder's images (list_images). Throws FolderError if the config or the
  // intrinsics have a problem or list_images does. The images are read only when played.
  ImageFolder(ImageFolderConfig config, const camera::Intrinsics& intrinsics);

  // Reads the next image into depth_mm (pixel_count() values, row-major, millimetres; 0 = no
  // measurement): each count becomes round(count * depth_unit_m / 0.001) mm, and a depth
  // beyond 65535 mm becomes 0, as in DepthRenderer::render_mm. An unusable image is skipped
  // (kSkipped, counted in skipped()); it still takes its turn, so the frames that follow keep
  // their place in the recording. Throws std::invalid_argument if depth_mm has the wrong size.
  [[nodiscard]] FolderStep next(std::span<uint16_t> depth_mm);

  const std::vector<std::filesystem::path>& files() const { return files_; }
  const camera::Intrinsics& intrinsics() const { return intrinsics_; }
  const ImageFolderConfig& config() const { return config_; }
  size_t pixel_count() const { return intrinsics_.pixel_count(); }
  bool finished() const { return finished_; }
  uint64_t frames_read() const { return frames_read_; }
  uint64_t skipped() const { return skipped_; }
  uint64_t completed_passes() const { return passes_; }  // times the last image was played

  // The depth in millimetres of one count of the images (the conversion table of next()).
  uint16_t to_mm(uint16_t count) const { return to_mm_[count]; }

 private:
  // Reads one image into depth_mm; what was wrong with it, or empty if it was read.
  std::string read(const std::filesystem::path& file, std::span<uint16_t> depth_mm) const;

  ImageFolderConfig config_;
  camera::Intrinsics intrinsics_;
  std::vector<std::filesystem::path> files_;
  std::vector<uint16_t> to_mm_;  // 65536 entries: count -> mm
  size_t next_index_ = 0;
  bool finished_ = false;
  uint64_t frames_read_ = 0;
  uint64_t skipped_ = 0;
  uint64_t passes_ = 0;
};

}  // namespace mitori::depth_camera
