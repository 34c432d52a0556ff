// The world's demonstration of the thesis's peg-in-hole (chapter 6): geometry read from the
// shipped models, smooth human-like motion with tremor, a truth that never penetrates the
// block, keeps its contacts and goes through the thesis's contact states in order, the same for
// the same seed and a little different for another.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "mitori/contact/transitions.hpp"
#include "mitori/world/demonstration.hpp"
#include "mitori/world/truth.hpp"
#include "support/prism_pairs.hpp"

namespace mitori::world {
namespace {

using ::testing::HasSubstr;
using V = Eigen::Vector3d;

const PegInHoleModels& models() {
  static const PegInHoleModels m = PegInHoleModels::load(MITORI_MODELS_DIR);
  return m;
}
const PairGeometry& geometry() { return models().geometry; }

// The block somewhere on the table and turned, so world and block frames differ.
DemonstrationConfig turned_scene() {
  DemonstrationConfig c;
  c.block_position_m = V(0.45, -0.12, 0.0);
  c.block_yaw_rad = 0.5;
  return c;
}

DemonstrationConfig played(Way way, DemonstrationConfig c = turned_scene()) {
  c.way = way;
  return c;
}

DemonstrationConfig without_tremor(DemonstrationConfig c) {
  c.tremor_peak_m = 0;
  c.tremor_rotation_peak_rad = 0;
  c.tremor_time_jitter_s = 0;
  return c;
}

Eigen::Isometry3d block_T_peg(const Sample& s) {
  EXPECT_TRUE(s.world_T_peg.isApprox(s.world_T_block * s.block_T_peg, 1e-12));
  return s.block_T_peg;
}

std::vector<V> peg_corners(const Eigen::Isometry3d& pose) {
  const auto& g = geometry();
  std::vector<V> out;
  for (double z : {0.0, g.peg_length_m})
    for (double x : {-g.peg_half_x_m, g.peg_half_x_m})
      for (double y : {-g.peg_half_y_m, g.peg_half_y_m}) out.push_back(pose * V(x, y, z));
  return out;
}

std::vector<V> box_corners(const Occluder& box) {
  std::vector<V> out;
  for (double x : {-0.5, 0.5})
    for (double y : {-0.5, 0.5})
      for (double z : {-0.5, 0.5}) out.push_back(box.world_T_box * V(x, y, z).cwiseProduct(box.size_m));
  return out;
}

// ---- geometry from the models ---------------------------------------------------------------

TEST(PairGeometryTest, DimensionsComeFromTheShippedModels) {
  const auto& g = geometry();
  EXPECT_NEAR(g.peg_half_x_m, 0.015, 1e-12);
  EXPECT_NEAR(g.peg_half_y_m, 0.015, 1e-12);
  EXPECT_NEAR(g.peg_length_m, 0.080, 1e-12);
  EXPECT_TRUE(g.block_min_m.isApprox(V(-0.05, -0.05, 0), 1e-12));
  EXPECT_TRUE(g.block_max_m.isApprox(V(0.05, 0.05, 0.06), 1e-12));
  EXPECT_NEAR(g.hole_centre_m.norm(), 0.0, 1e-12);
  EXPECT_NEAR(g.hole_half_x_m, 0.015, 1e-12);  // a zero-clearance fit
  EXPECT_NEAR(g.hole_bottom_z_m, 0.020, 1e-12);
  EXPECT_NEAR(g.hole_depth_m(), 0.040, 1e-12);
  // A blind square hole, square to the block, without a chamfer: the box less the hole is the block.
  EXPECT_EQ(g.peg_section_m.size(), 4u);
  EXPECT_EQ(g.hole_yaw_rad, 0.0);
  EXPECT_EQ(g.clearance_m, 0.0);
  EXPECT_FALSE(g.hole_through);
  EXPECT_EQ(g.chamfer_m, 0.0);
  EXPECT_TRUE(g.block_T_hole.isApprox(Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.06)), 1e-12));
  EXPECT_NEAR(0.1 * 0.1 * 0.06 - parts::polygon_area(g.hole_section_m) * g.hole_depth_m(), models().block.volume(),
              1e-12);
}

TEST(PairGeometryTest, ModelsThatAreNotAPegAndAHoledBlockAreRejected) {
  EXPECT_THROW(PairGeometry::from_models(models().block, models().peg), contact::ModelError);
  // A peg 2 mm wider than the hole.
  auto wide = models().peg;
  for (auto& v : wide.vertices) v.x() *= 32.0 / 30.0;
  try {
    PairGeometry::from_models(wide, models().block);
    FAIL() << "a peg wider than the hole was accepted";
  } catch (const contact::ModelError& e) {
    EXPECT_THAT(e.what(), HasSubstr("does not fit the hole"));
  }
  EXPECT_THROW(PegInHoleModels::load("/nonexistent"), contact::ModelError);
}

Eigen::Isometry3d at(double x, double y, double z, double tilt_about_x = 0) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(tilt_about_x, V::UnitX()).toRotationMatrix();
  t.translation() = V(x, y, z);
  return t;
}

TEST(PenetrationTest, KnownPosesGiveTheirDepth) {
  const auto& g = geometry();
  EXPECT_EQ(peg_penetration_m(g, at(0, 0.2, 0.2)), 0.0);                // free
  EXPECT_LT(peg_penetration_m(g, at(0.032, 0, 0.06)), 1e-12);           // standing on the top face
  EXPECT_LT(peg_penetration_m(g, at(0, 0, 0.04)), 1e-12);               // in the hole, touching its walls
  EXPECT_LT(peg_penetration_m(g, at(0, 0, 0.02)), 1e-12);               // at the bottom
  EXPECT_NEAR(peg_penetration_m(g, at(0.032, 0, 0.059)), 1e-3, 1e-12);  // 1 mm into the top face
  EXPECT_NEAR(peg_penetration_m(g, at(0.0005, 0, 0.03)), 5e-4, 1e-12);  // 0.5 mm into a wall
  EXPECT_NEAR(peg_penetration_m(g, at(0, 0, 0.0195)), 5e-4, 1e-12);     // through the bottom
  EXPECT_GT(peg_penetration_m(g, at(0, 0, 0.03, 0.01)), 1e-4);          // tilted in a tight hole
}

// ---- config ---------------------------------------------------------------------------------

