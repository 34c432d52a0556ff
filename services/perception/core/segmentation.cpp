#include "mitori/perception/segmentation.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace mitori::perception {

std::string SegmentationConfig::problem() const {
  if (foreground_threshold_mm == 0) return "foreground_threshold_mm must be > 0";
  if (min_votes < 1 || max_votes < min_votes || max_votes > 30000) return "need 1 <= min_votes <= max_votes <= 30000";
  if (warm_up_frames < min_votes) return "warm_up_frames must be at least min_votes";
  if (min_blob_pixels < 0) return "min_blob_pixels must be >= 0";
  return "";
}

Segmenter::Segmenter(int width, int height, SegmentationConfig config)
    : width_(width), height_(height), config_(config) {
  if (width <= 0 || height <= 0 || width > 4096 || height > 4096)
    throw std::invalid_argument("segmentation: bad frame size " + std::to_string(width) + "x" + std::to_string(height));
  if (const auto why = config.problem(); !why.empty()) throw std::invalid_argument("segmentation: " + why);
  const auto n = static_cast<size_t>(width) * static_cast<size_t>(height);
  mode_depth_.assign(n, 0);
  mode_votes_.assign(n, 0);
  nearer_depth_.assign(n, 0);
  nearer_run_.assign(n, 0);
}

void Segmenter::check_size(size_t n, const char* what) const {
  if (n != static_cast<size_t>(width_) * static_cast<size_t>(height_))
    throw std::invalid_argument(std::string("segmentation: ") + what + " has " + std::to_string(n) + " pixels, not " +
                                std::to_string(width_) + "x" + std::to_string(height_));
}

void Segmenter::add_background_frame(std::span<const uint16_t> depth_mm) {
  check_size(depth_mm.size(), "background frame");
  background_frames_.emplace_back(depth_mm.begin(), depth_mm.end());
}

void Segmenter::finish_background() {
  if (background_frames_.empty()) throw std::logic_error("segmentation: no background frame was added");
  const size_t n = background_frames_.front().size();
  background_.assign(n, 0);
  std::vector<uint16_t> values;
  for (size_t i = 0; i < n; ++i) {
    values.clear();
    for (const auto& f : background_frames_)
      if (f[i] != 0) values.push_back(f[i]);
    if (values.empty()) continue;  // never a return: nothing to subtract there
    auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
    std::nth_element(values.begin(), mid, values.end());
    background_[i] = *mid;
  }
  background_frames_.clear();
  background_frames_.shrink_to_fit();
}

bool Segmenter::set_background(std::vector<uint16_t> background) {
  if (background.size() != static_cast<size_t>(width_) * static_cast<size_t>(height_)) return false;
  background_ = std::move(background);
  background_frames_.clear();
  return true;
}

