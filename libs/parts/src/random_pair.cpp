#include "mitori/parts/random_pair.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace mitori::parts {

namespace {

constexpr double kMm = 0.001;
constexpr double kMaxBlockM = 0.12;
constexpr double kStripMarginM = 0.005;  // what catalogue.hpp promises beyond the peg's width
constexpr double kSideWallM = 0.005;     // material on the hole's other sides

// splitmix64: a portable stream (std::uniform_real_distribution differs between libraries).
class Draw {
 public:
  explicit Draw(uint64_t seed) : state_(seed ^ 0x7061727473ULL) {}  // "parts"
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  int integer(int lo, int hi) { return lo + static_cast<int>(unit() * (hi - lo + 1) * (1 - 1e-12)); }
  bool chance(double p) { return unit() < p; }

 private:
  double unit() {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  }
  uint64_t state_;
};

Section draw_section(Draw& d, std::string* kind) {
  switch (d.integer(0, 2)) {
    case 0: *kind = "a rectangular"; return rectangle(d.uniform(18, 40) * kMm, d.uniform(15, 40) * kMm);
    case 1: {
      const int sides = d.integer(3, 8);
      *kind = "a " + std::to_string(sides) + "-sided";
      return regular_polygon(sides, d.uniform(18, 34) * kMm);
    }
    default: {
      *kind = "an L-section";
      const double wx = d.uniform(24, 38), wy = d.uniform(24, 38);
      return l_section(wx * kMm, wy * kMm, d.uniform(0.35, 0.5) * std::min(wx, wy) * kMm);
    }
  }
}

// Extent of the mouth's outline (the section grown by clearance and chamfer, turned), x and y.
Eigen::Vector2d mouth_extent(const HoleSpec& hole, Eigen::Vector2d* low) {
  const auto mouth = placed(offset(hole.section, hole.clearance_m + hole.chamfer_m), hole.yaw_rad, {0, 0});
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const auto& p : mouth) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  *low = lo;
  return hi - lo;
}

}  // namespace

PairSpec random_pair(uint64_t seed) {
  Draw d(seed);
  // A draw that cannot be made into a valid pair is drawn again from the same stream, so the
  // seed still names one pair.
  for (int attempt = 0; attempt < 100; ++attempt) {
    PairSpec p;
    std::string kind;
    p.section = draw_section(d, &kind);
    p.peg_length_m = d.uniform(60, 100) * kMm;
    HoleSpec& h = p.block.hole;
    h.section = p.section;
    h.clearance_m = d.uniform(0.05, 0.5) * kMm;
    h.yaw_rad = d.chance(0.5) ? d.uniform(-45, 45) * std::numbers::pi / 180 : 0.0;
    h.chamfer_m = d.chance(0.3) ? d.uniform(1, 3) * kMm : 0.0;
    h.through = d.chance(0.2);
    const double height = d.uniform(45, 70) * kMm;
    h.depth_m = h.through ? 0 : d.uniform(25 * kMm, std::min(0.6 * p.peg_length_m, height - 10 * kMm));
    Eigen::Vector2d low;
    const Eigen::Vector2d mouth = mouth_extent(h, &low);
    const double peg_width = peg_width_m(p.section);
    const double need_x = kSideWallM + mouth.x() + peg_width + kStripMarginM + d.uniform(2, 10) * kMm;
    const double need_y = 2 * kSideWallM + mouth.y();
    const double size_x = std::max(need_x, d.uniform(80, 120) * kMm);
    const double size_y = std::max(need_y, d.uniform(80, 120) * kMm);
    if (size_x > kMaxBlockM || size_y > kMaxBlockM) continue;
    p.block.size_m = {size_x, size_y, height};
    // The mouth's -x edge kSideWallM (or more) from the block's -x edge; y anywhere it fits.
    const double room_y = size_y - need_y;
    h.centre_m = {-size_x / 2 + kSideWallM - low.x(), -size_y / 2 + kSideWallM - low.y() + d.uniform(0, room_y)};
    p.name = "random-" + std::to_string(seed);
    p.description = "A random pair (seed " + std::to_string(seed) + "): " + kind + " peg; parts nobody tuned on.";
    try {
      (void)make_peg(p);
      (void)make_block(p);
    } catch (const std::invalid_argument&) {
      continue;
    }
    if (put_down_strip_m(p.block) < peg_width + kStripMarginM) continue;
    return p;
  }
  throw std::logic_error("random_pair: no valid pair in 100 draws of seed " + std::to_string(seed));
}

}  // namespace mitori::parts
