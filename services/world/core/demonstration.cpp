#include "mitori/world/demonstration.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace mitori::world {

namespace {

using V = Eigen::Vector3d;
using Q = Eigen::Quaterniond;

// Tremor channels.
constexpr size_t kPegX = 0;        // 0..2 the peg's translation (block frame)
constexpr size_t kPegRotX = 3;     // 3..5 its rotation (block-frame axes through its origin)
constexpr size_t kTimeJitter = 6;  // along the motion
constexpr size_t kHandX = 7;       // 7..9, 10..12 the hand's own, after the release
constexpr size_t kHandRotX = 10;
constexpr size_t kChannels = 13;

// The peg is kept this far (m) from the edges of the strip it is put down on and above the top
// face while carried: well above the contact tolerance (0.1 mm), so no contact is made early.
constexpr double kFitMarginM = 0.3e-3;

// Blind, the person slides the peg towards where the hole is without stopping over it: it drops
// in the moment it is over it, and the far wall stops the slide. The slide plays its
// minimum-jerk profile up to this part of it (at 77 % of the profile's peak speed), the drop
// from 1 minus it on. Slowing to a stop over the hole, and down from rest, would hold it there
// aligned, free, for a moment a camera sees: the aligned way's state.
constexpr double kBlindMoveAtSpeed = 0.8;

// Minimum jerk: 0 -> 1 with zero velocity and acceleration at both ends.
double min_jerk(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10 - x * (15 - 6 * x));
}

// A tremor envelope falling from 1 to 0 over [t0, t1], twice continuously differentiable.
double fade_out(double t, double t0, double t1) { return 1 - min_jerk((t - t0) / (t1 - t0)); }

Eigen::Matrix3d rotation_vector(const V& r) {
  const double angle = r.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, r / angle).toRotationMatrix();
}

Eigen::Isometry3d isometry(const V& p, const Eigen::Matrix3d& r) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = p;
  return t;
}

bool finite(const V& v) { return v.allFinite(); }

