// load_intrinsics (image_folder.hpp): a recording's intrinsics file, read by the cell's one
// reader of intrinsics (the calibration file's are read the same way).
#include "mitori/cell/calibration.hpp"
#include "mitori/depth_camera/image_folder.hpp"

namespace mitori::depth_camera {

camera::Intrinsics load_intrinsics(const std::filesystem::path& file) {
  try {
    return cell::load_intrinsics(file);
  } catch (const cell::FileError& e) {
    throw FolderError(e.what());
  }
}

}  // namespace mitori::depth_camera
