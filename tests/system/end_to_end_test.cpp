// The README's main job, end to end, as CI runs it: the demonstration watched by the world,
// the depth camera, perception and task recognition; the task model planned by the planner
// and executed by the executor against the arm and the hand in the world's robot cell, with
// initial errors of a fixed seed; each service its own process under `mitori launch`. The job
// must end with every sub-skill succeeded and the peg at the bottom of the hole (with a second
// seed when the first ran to its end without: live runs vary), and leave the recording and the
// pictures where it says. The run is judged by a probe on the job's domain, from what the
// services published (task_model, skill_plan, skill_status, plan_outcome, peg_placement,
// health), and the job's exit code must agree with it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <vector>

#include "mitori/mcap/reader.hpp"
#include "mitori/mesh/mesh.hpp"
#include "support/process_group.hpp"
#include "support/scratch_dir.hpp"
#include "support/test_env.hpp"

namespace mitori {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

// What one run put on the mesh, as a subscriber of its own sees it. Made before the job starts,
// so it sees every skill_status (volatile) and keeps the latched samples after the services
// are gone; its dispatcher takes as they come, so a keep-all reader never fills up and holds
// back the executor.
class Probe {
 public:
  Probe() {
    dispatcher_.on_data<mitori_task_TaskModel>(models_, [this](const auto& m, const auto&) {
      const std::lock_guard lock(mutex_);
      sub_skills_.clear();
      for (uint32_t i = 0; i < m.transitions._length; ++i) sub_skills_.push_back(m.transitions._buffer[i].sub_skill);
    });
    dispatcher_.on_data<mitori_skill_SkillPlan>(plans_, [this](const auto& p, const auto&) {
      const std::lock_guard lock(mutex_);
      plan_.clear();
      for (uint32_t i = 0; i < p.steps._length; ++i) plan_.push_back(p.steps._buffer[i].command_id);
    });
    dispatcher_.on_data<mitori_skill_SubSkillCommand>(commands_, [this](const auto&, const auto&) {
      const std::lock_guard lock(mutex_);
      ++command_count_;
    });
    dispatcher_.on_data<mitori_skill_SubSkillStatus>(statuses_, [this](const auto& s, const auto&) {
      const std::lock_guard lock(mutex_);
      ++status_count_;
      if (s.state == mitori_skill_SKILL_SUCCEEDED || s.state == mitori_skill_SKILL_FAILED ||
          s.state == mitori_skill_SKILL_ABORTED)
        finals_[s.command_id] = {s.state, s.reason};
    });
    dispatcher_.on_data<mitori_skill_PlanOutcome>(outcomes_, [this](const auto& o, const auto&) {
      const std::lock_guard lock(mutex_);
      outcome_ = o;
    });
    dispatcher_.on_data<mitori_sim_PegPlacement>(placements_, [this](const auto& p, const auto&) {
      const std::lock_guard lock(mutex_);
      placement_ = p;
    });
    dispatcher_.on_data<mitori_system_Health>(health_, [this](const auto& h, const auto&) {
      const std::lock_guard lock(mutex_);
      if (h.state == mitori_system_SERVICE_FAILED) failed_services_.push_back(std::string(h.service) + ": " + h.detail);
    });
    dispatcher_.start();
  }

  struct Seen {
    std::vector<mitori_task_SubSkillKind> sub_skills;                            // of the task model's transitions
    std::vector<uint64_t> plan;                                                  // command ids of the plan's steps
    std::map<uint64_t, std::pair<mitori_skill_SkillState, std::string>> finals;  // by command id
    std::optional<mitori_skill_PlanOutcome> outcome;
    std::optional<mitori_sim_PegPlacement> placement;  // the newest
    std::vector<std::string> failed_services;
    uint64_t commands = 0;  // skill_command samples
    uint64_t statuses = 0;  // skill_status samples
  };
  Seen seen() const {
    const std::lock_guard lock(mutex_);
    return {sub_skills_, plan_, finals_, outcome_, placement_, failed_services_, command_count_, status_count_};
  }