std::string vec(const V& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

std::string num(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

struct Field {
  const char* name;
  double DemonstrationTiming::*member;
};
constexpr std::array<Field, 16> kTimingFields{{
    {"hold_start_s", &DemonstrationTiming::hold_start_s},
    {"carry_s", &DemonstrationTiming::carry_s},
    {"hover_s", &DemonstrationTiming::hover_s},
    {"put_down_s", &DemonstrationTiming::put_down_s},
    {"settle_s", &DemonstrationTiming::settle_s},
    {"slide_lateral_s", &DemonstrationTiming::slide_lateral_s},
    {"line_up_s", &DemonstrationTiming::line_up_s},
    {"slide_to_hole_s", &DemonstrationTiming::slide_to_hole_s},
    {"mouth_s", &DemonstrationTiming::mouth_s},
    {"insert_s", &DemonstrationTiming::insert_s},
    {"insert_pause_s", &DemonstrationTiming::insert_pause_s},
    {"push_s", &DemonstrationTiming::push_s},
    {"hold_bottom_s", &DemonstrationTiming::hold_bottom_s},
    {"open_s", &DemonstrationTiming::open_s},
    {"withdraw_s", &DemonstrationTiming::withdraw_s},
    {"hold_end_s", &DemonstrationTiming::hold_end_s},
}};

}  // namespace

std::string_view to_string(Phase p) {
  switch (p) {
    case Phase::kApproach: return "approach";
    case Phase::kPutDown: return "put_down";
    case Phase::kSlide: return "slide";
    case Phase::kTurn: return "turn";
    case Phase::kInsert: return "insert";
    case Phase::kPush: return "push";
    case Phase::kRelease: return "release";
  }
  return "?";
}

std::string_view to_string(Way w) {
  switch (w) {
    case Way::kAligned: return "aligned";
    case Way::kBlind: return "blind";
    case Way::kTilted: return "tilted";
  }
  return "?";
}

Way parse_way(std::string_view name) {
  std::string names;
  for (const Way w : kWays) {
    if (to_string(w) == name) return w;
    names += (names.empty() ? "" : ", ") + std::string(to_string(w));
  }
  throw std::invalid_argument("way of demonstrating '" + std::string(name) + "': not one of " + names);
}

std::string DemonstrationConfig::problem() const {
  auto bad = [](const std::string& field, const std::string& value, const std::string& need) {
    return field + " = " + value + ": " + need;
  };
  for (const auto& f : kTimingFields) {
    const double d = timing.*(f.member);
    if (!(d > 0) || !std::isfinite(d))
      return bad(std::string("timing.") + f.name, num(d), "must be a finite duration > 0");
  }
  if (!(timing.turn_s > 0) || !std::isfinite(timing.turn_s))
    return bad("timing.turn_s", num(timing.turn_s), "must be a finite duration > 0");
  if (!(tilt_variation_rad >= 0 && tilt_rad - tilt_variation_rad > 0.01 && tilt_rad + tilt_variation_rad <= 0.5))
    return bad("tilt_rad", num(tilt_rad) + " +- " + num(tilt_variation_rad),
               "must stay within [0.01, 0.5] rad with its variation (>= 0): a tilt the camera sees");
  if (!(timing_variation >= 0 && timing_variation <= 0.5))
    return bad("timing_variation", num(timing_variation), "must be in [0, 0.5]");
  if (!finite(block_position_m)) return bad("block_position_m", vec(block_position_m), "must be finite");
  if (!std::isfinite(block_yaw_rad)) return bad("block_yaw_rad", num(block_yaw_rad), "must be finite");
  if (!finite(start_offset_m)) return bad("start_offset_m", vec(start_offset_m), "must be finite");
  if (!std::isfinite(start_yaw_rad)) return bad("start_yaw_rad", num(start_yaw_rad), "must be finite");
  const std::pair<const char*, double> non_negative[] = {
      {"start_position_variation_m", start_position_variation_m},
      {"start_yaw_variation_rad", start_yaw_variation_rad},
      {"carry_bow_max_m", carry_bow_max_m},
      {"carry_lift_max_m", carry_lift_max_m},
      {"set_down_lateral_range_m", set_down_lateral_range_m},
      {"set_down_along_range_m", set_down_along_range_m},
      {"set_down_yaw_range_rad", set_down_yaw_range_rad},
      {"tremor_peak_m", tremor_peak_m},
      {"tremor_rotation_peak_rad", tremor_rotation_peak_rad},
      {"tremor_time_jitter_s", tremor_time_jitter_s},
  };
  for (const auto& [name, value] : non_negative)
    if (!(value >= 0) || !std::isfinite(value)) return bad(name, num(value), "must be finite and >= 0");
  if (!(start_tilt_rad >= 0 && start_tilt_rad <= 0.5))
    return bad("start_tilt_rad", num(start_tilt_rad), "must be in [0, 0.5]");
  if (!(hover_height_m > 0) || !std::isfinite(hover_height_m))
    return bad("hover_height_m", num(hover_height_m), "must be finite and > 0");
  if (!(insert_depth_fraction > 0 && insert_depth_fraction < 1))
    return bad("insert_depth_fraction", num(insert_depth_fraction), "must be in (0, 1)");
  if (!(tremor_min_hz > 0) || !std::isfinite(tremor_min_hz))
    return bad("tremor_min_hz", num(tremor_min_hz), "must be finite and > 0");
  if (!(tremor_max_hz >= tremor_min_hz) || !std::isfinite(tremor_max_hz))
    return bad("tremor_max_hz", num(tremor_max_hz), "must be finite and >= tremor_min_hz (" + num(tremor_min_hz) + ")");
  // The along-path tremor runs the clock at 1 + d(jitter)/dt >= 1 - 2 pi f_max jitter: keep
  // it well away from 0 so the motion never stops or reverses.
  if (2 * std::numbers::pi * tremor_max_hz * tremor_time_jitter_s > 0.5)
    return bad("tremor_time_jitter_s", num(tremor_time_jitter_s),
               "must be <= 0.5 / (2 pi tremor_max_hz) = " + num(0.5 / (2 * std::numbers::pi * tremor_max_hz)) +
                   " s, or the motion along the path could reverse");
  if (!finite(hand_box_size_m) || !(hand_box_size_m.minCoeff() > 0))
    return bad("hand_box_size_m", vec(hand_box_size_m), "must be finite and > 0 on every axis");
  if (!(grip_height_m > 0) || !std::isfinite(grip_height_m))
    return bad("grip_height_m", num(grip_height_m), "must be finite and > 0");
  if (!finite(withdraw_m) || !(withdraw_m.z() > 0))
    return bad("withdraw_m", vec(withdraw_m), "must be finite and go up (z > 0): the hand leaves upwards");
  return "";
}

DemonstrationConfig DemonstrationConfig::for_parts(const PairGeometry& g) const {
  using R = ReferenceParts;
  DemonstrationConfig c = *this;
  c.scale_to_parts = false;
  // Ratios to the reference parts: exactly 1 for the shipped pair, whose values are then kept.
  const double wide = std::max(g.peg_half_x_m, g.peg_half_y_m) * 2 / R::kPegWidthM;
  const double along_x = g.peg_half_x_m * 2 / R::kPegWidthM;
  const double along_y = g.peg_half_y_m * 2 / R::kPegWidthM;
  const double longer = g.peg_length_m / R::kPegLengthM;
  c.start_offset_m += V(g.block_max_m.x() - R::kBlockHalfM, g.block_max_m.y() - R::kBlockHalfM,
                        (g.top_z_m() - R::kTopZM) + (g.peg_length_m - R::kPegLengthM));
  c.hover_height_m *= wide;
  c.set_down_lateral_range_m *= wide;
  c.hand_box_size_m = V(hand_box_size_m.x() * along_x, hand_box_size_m.y() * along_y, hand_box_size_m.z() * wide);
  // The fingers' box, the peg at the bottom, as far above the top face as on the reference parts.
  c.grip_height_m *= longer;
  const double reference_gap = grip_height_m - hand_box_size_m.z() / 2 - R::kHoleDepthM;
  const double needed = g.hole_depth_m() + c.hand_box_size_m.z() / 2 + reference_gap * wide;
  if (needed > c.grip_height_m + 1e-9) c.grip_height_m = needed;
  c.withdraw_m *= longer;
  return c;
}

Demonstration::Demonstration(const DemonstrationConfig& config, uint64_t seed, const PairGeometry& geometry)
    : config_(config.scale_to_parts ? config.for_parts(geometry) : config),
      seed_(seed),
      geometry_(geometry),
      tremor_([&] {
        if (const auto p = config.problem(); !p.empty()) throw std::invalid_argument("demonstration config: " + p);
        uint64_t s = seed ^ 0x7472656d6f72ULL;  // "tremor": its own stream, independent of the motion's
        return Tremor(splitmix64(s), kChannels, config.tremor_min_hz, config.tremor_max_hz);
      }()) {
  const auto& g = geometry_;
  uint64_t rng = seed ^ 0x6d6f74696f6eULL;  // "motion"
  (void)splitmix64(rng);
  auto sym = [&](double range) { return range * (2 * uniform01(rng) - 1); };

  // Timing, each duration varied.
  DemonstrationTiming t = config_.timing;
  for (const auto& f : kTimingFields) t.*(f.member) *= 1 + sym(config_.timing_variation);

  world_T_block_ =
      isometry(config_.block_position_m, Eigen::AngleAxisd(config_.block_yaw_rad, V::UnitZ()).toRotationMatrix());
  peg_T_hand_ = isometry(V(0, 0, config_.grip_height_m), Eigen::Matrix3d::Identity());

  // Where the peg goes: its position on the top face from the strip frame, heights block frame.
  choose_strip();
  if (config.scale_to_parts)
    config_.set_down_lateral_range_m =
        std::min(config_.set_down_lateral_range_m, std::max(0.0, lateral_room_m(config_.set_down_along_range_m)));
  const double top = g.top_z_m();
  const double hole_y = 0.0;  // strip frame
  const double along = strip_along_m_;
  const double hole_yaw = g.hole_yaw_rad;
  const auto level = [](double yaw) { return Q(Eigen::AngleAxisd(yaw, V::UnitZ())); };
  const auto on_top = [&](const V& strip) {
    const Eigen::Vector2d b = strip_to_block(strip.x(), strip.y());
    return V(b.x(), b.y(), strip.z());
  };
  const Eigen::Vector2d axis = g.hole_centre_m;

  Pose start;
  start.p = config_.start_offset_m + V(sym(config_.start_position_variation_m), sym(config_.start_position_variation_m),
                                       sym(config_.start_position_variation_m));
  const double start_yaw = config_.start_yaw_rad + sym(config_.start_yaw_variation_rad);
  const double tilt_axis = 2 * std::numbers::pi * uniform01(rng);
  const double tilt = config_.start_tilt_rad * uniform01(rng);
  start.q = Q(Eigen::AngleAxisd(tilt, V(std::cos(tilt_axis), std::sin(tilt_axis), 0))) * level(start_yaw);

  const Pose set_down{
      on_top(V(along + sym(config_.set_down_along_range_m), hole_y + sym(config_.set_down_lateral_range_m), top)),
      level(hole_yaw + sym(config_.set_down_yaw_range_rad))};
  const Pose hover{set_down.p + V(0, 0, config_.hover_height_m), set_down.q};
  const Pose line_up{on_top(V(along + sym(config_.set_down_along_range_m), hole_y, top)), level(hole_yaw)};
  const Pose mouth{V(axis.x(), axis.y(), top), level(hole_yaw)};
  const Pose inserted{V(axis.x(), axis.y(), top - config_.insert_depth_fraction * g.hole_depth_m()), level(hole_yaw)};
  const Pose bottom{V(axis.x(), axis.y(), g.hole_bottom_z_m), level(hole_yaw)};

  // The carry bows sideways (either way) and up at its middle.
  V across = V::UnitZ().cross(hover.p - start.p);
  across = across.norm() > 1e-9 ? V(across.normalized()) : V::UnitX();
  const V bow = sym(config_.carry_bow_max_m) * across + config_.carry_lift_max_m * uniform01(rng) * V::UnitZ();

  final_ = isometry(bottom.p, bottom.q.toRotationMatrix());

  phase_starts_s_.assign(kPhaseCount, 0.0);
  const V none = V::Zero();
  add_move(t.hold_start_s, start, start, none);
  if (config_.way == Way::kTilted) {
    // Its own random stream, so that the other ways' demonstrations of a seed stay as they were.
    uint64_t tilt_rng = seed ^ 0x74696c746564ULL;  // "tilted"
    (void)splitmix64(tilt_rng);
    const double lean = config_.tilt_rad + config_.tilt_variation_rad * (2 * uniform01(tilt_rng) - 1);
    DemonstrationTiming tt = t;
    tt.turn_s *= 1 + config_.timing_variation * (2 * uniform01(tilt_rng) - 1);
    add_tilted_put_down(tt, lean, start, bow, set_down);
  } else {
    add_put_down(t, start, bow, hover, set_down);
    phase_starts_s_[static_cast<size_t>(Phase::kTurn)] = end_of_moves();  // no turn
  }
  phase_starts_s_[static_cast<size_t>(Phase::kSlide)] = end_of_moves();
  add_move(t.slide_lateral_s, set_down, line_up, none);
  line_up0_s_ = end_of_moves();
  add_move(t.line_up_s, line_up, line_up, none);
  line_up1_s_ = end_of_moves();
  add_move(t.slide_to_hole_s, line_up, mouth, none);
  const bool dropped_in = config_.way != Way::kAligned;  // blind, and tilted once it lies flat
  if (dropped_in)
    segments_.back().to = kBlindMoveAtSpeed;
  else
    add_move(t.mouth_s, mouth, mouth, none);
  phase_starts_s_[static_cast<size_t>(Phase::kInsert)] = end_of_moves();
  add_move(t.insert_s, mouth, inserted, none);
  if (dropped_in) segments_.back().from = 1 - kBlindMoveAtSpeed;
  add_move(t.insert_pause_s, inserted, inserted, none);
  phase_starts_s_[static_cast<size_t>(Phase::kPush)] = end_of_moves();
  add_move(t.push_s, inserted, bottom, none);
  add_move(t.hold_bottom_s, bottom, bottom, none);
  release_s_ = end_of_moves();
  phase_starts_s_[static_cast<size_t>(Phase::kRelease)] = release_s_;
  open_end_s_ = release_s_ + t.open_s;
  withdraw_end_s_ = open_end_s_ + t.withdraw_s;
  duration_s_ = withdraw_end_s_ + t.hold_end_s;

  check_fit();
}

void Demonstration::add_move(double duration_s, const Pose& from, const Pose& to, const Eigen::Vector3d& bow) {
  segments_.push_back({end_of_moves(), duration_s, from.p, to.p, bow, from.q, to.q, {}, 0.0, 1.0});
}

void Demonstration::add_put_down(const DemonstrationTiming& t, const Pose& start, const V& bow, const Pose& hover,
                                 const Pose& down) {
  const V none = V::Zero();
  add_move(t.carry_s, start, hover, bow);
  hover0_s_ = end_of_moves();
  add_move(t.hover_s, hover, hover, none);
  hover1_s_ = end_of_moves();
  phase_starts_s_[static_cast<size_t>(Phase::kPutDown)] = hover1_s_;
  add_move(t.put_down_s, hover, down, none);
  add_move(t.settle_s, down, down, none);
  set_down_ = isometry(down.p, down.q.toRotationMatrix());
}

double Demonstration::end_of_moves() const {
  return segments_.empty() ? 0.0 : segments_.back().t0_s + segments_.back().duration_s;
}

void Demonstration::add_tilted_put_down(const DemonstrationTiming& t, double tilt_rad, const Pose& start, const V& bow,
                                        const Pose& flat) {
  const auto& g = geometry_;
  // The edge it is put down on: of the bottom's outline (its convex hull: about a concave
  // edge the rest of an L would swing down through the face), the one facing the hole most.
  const V towards(-std::cos(strip_yaw_rad_), -std::sin(strip_yaw_rad_), 0);
  const Eigen::Matrix3d r = flat.q.toRotationMatrix();
  const auto& section = g.peg_section_m;
  const size_t n = section.size();
  size_t edge = n;
  double facing = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d normal = parts::edge_normal(section, i);
    const bool on_hull = std::all_of(section.begin(), section.end(),
                                     [&](const Eigen::Vector2d& p) { return normal.dot(p - section[i]) <= 1e-12; });
    const double f = (r * V(normal.x(), normal.y(), 0)).dot(towards);
    if (on_hull && f > facing) {
      facing = f;
      edge = i;
    }
  }
  if (edge == n) throw std::logic_error("demonstration: the peg's section has no edge on its convex hull");
  const V a = flat.p + r * V(section[edge].x(), section[edge].y(), 0);
  const V b = flat.p + r * V(section[(edge + 1) % n].x(), section[(edge + 1) % n].y(), 0);
  // Counter-clockwise, a -> b has the section on its left: turning about a -> b by +tilt lifts it.
  const Eigen::AngleAxisd lean(tilt_rad, (b - a).normalized());
  const Pose leaning{a + lean * (flat.p - a), Q(lean) * flat.q};
  const Pose hover{leaning.p + V(0, 0, config_.hover_height_m), leaning.q};
  add_put_down(t, start, bow, hover, leaning);
  phase_starts_s_[static_cast<size_t>(Phase::kTurn)] = end_of_moves();
  add_move(t.turn_s, leaning, flat, V::Zero());
  segments_.back().hinge = a;
}

