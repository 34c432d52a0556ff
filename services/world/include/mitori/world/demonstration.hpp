// A person's demonstration of the thesis's peg-in-hole (chapter 6, Figures 6.1-6.4) as a
// function of time: the physical truth the simulated depth camera renders and every later
// stage is scored against. Pure: Eigen and libs/contact; no clock, no global state.
//
// Phases (services/world/README.md has the full story):
//   approach  the peg, held in the fingers, is carried from a start pose above and aside of the
//             block to a hover pose just above the place where it will be put down;
//   put_down  it is lowered, level, onto the block's top face (the bottom face on the top face);
//             tilted, until one edge of its bottom is on the top face;
//   turn      tilted only: turned down about that edge until its bottom lies flat on the face;
//   slide     it is slid on the top face, first sideways into line with the hole (turning to
//             the hole's orientation), then straight toward the hole until it is over it;
//   insert    it goes down into the hole, axis aligned with the hole's;
//   push      it is pushed the rest of the way to the hole's bottom;
//   release   the fingers open and the hand withdraws; the peg stays at the bottom.
// Three ways of demonstrating (Way) choose which of these phases are played and how.
// Each move follows a minimum-jerk profile, with short pauses between them. A band-limited
// 8-12 Hz tremor is added only in directions the current contact leaves free, so the truth
// never penetrates the block and keeps the contact it should (see `DemonstrationConfig`).
// The holed block is fixed on the table; the world frame has z up, the table top at z = 0.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mitori/world/geometry.hpp"
#include "mitori/world/tremor.hpp"

namespace mitori::world {

// In the order they happen; a way that skips one gives it no time (it starts where the next
// one does).
enum class Phase { kApproach, kPutDown, kTurn, kSlide, kInsert, kPush, kRelease };
inline constexpr size_t kPhaseCount = 7;

std::string_view to_string(Phase p);

// How the person puts the peg in (issue [parts] item 2):
//   aligned  put down beside the hole, slid over it, paused there aligned (the peg's bottom
//            exactly over the mouth), then lowered in: rim -> aligned (free) -> in the hole;
//   blind    the same without looking: slid on the top face until it drops into the hole, no
//            pause over it, so the rim's singular state goes straight to the hole's (thesis
//            footnote to 7.2, Figure 2.19: singular maintaining to constraining);
//   tilted   put down tilted, the edge of its bottom that faces the hole first, turned down
//            about that edge until it lies flat on the top face (a rotation make-contact),
//            then slid and dropped in as in the blind way. (The peg's edge put into the
//            mouth itself needs a clearance: with none, no tilted peg can enter the hole.)
enum class Way { kAligned, kBlind, kTilted };
inline constexpr Way kWays[] = {Way::kAligned, Way::kBlind, Way::kTilted};
std::string_view to_string(Way w);
// The way named `name` ("aligned", "blind", "tilted"); std::invalid_argument listing them otherwise.
Way parse_way(std::string_view name);

// Nominal durations of the demonstration's moves and pauses, seconds. Each one is scaled per
// seed by a factor drawn in [1 - timing_variation, 1 + timing_variation].
struct DemonstrationTiming {
  double hold_start_s = 0.4;     // still at the start pose, the peg in the fingers
  double carry_s = 1.6;          // approach: start pose -> hover pose
  double hover_s = 0.3;          // pause above the put-down point; the tremor across the face fades
  double put_down_s = 0.8;       // lowering onto the top face
  double settle_s = 0.3;         // pause on the face
  double slide_lateral_s = 1.0;  // sideways (and turning) into line with the hole
  double line_up_s = 0.35;       // pause in line; the tremor along the face fades
  double slide_to_hole_s = 1.3;  // straight on to the hole's mouth
  double mouth_s = 0.35;         // pause over the hole (aligned only)
  double turn_s = 1.4;           // tilted: turning down flat about the edge it was put down on
  double insert_s = 1.0;         // into the hole, to insert_depth_fraction of its depth
  double insert_pause_s = 0.15;
  double push_s = 0.8;  // on to the bottom
  double hold_bottom_s = 0.4;
  double open_s = 0.25;     // the fingers open (release starts: no longer grasped)
  double withdraw_s = 1.0;  // the hand leaves
  double hold_end_s = 0.4;
};

// The thesis's parts, for which DemonstrationConfig's part-sized fields are given.
struct ReferenceParts {
  static constexpr double kPegWidthM = 0.03;  // its section's wider extent
  static constexpr double kPegLengthM = 0.08;
  static constexpr double kHoleDepthM = 0.04;
  static constexpr double kTopZM = 0.06;       // the block's height
  static constexpr double kBlockHalfM = 0.05;  // half the block's width
};

struct DemonstrationConfig {
  // ---- the parts ----
  // The part-sized fields below ([parts]) are given for the thesis's parts (ReferenceParts: a
  // 30 mm square peg 80 mm long, a 40 mm deep hole in a 100 x 100 x 60 mm block). With
  // scale_to_parts (the default) the demonstration scales them to the parts it is made with, so
  // the defaults fit any pair and the shipped square pair gets them as they are:
  //   start_offset_m           moved out with the block's half widths and up with its height and
  //                            the peg's length;
  //   hover_height_m, set_down_lateral_range_m, hand_box_size_m.z  x the peg's width ratio
  //                            (its section's wider extent over 30 mm); the lateral range is
  //                            also cut to what the strip beside the hole leaves;
  //   hand_box_size_m.x, .y    x the section's extent along the peg's x, y over 30 mm;
  //   grip_height_m            x the peg's length ratio, and raised where a deeper hole would
  //                            bring the fingers nearer the top face, with the peg at the
  //                            bottom, than they come on the reference parts (scaled);
  //   withdraw_m               x the peg's length ratio.
  // Without it they are taken as they are. Demonstration::config() gives the values used.
  bool scale_to_parts = true;