 private:
  mesh::Participant participant_{testing::test_domain(), testing::shipped_qos()};
  mesh::Reader<mitori_task_TaskModel> models_{participant_, "task_model"};
  mesh::Reader<mitori_skill_SkillPlan> plans_{participant_, "skill_plan"};
  mesh::Reader<mitori_skill_SubSkillCommand> commands_{participant_, "skill_command"};
  mesh::Reader<mitori_skill_SubSkillStatus> statuses_{participant_, "skill_status"};
  mesh::Reader<mitori_skill_PlanOutcome> outcomes_{participant_, "plan_outcome"};
  mesh::Reader<mitori_sim_PegPlacement> placements_{participant_, "peg_placement"};
  mesh::Reader<mitori_system_Health> health_{participant_, "health"};
  mutable std::mutex mutex_;
  std::vector<mitori_task_SubSkillKind> sub_skills_;
  std::vector<uint64_t> plan_;
  std::map<uint64_t, std::pair<mitori_skill_SkillState, std::string>> finals_;
  std::optional<mitori_skill_PlanOutcome> outcome_;
  std::optional<mitori_sim_PegPlacement> placement_;
  std::vector<std::string> failed_services_;
  uint64_t command_count_ = 0;
  uint64_t status_count_ = 0;
  mesh::Dispatcher dispatcher_{participant_};  // last: stopped before the readers go
};

// The main job's exit code, what it printed and what the probe saw, for one seed of the
// initial errors.
struct JobRun {
  std::optional<int> code;
  std::string out;
  Probe::Seen seen;
};

JobRun run_main_job(testing::ProcessGroup& processes, const std::filesystem::path& run, const std::string& seed) {
  const std::string name = "main-job-" + seed;
  Probe probe;
  const pid_t job =
      processes.spawn(name, {MITORI_MAIN_JOB, "--build", MITORI_BUILD_DIR, "--out", run.string(), "--seed", seed,
                             "--domain", std::to_string(testing::test_domain()), "--timeout", "200"});
  JobRun r;
  r.code = processes.wait_exit(job, 240s);
  r.out = processes.log_of(name);
  r.seen = probe.seen();
  return r;
}

// The last lines of a service's log in the run's folder, for a failure's message.
std::string log_tail(const std::filesystem::path& run, const std::string& service_log, size_t lines = 15) {
  std::ifstream in(run / "logs" / service_log);
  std::vector<std::string> all;
  for (std::string line; std::getline(in, line);) all.push_back(line);
  std::string s = "--- " + service_log + " (last lines)\n";
  for (size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) s += all[i] + "\n";
  return s;
}

// The mesh's verdict on a run: the plan succeeded and the peg ended at the bottom of the hole.
bool mesh_says_success(const Probe::Seen& s) {
  return s.outcome && s.outcome->succeeded && s.placement && s.placement->at_bottom;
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
    EXPECT_FALSE(mesh_says_success(job.seen)) << "exit 3, yet the mesh says the run succeeded";
    std::printf("FIGURE end to end: seed 11 did not reach the bottom; running seed 12\n%s\n", job.out.c_str());
    run = scratch.path() / "run-again";
    job = run_main_job(processes, run, "12");
    ASSERT_TRUE(job.code.has_value()) << "the second main job did not end within 240 s\n" << job.out;
  }
  const std::string& out = job.out;
  const Probe::Seen& seen = job.seen;
  EXPECT_EQ(*job.code, 0) << out;
  EXPECT_EQ(*job.code == 0, mesh_says_success(seen)) << "the job's verdict is the mesh's\n" << out;