namespace {

Eigen::Vector2d turn(double yaw, const Eigen::Vector2d& p) {
  if (yaw == 0) return p;  // exactly
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * p.x() - s * p.y(), s * p.x() + c * p.y()};
}

// The yaws the set-down footprint is checked at: across +-range, both ends included.
std::vector<double> yaws(double range) {
  std::vector<double> out;
  constexpr int kSteps = 40;
  for (int i = 0; i <= kSteps; ++i) out.push_back(range * (2.0 * i / kSteps - 1));
  return out;
}

}  // namespace

Eigen::Vector2d Demonstration::strip_to_block(double along_m, double lateral_m) const {
  const double c = std::cos(strip_yaw_rad_), s = std::sin(strip_yaw_rad_);
  return geometry_.hole_centre_m + Eigen::Vector2d(c * along_m - s * lateral_m, s * along_m + c * lateral_m);
}

void Demonstration::choose_strip() {
  const auto& g = geometry_;
  double best_room = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k) {
    const double quarter = k * std::numbers::pi / 2;
    const double yaw = g.hole_yaw_rad + quarter;
    parts::Polygon2d peg(g.peg_section_m.size());
    for (size_t i = 0; i < peg.size(); ++i) peg[i] = turn(-quarter, g.peg_section_m[i]);
    double mouth = -std::numeric_limits<double>::infinity(), back = -mouth;
    for (const auto& p : g.mouth_section_m()) mouth = std::max(mouth, turn(-quarter, p).x());
    for (const auto& p : peg) back = std::min(back, p.x());
    const double lo = mouth - back;  // the peg's origin just clear of the mouth
    // The farthest out the peg's origin goes with the peg still on the top face.
    const double c = std::cos(yaw), s = std::sin(yaw);
    double hi = std::numeric_limits<double>::infinity();
    for (const auto& p : peg) {
      // block x = hole_x + c (a + p.x) - s p.y, block y = hole_y + s (a + p.x) + c p.y
      if (std::abs(c) > 1e-12) {
        const double bound = c > 0 ? g.block_max_m.x() : g.block_min_m.x();
        hi = std::min(hi, (bound - g.hole_centre_m.x() + s * p.y()) / c - p.x());
      }
      if (std::abs(s) > 1e-12) {
        const double bound = s > 0 ? g.block_max_m.y() : g.block_min_m.y();
        hi = std::min(hi, (bound - g.hole_centre_m.y() - c * p.y()) / s - p.x());
      }
    }
    if (hi - lo > best_room + 1e-9) {
      best_room = hi - lo;
      strip_yaw_rad_ = yaw;
      strip_along_m_ = 0.5 * (lo + hi);
      peg_strip_m_ = peg;
      mouth_edge_m_ = mouth;
    }
  }
  if (!(best_room > 0))
    throw std::invalid_argument("demonstration (seed " + std::to_string(seed_) +
                                "): no strip of the top face beside the hole is wide enough to put the peg down on "
                                "(the widest leaves " +
                                num(best_room * 1e3) + " mm)");
}