TEST(DemonstrationConfigTest, DefaultsAreValidAndProblemsNameTheField) {
  EXPECT_EQ(DemonstrationConfig{}.problem(), "");
  auto with = [](auto change) {
    DemonstrationConfig c;
    change(c);
    return c.problem();
  };
  EXPECT_THAT(with([](auto& c) { c.timing.carry_s = 0; }), HasSubstr("timing.carry_s = 0"));
  EXPECT_THAT(with([](auto& c) { c.timing.open_s = std::nan(""); }), HasSubstr("timing.open_s"));
  EXPECT_THAT(with([](auto& c) { c.timing_variation = 0.8; }), HasSubstr("timing_variation"));
  EXPECT_THAT(with([](auto& c) { c.tremor_peak_m = -1e-4; }), HasSubstr("tremor_peak_m"));
  EXPECT_THAT(with([](auto& c) { c.tremor_rotation_peak_rad = -1; }), HasSubstr("tremor_rotation_peak_rad"));
  EXPECT_THAT(with([](auto& c) { c.tremor_max_hz = 5; }), HasSubstr("tremor_max_hz"));
  EXPECT_THAT(with([](auto& c) { c.tremor_min_hz = 0; }), HasSubstr("tremor_min_hz"));
  EXPECT_THAT(with([](auto& c) { c.tremor_time_jitter_s = 0.05; }), HasSubstr("could reverse"));
  EXPECT_THAT(with([](auto& c) { c.set_down_lateral_range_m = -0.01; }), HasSubstr("set_down_lateral_range_m"));
  EXPECT_THAT(with([](auto& c) { c.insert_depth_fraction = 1; }), HasSubstr("insert_depth_fraction"));
  EXPECT_THAT(with([](auto& c) { c.hand_box_size_m.y() = 0; }), HasSubstr("hand_box_size_m"));
  EXPECT_THAT(with([](auto& c) { c.withdraw_m.z() = -0.1; }), HasSubstr("withdraw_m"));
  EXPECT_THAT(with([](auto& c) { c.block_position_m.x() = INFINITY; }), HasSubstr("block_position_m"));
}

