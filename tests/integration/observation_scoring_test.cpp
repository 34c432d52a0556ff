// The observation pipeline scored against the truth on the twenty randomised demonstrations of
// seeds 1-20 at the default sensor (280x200, 15 fps, stereo noise, the demonstrator's fingers
// in view): the services' cores run offline (tools/observation), frame for frame as the
// services run them. Prints FIGURE lines; `mitori-observation-report` prints the full report.
//
// The goals (the issue's): the truth's sequence of states and sub-skills in at least 19 of the
// 20, and after the contact correction, while in contact, a median error of at most 1 mm and
// 0.5 degrees.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "mitori/observation/score.hpp"

namespace mitori::observation {
namespace {

TEST(ObservationScoring, TwentyDemonstrationsAgainstTheirTruth) {
  const auto models = world::PegInHoleModels::load(MITORI_MODELS_DIR);
  ScoreSummary all;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    RunOptions options;
    options.seed = seed;
    const auto score = score_run(run_observation(models, options), models);
    all.add(score);
    EXPECT_GT(score.contact_frames, 40u) << "seed " << seed << ": too few frames in contact to score";
    EXPECT_GT(score.peg_seen, 0.8) << "seed " << seed;
    std::printf(
        "seed %2llu: %s, %zu states (truth %zu), in contact perceived %.2f mm %.2f deg, corrected %.2f mm %.2f deg\n",
        static_cast<unsigned long long>(seed), score.states_match ? "recognised" : "NOT recognised",
        score.recognised_states.size(), score.true_states.size(), score.raw.position_mm, score.raw.angle_deg,
        score.corrected.position_mm, score.corrected.angle_deg);
  }
  std::printf("FIGURE recognised as the truth (states and sub-skills): %d of 20\n", all.matches);
  std::printf(
      "FIGURE peg error in contact, median over the runs: perceived %.2f mm %.2f deg, corrected %.2f mm %.2f deg\n",
      median(all.raw_mm), median(all.raw_deg), median(all.corrected_mm), median(all.corrected_deg));
  std::printf("FIGURE perception p50 per frame, median over the runs: %.1f ms\n", median(all.perception_p50));
  EXPECT_LE(median(all.corrected_mm), 1.0);
  EXPECT_LE(median(all.corrected_deg), 0.5);
  EXPECT_GE(all.matches, 19) << "the truth's states and sub-skills must be recognised in 19 of the 20 demonstrations";
}

}  // namespace
}  // namespace mitori::observation