double Demonstration::lateral_room_m(double along_margin_m) const {
  const auto& g = geometry_;
  const auto& c = config_;
  const double edge = kFitMarginM + c.tremor_peak_m;
  const double s = std::sin(strip_yaw_rad_), co = std::cos(strip_yaw_rad_);
  const Eigen::Vector2d sideways(-s, co);  // the strip frame's y, block frame
  double room = std::numeric_limits<double>::infinity();
  for (const double yaw : yaws(c.set_down_yaw_range_rad + c.tremor_rotation_peak_rad))
    for (const double along : {strip_along_m_ - along_margin_m, strip_along_m_ + along_margin_m})
      for (const auto& p : peg_strip_m_) {
        const Eigen::Vector2d q = turn(yaw, p);
        const Eigen::Vector2d b = strip_to_block(along + q.x(), q.y());
        for (int axis = 0; axis < 2; ++axis) {
          const double rate = std::abs(sideways(axis));
          const double up = g.block_max_m(axis) - edge - b(axis), down = b(axis) - (g.block_min_m(axis) + edge);
          if (std::min(up, down) < 0) return std::min(up, down);
          if (rate > 1e-12) room = std::min(room, std::min(up, down) / rate);
        }
      }
  return room;
}

void Demonstration::check_fit() const {
  const auto& g = geometry_;
  const auto& c = config_;
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument("demonstration (seed " + std::to_string(seed_) + "): " + what);
  };
  // On the strip beside the hole, turned by up to the yaw range plus the tremor's, moved by the
  // along range and the tremor: the peg's footprint must keep clear of the hole and the edge.
  double back = std::numeric_limits<double>::infinity();
  for (const double yaw : yaws(c.set_down_yaw_range_rad + c.tremor_rotation_peak_rad))
    for (const auto& p : peg_strip_m_) back = std::min(back, turn(yaw, p).x());
  if (strip_along_m_ - c.set_down_along_range_m + back - c.tremor_peak_m < mouth_edge_m_ + kFitMarginM ||
      lateral_room_m(c.set_down_along_range_m) < 0)
    fail("the peg, put down within set_down_along_range_m = " + num(c.set_down_along_range_m) +
         " and set_down_yaw_range_rad = " + num(c.set_down_yaw_range_rad) +
         " (with its tremor), would not stay on the strip of the top face beside the hole; reduce them");
  if (lateral_room_m(c.set_down_along_range_m) < c.set_down_lateral_range_m)
    fail("set_down_lateral_range_m = " + num(c.set_down_lateral_range_m) + " puts the peg over the block's edge");
  // Carried and hovering above the top face: every vertex of the peg, moved by the tremor's
  // bound, stays above it.
  double reach2 = 0;
  for (const auto& p : g.peg_section_m) reach2 = std::max(reach2, p.squaredNorm());
  const double radius = std::hypot(std::sqrt(reach2), g.peg_length_m);
  const double tremor_drop = c.tremor_peak_m + std::sqrt(3.0) * c.tremor_rotation_peak_rad * radius;
  const double t_end = phase_starts_s_[static_cast<size_t>(Phase::kPutDown)];
  for (double t = 0; t <= t_end; t += 0.005) {
    const Pose p = nominal(t);
    const Eigen::Matrix3d r = p.q.toRotationMatrix();
    for (const auto& s : g.peg_section_m)
      for (double z : {0.0, g.peg_length_m}) {
        const V corner = p.p + r * V(s.x(), s.y(), z);
        if (corner.z() - tremor_drop < g.top_z_m() + kFitMarginM)
          fail("the carried peg comes within " + num((corner.z() - g.top_z_m()) * 1e3) +
               " mm of the top face's height at t = " + num(t) + " s; raise start_offset_m (" + vec(c.start_offset_m) +
               ") or hover_height_m, or reduce start_tilt_rad");
      }
  }
  // The fingers' box, with the peg at the bottom of the hole, stays above the top face, and
  // holds the peg.
  const double box_bottom = g.hole_bottom_z_m + c.grip_height_m - c.hand_box_size_m.z() / 2;
  if (box_bottom < g.top_z_m() + kFitMarginM)
    fail("grip_height_m = " + num(c.grip_height_m) + " with hand_box_size_m.z = " + num(c.hand_box_size_m.z()) +
         " puts the fingers into the block when the peg is at the bottom (need grip_height_m >= " +
         num(g.top_z_m() + kFitMarginM - g.hole_bottom_z_m + c.hand_box_size_m.z() / 2) + ")");
  if (c.grip_height_m - c.hand_box_size_m.z() / 2 >= g.peg_length_m)
    fail("grip_height_m = " + num(c.grip_height_m) + " puts the fingers above the peg's top (" + num(g.peg_length_m) +
         "): the peg is too short to hold above the block with the fingers' box " + num(c.hand_box_size_m.z()) +
         " high");
}