TEST(DemonstrationConfigTest, TheConstructorRejectsABadConfigAndOneThatDoesNotFitTheGeometry) {
  auto message = [](const DemonstrationConfig& c) -> std::string {
    try {
      Demonstration d(c, 1, geometry());
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  DemonstrationConfig c;
  c.timing.insert_s = -1;
  EXPECT_THAT(message(c), HasSubstr("timing.insert_s"));
  c = {};
  c.set_down_yaw_range_rad = 0.3;  // a turned 30 mm peg does not fit the 35 mm strip
  EXPECT_THAT(message(c), HasSubstr("strip"));
  c = {};
  c.grip_height_m = 0.03;  // the fingers would reach into the block with the peg at the bottom
  EXPECT_THAT(message(c), HasSubstr("fingers"));
  c = {};
  c.start_offset_m.z() = 0.07;  // carried at the height of the top face
  EXPECT_THAT(message(c), HasSubstr("carried peg"));
}

// ---- phases and timing ------------------------------------------------------------------------

double nominal_duration(const DemonstrationTiming& t) {
  return t.hold_start_s + t.carry_s + t.hover_s + t.put_down_s + t.settle_s + t.slide_lateral_s + t.line_up_s +
         t.slide_to_hole_s + t.mouth_s + t.insert_s + t.insert_pause_s + t.push_s + t.hold_bottom_s + t.open_s +
         t.withdraw_s + t.hold_end_s;
}

TEST(DemonstrationTest, PhasesComeInOrderAndTheHandLetsGoAtTheRelease) {
  for (const Way way : kWays) {
    // The ways that do not tilt the peg skip the turn: it starts where the slide does.
    DemonstrationConfig c = turned_scene();
    c.way = way;
    const Demonstration d(c, 7, geometry());
    const auto& starts = d.phase_starts_s();
    ASSERT_EQ(starts.size(), kPhaseCount);
    EXPECT_EQ(starts[0], 0.0);
    for (size_t i = 1; i < starts.size(); ++i) {
      if (static_cast<Phase>(i - 1) == Phase::kTurn && way != Way::kTilted)
        EXPECT_EQ(starts[i], starts[i - 1]) << to_string(way);
      else
        EXPECT_GT(starts[i], starts[i - 1] + 0.3) << to_string(way) << " " << i;
    }
    EXPECT_LT(starts.back(), d.duration_s() - 1.0);
    for (double t = 0; t <= d.duration_s() && way != Way::kTilted; t += 0.01) {
      EXPECT_NE(d.at(t).phase, Phase::kTurn) << t;
    }
  }
  const Demonstration d(turned_scene(), 7, geometry());
  const auto& starts = d.phase_starts_s();
  const double nominal = nominal_duration(DemonstrationTiming{});
  EXPECT_GE(d.duration_s(), 0.85 * nominal);
  EXPECT_LE(d.duration_s(), 1.15 * nominal);
  for (double t = 0; t <= d.duration_s(); t += 0.01) {
    const Sample s = d.at(t);
    const size_t p = static_cast<size_t>(s.phase);
    EXPECT_GE(t, starts[p]);
    if (p + 1 < starts.size()) {
      EXPECT_LT(t, starts[p + 1]);
    }
    EXPECT_EQ(s.grasped, s.phase != Phase::kRelease) << t;
  }
  EXPECT_EQ(to_string(Phase::kApproach), "approach");
  EXPECT_EQ(to_string(Phase::kPutDown), "put_down");
  EXPECT_EQ(to_string(Phase::kRelease), "release");
}

// ---- smooth, human-like motion ----------------------------------------------------------------

constexpr double kDt = 1e-3;

// Finite-difference speed, acceleration and jerk maxima of a position along the demonstration.
struct Derivatives {
  double speed = 0, acceleration = 0, jerk = 0;
};
template <typename F>
Derivatives derivatives(const Demonstration& d, F position, double from_s = 0) {
  Derivatives out;
  const int n = static_cast<int>(d.duration_s() / kDt);
  std::vector<V> p(static_cast<size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) p[static_cast<size_t>(i)] = position(d.at(i * kDt));
  for (auto i = static_cast<size_t>(from_s / kDt); i + 3 < p.size(); ++i) {
    out.speed = std::max(out.speed, (p[i + 1] - p[i]).norm() / kDt);
    out.acceleration = std::max(out.acceleration, (p[i + 2] - 2 * p[i + 1] + p[i]).norm() / (kDt * kDt));
    out.jerk = std::max(out.jerk, (p[i + 3] - 3 * p[i + 2] + 3 * p[i + 1] - p[i]).norm() / (kDt * kDt * kDt));
  }
  return out;
}

TEST(DemonstrationTest, NoJumpsBetweenMillisecondSamples) {
  constexpr double kMaxSpeed = 1.0;  // m/s: far above a person's placing motion
  for (uint64_t seed : {1u, 2u, 3u}) {
    const Demonstration d(turned_scene(), seed, geometry());
    Sample prev = d.at(0);
    double fastest = 0;
    for (double t = kDt; t <= d.duration_s(); t += kDt) {
      const Sample s = d.at(t);
      const auto a = peg_corners(prev.world_T_peg), b = peg_corners(s.world_T_peg);
      const auto ha = box_corners(prev.hand), hb = box_corners(s.hand);
      for (size_t i = 0; i < a.size(); ++i) {
        fastest = std::max(fastest, (b[i] - a[i]).norm() / kDt);
        ASSERT_LT((b[i] - a[i]).norm(), kMaxSpeed * kDt) << "peg corner " << i << " at t = " << t;
        ASSERT_LT((hb[i] - ha[i]).norm(), kMaxSpeed * kDt) << "hand corner " << i << " at t = " << t;
      }
      ASSERT_TRUE(s.world_T_block.isApprox(prev.world_T_block, 0));
      prev = s;
    }
    // A person moves the peg at tens of centimetres per second at most.
    EXPECT_GT(fastest, 0.1);
    EXPECT_LT(fastest, 0.6);
  }
}

TEST(DemonstrationTest, TheSmoothMotionHasBoundedAccelerationAndJerk) {
  // Without tremor: minimum-jerk moves joined at rest, so acceleration and jerk stay small; a
  // velocity step of 1 mm/s would show as 1000 m/s^3, an acceleration step of 0.1 m/s^2 as 100.
  for (uint64_t seed : {1u, 2u, 3u}) {
    const Demonstration d(without_tremor(turned_scene()), seed, geometry());
    const auto origin = derivatives(d, [](const Sample& s) { return V(s.world_T_peg.translation()); });
    const auto tip = derivatives(d, [](const Sample& s) { return V(s.world_T_peg * V(0.015, 0.015, 0.08)); });
    const auto hand = derivatives(d, [](const Sample& s) { return V(s.hand.world_T_box.translation()); });
    for (const auto& [name, m] : {std::pair{"origin", origin}, {"tip", tip}, {"hand", hand}}) {
      SCOPED_TRACE(std::string(name) + " seed " + std::to_string(seed));
      EXPECT_LT(m.speed, 0.6);
      EXPECT_LT(m.acceleration, 2.0);
      EXPECT_LT(m.jerk, 30.0);
    }
  }
}

TEST(DemonstrationTest, WithTremorTheJerkStaysWithinTheTremorsBound) {
  const DemonstrationConfig c = turned_scene();
  for (uint64_t seed : {4u, 5u}) {
    const Demonstration smooth(without_tremor(c), seed, geometry());
    const Demonstration d(c, seed, geometry());
    auto origin = [](const Sample& s) { return V(s.world_T_peg.translation()); };
    const auto n = derivatives(smooth, origin);
    const auto m = derivatives(d, origin);
    // The along-path jitter acts from the hover pause on, where the moves are slow.
    const double hover_s = smooth.phase_starts_s()[static_cast<size_t>(Phase::kPutDown)] - 0.4;
    const auto in_contact = derivatives(smooth, origin, hover_s);
    EXPECT_LT(in_contact.speed, 0.1) << "placing moves are slow";
    // x(t) = p(t + w(t)) + e(t) n(t): chain rule with |w^(k)| <= jitter w^k and the additive
    // tremor's |n'''| <= peak w^3 on each axis (w = 2 pi f_max); 20 % for the fading envelopes.
    const double w = 2 * std::numbers::pi * c.tremor_max_hz;
    const double jw = c.tremor_time_jitter_s * w;
    const double bound = 1.2 * (std::pow(1 + jw, 3) * n.jerk + 3 * (1 + jw) * n.acceleration * jw * w +
                                in_contact.speed * jw * w * w + std::sqrt(3.0) * c.tremor_peak_m * w * w * w);
    EXPECT_LT(m.jerk, bound) << "seed " << seed;
    EXPECT_GT(m.jerk, n.jerk) << "the tremor is there";
    EXPECT_LT(m.acceleration, 1.2 * (std::pow(1 + jw, 2) * n.acceleration + in_contact.speed * jw * w +
                                     std::sqrt(3.0) * c.tremor_peak_m * w * w));
  }
}

// ---- geometric consistency of the truth ---------------------------------------------------------

TEST(DemonstrationTest, ThePegEndsAtTheHolesBottomOverTwentySeeds) {
  const auto& g = geometry();
  const V bottom(g.hole_centre_m.x(), g.hole_centre_m.y(), g.hole_bottom_z_m);
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const Demonstration d(turned_scene(), seed, geometry());
    const Sample end = d.at(d.duration_s());
    const Eigen::Isometry3d p = block_T_peg(end);
    EXPECT_LT((p.translation() - bottom).norm(), 0.5e-3) << "seed " << seed;
    EXPECT_LT(Eigen::AngleAxisd(p.linear()).angle(), 1e-6) << "seed " << seed;
    EXPECT_FALSE(end.grasped);
    // The hand has left: its box is well away from where it held the peg.
    const V grip = end.world_T_peg * V(0, 0, d.config().grip_height_m);
    EXPECT_GT((end.hand.world_T_box.translation() - grip).norm(), 0.1) << "seed " << seed;
  }
}

TEST(DemonstrationTest, NeverPenetratesAndKeepsItsContactsOverTwentySeeds) {
  constexpr double kPenetrationTolerance = 0.05e-3;
  const auto& g = geometry();
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Demonstration d(turned_scene(), seed, geometry());
    const auto& starts = d.phase_starts_s();
    const double slide = starts[static_cast<size_t>(Phase::kSlide)];
    const double insert = starts[static_cast<size_t>(Phase::kInsert)];
    const double release = starts[static_cast<size_t>(Phase::kRelease)];
    double deepest = 0, off_face = 0, off_axis = 0, lowest_hand = INFINITY;
    for (double t = 0; t <= d.duration_s(); t += 2 * kDt) {
      const Sample s = d.at(t);
      const Eigen::Isometry3d p = block_T_peg(s);
      deepest = std::max(deepest, peg_penetration_m(g, p));
      if (t >= slide && t < insert) {
        // Sliding: the bottom face stays on the top face (its four corners at its height).
        for (int i = 0; i < 4; ++i)
          off_face = std::max(off_face, std::abs(peg_corners(p)[static_cast<size_t>(i)].z() - g.top_z_m()));
      }
      if (t >= insert && t < release) {
        // Inserting: on the hole's axis and square to it (a zero-clearance fit).
        off_axis = std::max(off_axis, (p.translation().head<2>() - g.hole_centre_m).norm());
        off_axis = std::max(off_axis, Eigen::AngleAxisd(p.linear()).angle() * g.peg_length_m);
      }
      for (const V& corner : box_corners(s.hand))
        lowest_hand = std::min(lowest_hand, (s.world_T_block.inverse() * corner).z());
    }
    EXPECT_LT(deepest, kPenetrationTolerance);
    EXPECT_LT(off_face, 1e-9);
    EXPECT_LT(off_axis, 1e-9);
    EXPECT_GT(lowest_hand, g.top_z_m()) << "the fingers stay above the block";
  }
}

TEST(DemonstrationTest, WhileGraspedTheFingersHoldThePegsUpperPart) {
  const Demonstration d(turned_scene(), 3, geometry());
  for (double t = 0; t < d.phase_starts_s().back(); t += 0.05) {
    const Sample s = d.at(t);
    const Eigen::Isometry3d peg_T_box = s.world_T_peg.inverse() * s.hand.world_T_box;
    EXPECT_TRUE(peg_T_box.translation().isApprox(V(0, 0, d.config().grip_height_m), 1e-9)) << t;
    EXPECT_TRUE(peg_T_box.linear().isIdentity(1e-9)) << t;
    EXPECT_EQ(s.hand.size_m, d.config().hand_box_size_m);
  }
}

// ---- the expected contact-state sequence --------------------------------------------------------

