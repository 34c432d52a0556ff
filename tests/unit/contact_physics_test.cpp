// The world's contact physics: the peg held in the fingers' soft grasp against the holed block,
// by pure position control of the hand. It rests on a face with the spring's force, goes down
// the hole when aligned, jams when its tip is 2 mm off the axis, is straightened by the grasp
// when only tilted about its tip, slides with Coulomb friction, never passes through, falls
// into place when released, stays stable pressed on every wall, and does the same thing twice.
// The block stands turned and away from the origin, so world and block frames differ.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

#include "mitori/world/contact_physics.hpp"
#include "support/prism_pairs.hpp"

namespace mitori::world {
namespace {

using V = Eigen::Vector3d;

constexpr double kDtS = 0.002;
constexpr double kWeightN = 0.19 * 9.81;

const PegInHoleModels& models() {
  static const PegInHoleModels m = PegInHoleModels::load(MITORI_MODELS_DIR);
  return m;
}
const PairGeometry& geometry() { return models().geometry; }

// The block somewhere on the table and turned, so world and block frames differ.
Eigen::Isometry3d world_T_block() {
  return Eigen::Translation3d(0.45, -0.12, 0.0) * Eigen::AngleAxisd(0.5, V::UnitZ());
}

// The fingers hold the peg 60 mm up its length, the hand's axes along the peg's.
Eigen::Isometry3d hand_T_peg() { return Eigen::Isometry3d(Eigen::Translation3d(0, 0, -0.06)); }

// A peg pose in the block frame: its bottom centre at (x, y) from the hole's axis and
// `height_m` above the top face, tilted by `tilt_rad` about the block's y axis.
Eigen::Isometry3d block_T_peg(double x_m, double y_m, double height_m, double tilt_rad = 0) {
  const auto& g = geometry();
  return Eigen::Translation3d(g.hole_centre_m.x() + x_m, g.hole_centre_m.y() + y_m, g.top_z_m() + height_m) *
         Eigen::AngleAxisd(tilt_rad, V::UnitY());
}

// Where the hand is when it would hold the peg at block_T_peg with the grasp relaxed.
Eigen::Isometry3d hand_for(const Eigen::Isometry3d& block_T_peg) {
  return world_T_block() * block_T_peg * hand_T_peg().inverse();
}

Eigen::Isometry3d in_block(const Eigen::Isometry3d& world_T_peg) { return world_T_block().inverse() * world_T_peg; }

double tilt_rad(const Eigen::Isometry3d& world_T_peg) {
  return std::acos(std::clamp(world_T_peg.linear().col(2).z(), -1.0, 1.0));
}

struct Extremes {
  double peak_force_n = 0;
  double max_depth_m = 0;
  double max_tilt_rad = 0;
};

// Steps the physics while the hand moves at `speed_m_s` in a straight line from hand pose
// `from` to `to` (turning evenly on the way), then holds it there for hold_s.
Extremes drive(ContactPhysics& physics, const Eigen::Isometry3d& from, const Eigen::Isometry3d& to, double speed_m_s,
               double hold_s, const std::function<void(const PhysicsStep&)>& each = {}) {
  const double distance_m = (to.translation() - from.translation()).norm();
  const int moving = std::max(1, static_cast<int>(std::ceil(distance_m / (speed_m_s * kDtS))));
  const int total = moving + static_cast<int>(std::ceil(hold_s / kDtS));
  const Eigen::Quaterniond q0(from.linear()), q1(to.linear());
  Extremes run;
  for (int i = 1; i <= total; ++i) {
    const double s = std::min(1.0, static_cast<double>(i) / moving);
    Eigen::Isometry3d hand = Eigen::Isometry3d::Identity();
    hand.linear() = q0.slerp(s, q1).toRotationMatrix();
    hand.translation() = from.translation() + s * (to.translation() - from.translation());
    const PhysicsStep& step = physics.step(hand, kDtS);
    run.peak_force_n = std::max(run.peak_force_n, step.peak_contact_force_n);
    run.max_depth_m = std::max(run.max_depth_m, step.max_depth_m);
    run.max_tilt_rad = std::max(run.max_tilt_rad, tilt_rad(step.world_T_peg));
    if (each) each(step);
  }
  return run;
}

ContactPhysics grasped_at(const Eigen::Isometry3d& block_T_peg, const PhysicsOptions& options = {}) {
  ContactPhysics physics(models(), world_T_block(), options);
  physics.grasp(hand_for(block_T_peg), hand_T_peg());
  return physics;
}

// The peg tilted by `tilt_deg` about the block's y axis through the hand's origin, the hand
// over (x, 0) from the hole's axis with the upright peg's bottom `height_m` above the top face.
Eigen::Isometry3d tilted_about_hand(double x_m, double height_m, double tilt_deg) {
  return block_T_peg(x_m, 0, height_m) * hand_T_peg().inverse() *
         Eigen::AngleAxisd(tilt_deg * std::numbers::pi / 180, V::UnitY()) * hand_T_peg();
}

double bottom_above_top_m(const PhysicsStep& s) {
  return in_block(s.world_T_peg).translation().z() - geometry().top_z_m();
}

// On the top face's strip beside the hole (it is 35 mm wide for the 30 mm peg).
constexpr double kStripX = 0.0325;

struct Pressed {
  Eigen::Isometry3d world_T_hand;
  PhysicsStep step;
};
// The hand lowers the peg slowly until it first touches, then goes on `press_m` further and
// holds still for a second.
Pressed press(ContactPhysics& physics, const Eigen::Isometry3d& start, double press_m) {
  Eigen::Isometry3d hand = hand_for(start);
  while (physics.step(hand, kDtS).contacts.empty()) hand.translation().z() -= 0.002 * kDtS;
  const Eigen::Isometry3d pressed = Eigen::Translation3d(0, 0, -press_m) * hand;
  drive(physics, hand, pressed, 0.005, 1.0);
  return {pressed, physics.step(pressed, kDtS)};
}

TEST(ContactPhysicsTest, RestsOnTheTopFaceWithTheSpringsForce) {
  // The hand goes 5 mm below where the relaxed grasp would hold the peg on the face.
  const auto start = block_T_peg(kStripX, 0, 0.005);
  const auto pressed = block_T_peg(kStripX, 0, -0.005);
  auto physics = grasped_at(start);

  drive(physics, hand_for(start), hand_for(pressed), 0.010, 1.0);

  const PhysicsStep& s = physics.step(hand_for(pressed), kDtS);
  const double force_n = s.contact_wrench_world.force_n.z();
  EXPECT_NEAR(force_n, 3000 * 0.005 + kWeightN, 0.02 * (3000 * 0.005 + kWeightN));
  EXPECT_NEAR(force_n, 3000 * (0.005 - s.max_depth_m) + kWeightN, 1e-3);  // the spring less the penetration
  EXPECT_NEAR(s.contact_wrench_world.force_n.head<2>().norm(), 0.0, 1e-3);
  EXPECT_GT(s.max_depth_m, 0.0);  // the contact's spring alone: the clearance widens only the hole
  EXPECT_LT(s.max_depth_m, 3e-5);
  EXPECT_NEAR(bottom_above_top_m(s), -s.max_depth_m, 1e-7);
  EXPECT_LT(tilt_rad(s.world_T_peg), 1e-5);
  for (const auto& c : s.contacts) EXPECT_GT(c.normal_world.z(), 0.999);
  // The fingers push the peg down with all of it but the weight (hand axes = world axes here).
  EXPECT_NEAR(s.grasp_wrench_hand.force_n.z(), -(force_n - kWeightN), 1e-3);
  EXPECT_NEAR(s.grasp_wrench_hand.torque_nm.norm(), 0.0, 1e-4);
}

TEST(ContactPhysicsTest, ThePressFromFirstContactIsTheSpringsAlone) {
  // Before it touches, the spring already carries the weight: from first contact on, the
  // contact takes the weight back and the hand's travel adds stiffness x travel.
  auto physics = grasped_at(block_T_peg(kStripX, 0, 0.002));

  const PhysicsStep s = press(physics, block_T_peg(kStripX, 0, 0.002), 0.005).step;

  EXPECT_NEAR(s.contact_wrench_world.force_n.z(), 3000 * 0.005, 0.02 * 3000 * 0.005);
}

TEST(ContactPhysicsTest, AlignedPegGoesDownTheHoleFreely) {
  const auto start = block_T_peg(0, 0, 0.010);
  const auto end = block_T_peg(0, 0, -geometry().hole_depth_m() + 0.001);
  auto physics = grasped_at(start);

  const Extremes run = drive(physics, hand_for(start), hand_for(end), 0.020, 0.3);

  const PhysicsStep& s = physics.step(hand_for(end), kDtS);
  const double sag_m = kWeightN / 3000;
  EXPECT_NEAR(in_block(s.world_T_peg).translation().z(), geometry().hole_bottom_z_m + 0.001 - sag_m, 1e-4);
  EXPECT_LT(run.peak_force_n, 2.0);
}

// Pure position control straight down to 30 mm below the top face: the peg sits on the rim,
// tips over it in the soft grasp, and the spring's compression goes into the contact.
void expect_jams(const Eigen::Isometry3d& start, const Eigen::Isometry3d& end) {
  auto physics = grasped_at(start);
  double lowest_m = 1;

  const Extremes run = drive(physics, hand_for(start), hand_for(end), 0.020, 0.5,
                             [&](const PhysicsStep& s) { lowest_m = std::min(lowest_m, bottom_above_top_m(s)); });

  EXPECT_GT(lowest_m, -0.004);  // the bottom's centre, tipped a few mm, not in the hole
  EXPECT_GT(run.peak_force_n, 50.0);
  EXPECT_GT(run.max_tilt_rad, 5 * std::numbers::pi / 180);
  EXPECT_LT(run.max_depth_m, 5e-4);
}

TEST(ContactPhysicsTest, PegTwoMillimetresOffTheAxisJams) {
  expect_jams(block_T_peg(0.002, 0, 0.005), block_T_peg(0.002, 0, -0.030));
}

TEST(ContactPhysicsTest, PegTiltedTwoDegreesAboutTheHandJams) {
  // The hand over the hole's axis, turned: the peg's tip misses the axis by 60 mm x sin 2°.
  expect_jams(tilted_about_hand(0, 0.007, 2), tilted_about_hand(0, -0.030, 2));
  expect_jams(tilted_about_hand(0, 0.007, -2), tilted_about_hand(0, -0.030, -2));
}

TEST(ContactPhysicsTest, TwoDegreeTiltAboutTheTipIsStraightenedByTheGrasp) {
  // The tip on the axis: it enters, the rim turns it upright in the soft grasp, and it goes
  // down; a 10-degree tilt cannot enter and stays on the rim.
  const auto down = [](double tilt_deg) {
    const double tilt = tilt_deg * std::numbers::pi / 180;
    const auto end = block_T_peg(0, 0, -0.030, tilt);
    auto physics = grasped_at(block_T_peg(0, 0, 0.005, tilt));
    const Extremes run = drive(physics, hand_for(block_T_peg(0, 0, 0.005, tilt)), hand_for(end), 0.020, 0.3);
    return std::pair{run, physics.step(hand_for(end), kDtS)};
  };

  const auto [run, s] = down(2);
  const auto [steep_run, steep] = down(10);

  EXPECT_LT(bottom_above_top_m(s), -0.028);
  EXPECT_LT(tilt_rad(s.world_T_peg), 0.6 * std::numbers::pi / 180);
  EXPECT_LT(run.peak_force_n, 20.0);
  EXPECT_GT(bottom_above_top_m(steep), -0.008);
  EXPECT_GT(steep_run.peak_force_n, 50.0);
}

TEST(ContactPhysicsTest, SlidingFrictionIsCoulombs) {
  auto physics = grasped_at(block_T_peg(kStripX, -0.010, 0.002));
  const Eigen::Isometry3d hand = press(physics, block_T_peg(kStripX, -0.010, 0.002), 0.005).world_T_hand;
  const V drag_world = world_T_block().linear() * V::UnitY();
  int step = 0;
  double worst = 0;

  drive(physics, hand, Eigen::Translation3d(0.020 * drag_world) * hand, 0.010, 0.0, [&](const PhysicsStep& s) {
    if (++step < 250 || step > 750) return;  // sliding steadily, between 0.5 s and 1.5 s
    const V tangential(s.contact_wrench_world.force_n.x(), s.contact_wrench_world.force_n.y(), 0);
    worst = std::max(worst, std::abs(tangential.norm() / s.contact_wrench_world.force_n.z() - 0.3));
    EXPECT_LT(tangential.normalized().dot(drag_world), -0.99);
  });

  EXPECT_LT(worst, 0.3 * 0.03);
}

TEST(ContactPhysicsTest, SameInputsGiveBitIdenticalRuns) {
  const auto start = block_T_peg(0.002, 0.001, 0.005);
  const auto end = block_T_peg(0.002, 0.001, -0.030);
  auto first = grasped_at(start);
  auto second = grasped_at(start);
  std::vector<PhysicsStep> trace;
  const Extremes run =
      drive(first, hand_for(start), hand_for(end), 0.020, 0.0, [&](const PhysicsStep& s) { trace.push_back(s); });
  ASSERT_GT(run.peak_force_n, 20.0);  // the runs include hard contact

  size_t i = 0;
  drive(second, hand_for(start), hand_for(end), 0.020, 0.0, [&](const PhysicsStep& s) {
    ASSERT_LT(i, trace.size());
    EXPECT_TRUE(s.world_T_peg.matrix() == trace[i].world_T_peg.matrix()) << "step " << i;
    EXPECT_TRUE(s.grasp_wrench_hand == trace[i].grasp_wrench_hand) << "step " << i;
    EXPECT_TRUE(s.contact_wrench_world == trace[i].contact_wrench_world) << "step " << i;
    ++i;
  });
  EXPECT_EQ(i, trace.size());
}

TEST(ContactPhysicsTest, TwoHundredNewtonsDoNotPushThrough) {
  const double press_m = 200.0 / 3000;
  const double bottom_m = -geometry().hole_depth_m();
  for (const auto& [name, start] :
       {std::pair{"on the face", block_T_peg(kStripX, 0, 0.002)}, std::pair{"on the rim", block_T_peg(0.002, 0, 0.002)},
        std::pair{"at the bottom", block_T_peg(0, 0, bottom_m + 0.002)}}) {
    SCOPED_TRACE(name);
    auto physics = grasped_at(start);
    const Eigen::Isometry3d pressed = Eigen::Translation3d(0, 0, -press_m - 0.002) * hand_for(start);

    const Extremes run = drive(physics, hand_for(start), pressed, 0.050, 0.5);

    EXPECT_GT(run.peak_force_n, 150.0);
    EXPECT_LT(run.max_depth_m, 1e-3);
  }
}

// Steps a released peg for `duration_s` and returns how far it moved over the last 0.1 s.
double settle(ContactPhysics& physics, double duration_s) {
  const Eigen::Isometry3d hand = Eigen::Isometry3d::Identity();  // not holding anything
  Eigen::Isometry3d before = physics.world_T_peg();
  const int steps = static_cast<int>(duration_s / kDtS);
  for (int i = 0; i < steps; ++i) {
    if (i == steps - 50) before = physics.world_T_peg();
    physics.step(hand, kDtS);
  }
  return (physics.world_T_peg().translation() - before.translation()).norm();
}

TEST(ContactPhysicsTest, ReleasedInTheHoleThePegFallsToTheBottom) {
  const auto held = block_T_peg(0, 0, -geometry().hole_depth_m() + 0.005);
  auto physics = grasped_at(held);
  drive(physics, hand_for(held), hand_for(held), 1.0, 0.1);

  physics.release();
  const double moving_m = settle(physics, 1.0);

  EXPECT_FALSE(physics.grasped());
  EXPECT_LT(moving_m, 1e-6);
  EXPECT_NEAR(in_block(physics.world_T_peg()).translation().z(), geometry().hole_bottom_z_m, 2e-4);
  EXPECT_LT(tilt_rad(physics.world_T_peg()), 0.5 * std::numbers::pi / 180);
}

TEST(ContactPhysicsTest, ReleasedOnTheTopFaceThePegStaysThere) {
  auto physics = grasped_at(block_T_peg(kStripX, 0, 0.002));
  const PhysicsStep resting = press(physics, block_T_peg(kStripX, 0, 0.002), 0.001).step;

  physics.release();
  const double moving_m = settle(physics, 1.0);

  const Eigen::Isometry3d b = in_block(physics.world_T_peg());
  EXPECT_LT(moving_m, 1e-6);
  EXPECT_NEAR(b.translation().z(), geometry().top_z_m(), 2e-4);
  EXPECT_LT((b.translation() - in_block(resting.world_T_peg).translation()).head<2>().norm(), 1e-4);
}

TEST(ContactPhysicsTest, PlacedAboveTheTableThePegLandsOnIt) {
  ContactPhysics physics(models(), world_T_block(), {});
  physics.place(Eigen::Isometry3d(Eigen::Translation3d(0.2, 0.2, 0.01)));

  const double moving_m = settle(physics, 1.0);

  EXPECT_LT(moving_m, 1e-6);
  EXPECT_NEAR(physics.world_T_peg().translation().z(), 0.0, 1e-5);
  EXPECT_NEAR(physics.world_T_peg().translation().head<2>().norm(), std::hypot(0.2, 0.2), 1e-6);
}

TEST(ContactPhysicsTest, ContactStiffnessDoesNotDependOnTheSpacing) {
  // Lying flat under its weight, the peg touches along its bottom's perimeter, 4 x 30 mm;
  // each bottom corner also stands for half a step up its vertical edge, a few percent more.
  const double expected_m = kWeightN / (1e6 * 4);
  for (double spacing_m : {0.0005, 0.001, 0.002}) {
    SCOPED_TRACE(spacing_m);
    PhysicsOptions options;
    options.sample_spacing_m = spacing_m;
    ContactPhysics physics(models(), world_T_block(), options);
    physics.place(world_T_block() * block_T_peg(kStripX, 0, 0));

    settle(physics, 0.5);

    EXPECT_NEAR(physics.step(Eigen::Isometry3d::Identity(), kDtS).max_depth_m, expected_m, 0.04 * expected_m);
  }
}

// Grasped half-way down the hole, the hand turns 5 degrees about the peg's axis and moves
// 0.5 mm aside: every vertical edge presses on a wall, the rim's crossings with them on the peg.
Eigen::Isometry3d twisted_in_the_hole(ContactPhysics& physics) {
  const auto held = block_T_peg(0, 0, -0.020);
  physics.grasp(hand_for(held), hand_T_peg());
  const Eigen::Isometry3d twisted =
      hand_for(Eigen::Translation3d(0.0005, 0, 0) * held * Eigen::AngleAxisd(5 * std::numbers::pi / 180, V::UnitZ()));
  drive(physics, hand_for(held), twisted, 0.005, 0.0);
  return twisted;
}

TEST(ContactPhysicsTest, StaysStableTwistedAgainstEveryWall) {
  ContactPhysics physics(models(), world_T_block(), {});
  const Eigen::Isometry3d hand = twisted_in_the_hole(physics);
  Eigen::Isometry3d previous = physics.world_T_peg();
  double fastest_m_s = 0;
  int step = 0;

  const Extremes run = drive(physics, hand, hand, 1.0, 1.0, [&](const PhysicsStep& s) {
    const double speed_m_s = (s.world_T_peg.translation() - previous.translation()).norm() / kDtS;
    if (++step > 250) fastest_m_s = std::max(fastest_m_s, speed_m_s);
    previous = s.world_T_peg;
  });

  const PhysicsStep& s = physics.step(hand, kDtS);
  std::array<int, 4> walls{};  // pushed towards block +x, -x, +y, -y
  for (const auto& c : s.contacts) {
    const V n = world_T_block().linear().transpose() * c.normal_world;
    for (size_t axis = 0; axis < 4; ++axis)
      if (n(static_cast<Eigen::Index>(axis / 2)) * (axis % 2 == 0 ? 1 : -1) > 0.9) ++walls[axis];
  }
  for (const int w : walls) EXPECT_GE(w, 4);
  EXPECT_LT(run.max_depth_m, 5e-4);
  EXPECT_LT(fastest_m_s, 1e-4);                                 // at rest but for friction's creep
  EXPECT_GT(std::abs(s.grasp_wrench_hand.torque_nm.z()), 0.1);  // the walls hold the turn against the spring
}

TEST(ContactPhysicsTest, PrintsTheTimePerStep) {
  ContactPhysics free_physics(models(), world_T_block(), {});
  free_physics.grasp(hand_for(block_T_peg(0, 0, 0.05)), hand_T_peg());
  ContactPhysics held_physics(models(), world_T_block(), {});
  const Eigen::Isometry3d twisted = twisted_in_the_hole(held_physics);
  const int steps = 2000;
  auto time_us = [&](ContactPhysics& physics, const Eigen::Isometry3d& hand, size_t* contacts) {
    const auto begin = std::chrono::steady_clock::now();
    for (int i = 0; i < steps; ++i) *contacts = physics.step(hand, kDtS).contacts.size();
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - begin).count() / steps;
  };

