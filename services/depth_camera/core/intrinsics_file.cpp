// load_intrinsics (image_folder.hpp): the camera's intrinsics file, read with yaml-cpp.
#include "mitori/depth_camera/image_folder.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <system_error>

namespace mitori::depth_camera {

namespace {

constexpr std::array<const char*, 6> kKeys{"width", "height", "fx", "fy", "cx", "cy"};

std::string text_of(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string known_keys() {
  std::string text;
  for (const char* key : kKeys) text += (text.empty() ? "" : ", ") + std::string(key);
  return text;
}

class IntrinsicsFile {
 public:
  IntrinsicsFile(const std::filesystem::path& file, const YAML::Node& root) : file_(file.string()) {
    if (!root.IsMap()) fail_at(root, "an intrinsics file is a map of " + known_keys());
    for (const auto& kv : root) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
      if (std::find_if(kKeys.begin(), kKeys.end(), [&](const char* k) { return key == k; }) == kKeys.end())
        fail_at(kv.first, "field '" + key + "': unknown field (known: " + known_keys() + ")");
      if (values_.contains(key)) fail_at(kv.first, "field '" + key + "': given twice");
      values_.emplace(key, kv.second);
    }
  }

  uint32_t size(const std::string& key) const {
    const std::string text = scalar(key);
    long long v = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (error != std::errc() || end != text.data() + text.size() || text.empty())
      fail(key, "expected a whole number of pixels");
    if (v < 1 || v > 65535) fail(key, "must be between 1 and 65535");
    return static_cast<uint32_t>(v);
  }

  double number(const std::string& key) const {
    const std::string text = scalar(key);
    double v = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (error != std::errc() || end != text.data() + text.size() || text.empty()) fail(key, "expected a number");
    return v;
  }

  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    const YAML::Node& n = values_.at(key);
    fail_at(n, "field '" + key + "', value '" + (n.IsScalar() ? n.Scalar() : "") + "': " + why);
  }

 private:
  std::string scalar(const std::string& key) const {
    const auto it = values_.find(key);
    if (it == values_.end()) throw FolderError(file_ + ": field '" + key + "' is missing");
    if (!it->second.IsScalar()) fail(key, "expected a single value");
    return it->second.Scalar();
  }

  [[noreturn]] void fail_at(const YAML::Node& n, const std::string& why) const {
    std::string where = file_;
    if (n.IsDefined() && n.Mark().line >= 0) where += ":" + std::to_string(n.Mark().line + 1);
    throw FolderError(where + ": " + why);
  }

  std::string file_;
  std::map<std::string, YAML::Node> values_;
};

}  // namespace

camera::Intrinsics load_intrinsics(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw FolderError(file.string() + ": cannot open the intrinsics file");
  std::ostringstream text;
  text << in.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw FolderError(file.string() + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  const IntrinsicsFile f(file, root);
  camera::Intrinsics k;
  k.width = f.size("width");
  k.height = f.size("height");
  k.fx = f.number("fx");
  k.fy = f.number("fy");
  k.cx = f.number("cx");
  k.cy = f.number("cy");
  if (!std::isfinite(k.fx) || !(k.fx > 0)) f.fail("fx", "must be finite and positive");
  if (!std::isfinite(k.fy) || !(k.fy > 0)) f.fail("fy", "must be finite and positive");
  // The image covers [-0.5, width - 0.5] x [-0.5, height - 0.5] (camera.hpp).
  const auto outside = [](double c, uint32_t size) { return !std::isfinite(c) || c < -0.5 || c > size - 0.5; };
  if (outside(k.cx, k.width))
    f.fail("cx",
           "must lie inside the image, -0.5 to " + text_of(k.width - 0.5) + " (width " + std::to_string(k.width) + ")");
  if (outside(k.cy, k.height))
    f.fail("cy", "must lie inside the image, -0.5 to " + text_of(k.height - 0.5) + " (height " +
                     std::to_string(k.height) + ")");
  // The checks above are camera::Intrinsics::problem()'s, field by field; a rule added there applies here.
  if (const auto why = k.problem(); !why.empty()) throw FolderError(file.string() + ": " + why);
  return k;
}

}  // namespace mitori::depth_camera