Demonstration::Pose Demonstration::nominal(double t_s) const {
  auto it =
      std::upper_bound(segments_.begin(), segments_.end(), t_s, [](double t, const Segment& s) { return t < s.t0_s; });
  const Segment& seg = it == segments_.begin() ? segments_.front() : *std::prev(it);
  return on_path(seg, (t_s - seg.t0_s) / seg.duration_s);
}

Demonstration::Pose Demonstration::on_path(const Segment& seg, double x) {
  const double s = seg.from == 0 && seg.to == 1 ? min_jerk(x)
                                                : (min_jerk(seg.from + x * (seg.to - seg.from)) - min_jerk(seg.from)) /
                                                      (min_jerk(seg.to) - min_jerk(seg.from));
  Pose p{seg.p0 + s * (seg.p1 - seg.p0) + std::sin(std::numbers::pi * s) * seg.bow, seg.q0.slerp(s, seg.q1)};
  if (seg.hinge) p.p = *seg.hinge + (p.q * seg.q0.conjugate()) * (seg.p0 - *seg.hinge);
  return p;
}

Eigen::Isometry3d Demonstration::nominal_block_T_peg(double t_s) const {
  t_s = std::clamp(t_s, 0.0, duration_s_);
  if (t_s >= release_s_) return final_;
  const Pose p = nominal(t_s);
  return isometry(p.p, p.q.toRotationMatrix());
}