  Way way = Way::kAligned;
  // tilted: the tilt the peg is put down with, about the edge of its bottom that faces the
  // hole, U[tilt_rad - variation, tilt_rad + variation].
  double tilt_rad = 0.15;
  double tilt_variation_rad = 0.04;

  // ---- scene (world frame: z up, the table top at z = 0) ----
  Eigen::Vector3d block_position_m = Eigen::Vector3d::Zero();  // the block's bottom-face centre
  double block_yaw_rad = 0.0;                                  // about world z

  // ---- approach (block frame) ----
  // [parts] The peg's start pose: its origin at block_T_peg = start_offset_m (+- the variation on each
  // axis), turned by start_yaw_rad (+- variation) about z and tilted by up to start_tilt_rad
  // about a random horizontal axis, as a hand holds it.
  Eigen::Vector3d start_offset_m{0.20, 0.12, 0.17};
  double start_position_variation_m = 0.02;
  double start_yaw_rad = 0.35;
  double start_yaw_variation_rad = 0.15;
  double start_tilt_rad = 0.12;
  // The carry path bows sideways by up to this (either way) and lifts by up to carry_lift_max_m
  // at its middle (a person's hand moves on a gentle arc, not a line).
  double carry_bow_max_m = 0.03;
  double carry_lift_max_m = 0.03;
  double hover_height_m = 0.025;  // [parts] the peg's bottom above the top face before it is put down

  // ---- where the peg is put down on the top face (block frame) ----
  // On the strip of the top face beside the hole on the side of the hole frame (+x, -x, +y or -y,
  // +x on a tie) that leaves the most room, in the middle of the strip's width; sideways
  // uniformly within +- set_down_lateral_range_m [parts] of the hole's axis, across the strip
  // within +- set_down_along_range_m, turned within +- set_down_yaw_range_rad from the hole's
  // orientation. The strip is only a little wider than the peg (35 mm for 30 mm on the shipped
  // models), so the along and yaw ranges are small; the constructor checks the peg (with its
  // tremor) stays on the strip.
  double set_down_lateral_range_m = 0.02;
  double set_down_along_range_m = 0.0005;
  double set_down_yaw_range_rad = 0.06;
  double insert_depth_fraction = 0.6;  // of the hole's depth, where `insert` ends and `push` begins