struct ExpectedState {
  const char* signature;  // libs/contact's DOF classification (see dof_signature)
  Phase phase;            // the phase the state begins in
  size_t contacts;        // elements of the relation
};
// free; the bottom face on the top face (its four corners, vertex-face); slid over the hole's
// edge (two corners on the top face, two on the rim edges: singular, with the rim's corners on
// the peg's bottom edges); over the hole, aligned (the corners exactly on the rim's corners:
// libs/contact finds no element, so it reads as free); in the hole (walls on the four sides);
// at the bottom.
const ExpectedState kExpected[] = {
    {"T m3 | R m3", Phase::kApproach, 0},
    {"T m2 d1 | R m1 d2", Phase::kPutDown, 4},
    {"T m1 tsm1 sd1 | R m1 sd2 singular", Phase::kSlide, 8},
    {"T m3 | R m3", Phase::kSlide, 0},
    {"T m1 c2 | R c3", Phase::kInsert, 16},
    {"T d1 c2 | R c3", Phase::kPush, 20},
};

void expect_the_thesis_sequence(const std::vector<ContactRun>& runs) {
  ASSERT_EQ(runs.size(), std::size(kExpected)) << [&] {
    std::string all;
    for (const auto& r : runs) all += "\n  " + dof_signature(r) + " (" + std::string(to_string(r.phase)) + ")";
    return all;
  }();
  for (size_t i = 0; i < runs.size(); ++i) {
    SCOPED_TRACE("state " + std::to_string(i));
    EXPECT_EQ(dof_signature(runs[i]), kExpected[i].signature);
    EXPECT_EQ(runs[i].phase, kExpected[i].phase) << to_string(runs[i].phase);
    EXPECT_EQ(runs[i].relation.contacts.size(), kExpected[i].contacts);
    EXPECT_GE(runs[i].frames, 3u) << "a state the camera sees, not a flicker";
  }
}

TEST(TruthContactSequenceTest, TwentySeedsGoThroughTheThesisStatesInOrder) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Demonstration d(turned_scene(), seed, geometry());
    const auto runs = truth_contact_sequence(d, models(), 30.0);
    expect_the_thesis_sequence(runs);
    if (runs.size() != std::size(kExpected)) continue;
    // On the top face: the peg's four bottom corners on it, pushing along its normal.
    const V up = d.world_T_block().linear() * V::UnitZ();
    for (const auto& c : runs[1].relation.contacts) {
      EXPECT_EQ(c.element.type, contact::ContactType::kVertexFace);
      EXPECT_NEAR(c.element.normal.dot(up), 1.0, 1e-9);
    }
    EXPECT_EQ(runs[1].analysis.dofs.translation, (contact::DofCounts{2, 1, 0}));
    EXPECT_TRUE(runs[2].analysis.singular);
    EXPECT_EQ(runs[4].analysis.dofs.translation, (contact::DofCounts{1, 0, 2}));
    EXPECT_EQ(runs[5].analysis.dofs.translation, (contact::DofCounts{0, 1, 2}));
    // The aligned state is the pause over the hole, and the last state lasts to the end.
    const Eigen::Isometry3d mouth = block_T_peg(d.at(0.5 * (runs[3].first_s + runs[3].last_s)));
    EXPECT_LT((mouth.translation() - V(0, 0, geometry().top_z_m())).norm(), 1e-9);
    EXPECT_NEAR(runs.back().last_s, d.duration_s(), 1.0 / 30.0);
  }
}

TEST(TruthContactSequenceTest, AtAThousandFramesASecondNoBriefStateIsMissed) {
  for (uint64_t seed : {1u, 11u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Demonstration d(turned_scene(), seed, geometry());
    expect_the_thesis_sequence(truth_contact_sequence(d, models(), 1000.0));
  }
}

TEST(TruthContactSequenceTest, TheTruthDoesNotDependOnWhereTheBlockStands) {
  DemonstrationConfig here;  // the block at the world origin, square to the world axes
  for (uint64_t seed : {3u, 8u}) {
    const auto a = truth_contact_sequence(Demonstration(here, seed, geometry()), models(), 30.0);
    const Demonstration turned(turned_scene(), seed, geometry());
    const auto b = truth_contact_sequence(turned, models(), 30.0);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].key, b[i].key);
      EXPECT_EQ(a[i].first_s, b[i].first_s);
      EXPECT_EQ(a[i].frames, b[i].frames);
      ASSERT_EQ(a[i].relation.contacts.size(), b[i].relation.contacts.size());
      // The elements are in world coordinates: the turned scene's are the others, moved.
      for (size_t k = 0; k < a[i].relation.contacts.size(); ++k) {
        const auto& ea = a[i].relation.contacts[k].element;
        const auto& eb = b[i].relation.contacts[k].element;
        EXPECT_LT((turned.world_T_block() * ea.point - eb.point).norm(), 1e-12);
        EXPECT_LT((turned.world_T_block().linear() * ea.normal - eb.normal).norm(), 1e-12);
      }
    }
  }
}

TEST(TruthContactSequenceTest, RejectsABadFrameRate) {
  const Demonstration d(DemonstrationConfig{}, 1, geometry());
  EXPECT_THROW(truth_contact_sequence(d, models(), 0.0), std::invalid_argument);
  EXPECT_THROW(truth_contact_sequence(d, models(), 30.0, -1e-4), std::invalid_argument);
  EXPECT_THROW(truth_contact_sequence(d, models(), 30.0, 0.0, -0.1), std::invalid_argument);
}

TEST(TruthContactSequenceTest, PassagesOfALooseFitAreLeftOutAndTheirNeighboursJoin) {
  // The catalogue's rectangular peg, 0.1 mm clearance: its corners cross the tolerance zone one
  // by one as it lifts off the rim and drops into the hole.
  const auto loose = PegInHoleModels::load(std::string(MITORI_MODELS_DIR) + "/../rect_peg");
  const Demonstration d(DemonstrationConfig{}, 1, loose.geometry);
  const auto every_run = truth_contact_sequence(d, loose, 15.0, 0.0, 0.0);
  const auto states = truth_contact_sequence(d, loose, 15.0);
  const auto brief = [](const ContactRun& r) { return static_cast<double>(r.frames) / 15.0 < kMinDwellS; };
  EXPECT_TRUE(std::any_of(every_run.begin(), every_run.end(), brief)) << "the passages this test is about";
  EXPECT_TRUE(std::none_of(states.begin(), states.end(), brief));
  EXPECT_LT(states.size(), every_run.size());
  for (size_t i = 1; i < states.size(); ++i) {
    EXPECT_NE(states[i].key, states[i - 1].key) << "neighbours of a passage in one state join";
    EXPECT_GT(states[i].first_s, states[i - 1].last_s);
  }
}

// ---- ways of demonstrating ------------------------------------------------------------------------

std::string sequence_text(const std::vector<ContactRun>& runs) {
  std::string all;
  for (const auto& r : runs)
    all += "\n  " + dof_signature(r) + " (" + std::string(to_string(r.phase)) + ", " + std::to_string(r.frames) +
           " frames)";
  return all;
}