  size_t free_contacts = 0, held_contacts = 0;
  const double free_us = time_us(free_physics, hand_for(block_T_peg(0, 0, 0.05)), &free_contacts);
  const double held_us = time_us(held_physics, twisted, &held_contacts);

  std::printf("ContactPhysics: %.1f us per 2 ms step in free space, %.1f us with %zu contact points\n", free_us,
              held_us, held_contacts);
  EXPECT_EQ(free_contacts, 0u);
  EXPECT_GT(held_contacts, 16u);
}

TEST(ContactPhysicsTest, RejectsOptionsOutOfRange) {
  PhysicsOptions options;
  options.material.stiffness_n_m = -5;
  try {
    ContactPhysics physics(models(), world_T_block(), options);
    FAIL() << "accepted a negative stiffness";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("material.stiffness_n_m"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-5"), std::string::npos) << e.what();
  }
  ContactPhysics physics(models(), world_T_block(), {});
  EXPECT_THROW(physics.step(Eigen::Isometry3d::Identity(), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace mitori::world

namespace mitori::world {
namespace {

// A 30 x 20 mm rectangular peg in a hole off the top face's centre, turned 25 degrees, with a
// 0.1 mm clearance in the CAD.
const PegInHoleModels& turned_hole() {
  static const PegInHoleModels m = [] {
    testing::PrismPair p;
    p.peg_section = testing::rectangle(0.03, 0.02);
    p.clearance_m = 0.1e-3;
    p.hole_centre_m = Eigen::Vector2d(-0.012, 0.008);
    p.hole_yaw_rad = 25 * std::numbers::pi / 180;
    return testing::write_pair(p, std::filesystem::temp_directory_path() / "mitori_prism_pairs" / "physics_turned");
  }();
  return m;
}

TEST(ContactPhysicsPrismTest, APegRestingInATurnedHoleIsPushedOutOfTheWallItIsIn) {
  const auto& g = turned_hole().geometry;
  ContactPhysics physics(turned_hole(), world_T_block());
  const Eigen::Matrix3d world_R_hole = world_T_block().linear() * g.block_T_hole.linear();
  const Eigen::Isometry3d at_bottom = g.block_T_hole * Eigen::Translation3d(0, 0, -g.hole_depth_m() + 0.001);
  // Centred, the CAD's clearance is the real one: no wall touches it.
  physics.place(world_T_block() * at_bottom);
  EXPECT_TRUE(physics.step(world_T_block() * at_bottom, 1e-6).contacts.empty());
  // 0.3 mm along the hole's x, then along its y: 0.2 mm into the wall on that side.
  for (const V& shift : {V(0.3e-3, 0, 0), V(0, -0.3e-3, 0)}) {
    SCOPED_TRACE("shift " + std::to_string(shift.x()) + ", " + std::to_string(shift.y()));
    const Eigen::Isometry3d into_wall = at_bottom * Eigen::Translation3d(shift);
    physics.place(world_T_block() * into_wall);
    const PhysicsStep& s = physics.step(world_T_block() * into_wall, 1e-6);
    // Across the wall: the walls' normal forces (friction, as the pushed peg starts to turn, is
    // along the wall).
    V force = s.contact_wrench_world.force_n;
    force.z() = 0;
    const V out = -(world_R_hole * shift.normalized());
    EXPECT_GT(force.dot(out), 0.999 * force.norm());
    EXPECT_GT(force.norm(), 100.0);
    EXPECT_NEAR(s.max_depth_m, 0.2e-3, 1e-6);
    for (const auto& c : s.contacts) EXPECT_GT(c.normal_world.dot(out), 0.99);
  }
}

}  // namespace
}  // namespace mitori::world
