// The execution experiment offline (tools/execution): the truth's task model of demonstration 1
// planned and executed in the simulated cell with random initial errors (the hole up to 2 mm
// away, the peg up to 2 mm and 2 degrees off in the grasp), judged by where the physics leaves
// the peg. The force-controlled plan must reach the bottom in at least 19 of 20 runs (the
// issue's 95 %); replaying the demonstration with position control only must jam, with large
// forces, in most.
#include <gtest/gtest.h>

#include <algorithm>

#include "mitori/execution/execution_run.hpp"
#include "mitori/observation/offline_run.hpp"

namespace mitori::execution {
namespace {

constexpr double kFps = 100.0;

struct Setup {
  world::PegInHoleModels models = world::PegInHoleModels::load(MITORI_MODELS_DIR);
  ExecutionOptions options;
  PlannedTask task = planned_task(observation::true_task_model(1, models, kFps), kFps, options.approach_m);
  planner::Plan plan = planner::plan_task(task.states, task.transitions, options.planner);
  world::Demonstration demonstration{world::DemonstrationConfig{}, 1, models.geometry};
};

const Setup& setup() {
  static const Setup s;
  return s;
}

TEST(ExecutionOffline, WithoutErrorsThePlanReachesTheBottom) {
  const auto& s = setup();
  const auto r = execute_plan(s.models, s.plan, s.task, Scenario{}, s.options);
  EXPECT_TRUE(r.success) << r.verdict;
  EXPECT_LT(std::abs(r.depth_error_m), 0.001);
}

TEST(ExecutionOffline, TheForceControlledPlanSucceedsUnderInitialErrors) {
  const auto& s = setup();
  int successes = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const auto r = execute_plan(s.models, s.plan, s.task, draw_scenario(seed, ErrorBounds{}), s.options);
    successes += r.success ? 1 : 0;
    if (r.success)
      EXPECT_LT(r.sensed_peak_force_n, s.options.runner.max_force_n) << "seed " << seed;
    else
      std::printf("seed %llu failed: %s\n", static_cast<unsigned long long>(seed), r.verdict.c_str());
  }
  EXPECT_GE(successes, 19);
}

TEST(ExecutionOffline, ThePositionOnlyReplayJamsWithLargeForces) {
  const auto& s = setup();
  int successes = 0, large = 0;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    const auto r =
        replay_position_only(s.models, s.demonstration, s.task, draw_scenario(seed, ErrorBounds{}), s.options);
    successes += r.success ? 1 : 0;
    large += r.peak_force_n > 50.0 ? 1 : 0;
  }
  EXPECT_LE(successes, 2);
  EXPECT_GE(large, 8);
}

// The blind and the tilted way: their plans hold the class-2 drop and the rotation make-contact,
// each run by its own hybrid control, and most runs under the same errors reach the bottom
// (on tuning seeds; the held-out figures are in the README).
int bottom_reached(world::Way way, contact::SubSkill must_hold, int runs) {
  const auto& s = setup();
  const PlannedTask task =
      planned_task(observation::true_task_model(1, s.models, kFps, way), kFps, s.options.approach_m);
  const planner::Plan plan = planner::plan_task(task.states, task.transitions, s.options.planner);
  EXPECT_TRUE(std::any_of(plan.steps.begin(), plan.steps.end(),
                          [&](const skill::SkillCommand& c) { return c.kind == must_hold; }));
  int successes = 0;
  for (uint64_t seed = 1; seed <= static_cast<uint64_t>(runs); ++seed) {
    const auto r = execute_plan(s.models, plan, task, draw_scenario(seed, ErrorBounds{}), s.options);
    successes += r.success ? 1 : 0;
    if (!r.success) std::printf("seed %llu failed: %s\n", static_cast<unsigned long long>(seed), r.verdict.c_str());
  }
  return successes;
}

TEST(ExecutionOffline, TheBlindWayDropsFromTheRimIntoTheHole) {
  EXPECT_GE(bottom_reached(world::Way::kBlind, contact::SubSkill::kSingularMaintainingToConstraining, 10), 9);
}

TEST(ExecutionOffline, TheTiltedWayTurnsThePegFlatAndDropsItIn) {
  EXPECT_GE(bottom_reached(world::Way::kTilted, contact::SubSkill::kMakeContactRotation, 10), 6);
}

}  // namespace
}  // namespace mitori::execution