namespace {

// Drops connected regions of `mask` smaller than `min_pixels`, after an opening. Only the
// rectangle `roi` can hold set pixels; it is cleaned alone (the opening and the labelling cost
// what the parts' pixels do, not the whole frame). The rectangle reaches two pixels past every
// set pixel (or the frame's border), so the opening sees what it would in the whole frame.
void clean(cv::Mat& mask, cv::Rect roi, int min_pixels) {
  if (roi.empty()) return;
  cv::Mat part = mask(roi);
  cv::morphologyEx(part, part, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  if (min_pixels <= 1) return;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(part, labels, stats, centroids, 8, CV_32S);
  std::vector<uint8_t> keep(static_cast<size_t>(n), 0);
  for (int i = 1; i < n; ++i) keep[static_cast<size_t>(i)] = stats.at<int>(i, cv::CC_STAT_AREA) >= min_pixels ? 255 : 0;
  for (int v = 0; v < part.rows; ++v) {
    uint8_t* row = part.ptr<uint8_t>(v);
    const int* label = labels.ptr<int>(v);
    for (int u = 0; u < part.cols; ++u) row[u] = keep[static_cast<size_t>(label[u])];
  }
}

// The set pixels' bounding rectangle grown by `margin`, within a width x height frame.
struct Bounds {
  int u0 = std::numeric_limits<int>::max(), v0 = std::numeric_limits<int>::max(), u1 = -1, v1 = -1;
  void add(int u, int v) {
    u0 = std::min(u0, u);
    u1 = std::max(u1, u);
    v0 = std::min(v0, v);
    v1 = std::max(v1, v);
  }
  cv::Rect rect(int margin, int width, int height) const {
    if (u1 < 0) return {};
    const int a = std::max(0, u0 - margin), b = std::max(0, v0 - margin);
    return {a, b, std::min(width - 1, u1 + margin) - a + 1, std::min(height - 1, v1 + margin) - b + 1};
  }
};

}  // namespace

SegmentationCounts Segmenter::classify(std::span<const uint16_t> depth_mm, std::span<PixelClass> out) {
  check_size(depth_mm.size(), "frame");
  check_size(out.size(), "output");
  if (background_.empty()) throw std::logic_error("segmentation: classify before the background is known");
  // The masks' buffers are kept from frame to frame (no allocation in steady state).
  environment_mask_.assign(out.size(), 0);
  grasped_mask_.assign(out.size(), 0);
  cv::Mat environment_mask(height_, width_, CV_8U, environment_mask_.data());
  cv::Mat grasped_mask(height_, width_, CV_8U, grasped_mask_.data());
  const bool warm_up = !ready();
  ++frames_;
  Bounds environment_bounds, grasped_bounds;
  const auto agree = [tolerance = config_.stable_tolerance_mm](uint16_t a, uint16_t b) {
    return std::abs(static_cast<int>(a) - static_cast<int>(b)) <= tolerance;
  };
  for (int v = 0; v < height_; ++v) {
    const size_t row = static_cast<size_t>(v) * static_cast<size_t>(width_);
    uint8_t* environment = environment_mask.ptr<uint8_t>(v);
    uint8_t* grasped = grasped_mask.ptr<uint8_t>(v);
    for (int u = 0; u < width_; ++u) {
      const size_t i = row + static_cast<size_t>(u);
      const uint16_t d = depth_mm[i];
      if (d == 0) continue;
      const uint16_t bg = background_[i];
      const bool part = bg == 0 || d + config_.foreground_threshold_mm < bg;
      if (!part) continue;
      // The mode vote: agreeing depths strengthen the pixel's surface, farther ones wear it
      // down (what stood there has gone), a nearer one replaces it only after holding the pixel
      // as long (see the header).
      uint16_t& mode = mode_depth_[i];
      int16_t& votes = mode_votes_[i];
      int16_t& nearer_run = nearer_run_[i];
      const bool at_mode_before = votes > 0 && agree(d, mode);
      const bool nearer_than_mode = votes > 0 && !at_mode_before && d < mode;
      if (!nearer_than_mode) nearer_run = 0;  // a run of the nearer depth is broken by anything else
      if (at_mode_before) {
        if (votes < config_.max_votes) ++votes;
      } else if (nearer_than_mode) {
        uint16_t& nearer = nearer_depth_[i];
        if (nearer_run > 0 && agree(d, nearer)) {
          if (nearer_run < config_.max_votes) ++nearer_run;
        } else {
          nearer = d;
          nearer_run = 1;
        }
        if (nearer_run >= votes) {
          mode = nearer;
          votes = nearer_run;
          nearer_run = 0;
        }
      } else if (votes > 0) {
        --votes;
      } else {
        mode = d;
        votes = 1;
      }
      const bool trusted = votes >= config_.min_votes;
      const bool at_mode = agree(d, mode);
      if (warm_up || (trusted && at_mode)) {
        environment[u] = 255;
        environment_bounds.add(u, v);
      } else if (!trusted || d + config_.nearer_margin_mm < mode) {
        grasped[u] = 255;
        grasped_bounds.add(u, v);
      }
    }
  }
  clean(environment_mask, environment_bounds.rect(2, width_, height_), config_.min_blob_pixels);
  clean(grasped_mask, grasped_bounds.rect(2, width_, height_), config_.min_blob_pixels);
  SegmentationCounts counts;
  for (int v = 0; v < height_; ++v) {
    const size_t row = static_cast<size_t>(v) * static_cast<size_t>(width_);
    const uint8_t* environment = environment_mask.ptr<uint8_t>(v);
    const uint8_t* grasped = grasped_mask.ptr<uint8_t>(v);
    for (int u = 0; u < width_; ++u) {
      const size_t i = row + static_cast<size_t>(u);
      if (grasped[u] != 0) {
        out[i] = PixelClass::kGrasped;
        ++counts.grasped;
      } else if (environment[u] != 0) {
        out[i] = PixelClass::kEnvironment;
        ++counts.environment;
      } else if (depth_mm[i] == 0) {
        out[i] = PixelClass::kInvalid;
        ++counts.invalid;
      } else {
        out[i] = PixelClass::kBackground;
      }
    }
  }
  return counts;
}

}  // namespace mitori::perception