TEST(WayTest, EachWayHasItsNameAndAnUnknownOneIsRefused) {
  for (const Way w : kWays) EXPECT_EQ(parse_way(to_string(w)), w);
  try {
    parse_way("sideways");
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'sideways'"));
    EXPECT_THAT(e.what(), HasSubstr("aligned, blind, tilted"));
  }
}

TEST(WayTest, TheAlignedWayIsTheDefaultAndTheOtherWaysLeaveItsSeedsAsTheyWere) {
  EXPECT_EQ(DemonstrationConfig{}.way, Way::kAligned);
  // The blind way only leaves out the pause over the hole: the same start, put-down and slide.
  const Demonstration aligned(played(Way::kAligned), 4, geometry());
  const Demonstration blind(played(Way::kBlind), 4, geometry());
  const double slide = aligned.phase_starts_s()[static_cast<size_t>(Phase::kSlide)];
  for (double t = 0; t < slide; t += 0.05)
    EXPECT_TRUE(aligned.at(t).world_T_peg.isApprox(blind.at(t).world_T_peg, 1e-12)) << t;
  EXPECT_LT(blind.duration_s(), aligned.duration_s() - 0.25);
}

TEST(WayTest, BlindTwentySeedsGoFromTheRimStraightIntoTheHole) {
  // The thesis's states without the pause aligned over the hole: the peg drops in as it comes
  // over it, so the singular rim state goes straight to the hole's (singular maintaining to
  // constraining, Figure 2.19).
  std::vector<ExpectedState> expected(std::begin(kExpected), std::end(kExpected));
  expected.erase(expected.begin() + 3);
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Demonstration d(played(Way::kBlind), seed, geometry());
    const auto runs = truth_contact_sequence(d, models(), 30.0);
    ASSERT_EQ(runs.size(), expected.size()) << sequence_text(runs);
    for (size_t i = 0; i < runs.size(); ++i) {
      EXPECT_EQ(dof_signature(runs[i]), expected[i].signature) << sequence_text(runs);
      EXPECT_EQ(runs[i].phase, expected[i].phase) << sequence_text(runs);
    }
    const auto plan = contact::plan_transition(runs[2].relation, runs[2].analysis, runs[3].relation, runs[3].analysis);
    EXPECT_EQ(plan.translation_skill, contact::SubSkill::kSingularMaintainingToConstraining);
  }
}

TEST(WayTest, TiltedTwentySeedsPutAnEdgeDownTurnItFlatAndSlideItIn) {
  const auto& g = geometry();
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Demonstration d(played(Way::kTilted), seed, g);
    double deepest = 0, lowest_hand = INFINITY;
    for (double t = 0; t <= d.duration_s(); t += 2 * kDt) {
      const Sample s = d.at(t);
      deepest = std::max(deepest, peg_penetration_m(g, block_T_peg(s)));
      for (const V& corner : box_corners(s.hand))
        lowest_hand = std::min(lowest_hand, (s.world_T_block.inverse() * corner).z());
    }
    EXPECT_LT(deepest, 0.05e-3);
    EXPECT_GT(lowest_hand, g.top_z_m()) << "the fingers stay above the block";
    const Eigen::Isometry3d down = d.set_down_block_T_peg();
    EXPECT_GT(Eigen::AngleAxisd(down.linear()).angle(), 0.1) << "put down tilted";
    // Free; the edge that faces the hole on the top face (its two corners); turned flat onto
    // it (a rotation make-contact); then the blind way's slide and drop.
    std::vector<ExpectedState> expected(std::begin(kExpected), std::end(kExpected));
    expected.erase(expected.begin() + 3);
    expected.insert(expected.begin() + 1, {"T m2 d1 | R m2 d1", Phase::kPutDown, 2});
    expected[2].phase = Phase::kTurn;
    const auto runs = truth_contact_sequence(d, models(), 30.0);
    ASSERT_EQ(runs.size(), expected.size()) << sequence_text(runs);
    for (size_t i = 0; i < runs.size(); ++i) {
      EXPECT_EQ(dof_signature(runs[i]), expected[i].signature) << sequence_text(runs);
      EXPECT_EQ(runs[i].phase, expected[i].phase) << sequence_text(runs);
      EXPECT_EQ(runs[i].relation.contacts.size(), expected[i].contacts) << sequence_text(runs);
    }
    const auto turn = contact::plan_transition(runs[1].relation, runs[1].analysis, runs[2].relation, runs[2].analysis);
    EXPECT_EQ(turn.rotation_skill, contact::SubSkill::kMakeContactRotation);
  }
}

// ---- seeds ----------------------------------------------------------------------------------------

bool same(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.matrix().array() == b.matrix().array()).all();
}

TEST(DemonstrationSeedTest, TheSameSeedGivesIdenticalSamples) {
  const Demonstration a(turned_scene(), 42, geometry());
  const Demonstration b(turned_scene(), 42, geometry());
  ASSERT_EQ(a.duration_s(), b.duration_s());
  EXPECT_EQ(a.phase_starts_s(), b.phase_starts_s());
  for (double t = 0; t <= a.duration_s(); t += 0.0137) {
    const Sample x = a.at(t), y = b.at(t);
    ASSERT_TRUE(same(x.world_T_peg, y.world_T_peg)) << t;
    ASSERT_TRUE(same(x.hand.world_T_box, y.hand.world_T_box)) << t;
    ASSERT_EQ(x.phase, y.phase);
    ASSERT_EQ(x.grasped, y.grasped);
  }
}

TEST(DemonstrationSeedTest, OtherSeedsDifferByMillimetresAndTenthsOfASecond) {
  std::vector<double> durations, set_down_y, start_x;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const Demonstration d(turned_scene(), seed, geometry());
    durations.push_back(d.duration_s());
    set_down_y.push_back(d.set_down_block_T_peg().translation().y());
    start_x.push_back(block_T_peg(d.at(0)).translation().x());
  }
  auto range = [](const std::vector<double>& v) {
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    return *hi - *lo;
  };
  EXPECT_GT(range(durations), 0.3);
  EXPECT_LT(range(durations), 0.3 * nominal_duration(DemonstrationTiming{}));
  EXPECT_GT(range(set_down_y), 0.015);
  EXPECT_LE(range(set_down_y), 2 * DemonstrationConfig{}.set_down_lateral_range_m);
  EXPECT_GT(range(start_x), 0.01);
  EXPECT_LE(range(start_x), 2 * DemonstrationConfig{}.start_position_variation_m + 1e-3);

  // Two seeds side by side: their phases start a few tenths of a second apart, their peg a
  // few millimetres to centimetres apart, and they end in the same place.
  const Demonstration a(turned_scene(), 1, geometry());
  const Demonstration b(turned_scene(), 2, geometry());
  double phase_gap = 0;
  for (size_t i = 0; i < kPhaseCount; ++i)
    phase_gap = std::max(phase_gap, std::abs(a.phase_starts_s()[i] - b.phase_starts_s()[i]));
  EXPECT_GT(phase_gap, 0.1);
  EXPECT_LT(phase_gap, 2.0);
  double apart = 0;
  for (double t = 0; t <= std::min(a.duration_s(), b.duration_s()); t += 0.01)
    apart = std::max(apart, (a.at(t).world_T_peg.translation() - b.at(t).world_T_peg.translation()).norm());
  EXPECT_GT(apart, 0.003);
  EXPECT_LT((a.at(a.duration_s()).world_T_peg.translation() - b.at(b.duration_s()).world_T_peg.translation()).norm(),
            1e-9);
}