  DemonstrationTiming timing;
  double timing_variation = 0.15;  // each duration x U[1 - v, 1 + v]

  // ---- tremor (physiological, band-limited, deterministic per seed) ----
  // Across the motion: the peg's position moves by up to tremor_peak_m on each axis and turns
  // by up to tremor_rotation_peak_rad about each axis (peak bounds; the realised peak over a
  // demonstration is typically 0.7-1 of it), in the directions the contact leaves free:
  //   free (approach)      all three translations and rotations;
  //   on the top face      translation along the face and rotation about its normal only (the
  //                        bottom face stays on the top face): the tremor along the face normal
  //                        and about the horizontal axes fades out during the hover pause;
  //   in line with, over   none across the motion: the peg is in line with the hole to enter a
  //   and in the hole      zero-clearance fit, so the tremor along the face fades out during the
  //                        line-up pause;
  // Along the motion, from the put-down on (it fades in during the hover pause): the
  // demonstration runs ahead of and behind its smooth timing by up to tremor_time_jitter_s, at
  // the same frequencies. That moves the peg only along its path, by speed x jitter (0.2 mm
  // at 50 mm/s with the default, the speed of the moves in contact), vanishes when the hand
  // pauses, and never reverses the motion (2 pi tremor_max_hz jitter < 1), so it cannot push
  // the peg into a face it has just reached nor make a contact flicker.
  double tremor_peak_m = 0.2e-3;
  double tremor_rotation_peak_rad = 0.002;
  double tremor_time_jitter_s = 0.004;
  double tremor_min_hz = 8.0;
  double tremor_max_hz = 12.0;

  // ---- [parts] the demonstrator's fingers, as one occluding box (peg frame at the grasp) ----
  // The box is centred on the peg's axis at grip_height_m above the peg's bottom, aligned with
  // the peg; it overlaps the peg's upper part (the fingers wrap around it). After the release
  // the hand moves by withdraw_m (block frame) with its own tremor.
  Eigen::Vector3d hand_box_size_m{0.036, 0.05, 0.025};
  double grip_height_m = 0.06;
  Eigen::Vector3d withdraw_m{0.06, 0.05, 0.12};

  // Empty when usable; otherwise the first field at fault, with its value and what it must
  // be (durations > 0, tremor >= 0, variations >= 0, frequencies 0 < min <= max, ...).
  std::string problem() const;
  // This config with its part-sized fields scaled to the parts (see scale_to_parts; the
  // lateral range is cut by the Demonstration, which knows the strip), scale_to_parts off.
  DemonstrationConfig for_parts(const PairGeometry& geometry) const;
};

// The hand's occluder: a box of size_m centred at world_T_box, its edges along the box axes.
struct Occluder {
  Eigen::Isometry3d world_T_box = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
};

struct Sample {
  double t_s = 0;
  Phase phase = Phase::kApproach;
  bool grasped = true;  // the fingers hold the peg (false from the start of `release`)
  Eigen::Isometry3d world_T_peg = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d world_T_block = Eigen::Isometry3d::Identity();
  // The peg in the block's frame, the truth world_T_peg is made from (world_T_block *
  // block_T_peg): exact where the demonstration is exact (on the hole's axis, on the face).
  Eigen::Isometry3d block_T_peg = Eigen::Isometry3d::Identity();
  Occluder hand;
};

class Demonstration {
 public:
  // Throws std::invalid_argument with config.problem(), or when the config does not fit the
  // geometry (the peg would not stay on the top face while it is put down and turned, the
  // hover pose is too low for the tilted peg, the hand's box would reach into the block).
  Demonstration(const DemonstrationConfig& config, uint64_t seed, const PairGeometry& geometry);

  double duration_s() const { return duration_s_; }
  // The truth at t (clamped to [0, duration_s()]).
  Sample at(double t_s) const;
  // The same without tremor: the smooth, minimum-jerk motion the tremor is added to.
  Eigen::Isometry3d nominal_block_T_peg(double t_s) const;

  // When each phase starts, in Phase order; the first is 0.
  const std::vector<double>& phase_starts_s() const { return phase_starts_s_; }
  Phase phase_at(double t_s) const;