Eigen::Isometry3d Demonstration::tremored_block_T_peg(double t_s) const {
  if (t_s >= release_s_) return final_;  // let go: the peg rests at the bottom
  const auto& c = config_;
  // Across the motion: only in the directions the contact of the moment leaves free.
  const double across_face = fade_out(t_s, hover0_s_, hover1_s_);  // normal of the top face, tilts
  // Along the motion, from the put-down on: the clock runs a little ahead and behind. (While
  // the peg is carried freely the tremor on all axes covers it; there the fast carry would
  // turn the jitter into millimetres.)
  const double along_path = 1 - across_face;
  const double jitter_s = c.tremor_time_jitter_s * along_path * tremor_.value(kTimeJitter, t_s);
  const Pose p = nominal(std::clamp(t_s + jitter_s, 0.0, release_s_));
  const double along_face = fade_out(t_s, line_up0_s_, line_up1_s_);  // in the face, about its normal
  const V dp = c.tremor_peak_m * V(along_face * tremor_.value(kPegX, t_s), along_face * tremor_.value(kPegX + 1, t_s),
                                   across_face * tremor_.value(kPegX + 2, t_s));
  const V dr = c.tremor_rotation_peak_rad * V(across_face * tremor_.value(kPegRotX, t_s),
                                              across_face * tremor_.value(kPegRotX + 1, t_s),
                                              along_face * tremor_.value(kPegRotX + 2, t_s));
  return isometry(p.p + dp, rotation_vector(dr) * p.q.toRotationMatrix());
}