// ---- tremor ----------------------------------------------------------------------------------------

TEST(TremorTest, BoundedDeterministicAndSeedDependent) {
  const Tremor a(9, 3, 8, 12), b(9, 3, 8, 12), c(10, 3, 8, 12);
  double peak = 0, differ = 0;
  for (double t = 0; t < 5; t += 1e-3) {
    for (size_t ch = 0; ch < 3; ++ch) {
      peak = std::max(peak, std::abs(a.value(ch, t)));
      ASSERT_EQ(a.value(ch, t), b.value(ch, t));
      differ = std::max(differ, std::abs(a.value(ch, t) - c.value(ch, t)));
    }
  }
  EXPECT_LE(peak, 1.0);
  EXPECT_GT(peak, 0.6);
  EXPECT_GT(differ, 0.5);
  EXPECT_THROW(Tremor(1, 3, 0, 12), std::invalid_argument);
  EXPECT_THROW(Tremor(1, 3, 12, 8), std::invalid_argument);
}

// Fraction of the signal's power (Hann-windowed DFT) within [lo_hz, hi_hz].
double band_fraction(const std::vector<double>& x, double dt, double lo_hz, double hi_hz) {
  const size_t n = x.size();
  double in = 0, all = 0;
  for (double f = 0.25; f <= 0.5 / dt; f += 0.25) {
    double re = 0, im = 0;
    for (size_t i = 0; i < n; ++i) {
      const double w = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n - 1));
      re += w * x[i] * std::cos(2 * std::numbers::pi * f * static_cast<double>(i) * dt);
      im += w * x[i] * std::sin(2 * std::numbers::pi * f * static_cast<double>(i) * dt);
    }
    const double p = re * re + im * im;
    all += p;
    if (f >= lo_hz && f <= hi_hz) in += p;
  }
  return in / all;
}

TEST(TremorTest, TheDemonstrationsTremorIsWithinItsAmplitudeAndBand) {
  const DemonstrationConfig c = turned_scene();
  for (uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Demonstration with(c, seed, geometry());
    const Demonstration smooth(without_tremor(c), seed, geometry());
    // While carried (before the hover pause, where it starts to fade) the tremor is free on
    // every axis: the difference to the smooth motion is the tremor itself.
    const double end = with.phase_starts_s()[static_cast<size_t>(Phase::kPutDown)] - 0.5;
    std::vector<double> axis[3];
    double peak[3] = {0, 0, 0}, turn = 0;
    for (double t = 0; t < end; t += kDt) {
      const Eigen::Isometry3d a = block_T_peg(with.at(t));
      const Eigen::Isometry3d n = smooth.nominal_block_T_peg(t);
      EXPECT_TRUE(n.isApprox(block_T_peg(smooth.at(t)), 1e-12));
      const V d = a.translation() - n.translation();
      for (int i = 0; i < 3; ++i) {
        axis[i].push_back(d(i));
        peak[i] = std::max(peak[i], std::abs(d(i)));
      }
      turn = std::max(turn, Eigen::AngleAxisd(a.linear() * n.linear().transpose()).angle());
    }
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(peak[i], c.tremor_peak_m + 1e-12) << "axis " << i;
      EXPECT_GE(peak[i], 0.4 * c.tremor_peak_m) << "axis " << i;
      EXPECT_GT(band_fraction(axis[i], kDt, 6.0, 14.0), 0.95) << "axis " << i;
    }
    // Physiological tremor: a tenth to three tenths of a millimetre.
    const double largest = std::max({peak[0], peak[1], peak[2]});
    EXPECT_GE(largest, 0.1e-3);
    EXPECT_LE(largest, 0.3e-3);
    EXPECT_LE(turn, std::sqrt(3.0) * c.tremor_rotation_peak_rad + 1e-12);
    EXPECT_GT(turn, 0.3 * c.tremor_rotation_peak_rad);
  }
}

TEST(TremorTest, InContactTheTremorOnlyMovesTheWayTheContactAllows) {
  const DemonstrationConfig c = turned_scene();
  const Demonstration with(c, 6, geometry());
  const Demonstration smooth(without_tremor(c), 6, geometry());
  const auto& starts = with.phase_starts_s();
  // Sliding sideways on the top face: the tremor moves the peg within the face and turns it
  // about the face's normal, and does move it.
  double along_face = 0;
  for (double t = starts[static_cast<size_t>(Phase::kSlide)]; t < starts[static_cast<size_t>(Phase::kSlide)] + 0.5;
       t += kDt) {
    const Eigen::Isometry3d a = block_T_peg(with.at(t));
    const Eigen::Isometry3d n = smooth.nominal_block_T_peg(t);
    EXPECT_NEAR(a.translation().z(), n.translation().z(), 1e-12);
    const V axis = Eigen::AngleAxisd(a.linear() * n.linear().transpose()).axis();
    const double angle = Eigen::AngleAxisd(a.linear() * n.linear().transpose()).angle();
    if (angle > 1e-9) {
      EXPECT_NEAR(std::abs(axis.z()), 1.0, 1e-9);
    }
    along_face = std::max(along_face, (a.translation() - n.translation()).norm());
  }
  EXPECT_GT(along_face, 0.05e-3);
  // Inserting: only along the hole's axis.
  for (double t = starts[static_cast<size_t>(Phase::kInsert)]; t < starts[static_cast<size_t>(Phase::kRelease)];
       t += kDt) {
    const Eigen::Isometry3d a = block_T_peg(with.at(t));
    EXPECT_LT(a.translation().head<2>().norm(), 1e-12);
    EXPECT_TRUE(a.linear().isIdentity(1e-12));
  }
}

}  // namespace
}  // namespace mitori::world

