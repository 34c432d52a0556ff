// The observation pipeline scored against the truth on randomised demonstrations at the default
// sensor (280x200, 15 fps, stereo noise, the demonstrator's fingers in view): the services'
// cores run offline (tools/observation), frame for frame as the services run them. Prints FIGURE
// lines; `mitori-observation-report` prints the full report and the whole matrix of pairs.
//
// A small, fast part of that matrix, on tuning seeds: the thesis's pair on eight demonstrations
// of the aligned way and two each of the blind and the tilted way, and two pairs with a
// clearance (a rectangular peg; a square one through a hole with no bottom) on two each. The
// goals (the issue's): the truth's sequence of states and sub-skills in at least 19 of 20 (here
// 7 of 8, and both of two), and after the contact correction, while in contact, a median error
// of at most 1 mm and 0.5 degrees.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "mitori/observation/score.hpp"

namespace mitori::observation {
namespace {

struct Cell {
  const char* pair;  // a folder of models/
  world::Way way;
  int demonstrations;
  int at_least;  // recognised as the truth
};

class ObservationScoring : public ::testing::TestWithParam<Cell> {};

TEST_P(ObservationScoring, DemonstrationsAgainstTheirTruth) {
  const Cell cell = GetParam();
  const auto models = world::PegInHoleModels::load(std::string(MITORI_MODELS_DIR) + "/../" + cell.pair);
  ScoreSummary all;
  for (uint64_t seed = 1; seed <= static_cast<uint64_t>(cell.demonstrations); ++seed) {
    RunOptions options;
    options.seed = seed;
    options.way = cell.way;
    const auto score = score_run(run_observation(models, options), models);
    all.add(score);
    EXPECT_GT(score.contact_frames, 40u) << "seed " << seed << ": too few frames in contact to score";
    EXPECT_GT(score.peg_seen, 0.8) << "seed " << seed;
    std::printf(
        "%s %s seed %2llu: %s, %zu states (truth %zu), in contact perceived %.2f mm %.2f deg, corrected %.2f mm "
        "%.2f deg\n",
        cell.pair, std::string(to_string(cell.way)).c_str(), static_cast<unsigned long long>(seed),
        score.states_match ? "recognised" : "NOT recognised", score.recognised_states.size(), score.true_states.size(),
        score.raw.position_mm, score.raw.angle_deg, score.corrected.position_mm, score.corrected.angle_deg);
  }
  const std::string name = std::string(cell.pair) + " " + std::string(to_string(cell.way));
  std::printf("FIGURE %s recognised as the truth (states and sub-skills): %d of %d\n", name.c_str(), all.matches,
              cell.demonstrations);
  std::printf(
      "FIGURE %s peg error in contact, median over the runs: perceived %.2f mm %.2f deg, corrected %.2f mm %.2f "
      "deg\n",
      name.c_str(), median(all.raw_mm), median(all.raw_deg), median(all.corrected_mm), median(all.corrected_deg));
  std::printf("FIGURE %s perception p50 per frame, median over the runs: %.1f ms\n", name.c_str(),
              median(all.perception_p50));
  EXPECT_LE(median(all.corrected_mm), 1.0);
  EXPECT_LE(median(all.corrected_deg), 0.5);
  EXPECT_GE(all.matches, cell.at_least) << "the truth's states and sub-skills must be recognised in " << cell.at_least
                                        << " of the " << cell.demonstrations << " demonstrations";
}

// A frame that searches spreads its candidates over threads; the poses must not depend on how
// many. The hexagonal peg searches often (its corners confuse the tracker), on both objects.
TEST(ObservationThreads, ThePosesDoNotDependOnTheThreads) {
  const auto models = world::PegInHoleModels::load(std::string(MITORI_MODELS_DIR) + "/../hex_peg");
  RunOptions options;
  options.seed = 3;
  options.perception.threads = 1;
  const auto one = run_observation(models, options);
  options.perception.threads = 3;
  const auto three = run_observation(models, options);
  ASSERT_EQ(one.frames.size(), three.frames.size());
  size_t compared = 0;
  for (size_t i = 0; i < one.frames.size(); ++i) {
    const auto &a = one.frames[i], &b = three.frames[i];
    ASSERT_EQ(a.peg.has_value(), b.peg.has_value()) << "frame " << i;
    ASSERT_EQ(a.block.has_value(), b.block.has_value()) << "frame " << i;
    if (a.peg) {
      EXPECT_TRUE(a.peg->fit.world_T_model.matrix() == b.peg->fit.world_T_model.matrix()) << "frame " << i;
      ++compared;
    }
    if (a.block) {
      EXPECT_TRUE(a.block->fit.world_T_model.matrix() == b.block->fit.world_T_model.matrix()) << "frame " << i;
    }
  }
  EXPECT_GT(compared, 50u);
}

INSTANTIATE_TEST_SUITE_P(Pairs, ObservationScoring,
                         ::testing::Values(Cell{"square_peg", world::Way::kAligned, 8, 7},
                                           Cell{"square_peg", world::Way::kBlind, 2, 2},
                                           Cell{"square_peg", world::Way::kTilted, 2, 2},
                                           Cell{"rect_peg", world::Way::kAligned, 2, 2},
                                           Cell{"through_hole", world::Way::kAligned, 2, 2}),
                         [](const ::testing::TestParamInfo<Cell>& cell) {
                           return std::string(cell.param.pair) + "_" + std::string(to_string(cell.param.way));
                         });

}  // namespace
}  // namespace mitori::observation
