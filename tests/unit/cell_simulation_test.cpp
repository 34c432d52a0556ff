// The simulated robot cell without DDS (what mitori-sim-cell and the offline execution both
// step): the first tool pose grasps, only newer poses step the physics, the fingertips are
// computed once the hand's joints are known, the hand's opening lets go once, the block stands
// off by the scenario's hole error, and the placement is given when it first comes and when it
// changes, not with every cycle.
#include <gtest/gtest.h>

#include "mitori/robot/grasp.hpp"
#include "mitori/world/cell_simulation.hpp"

namespace mitori::world {
namespace {

using V = Eigen::Vector3d;

class CellSimulationTest : public ::testing::Test {
 protected:
  CellSimulationTest() : models_(PegInHoleModels::load(MITORI_MODELS_DIR)), cell_(models_, scenario(), hand_, {}) {}

  static Scenario scenario() {
    Scenario s;
    s.hole_shift_m = Eigen::Vector2d(0.001, -0.0005);
    return s;
  }
  // The arm's tool pose that holds the peg (nominally) at `block_p_peg`, upright.
  Eigen::Isometry3d tcp_holding_peg_at(const V& block_p_peg) const {
    return Eigen::Translation3d(block_p_peg) *
           robot::nominal_tcp_T_object(CellSimulationConfig{}.grasp_depth_m).inverse();
  }
  const CellOutput& at(const V& block_p_peg, int64_t stamp_ns, bool with_fingers = true, bool release = false) {
    return cell_.step({.world_T_tcp = tcp_holding_peg_at(block_p_peg),
                       .stamp_ns = stamp_ns,
                       .fingers = with_fingers ? &fingers_ : nullptr,
                       .release = release});
  }

  PegInHoleModels models_;
  robot::HandModel hand_ = robot::HandModel::right();
  std::vector<robot::FingerJoints> fingers_ = std::vector<robot::FingerJoints>(hand_.fingers.size(), hand_.closed_rad);
  CellSimulation cell_;
};

TEST_F(CellSimulationTest, TheFirstPoseGraspsAndOnlyNewerPosesStepThePhysics) {
  EXPECT_FALSE(cell_.grasped_once());
  EXPECT_NE(cell_.summary().find("the peg not grasped"), std::string::npos);
  const V above(0, 0, 0.08);
  const auto& first = at(above, 1'000'000);
  EXPECT_FALSE(first.stepped);
  ASSERT_EQ(first.notes.size(), 1u);
  EXPECT_EQ(first.notes[0].text, "the peg is in the fingers");
  EXPECT_TRUE(cell_.grasped());
  EXPECT_FALSE(at(above, 1'000'000).stepped) << "a repeated pose";
  EXPECT_FALSE(at(above, 500'000).stepped) << "an older pose";
  EXPECT_EQ(cell_.steps(), 0u);
  EXPECT_TRUE(at(above, 3'000'000).stepped);
  EXPECT_EQ(cell_.steps(), 1u);
  EXPECT_NEAR((cell_.world_T_peg().translation() - above).norm(), 0.0, 0.0005) << "held where the hand holds it";
  EXPECT_TRUE(
      cell_.block_T_peg().translation().isApprox(cell_.world_T_block().inverse() * cell_.world_T_peg().translation()));
}

TEST_F(CellSimulationTest, TheBlockStandsOffByTheHoleError) {
  EXPECT_TRUE(cell_.world_T_block().translation().isApprox(V(0.001, -0.0005, 0.0)));
}

TEST_F(CellSimulationTest, FingertipsAreFeltOnceTheHandsJointsAreKnown) {
  at(V(0, 0, 0.08), 0, false);
  EXPECT_FALSE(at(V(0, 0, 0.08), 2'000'000, false).fingertip_wrench);
  const auto& out = at(V(0, 0, 0.08), 4'000'000, true);
  ASSERT_TRUE(out.fingertip_wrench);
  EXPECT_EQ(out.fingertip_wrench->size(), hand_.fingers.size());
  double total = 0;
  for (const auto& w : *out.fingertip_wrench) total += w.force_n.norm();
  EXPECT_GT(total, 0.0) << "the fingers hold the peg's weight";
}

TEST_F(CellSimulationTest, ThePlacementIsGivenWhenItFirstComesAndWhenItChangesNotEveryCycle) {
  at(V(0, 0, 0.08), 0);
  EXPECT_TRUE(at(V(0, 0, 0.08), 2'000'000).placement_changed);
  int given = 0;
  for (int i = 2; i < 50; ++i) given += at(V(0, 0, 0.08), i * 2'000'000).placement_changed ? 1 : 0;
  EXPECT_EQ(given, 0) << "the peg did not move";
  EXPECT_FALSE(cell_.placement().at_bottom);
}

TEST_F(CellSimulationTest, TheHandsOpeningLetsGoOnce) {
  at(V(0, 0, 0.08), 0);
  const auto& out = at(V(0, 0, 0.08), 2'000'000, true, true);
  EXPECT_FALSE(cell_.grasped());
  ASSERT_FALSE(out.notes.empty());
  EXPECT_EQ(out.notes[0].text, "the hand let go of the peg");
  const auto& again = at(V(0, 0, 0.08), 4'000'000, true, true);
  for (const auto& n : again.notes) EXPECT_NE(n.text, "the hand let go of the peg");
  EXPECT_TRUE(cell_.grasped_once());
}

}  // namespace
}  // namespace mitori::world