  // The task model: the demonstration's sub-skills, starting by making the contact.
  ASSERT_FALSE(seen.sub_skills.empty()) << "no task_model on the mesh\n"
                                        << out << log_tail(run, "observation/task_recognition.log")
                                        << log_tail(run, "observation/perception.log")
                                        << log_tail(run, "observation/world.log");
  EXPECT_EQ(seen.sub_skills.front(), mitori_task_SKILL_MAKE_CONTACT_TRANSLATION);
  EXPECT_NE(std::find(seen.sub_skills.begin(), seen.sub_skills.end(), mitori_task_SKILL_SLIDE_TRANSLATION),
            seen.sub_skills.end());
  // The plan: the move to the start and one command or more per sub-skill, each succeeded.
  ASSERT_GE(seen.plan.size(), seen.sub_skills.size()) << "no skill_plan on the mesh\n" << out;
  for (size_t i = 0; i < seen.plan.size(); ++i) {
    const auto it = seen.finals.find(seen.plan[i]);
    ASSERT_NE(it, seen.finals.end()) << "no final skill_status for step " << i + 1 << "\n" << out;
    EXPECT_EQ(it->second.first, mitori_skill_SKILL_SUCCEEDED) << "step " << i + 1 << ": " << it->second.second;
  }
  // The plan's outcome says so.
  ASSERT_TRUE(seen.outcome.has_value()) << "no plan_outcome on the mesh\n" << out;
  EXPECT_TRUE(seen.outcome->succeeded) << seen.outcome->reason;
  EXPECT_EQ(seen.outcome->step_count, seen.plan.size());
  EXPECT_EQ(seen.outcome->steps_succeeded, seen.plan.size());
  EXPECT_FALSE(seen.outcome->has_failed_step);
  EXPECT_GT(seen.outcome->duration_s, 0.0);
  // Where the peg ended, from the cell as it stopped.
  ASSERT_TRUE(seen.placement.has_value()) << "no peg_placement on the mesh\n" << out;
  EXPECT_TRUE(seen.placement->ended) << "the cell's last placement is the one it sends as it stops";
  EXPECT_TRUE(seen.placement->grasped);
  EXPECT_TRUE(seen.placement->at_bottom);
  EXPECT_GT(seen.placement->peak_contact_force_n, 0.0) << "the peg was pushed into the hole";
  EXPECT_THAT(seen.failed_services, ::testing::IsEmpty());

  // What it leaves: the recording, the pictures, the logs.
  ASSERT_TRUE(std::filesystem::exists(run / "run.mcap"));
  EXPECT_GT(std::filesystem::file_size(run / "run.mcap"), 100'000u);
  EXPECT_TRUE(std::filesystem::exists(run / "pictures" / "cell_peg_path.svg"));
  EXPECT_TRUE(std::filesystem::exists(run / "pictures" / "sim_peg_path.svg"));
  size_t depth_pictures = 0;
  for (const auto& e : std::filesystem::directory_iterator(run / "pictures"))
    if (e.path().extension() == ".png") ++depth_pictures;
  EXPECT_GE(depth_pictures, 5u) << "a depth picture every 2 s of a 20 s demonstration";
  // The recording has the run's commands and statuses (mitori bag info lists them).
  const pid_t info = processes.spawn("bag-info", {MITORI_CLI_BIN, "bag", "info", (run / "run.mcap").string()});
  ASSERT_EQ(processes.wait_exit(info, 30s), 0);
  const std::string bag = processes.log_of("bag-info");
  for (const char* topic : {"skill_plan", "skill_command", "skill_status", "plan_outcome", "peg_placement",
                            "arm_setpoint", "hand_contact", "task_model"})
    EXPECT_THAT(bag, HasSubstr(topic)) << bag;
  // Every command and every status, the first ones too: the recorder's readers were on the mesh
  // before the planner and the executor started.
  const mcap::Reader recording(run / "run.mcap");
  const auto stats = recording.statistics();
  ASSERT_TRUE(stats.has_value());
  std::map<std::string, uint64_t> recorded;
  for (const auto& [id, ch] : recording.channels())
    if (const auto it = stats->channel_message_counts.find(id); it != stats->channel_message_counts.end())
      recorded[ch.topic] += it->second;
  EXPECT_EQ(seen.commands, seen.plan.size()) << "one command per step of the plan";
  EXPECT_EQ(recorded["skill_command"], seen.commands) << bag;
  EXPECT_EQ(recorded["skill_status"], seen.statuses) << bag;
}

}  // namespace
}  // namespace mitori