  const Eigen::Isometry3d& world_T_block() const { return world_T_block_; }
  // Where the peg is put down and where it ends (the hole's bottom), block frame.
  const Eigen::Isometry3d& set_down_block_T_peg() const { return set_down_; }
  const Eigen::Isometry3d& final_block_T_peg() const { return final_; }
  const PairGeometry& geometry() const { return geometry_; }
  // The config used: the part-sized fields scaled to the parts (DemonstrationConfig::scale_to_parts).
  const DemonstrationConfig& config() const { return config_; }
  uint64_t seed() const { return seed_; }

 private:
  struct Segment {
    double t0_s;
    double duration_s;
    Eigen::Vector3d p0, p1, bow;  // position from, to; bow: offset at mid-path (sin(pi s))
    Eigen::Quaterniond q0, q1;
    // Turning about this point (block frame) rather than about the peg's origin: a hinge.
    std::optional<Eigen::Vector3d> hinge;
    // The part of a minimum-jerk profile the move plays, [from, to] of it: to < 1 arrives at
    // speed, as a move aimed past its end that something stops there (the hole's far wall);
    // from > 0 leaves at speed (the peg dropping into the hole the moment it is over it).
    double from = 0.0, to = 1.0;
  };

  struct Pose {
    Eigen::Vector3d p;
    Eigen::Quaterniond q;
  };
  void add_move(double duration_s, const Pose& from, const Pose& to, const Eigen::Vector3d& bow);
  double end_of_moves() const;  // when the last move added ends
  // Carried from `start` to `hover`, a pause, lowered to `down` (the put-down), a pause there.
  void add_put_down(const DemonstrationTiming& t, const Pose& start, const Eigen::Vector3d& bow, const Pose& hover,
                    const Pose& down);
  Pose nominal(double t_s) const;
  // On `segment` at x of its duration (0 to 1), without tremor.
  static Pose on_path(const Segment& segment, double x);
  Eigen::Isometry3d tremored_block_T_peg(double t_s) const;
  // The strip the peg is put down on: the hole frame turned by strip_yaw_rad_ about z has it on
  // its +x side; the peg's origin in the strip's middle is strip_along_m_ from the hole's axis.
  void choose_strip();
  // How far sideways (either way) the peg, put down with the config's ranges and tremor, stays
  // on the top face; negative when it does not at all.
  double lateral_room_m(double along_margin_m) const;
  Eigen::Vector2d strip_to_block(double along_m, double lateral_m) const;
  void check_fit() const;
  // The tilted way's put-down: an edge of the peg's bottom first, `flat` tilted by tilt_rad
  // about it, then turned flat about it onto `flat`.
  void add_tilted_put_down(const DemonstrationTiming& t, double tilt_rad, const Pose& start, const Eigen::Vector3d& bow,
                           const Pose& flat);

  DemonstrationConfig config_;
  uint64_t seed_;
  PairGeometry geometry_;
  Tremor tremor_;
  Eigen::Isometry3d world_T_block_;
  Eigen::Isometry3d peg_T_hand_;
  Eigen::Isometry3d set_down_;
  Eigen::Isometry3d final_;
  double strip_yaw_rad_ = 0;  // about z, block frame
  double strip_along_m_ = 0;
  parts::Polygon2d peg_strip_m_;  // the peg's section, in line with the hole, strip frame
  double mouth_edge_m_ = 0;       // the hole's mouth's farthest reach along the strip frame's x
  std::vector<Segment> segments_;
  std::vector<double> phase_starts_s_;
  // Times the tremor envelopes change: the across-face tremor fades (and the along-path one
  // rises) over [hover0, hover1], the along-face tremor fades over [line_up0, line_up1], the
  // hand's own tremor rises over the opening.
  double hover0_s_ = 0, hover1_s_ = 0, line_up0_s_ = 0, line_up1_s_ = 0;
  double release_s_ = 0, open_end_s_ = 0, withdraw_end_s_ = 0;
  double duration_s_ = 0;
};

}  // namespace mitori::world
