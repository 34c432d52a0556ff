#include "mitori/perception/segmentation.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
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

// Drops connected regions of `mask` smaller than `min_pixels`, after an opening.
void clean(cv::Mat& mask, int min_pixels) {
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  if (min_pixels <= 1) return;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<uint8_t> keep(static_cast<size_t>(n), 0);
  for (int i = 1; i < n; ++i) keep[static_cast<size_t>(i)] = stats.at<int>(i, cv::CC_STAT_AREA) >= min_pixels ? 255 : 0;
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) mask.at<uint8_t>(v, u) = keep[static_cast<size_t>(labels.at<int>(v, u))];
}

}  // namespace

SegmentationCounts Segmenter::classify(std::span<const uint16_t> depth_mm, std::span<PixelClass> out) {
  check_size(depth_mm.size(), "frame");
  check_size(out.size(), "output");
  if (background_.empty()) throw std::logic_error("segmentation: classify before the background is known");
  cv::Mat environment(height_, width_, CV_8U, cv::Scalar(0));
  cv::Mat grasped(height_, width_, CV_8U, cv::Scalar(0));
  std::vector<bool> invalid(out.size(), false);
  const bool warm_up = !ready();
  ++frames_;
  for (size_t i = 0; i < depth_mm.size(); ++i) {
    const uint16_t d = depth_mm[i];
    if (d == 0) {
      invalid[i] = true;
      continue;
    }
    const uint16_t bg = background_[i];
    const bool part = bg == 0 || d + config_.foreground_threshold_mm < bg;
    if (!part) continue;
    // The mode vote: agreeing depths strengthen the pixel's surface, others wear it down.
    uint16_t& mode = mode_depth_[i];
    int16_t& votes = mode_votes_[i];
    if (votes > 0 && std::abs(static_cast<int>(d) - static_cast<int>(mode)) <= config_.stable_tolerance_mm) {
      if (votes < config_.max_votes) ++votes;
    } else if (votes > 0) {
      --votes;
    } else {
      mode = d;
      votes = 1;
    }
    const bool trusted = votes >= config_.min_votes;
    const auto v = static_cast<int>(i / static_cast<size_t>(width_));
    const auto u = static_cast<int>(i % static_cast<size_t>(width_));
    const bool at_mode = std::abs(static_cast<int>(d) - static_cast<int>(mode)) <= config_.stable_tolerance_mm;
    if (warm_up || (trusted && at_mode))
      environment.at<uint8_t>(v, u) = 255;
    else if (!trusted || d + config_.nearer_margin_mm < mode)
      grasped.at<uint8_t>(v, u) = 255;
  }
  clean(environment, config_.min_blob_pixels);
  clean(grasped, config_.min_blob_pixels);
  SegmentationCounts counts;
  for (size_t i = 0; i < out.size(); ++i) {
    const auto v = static_cast<int>(i / static_cast<size_t>(width_));
    const auto u = static_cast<int>(i % static_cast<size_t>(width_));
    if (grasped.at<uint8_t>(v, u) != 0) {
      out[i] = PixelClass::kGrasped;
      ++counts.grasped;
    } else if (environment.at<uint8_t>(v, u) != 0) {
      out[i] = PixelClass::kEnvironment;
      ++counts.environment;
    } else if (invalid[i]) {
      out[i] = PixelClass::kInvalid;
      ++counts.invalid;
    } else {
      out[i] = PixelClass::kBackground;
    }
  }
  return counts;
}

}  // namespace mitori::perception
