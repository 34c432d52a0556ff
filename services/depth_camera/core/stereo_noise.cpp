#include "mitori/depth_camera/stereo_noise.hpp"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mitori::depth_camera {

namespace {

bool positive(double x) { return std::isfinite(x) && x > 0; }

}  // namespace

std::string StereoNoiseConfig::problem() const {
  std::ostringstream why;
  if (!positive(baseline_m)) {
    why << "baseline_m = " << baseline_m << " must be finite and positive";
  } else if (!std::isfinite(sigma_at_1m_m) || sigma_at_1m_m < 0) {
    why << "sigma_at_1m_m = " << sigma_at_1m_m << " must be finite and >= 0";
  } else if (disparity_subpixel < 0) {
    why << "disparity_subpixel = " << disparity_subpixel << " must be >= 0 (0: no quantisation)";
  } else if (!positive(edge_threshold_m)) {
    why << "edge_threshold_m = " << edge_threshold_m << " must be finite and positive";
  } else if (edge_width_px < 0 || edge_width_px > 64) {
    why << "edge_width_px = " << edge_width_px << " must be in [0, 64] (0: no edge invalidation)";
  } else if (!positive(min_valid_m) || !positive(max_valid_m) || !(min_valid_m < max_valid_m)) {
    why << "valid range [" << min_valid_m << ", " << max_valid_m << "] m must satisfy 0 < min_valid_m < max_valid_m";
  } else if (max_valid_m > 65.535) {
    why << "max_valid_m = " << max_valid_m << " does not fit 16-bit millimetres (<= 65.535)";
  }
  return why.str();
}

StereoNoise::StereoNoise(const camera::Intrinsics& intrinsics, const StereoNoiseConfig& config, uint64_t seed)
    : intrinsics_(intrinsics), config_(config), rng_(seed) {
  if (const auto why = intrinsics.problem(); !why.empty())
    throw std::invalid_argument("stereo noise: intrinsics: " + why);
  if (const auto why = config.problem(); !why.empty()) throw std::invalid_argument("stereo noise: " + why);
  focal_baseline_ = intrinsics_.fx * config_.baseline_m;
  sigma_disparity_ = config_.sigma_at_1m_m * focal_baseline_;
}

void StereoNoise::reseed(uint64_t seed) {
  rng_.seed(seed);
  have_spare_ = false;
}

double StereoNoise::depth_step_m(double z_m) const {
  if (config_.disparity_subpixel == 0) return 0;
  return z_m * z_m / (focal_baseline_ * config_.disparity_subpixel);
}

// Marsaglia's polar method on the 53-bit uniforms of mt19937_64 (fully specified by the
// standard), so a seed gives the same frames with every standard library, which
// std::normal_distribution does not promise. Two normals per accepted pair, no trigonometry.
double StereoNoise::normal() {
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  constexpr double kScale = 2.0 / 9007199254740992.0;  // 2 / 2^53
  double x = 0, y = 0, r2 = 0;
  do {
    x = static_cast<double>(rng_() >> 11) * kScale - 1.0;  // [-1, 1)
    y = static_cast<double>(rng_() >> 11) * kScale - 1.0;
    r2 = x * x + y * y;
  } while (r2 >= 1.0 || r2 == 0.0);
  const double f = std::sqrt(-2.0 * std::log(r2) / r2);
  spare_ = y * f;
  have_spare_ = true;
  return x * f;
}

void StereoNoise::check_sizes(size_t in, size_t out) const {
  const size_t n = intrinsics_.pixel_count();
  if (in != n || out != n)
    throw std::invalid_argument("stereo noise: buffers hold " + std::to_string(in) + " and " + std::to_string(out) +
                                " values, the image has " + std::to_string(n));
}

