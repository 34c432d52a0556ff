// The README's main job, end to end, as CI runs it: the demonstration watched by the world,
// the depth camera, perception and task recognition; the task model planned by the planner
// and executed by the executor against the arm and the hand in the world's robot cell, with
// initial errors of a fixed seed; each service its own process under `mitori launch`. The job
// must end with every sub-skill succeeded and the peg at the bottom of the hole (with a second
// seed when the first ran to its end without: live runs vary), and leave the recording and the
// pictures where it says.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>

#include "support/process_group.hpp"
#include "support/scratch_dir.hpp"
#include "support/test_env.hpp"

namespace mitori {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The main job's exit code and what it printed, for one seed of the initial errors.
struct JobRun {
  std::optional<int> code;
  std::string out;
};

JobRun run_main_job(testing::ProcessGroup& processes, const std::filesystem::path& run, const std::string& seed) {
  const std::string name = "main-job-" + seed;
  const pid_t job =
      processes.spawn(name, {MITORI_MAIN_JOB, "--build", MITORI_BUILD_DIR, "--out", run.string(), "--seed", seed,
                             "--domain", std::to_string(testing::test_domain()), "--timeout", "200"});
  JobRun r;
  r.code = processes.wait_exit(job, 240s);
  r.out = processes.log_of(name);
  return r;
}

TEST(EndToEnd, TheMainJobWatchesPlansAndPutsThePegAtTheBottom) {
  testing::ScratchDir scratch("end_to_end");
  testing::ProcessGroup processes(scratch.path() / "processes");
  auto run = scratch.path() / "run";
  JobRun job = run_main_job(processes, run, "11");
  ASSERT_TRUE(job.code.has_value()) << "the main job did not end within 240 s\n" << job.out;
  // Ran to its end, the peg not at the bottom (exit 3): the live recognition and the run's errors
  // vary, and about one run in ten of the experiment fails (README). A second run with other
  // errors must then succeed: a system that usually fails fails this test.
  if (*job.code == 3) {
    std::printf("FIGURE end to end: seed 11 did not reach the bottom; running seed 12\n%s\n", job.out.c_str());
    run = scratch.path() / "run-again";
    job = run_main_job(processes, run, "12");
    ASSERT_TRUE(job.code.has_value()) << "the second main job did not end within 240 s\n" << job.out;
  }
  const std::string& out = job.out;
  EXPECT_EQ(*job.code, 0) << out;

  // What it prints: the recognised sub-skills, the plan, the execution's result.
  EXPECT_THAT(out, HasSubstr("task model peg_in_hole with"));
  EXPECT_THAT(out, HasSubstr("0 -> 1: make-contact in translation"));
  EXPECT_THAT(out, HasSubstr("1. to the start, free: move"));
  EXPECT_THAT(out, HasSubstr("slide in translation"));
  EXPECT_THAT(out, HasSubstr("initial errors of seed 1"));
  EXPECT_THAT(out, HasSubstr("plan finished: all"));
  EXPECT_THAT(out, HasSubstr("(at the bottom)"));
  EXPECT_THAT(out, Not(HasSubstr("failed")));

  // What it leaves: the recording, the pictures, the logs.
  ASSERT_TRUE(std::filesystem::exists(run / "run.mcap"));
  EXPECT_GT(std::filesystem::file_size(run / "run.mcap"), 100'000u);
  EXPECT_TRUE(std::filesystem::exists(run / "pictures" / "cell_peg_path.svg"));
  EXPECT_TRUE(std::filesystem::exists(run / "pictures" / "sim_peg_path.svg"));
  size_t depth_pictures = 0;
  for (const auto& e : std::filesystem::directory_iterator(run / "pictures"))
    if (e.path().extension() == ".png") ++depth_pictures;
  EXPECT_GE(depth_pictures, 5u) << "a depth picture every 2 s of a 20 s demonstration";
  const std::string planner = read_file(run / "logs" / "execution" / "planner.log");
  EXPECT_THAT(planner, HasSubstr("sub-skill 1/")) << planner;
  // The recording has the run's commands and statuses (mitori bag info lists them).
  const pid_t info = processes.spawn("bag-info", {MITORI_CLI_BIN, "bag", "info", (run / "run.mcap").string()});
  ASSERT_EQ(processes.wait_exit(info, 30s), 0);
  const std::string bag = processes.log_of("bag-info");
  for (const char* topic :
       {"skill_plan", "skill_command", "skill_status", "arm_setpoint", "hand_contact", "task_model"})
    EXPECT_THAT(bag, HasSubstr(topic)) << bag;
}

}  // namespace
}  // namespace mitori
