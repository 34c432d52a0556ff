// `mitori deploy check`'s topic graph: every topic a service reads has a writer of the instance
// it reads, and a control loop shares a host or names the clock synchronisation.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "deploy_test_support.hpp"
#include "mitori/qos/catalogue.hpp"

namespace mitori::deploy {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

const std::string kHead = "mitori_deployment: 1\nname: t\nhosts:\n  - name: vision\n    services:\n";

class DeployGraph : public ::testing::Test {
 protected:
  std::vector<std::string> problems_of(const std::string& yaml) const {
    return topic_graph_problems(files_.parse(yaml));
  }

  test::DeployFiles files_;
};

TEST(DeployGraphShipped, TheShippedDeploymentsHaveAWholeTopicGraph) {
  for (const char* name : {"local.yaml", "lab.yaml", "observation.yaml", "execution.yaml"}) {
    const Deployment d = load(fs::path(MITORI_DEPLOY_DIR) / name);
    EXPECT_THAT(topic_graph_problems(d), IsEmpty()) << name;
  }
}

TEST_F(DeployGraph, AReaderWithoutAWriterIsNamedWithItsServiceAndHost) {
  const auto problems = problems_of(kHead + "      - {name: eyes, program: perception}\n");

  ASSERT_EQ(problems.size(), 1u);
  EXPECT_THAT(problems[0], HasSubstr("service eyes (host vision, perception) reads depth_frames, which no service"));
  EXPECT_THAT(problems[0], HasSubstr("external_topics"));
}

TEST_F(DeployGraph, ATopicListedAsExternalNeedsNoWriter) {
  EXPECT_THAT(problems_of("mitori_deployment: 1\nname: t\nexternal_topics: [depth_frames]\n"
                          "hosts:\n  - name: v\n    services:\n      - {name: eyes, program: perception}\n"),
              IsEmpty());
}

TEST_F(DeployGraph, ARenderingCameraNeedsTheWorldItRenders) {
  // No world at all.
  EXPECT_THAT(problems_of(kHead + "      - {name: cam, program: depth_camera}\n"),
              ElementsAre(HasSubstr("cam (host vision, depth_camera) reads world_truth, which no service")));
  // The robot cell's world ("cell") is not the demonstration world the camera renders ("sim").
  EXPECT_THAT(
      problems_of(kHead + "      - {name: cam, program: depth_camera}\n      - {name: cell, program: sim_cell}\n"
                          "      - {name: arm, program: arm}\n"),
      ElementsAre(AllOf(HasSubstr("reads world_truth of world_id 'sim'"), HasSubstr("'cell' by cell"))));
  // With the world it renders.
  EXPECT_THAT(problems_of(kHead + "      - {name: cam, program: depth_camera}\n      - {name: w, program: world}\n"),
              IsEmpty());
  // A camera that renders the cell's world, by its config.
  files_.write("cell_camera.yaml", "world_id: cell\n");
  EXPECT_THAT(problems_of(kHead + "      - {name: cam, program: depth_camera, config: cell_camera.yaml}\n"
                                  "      - {name: cell, program: sim_cell}\n      - {name: arm, program: arm}\n"),
              IsEmpty());
}

TEST_F(DeployGraph, ACameraPlayingAFolderNeedsNoWorld) {
  files_.write("folder.yaml", "source: folder\nfolder: /data/rec\n");

  EXPECT_THAT(problems_of(kHead + "      - {name: cam, program: depth_camera, config: folder.yaml}\n"), IsEmpty());
}

const std::string kControlLoop =
    "hosts:\n"
    "  - name: arm-controller\n    services:\n"
    "      - {name: arm, program: arm}\n      - {name: executor, program: executor}\n"
    "      - {name: planner, program: planner}\n      - {name: cell, program: sim_cell}\n"
    "  - name: hand-controller\n    services:\n      - {name: hand, program: hand}\n";

TEST_F(DeployGraph, AControlLoopAcrossHostsWithoutClockSyncIsAProblem) {
  const auto problems = problems_of("mitori_deployment: 1\nname: t\nexternal_topics: [task_model]\n" + kControlLoop);

  ASSERT_EQ(problems.size(), 1u);
  EXPECT_THAT(problems[0], HasSubstr("the control loop of "));
  EXPECT_THAT(problems[0], HasSubstr("hand (hand-controller)"));
  EXPECT_THAT(problems[0], HasSubstr("executor (arm-controller)"));
  EXPECT_THAT(problems[0], HasSubstr("spans hosts arm-controller, hand-controller"));
  EXPECT_THAT(problems[0], HasSubstr("clock_sync"));
  EXPECT_THAT(problems[0], ::testing::Not(HasSubstr("planner"))) << "the planner is not on the control path";
}

TEST_F(DeployGraph, AControlLoopAcrossHostsWithClockSyncIsWhole) {
  EXPECT_THAT(
      problems_of("mitori_deployment: 1\nname: t\nexternal_topics: [task_model]\nclock_sync: ptp\n" + kControlLoop),
      IsEmpty());
}

TEST_F(DeployGraph, AControlLoopOnOneHostNeedsNoClockSync) {
  EXPECT_THAT(problems_of("mitori_deployment: 1\nname: t\nexternal_topics: [task_model]\n"
                          "hosts:\n  - name: controller\n    services:\n"
                          "      - {name: arm, program: arm}\n      - {name: executor, program: executor}\n"
                          "      - {name: hand, program: hand}\n      - {name: cell, program: sim_cell}\n"
                          "  - name: planning\n    services:\n      - {name: planner, program: planner}\n"),
              IsEmpty());
}

TEST_F(DeployGraph, ClockSyncIsOneOfTheKnownMethods) {
  test::expect_problem(files_.problems("mitori_deployment: 1\nname: t\nclock_sync: sundial\nhosts:\n  - name: a\n"),
                       "clock_sync", 3, {"ptp", "chrony"});
}

TEST(DeployShared, TheShippedDeploymentsShareOneCalibrationAndOneCell) {
  for (const char* name : {"local.yaml", "lab.yaml", "observation.yaml", "execution.yaml"}) {
    const Deployment d = load(fs::path(MITORI_DEPLOY_DIR) / name);
    EXPECT_THAT(shared_file_problems(d), IsEmpty()) << name;
  }
}

const std::string kCalibration =
    "intrinsics: {width: 6, height: 4, fx: 5, fy: 5, cx: 2.5, cy: 1.5}\n"
    "world_T_camera: {position_m: [0, 0, 1], orientation_xyzw: [1, 0, 0, 0]}\n";

TEST_F(DeployGraph, ServicesReadingDifferentCalibrationsAreAProblem) {
  files_.write("a/calibration.yaml", kCalibration);
  files_.write("a/camera.yaml", "calibration: calibration.yaml\n");
  files_.write("b/calibration.yaml", kCalibration);
  files_.write("b/perception.yaml", "calibration: calibration.yaml\n");
  const auto d = files_.parse(kHead +
                              "      - {name: cam, program: depth_camera, config: a/camera.yaml}\n"
                              "      - {name: eyes, program: perception, config: b/perception.yaml}\n");

  const auto problems = shared_file_problems(d);

  ASSERT_EQ(problems.size(), 1u);
  EXPECT_THAT(problems[0], HasSubstr("read different camera calibration files"));
  EXPECT_THAT(problems[0], HasSubstr((files_.dir() / "a/calibration.yaml").string() + ": cam (vision)"));
  EXPECT_THAT(problems[0], HasSubstr((files_.dir() / "b/calibration.yaml").string() + ": eyes (vision)"));
}

TEST_F(DeployGraph, ServicesNamingOneCalibrationShareIt) {
  files_.write("calibration.yaml", kCalibration);
  files_.write("config/camera.yaml", "calibration: ../calibration.yaml\n");
  files_.write("perception.yaml", "calibration: calibration.yaml\n");

  EXPECT_THAT(shared_file_problems(
                  files_.parse(kHead + "      - {name: cam, program: depth_camera, config: config/camera.yaml}\n"
                                       "      - {name: eyes, program: perception, config: perception.yaml}\n")),
              IsEmpty());
}

TEST_F(DeployGraph, ACellFileThatDoesNotLoadIsNamedWithItsReaders) {
  files_.write("cell.yaml", "arm_base_m: [-0.55, 0, 0]\n");
  files_.write("arm.yaml", "cell: cell.yaml\n");
  files_.write("executor.yaml", "cell: cell.yaml\n");

  const auto problems =
      shared_file_problems(files_.parse(kHead + "      - {name: arm, program: arm, config: arm.yaml}\n"
                                                "      - {name: ex, program: executor, config: executor.yaml}\n"));

  ASSERT_EQ(problems.size(), 1u);
  EXPECT_THAT(problems[0], HasSubstr("the cell geometry of arm (vision), ex (vision) does not load"));
  EXPECT_THAT(problems[0], HasSubstr("field 'environment' is missing"));
}

// The programs' table and the QoS catalogue name the same topics, and the control path is the
// catalogue's control profiles.
TEST(DeployPrograms, EveryTopicOfTheTableIsInTheCatalogueAndTheControlPathIsItsControlProfiles) {
  const auto qos = qos::QosConfig::load_default();
  for (const auto& [name, program] : programs())
    for (const auto* list : {&program.reads, &program.writes})
      for (const auto& use : *list) EXPECT_NE(qos.catalogue.find(use.topic), nullptr) << name << ": " << use.topic;
  std::set<std::string> control_profiled;
  for (const auto& [topic, entry] : qos.catalogue.topics())
    if (entry.profile.rfind("control_", 0) == 0) control_profiled.insert(topic);
  EXPECT_EQ(std::set<std::string>(control_topics().begin(), control_topics().end()), control_profiled);
}

}  // namespace
}  // namespace mitori::deploy