void StereoNoise::mark_edges(std::span<const float> true_m) {
  const size_t w = intrinsics_.width;
  const size_t h = intrinsics_.height;
  edge_.assign(w * h, 0);
  const int width_px = config_.edge_width_px;
  if (width_px == 0) return;
  const float threshold = static_cast<float>(config_.edge_threshold_m);
  // A pixel is on an edge if one of its 8 neighbours has no return or differs by more than
  // the threshold. Each unordered neighbour pair is looked at once (right, down, both diagonals
  // down) and marks both ends.
  auto jump = [&](size_t i, size_t j) {
    const float a = true_m[i];
    const float b = true_m[j];
    return (a > 0) != (b > 0) || (a > 0 && std::abs(a - b) > threshold);
  };
  for (size_t v = 0; v < h; ++v) {
    for (size_t u = 0; u < w; ++u) {
      const size_t i = v * w + u;
      auto mark = [&](size_t j) {
        if (jump(i, j)) {
          edge_[i] = 1;
          edge_[j] = 1;
        }
      };
      if (u + 1 < w) mark(i + 1);
      if (v + 1 < h) {
        mark(i + w);
        if (u + 1 < w) mark(i + w + 1);
        if (u > 0) mark(i + w - 1);
      }
    }
  }
  if (width_px == 1) return;
  // Dilate by width_px - 1 (a square window: separable, rows then columns).
  const size_t r = static_cast<size_t>(width_px - 1);
  dilated_.assign(w * h, 0);
  for (size_t v = 0; v < h; ++v) {
    for (size_t u = 0; u < w; ++u) {
      if (!edge_[v * w + u]) continue;
      const size_t lo = u >= r ? u - r : 0;
      const size_t hi = std::min(w - 1, u + r);
      std::fill(dilated_.begin() + static_cast<std::ptrdiff_t>(v * w + lo),
                dilated_.begin() + static_cast<std::ptrdiff_t>(v * w + hi + 1), uint8_t{1});
    }
  }
  std::fill(edge_.begin(), edge_.end(), uint8_t{0});
  for (size_t v = 0; v < h; ++v) {
    const size_t lo = v >= r ? v - r : 0;
    const size_t hi = std::min(h - 1, v + r);
    for (size_t u = 0; u < w; ++u) {
      if (!dilated_[v * w + u]) continue;
      for (size_t vv = lo; vv <= hi; ++vv) edge_[vv * w + u] = 1;
    }
  }
}

// Steps 1-4 and 6 for one pixel off an edge: the measured depth, or 0.
double StereoNoise::measure(float true_z) {
  const double z = true_z;
  if (!(z > 0) || !std::isfinite(z)) return 0;
  const double fb = focal_baseline_;
  double d = fb / z;
  if (sigma_disparity_ > 0) d += sigma_disparity_ * normal();
  if (!(d > 0)) return 0;
  if (config_.disparity_subpixel > 0) {
    // d > 0: truncating d * s + 0.5 rounds to nearest, without a libm call.
    const double steps = static_cast<double>(config_.disparity_subpixel);
    d = static_cast<double>(static_cast<int64_t>(d * steps + 0.5)) / steps;
    if (!(d > 0)) return 0;
  }
  const double z_measured = fb / d;
  return z_measured >= config_.min_valid_m && z_measured <= config_.max_valid_m ? z_measured : 0.0;
}

void StereoNoise::apply(std::span<const float> true_m, std::span<float> measured_m) {
  check_sizes(true_m.size(), measured_m.size());
  mark_edges(true_m);  // before writing: measured_m may alias true_m
  for (size_t i = 0; i < true_m.size(); ++i) {
    measured_m[i] = edge_[i] ? 0.0f : static_cast<float>(measure(true_m[i]));
  }
}

void StereoNoise::apply(std::span<const float> true_m, std::span<uint16_t> measured_mm) {
  check_sizes(true_m.size(), measured_mm.size());
  mark_edges(true_m);
  for (size_t i = 0; i < true_m.size(); ++i) {
    // Rounded to the float's millimetres, as apply() into metres and a conversion would give.
    // In range (<= 65.535 m by the config check), so the value fits.
    const float z = edge_[i] ? 0.0f : static_cast<float>(measure(true_m[i]));
    measured_mm[i] = static_cast<uint16_t>(static_cast<double>(z) * 1000.0 + 0.5);
  }
}

}  // namespace mitori::depth_camera