Phase Demonstration::phase_at(double t_s) const {
  size_t i = 0;
  while (i + 1 < phase_starts_s_.size() && t_s >= phase_starts_s_[i + 1]) ++i;
  return static_cast<Phase>(i);
}

Sample Demonstration::at(double t_s) const {
  t_s = std::clamp(t_s, 0.0, duration_s_);
  Sample s;
  s.t_s = t_s;
  s.phase = phase_at(t_s);
  s.grasped = t_s < release_s_;
  s.world_T_block = world_T_block_;
  s.block_T_peg = tremored_block_T_peg(t_s);
  s.world_T_peg = world_T_block_ * s.block_T_peg;
  s.hand.size_m = config_.hand_box_size_m;
  if (s.grasped) {
    s.hand.world_T_box = s.world_T_peg * peg_T_hand_;
    return s;
  }
  // Released: the fingers open where they are, then the hand withdraws, its own tremor rising
  // as it lets go.
  const Eigen::Isometry3d base = final_ * peg_T_hand_;
  const double shake = 1 - fade_out(t_s, release_s_, open_end_s_);
  const double away = min_jerk((t_s - open_end_s_) / (withdraw_end_s_ - open_end_s_));
  const V dp = config_.tremor_peak_m * shake *
               V(tremor_.value(kHandX, t_s), tremor_.value(kHandX + 1, t_s), tremor_.value(kHandX + 2, t_s));
  const V dr = config_.tremor_rotation_peak_rad * shake *
               V(tremor_.value(kHandRotX, t_s), tremor_.value(kHandRotX + 1, t_s), tremor_.value(kHandRotX + 2, t_s));
  s.hand.world_T_box = world_T_block_ * isometry(base.translation() + away * config_.withdraw_m + dp,
                                                 rotation_vector(dr) * base.linear());
  return s;
}

}  // namespace mitori::world
