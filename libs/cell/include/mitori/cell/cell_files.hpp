// The lab cell's shared files: the camera calibration and the cell geometry, one file each,
// read by every service that needs them (deploy/config/calibration.yaml and cell.yaml ship the
// thesis cell's). Pure: no DDS, no clock.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace mitori::cell {

// A file that cannot be used: "<file>:<line>: field 'intrinsics.fx', value '-3': must be ...".
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr const char* kCalibrationFile = "calibration.yaml";
inline constexpr const char* kCellFile = "cell.yaml";

// A file the install ships with the service configs (<prefix>/share/mitori/deploy/config/<name>
// of the installed tree this executable runs from, else the source tree's deploy/config/<name>):
// what a service reads when its config names no file of the lab's own.
std::filesystem::path shipped_config(const std::string& name);

// The file a service's config names (`value` of its key `calibration` or `cell`), relative to
// the config file's folder; the shipped `shipped_name` when the config names none (`value`
// empty). Lexically normalised, so two services naming one file get the same path.
std::filesystem::path configured_file(const std::string& value, const std::filesystem::path& config_file,
                                      const std::string& shipped_name);

}  // namespace mitori::cell
