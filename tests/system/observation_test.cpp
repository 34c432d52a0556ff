// The observation pipeline as separate processes under `mitori launch` on an isolated domain:
// the world plays a demonstration, the depth camera renders it, perception finds the poses and
// task recognition publishes contact states and, at the end, the task model. Perception is
// killed mid-demonstration; the launcher restarts it and the pose stream comes back while the
// other services run on.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <map>

#include "mitori/bridge/geometry.hpp"
#include "mitori/mesh/mesh.hpp"
#include "mitori/observation/offline_run.hpp"
#include "support/launch_status.hpp"
#include "support/process_group.hpp"
#include "support/scratch_dir.hpp"
#include "support/test_env.hpp"

namespace mitori {
namespace {

using namespace std::chrono_literals;
using StatusMap = std::map<std::string, testing::LaunchedService>;

// The four services on this host over loopback, on the test's domain: the world (world.yaml in
// `dir`), the camera and perception as `middle` lists them, task recognition.
std::filesystem::path write_deployment(const std::filesystem::path& dir, const std::string& name,
                                       const std::string& middle) {
  const auto file = dir / "observation.yaml";
  std::ofstream(file) << "mitori_deployment: 1\nname: " << name << "\ndomain: " << testing::test_domain()
                      << "\nhosts:\n  - name: local\n    interface: lo\n    address: 127.0.0.1\n    multicast: false\n"
                         "    services:\n"
                         "      - {name: world, program: world, config: world.yaml}\n"
                      << middle << "      - {name: task_recognition, program: task_recognition}\n";
  return file;
}

// A state by what does not depend on how the models' symmetric features are numbered (which
// of the block's four turns perception settled on): its elements counted by type, its
// translation and rotation DOFs (maintaining/detaching/constraining), whether it is singular.
// The scoring test compares the features themselves, up to the symmetries.
std::string outline(int vertex_face, int face_vertex, int edge_edge, std::array<int, 6> dofs, bool singular) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%d VF + %d FV + %d EE (T %d/%d/%d | R %d/%d/%d)%s", vertex_face, face_vertex,
                edge_edge, dofs[0], dofs[1], dofs[2], dofs[3], dofs[4], dofs[5], singular ? " singular" : "");
  return buf;
}

std::vector<std::string> outline(const mitori_task_TaskModel& m) {
  std::vector<std::string> out;
  for (uint32_t i = 0; i < m.states._length; ++i) {
    const auto& a = m.states._buffer[i];
    int n[3] = {0, 0, 0};
    for (uint32_t k = 0; k < a.elements._length; ++k) ++n[a.elements._buffer[k].type];
    out.push_back(outline(n[0], n[1], n[2],
                          {a.translation.maintaining, a.translation.detaching, a.translation.constraining,
                           a.rotation.maintaining, a.rotation.detaching, a.rotation.constraining},
                          a.singular));
  }
  for (uint32_t i = 0; i < m.transitions._length; ++i)
    out.push_back("skill " + std::to_string(m.transitions._buffer[i].sub_skill));
  return out;
}

std::vector<std::string> outline(const task_recognition::TaskModel& m) {
  std::vector<std::string> out;
  for (const auto& s : m.states) {
    int n[3] = {0, 0, 0};
    for (const auto& c : s.relation.contacts) ++n[static_cast<int>(c.element.type)];
    const auto& t = s.analysis.dofs.translation;
    const auto& r = s.analysis.dofs.rotation;
    out.push_back(outline(n[0], n[1], n[2],
                          {t.maintaining, t.detaching, t.constraining, r.maintaining, r.detaching, r.constraining},
                          s.analysis.singular));
  }
  // The IDL's SubSkillKind lists the sub-skills in contact::SubSkill's order.
  for (const auto& t : m.transitions) out.push_back("skill " + std::to_string(static_cast<int>(t.plan.sub_skill)));
  return out;
}