namespace mitori::world {
namespace {

// ---- prism pairs other than the shipped square one ---------------------------------------------

namespace prism {

using testing::PrismPair;

// A hexagonal peg (32 mm across its corners) in a hole turned 10 degrees, 0.2 mm clearance.
PrismPair hexagonal() {
  PrismPair p;
  p.peg_section = testing::regular_polygon(6, 0.016);
  p.clearance_m = 0.2e-3;
  p.hole_yaw_rad = 10 * std::numbers::pi / 180;
  return p;
}
// A 30 x 20 mm rectangular peg in a hole off the top face's centre, turned 25 degrees.
PrismPair turned_rectangle() {
  PrismPair p;
  p.peg_section = testing::rectangle(0.03, 0.02);
  p.clearance_m = 0.1e-3;
  p.hole_centre_m = Eigen::Vector2d(-0.012, 0.008);
  p.hole_yaw_rad = 25 * std::numbers::pi / 180;
  return p;
}
// A 30 mm square peg 100 mm long through a hole through the block, 0.05 mm clearance.
PrismPair through_square() {
  PrismPair p;
  p.peg_section = testing::rectangle(0.03, 0.03);
  p.peg_length_m = 0.1;
  p.clearance_m = 0.05e-3;
  p.through = true;
  return p;
}

// A triangular peg (side 30 mm) in a hole with 0.2 mm clearance.
PrismPair triangular() {
  PrismPair p;
  p.peg_section = testing::regular_polygon(3, 0.03 / std::sqrt(3.0));
  p.clearance_m = 0.2e-3;
  return p;
}

// The hexagonal pair with a 1 mm chamfer at the hole's mouth.
PrismPair chamfered_hexagon() {
  PrismPair p = hexagonal();
  p.chamfer_m = 1e-3;
  return p;
}

PegInHoleModels load(const PrismPair& pair, const std::string& name) {
  return testing::write_pair(pair, std::filesystem::temp_directory_path() / "mitori_prism_pairs" / name);
}

constexpr double kDeg = std::numbers::pi / 180;

}  // namespace prism

TEST(PrismPairTest, AHexagonalPegsHoleIsReadWithItsClearanceAndTurn) {
  const auto g = prism::load(prism::hexagonal(), "hexagon").geometry;
  EXPECT_EQ(g.peg_section_m.size(), 6u);
  EXPECT_NEAR(g.clearance_m, 0.2e-3, 1e-9);
  EXPECT_NEAR(g.play_m, 0.4e-3, 1e-9);  // against one flat, two clearances from the one opposite
  // The hexagon looks the same every 60 degrees: 10 is the smallest turn that matches.
  EXPECT_NEAR(g.hole_yaw_rad, 10 * prism::kDeg, 1e-9);
  EXPECT_NEAR(g.hole_centre_m.norm(), 0.0, 1e-9);
  EXPECT_NEAR(g.hole_depth_m(), 0.04, 1e-12);
  EXPECT_FALSE(g.hole_through);
  // The hole's section is the peg's offset by the clearance, vertex for vertex.
  const auto offset = parts::offset_polygon(g.peg_section_m, 0.2e-3);
  for (size_t i = 0; i < offset.size(); ++i) EXPECT_LT((offset[i] - g.hole_section_m[i]).norm(), 1e-9) << i;
}

TEST(PrismPairTest, ATurnedOffCentreRectangularHoleIsFoundWhereItIs) {
  const auto g = prism::load(prism::turned_rectangle(), "turned_rectangle").geometry;
  EXPECT_NEAR(g.clearance_m, 0.1e-3, 1e-9);
  EXPECT_NEAR(g.play_m, 0.2e-3, 1e-9);
  EXPECT_NEAR(g.hole_yaw_rad, 25 * prism::kDeg, 1e-9);  // not 205: the smallest turn
  EXPECT_TRUE(g.hole_centre_m.isApprox(Eigen::Vector2d(-0.012, 0.008), 1e-9));
  EXPECT_NEAR(g.block_T_hole.translation().z(), 0.06, 1e-12);  // at the mouth
  EXPECT_NEAR(g.hole_depth_m(), 0.04, 1e-12);
  // The centred peg touches no wall; 0.15 mm along the hole's x it is 0.05 mm into one.
  const Eigen::Isometry3d bottom = g.block_T_hole * Eigen::Translation3d(0, 0, -0.03);
  EXPECT_EQ(peg_penetration_m(g, bottom), 0.0);
  EXPECT_NEAR(peg_penetration_m(g, bottom * Eigen::Translation3d(0.15e-3, 0, 0)), 0.05e-3, 1e-9);
  EXPECT_NEAR(peg_penetration_m(g, bottom * Eigen::Translation3d(0, -0.3e-3, 0)), 0.2e-3, 1e-9);
}

TEST(PrismPairTest, ATriangularHolesPlayIsThreeClearancesFromACornerToTheWallOpposite) {
  const auto g = prism::load(prism::triangular(), "triangle").geometry;
  EXPECT_NEAR(g.clearance_m, 0.2e-3, 1e-9);
  // Pushed into a corner (two clearances from the centre along its bisector), the peg stands
  // one clearance plus those two from the third wall.
  EXPECT_NEAR(g.play_m, 0.6e-3, 1e-9);
}

// The truth's relation of a peg at the bottom of a hole with clearance is one state wherever in
// the play it rests: centred, against one wall (the opposite one two clearances away), or in a
// corner. Elements by type and features, sorted.
TEST(PrismPairTest, APegAtTheBottomOfALooseHoleIsInOneStateWhereverItRests) {
  for (const auto& [pair, name] :
       {std::pair{prism::turned_rectangle(), "turned_rectangle"}, std::pair{prism::hexagonal(), "hexagon"}}) {
    const auto models = prism::load(pair, name);
    const auto& g = models.geometry;
    const auto elements = [&](double dx, double dy) {
      const Eigen::Isometry3d block_T_peg = g.block_T_hole * Eigen::Translation3d(dx, dy, -g.hole_depth_m());
      std::vector<std::tuple<int, int, int>> out;
      for (const auto& c : contact::detect_contacts(models.peg, block_T_peg, models.block,
                                                    Eigen::Isometry3d::Identity(), truth_tolerance_m(g))
                               .contacts)
        out.emplace_back(static_cast<int>(c.element.type), c.grasped_feature, c.environment_feature);
      std::sort(out.begin(), out.end());
      return out;
    };
    const auto centred = elements(0, 0);
    ASSERT_FALSE(centred.empty()) << name;
    // In the hole frame the first edge's normal is the peg's section's; lean on that wall and
    // on its neighbour (just inside: the walls hold it).
    const Eigen::Vector2d n0 = parts::edge_normal(g.peg_section_m, 0), n1 = parts::edge_normal(g.peg_section_m, 1);
    const double c = g.clearance_m * 0.999;
    const Eigen::Vector2d against_one = n0 * c;
    Eigen::Matrix2d walls;
    walls << n0.transpose(), n1.transpose();
    const Eigen::Vector2d in_corner = walls.inverse() * Eigen::Vector2d(c, c);
    EXPECT_EQ(elements(against_one.x(), against_one.y()), centred) << name << ": against one wall";
    EXPECT_EQ(elements(in_corner.x(), in_corner.y()), centred) << name << ": in a corner";
  }
}

TEST(PrismPairTest, AThroughHoleIsReadToTheBlocksBottom) {
  const auto g = prism::load(prism::through_square(), "through_square").geometry;
  EXPECT_TRUE(g.hole_through);
  EXPECT_NEAR(g.hole_bottom_z_m, 0.0, 1e-12);
  EXPECT_NEAR(g.hole_depth_m(), 0.06, 1e-12);
  EXPECT_NEAR(g.clearance_m, 0.05e-3, 1e-9);
  EXPECT_EQ(g.hole_yaw_rad, 0.0);
  // Through the hole the peg can stand on the table, below the block's bottom: no penetration.
  EXPECT_EQ(peg_penetration_m(g, g.block_T_hole * Eigen::Translation3d(0, 0, -0.07)), 0.0);
}

TEST(PrismPairTest, AChamferWidensTheMouth) {
  const auto g = prism::load(prism::chamfered_hexagon(), "chamfered_hexagon").geometry;
  EXPECT_NEAR(g.chamfer_m, 1e-3, 1e-12);
  EXPECT_NEAR(g.clearance_m, 0.2e-3, 1e-9);
  EXPECT_NEAR(g.hole_yaw_rad, 10 * prism::kDeg, 1e-9);
  EXPECT_NEAR(g.hole_depth_m(), 0.04, 1e-12);
  // Across a flat of the hexagon (its normal at 30 degrees in the hole frame), 0.5 mm beyond the
  // walls: in the hole 0.8 mm above the walls' top, in the block 0.2 mm above it, 0.3 mm below the
  // slope (0.21 mm across it).
  const double apothem = 0.016 * std::cos(30 * prism::kDeg) + 0.2e-3;
  const auto point = [&](double above_walls_m) {
    const V out(std::cos(30 * prism::kDeg), std::sin(30 * prism::kDeg), 0);
    return V(g.block_T_hole * (V((apothem + 0.5e-3) * out) + V(0, 0, -1e-3 + above_walls_m)));
  };
  EXPECT_TRUE(g.in_hole(point(0.8e-3)));
  EXPECT_FALSE(g.in_hole(point(0.2e-3)));
  EXPECT_NEAR(g.block_depth_m(point(0.2e-3)), 0.3e-3 / std::sqrt(2.0), 1e-9);
  EXPECT_EQ(g.mouth_section_m().size(), 6u);
}

TEST(PrismPairTest, APegThatIsNotThePrismOfTheHoleIsRejected) {
  const auto hexagon = prism::load(prism::hexagonal(), "hexagon");
  const auto rectangle = prism::load(prism::turned_rectangle(), "turned_rectangle");
  const auto message = [](const contact::Polyhedron& peg, const contact::Polyhedron& block) -> std::string {
    try {
      PairGeometry::from_models(peg, block);
    } catch (const contact::ModelError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_THAT(message(hexagon.peg, rectangle.block), HasSubstr("does not fit the hole"));
  auto stepped = hexagon.peg;  // a vertex of the top cap half way down
  for (auto& v : stepped.vertices)
    if (v.z() > 0.01) {
      v.z() = 0.04;
      break;
    }
  EXPECT_THAT(message(stepped, hexagon.block), HasSubstr("neither cap"));
  auto wide = hexagon.peg;  // 0.5 mm wider across: more than the clearance
  for (auto& v : wide.vertices) v.head<2>() *= 1.03;
  EXPECT_THAT(message(wide, hexagon.block), HasSubstr("does not fit the hole"));
}

TEST(PrismPairTest, TheDemonstrationNeverPenetratesAndGoesThroughContactStates) {
  for (const auto& [name, pair] : {std::pair{"hexagon", prism::hexagonal()},
                                   {"turned_rectangle", prism::turned_rectangle()},
                                   {"through_square", prism::through_square()},
                                   {"chamfered_hexagon", prism::chamfered_hexagon()}}) {
    const auto models = prism::load(pair, name);
    const auto& g = models.geometry;
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const Way way = kWays[seed % std::size(kWays)];
      SCOPED_TRACE(std::string(name) + " seed " + std::to_string(seed) + " " + std::string(to_string(way)));
      const Demonstration d(played(way), seed, g);
      double deepest = 0, lowest_hand = INFINITY;
      for (double t = 0; t <= d.duration_s(); t += 0.01) {
        const Sample s = d.at(t);
        deepest = std::max(deepest, peg_penetration_m(g, s.block_T_peg));
        for (const V& corner : box_corners(s.hand))
          lowest_hand = std::min(lowest_hand, (s.world_T_block.inverse() * corner).z());
      }
      EXPECT_LT(deepest, 0.05e-3);
      EXPECT_GT(lowest_hand, g.top_z_m()) << "the fingers stay above the block";
      // It ends at the hole's bottom, in line with the hole.
      const Eigen::Isometry3d end = d.at(d.duration_s()).block_T_peg;
      EXPECT_TRUE(end.isApprox(g.block_T_hole * Eigen::Translation3d(0, 0, -g.hole_depth_m()), 1e-9));
      // Free, then on the top face (its bottom's corners on it), over the rim, free over and in
      // the hole (there is room around it), at its bottom.
      const auto runs = truth_contact_sequence(d, models, 30.0);
      ASSERT_GE(runs.size(), 4u);
      EXPECT_TRUE(runs.front().relation.contacts.empty());
      EXPECT_EQ(runs[1].phase, Phase::kPutDown);
      EXPECT_FALSE(runs[1].relation.contacts.empty());
      for (const auto& c : runs[1].relation.contacts) EXPECT_EQ(c.element.type, contact::ContactType::kVertexFace);
      // In a blind hole the peg ends on its bottom; through one, on the table, which is not the block.
      if (!g.hole_through) {
        EXPECT_GE(runs.back().phase, Phase::kInsert);
      }
    }
  }
}

TEST(PrismPairTest, ThePartSizedDefaultsFollowTheParts) {
  const auto hexagon = prism::load(prism::hexagonal(), "hexagon");
  const Demonstration square(DemonstrationConfig{}, 1, geometry());
  const Demonstration hex(DemonstrationConfig{}, 1, hexagon.geometry);
  // The shipped pair gets the values as they are.
  EXPECT_EQ(square.config().hand_box_size_m, DemonstrationConfig{}.hand_box_size_m);
  EXPECT_EQ(square.config().grip_height_m, DemonstrationConfig{}.grip_height_m);
  // The hexagon is 32 mm across its corners, 27.7 mm across its flats.
  EXPECT_NEAR(hex.config().hand_box_size_m.x(), 0.036 * 32 / 30, 1e-9);
  EXPECT_NEAR(hex.config().hand_box_size_m.y(), 0.05 * 16 * std::sqrt(3.0) / 30, 1e-9);
  // A deeper hole raises the grip, so that the fingers stay above the top face.
  auto deep_pair = prism::hexagonal();
  deep_pair.hole_depth_m = 0.05;
  const auto deep = prism::load(deep_pair, "deep_hexagon");
  EXPECT_GT(Demonstration(DemonstrationConfig{}, 1, deep.geometry).config().grip_height_m,
            hex.config().grip_height_m + 0.009);
  // Beside the turned, off-centre hole, on whichever side has the most room, the peg is put
  // down clear of the hole and on the block.
  const auto turned = prism::load(prism::turned_rectangle(), "turned_rectangle");
  const Demonstration t(DemonstrationConfig{}, 1, turned.geometry);
  EXPECT_EQ(peg_penetration_m(turned.geometry, t.set_down_block_T_peg()), 0.0);
  // Where no strip is wide enough for the peg, the demonstration says so.
  auto cramped = prism::turned_rectangle();
  cramped.block_size_m = V(0.045, 0.045, 0.06);
  cramped.hole_centre_m.setZero();
  const auto small = prism::load(cramped, "cramped");
  try {
    Demonstration(DemonstrationConfig{}, 1, small.geometry);
    FAIL() << "a block without room beside the hole was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("strip"));
  }
}

}  // namespace
}  // namespace mitori::world