TEST(ObservationPipeline, ProducesPosesAndATaskModelAndSurvivesAPerceptionCrash) {
  testing::ScratchDir scratch("observation");
  testing::ProcessGroup processes(scratch.path() / "processes");
  const auto dir = scratch.path();
  // Under a loaded CI machine the services have been seen to take 17 s to start; the world's
  // default 10 s wait then ran the timeline before the camera, and nothing was recognised.
  std::ofstream(dir / "world.yaml") << "seed: 3\nwait_for_observers_s: 60\n";
  std::ofstream(dir / "perception.yaml") << "background_file: " << (dir / "background.bin").string() << "\n";
  const auto file = write_deployment(dir, "obstest",
                                     "      - {name: depth_camera, program: depth_camera}\n"
                                     "      - {name: perception, program: perception, config: perception.yaml,\n"
                                     "         restart: {initial_delay_s: 0.2}}\n");
  mesh::Participant participant(testing::test_domain(), testing::shipped_qos());
  mesh::Reader<mitori_perception_ObjectPose> poses(participant, "object_poses");
  mesh::Reader<mitori_sim_WorldTruth> truth(participant, "world_truth");
  mesh::Reader<mitori_task_TaskModel> models(participant, "task_model");
  const auto logs = dir / "logs";
  const pid_t launcher = processes.spawn(
      "launch", {MITORI_CLI_BIN, "launch", file.string(), "--host", "local", "--log-dir", logs.string(), "--no-color"});

  Eigen::Isometry3d block_truth = Eigen::Isometry3d::Identity();
  bool have_truth = false;
  std::vector<double> block_errors_mm;
  uint64_t last_peg_seq = 0;
  auto drain = [&] {
    for (const auto& s : truth.take(0ms))
      if (s.valid())
        for (uint32_t i = 0; i < s.data.objects._length; ++i)
          if (std::string(s.data.objects._buffer[i].object_id) == "holed_block" && s.data.objects._buffer[i].in_view) {
            block_truth = bridge::from_idl(s.data.objects._buffer[i].world_T_object);
            have_truth = true;
          }
    for (const auto& s : poses.take(50ms)) {
      if (!s.valid()) continue;
      const std::string id = s.data.object_id;
      if (id == "peg") last_peg_seq = std::max(last_peg_seq, s.data.header.seq);
      if (id == "holed_block" && have_truth)
        block_errors_mm.push_back(
            (bridge::from_idl(s.data.world_T_object).translation() - block_truth.translation()).norm() * 1000);
    }
  };
  // The peg is seen once the demonstrator comes in.
  ASSERT_TRUE(mesh::wait_until(
      [&] {
        drain();
        return last_peg_seq > 0;
      },
      30s))
      << processes.log_of("launch");
  const auto before = testing::read_launch_status(logs / "status");
  ASSERT_TRUE(before.count("perception") && before.count("world") && before.count("depth_camera"));
  const uint64_t seq_at_kill = last_peg_seq;
  ASSERT_EQ(kill(before.at("perception").pid, SIGKILL), 0);
  // Restarted by the launcher; the peg's poses come back from later frames.
  ASSERT_TRUE(mesh::wait_until(
      [&] {
        drain();
        return last_peg_seq > seq_at_kill + 15;
      },
      20s))
      << "the pose stream did not recover\n"
      << processes.log_of("launch");
  const auto after = testing::read_launch_status(logs / "status");
  EXPECT_EQ(after.at("perception").restarts, 1);
  EXPECT_EQ(after.at("world").pid, before.at("world").pid) << "the world must run on";
  EXPECT_EQ(after.at("depth_camera").pid, before.at("depth_camera").pid) << "the camera must run on";
  EXPECT_EQ(after.at("task_recognition").pid, before.at("task_recognition").pid);

  // The demonstration ends: task recognition publishes the task model (latched).
  std::optional<size_t> states;
  ASSERT_TRUE(mesh::wait_until(
      [&] {
        drain();
        for (const auto& s : models.take(0ms))
          if (s.valid()) states = s.data.states._length;
        return states.has_value();
      },
      40s))
      << processes.log_of("launch");
  // Perception restarted mid-demonstration learns each pixel's depth history again with the
  // peg in view, so the states around the restart may be lost: only that a model with a
  // transition comes is checked here (the undisturbed test below checks more).
  EXPECT_GE(*states, 2u);
  ASSERT_GT(block_errors_mm.size(), 50u);
  std::sort(block_errors_mm.begin(), block_errors_mm.end());
  EXPECT_LT(block_errors_mm[block_errors_mm.size() / 2], 0.5) << "median block position error, mm";
  std::printf("FIGURE block position error: median %.3f mm over %zu poses; task model with %zu states\n",
              block_errors_mm[block_errors_mm.size() / 2], block_errors_mm.size(), *states);

  processes.signal(launcher, SIGINT);
  const auto code = processes.wait_exit(launcher, 20s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << processes.log_of("launch");
}

// Without the crash: the task model the four processes publish has the states of the one the
// world's true poses give (offline, the same seed is recognised state for state and sub-skill
// for sub-skill: tests/integration/observation_scoring_test.cpp).
TEST(ObservationPipeline, AnUndisturbedDemonstrationGivesTheTruthsTaskModel) {
  testing::ScratchDir scratch("observation_clean");
  testing::ProcessGroup processes(scratch.path() / "processes");
  const auto dir = scratch.path();
  constexpr uint64_t kSeed = 3;
  std::ofstream(dir / "world.yaml") << "seed: " << kSeed << "\nwait_for_observers_s: 60\n";
  std::ofstream(dir / "camera.yaml") << "seed: " << kSeed << "\n";
  const auto file = write_deployment(dir, "obsclean",
                                     "      - {name: depth_camera, program: depth_camera, config: camera.yaml}\n"
                                     "      - {name: perception, program: perception}\n");
  mesh::Participant participant(testing::test_domain(), testing::shipped_qos());
  mesh::Reader<mitori_task_TaskModel> models(participant, "task_model");
  const auto logs = dir / "logs";
  const pid_t launcher = processes.spawn(
      "launch", {MITORI_CLI_BIN, "launch", file.string(), "--host", "local", "--log-dir", logs.string(), "--no-color"});
  std::optional<std::vector<std::string>> recognised;
  ASSERT_TRUE(mesh::wait_until(
      [&] {
        for (const auto& s : models.take(0ms))
          if (s.valid()) recognised = outline(s.data);
        return recognised.has_value();
      },
      60s))
      << processes.log_of("launch");
  const auto truth =
      outline(observation::true_task_model(kSeed, world::PegInHoleModels::load(MITORI_MODELS_DIR), 15.0));
  const auto states = [](const std::vector<std::string>& v) {
    return std::count_if(v.begin(), v.end(), [](const std::string& s) { return s.rfind("skill", 0) != 0; });
  };
  std::printf("FIGURE undisturbed demonstration (seed %llu): task model with %td states, the truth's has %td; %s\n",
              static_cast<unsigned long long>(kSeed), states(*recognised), states(truth),
              *recognised == truth ? "the same states and sub-skills" : "NOT the truth's");
  EXPECT_EQ(*recognised, truth) << processes.log_of("launch");
  processes.signal(launcher, SIGINT);
  const auto code = processes.wait_exit(launcher, 20s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << processes.log_of("launch");
}

}  // namespace
}  // namespace mitori
