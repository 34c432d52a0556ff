// `mitori launch` and `mitori deploy` as a lab runs them, on one machine over loopback: the
// launcher starts a host's services with its generated DDS config, restarts a killed one,
// gives up on one that keeps crashing, stops them all on a signal and leaves no orphan when
// it is killed itself.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <set>
#include <thread>

#include "mitori/mesh/mesh.hpp"
#include "support/launch_status.hpp"
#include "support/process_group.hpp"
#include "support/scratch_dir.hpp"
#include "support/test_env.hpp"

namespace mitori {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;
using testing::LaunchedService;
using testing::process_alive;
using testing::ProcessGroup;
using testing::run_command;
using testing::wait_launch_status;
using StatusMap = std::map<std::string, LaunchedService>;

const std::string kMitori = MITORI_CLI_BIN;

class Launch : public ::testing::Test {
 protected:
  Launch() : scratch_("launch"), processes_(scratch_.path() / "processes") {}

  // A one-host deployment on loopback, on this test's domain, with the given services block.
  std::filesystem::path write_deployment(const std::string& services) {
    std::ofstream(scratch_.path() / "camera.yaml") << "rate_hz: 30\nwidth: 64\nheight: 48\n";
    const auto file = scratch_.path() / "local.yaml";
    std::ofstream(file) << "mitori_deployment: 1\nname: launchtest\ndomain: " << testing::test_domain()
                        << "\nhosts:\n  - name: local\n    interface: lo\n    address: 127.0.0.1\n"
                           "    multicast: false\n    services:\n"
                        << services;
    return file;
  }
  std::filesystem::path log_dir() const { return scratch_.path() / "logs"; }
  std::filesystem::path status_file() const { return log_dir() / "status"; }

  pid_t launch(const std::filesystem::path& file) {
    return processes_.spawn(
        "launch", {kMitori, "launch", file.string(), "--host", "local", "--log-dir", log_dir().string(), "--no-color"});
  }

  static bool all_running(const StatusMap& s, const std::set<std::string>& names) {
    for (const auto& n : names) {
      const auto it = s.find(n);
      if (it == s.end() || it->second.state != "running") return false;
    }
    return true;
  }

  testing::ScratchDir scratch_;
  ProcessGroup processes_;
};

constexpr const char* kCameraAndMonitor =
    "      - name: camera\n        program: frame_source\n        config: camera.yaml\n"
    "      - name: monitor\n        program: frame_monitor\n"
    "        restart: {policy: on-failure, initial_delay_s: 0.2}\n";

TEST_F(Launch, CheckReportsEveryProblemWithItsPlace) {
  const auto file = scratch_.path() / "bad.yaml";
  std::ofstream(file) << "mitori_deployment: 1\nname: bad\ncolour: blue\nhosts:\n"
                         "  - name: a\n    interface: eth/0\n    services:\n"
                         "      - {name: x, program: frame_sorce}\n"
                         "  - name: a\n";
  const auto r = run_command(kMitori + " deploy check " + file.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("colour"));
  EXPECT_THAT(r.output, HasSubstr("hosts[0].interface"));
  EXPECT_THAT(r.output, HasSubstr("hosts[0].services[0].program"));
  EXPECT_THAT(r.output, HasSubstr("frame_sorce"));
  EXPECT_THAT(r.output, HasSubstr("hosts[1].name"));

  const auto good = write_deployment(kCameraAndMonitor);
  const auto ok = run_command(kMitori + " deploy check " + good.string());
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
}

TEST_F(Launch, DryRunShowsAnyHostsPlanOnAnyMachineAndLeavesNothingBehind) {
  const auto file = write_deployment(kCameraAndMonitor);
  const auto r =
      run_command(kMitori + " launch " + file.string() + " --host local --dry-run --log-dir " + log_dir().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto xml = log_dir() / "cyclone-local.xml";
  EXPECT_THAT(r.output, HasSubstr("--dds-config " + xml.string()));
  EXPECT_THAT(r.output, HasSubstr("--name camera"));
  EXPECT_THAT(r.output, HasSubstr("dry run: nothing written"));
  EXPECT_FALSE(std::filesystem::exists(log_dir())) << "a dry run writes no log folder or DDS config";
  const auto config = run_command(kMitori + " deploy config " + file.string() + " --host local");
  EXPECT_THAT(config.output, HasSubstr("<Peer Address=\"127.0.0.1\""));
  EXPECT_THAT(config.output, HasSubstr("<AllowMulticast>false</AllowMulticast>"));

  // A host of another machine (its interface is not here): the plan, and why it would not start here.
  const auto other = scratch_.path() / "other.yaml";
  std::ofstream(other) << "mitori_deployment: 1\nname: other\nhosts:\n  - name: arm\n    interface: ethnosuch0\n"
                          "    address: 10.99.99.99\n    services:\n      - {name: arm, program: arm}\n";
  const auto away = run_command(kMitori + " launch " + other.string() + " --host arm --dry-run");
  EXPECT_EQ(away.exit_code, 0) << away.output;
  EXPECT_THAT(away.output, HasSubstr("note: cannot launch host 'arm' here:"));
  EXPECT_THAT(away.output, HasSubstr("--name arm"));
}

// The shipped lab file: any machine shows the arm controller's plan (this one lacks its
// interface, which is a note, not a refusal), with the control path pinned at real-time priority.
TEST_F(Launch, TheLabsArmControllerPlanShowsOnAnyMachine) {
  const std::string lab = std::string(MITORI_DEPLOY_DIR) + "/lab.yaml";
  const auto check = run_command(kMitori + " deploy check " + lab);
  ASSERT_EQ(check.exit_code, 0) << check.output;
  EXPECT_THAT(check.output, HasSubstr("arm-controller (enp2s0, 192.168.10.21, multicast on): arm executor"));

  const auto r = run_command(kMitori + " launch --dry-run --host arm-controller " + lab);

  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* part : {"dry run: nothing written", "mitori-arm --name arm", "mitori-executor --name executor",
                           "SCHED_FIFO priority 80", "SCHED_FIFO priority 75", "cpu_affinity: 1", "cpu_affinity: 2"})
    EXPECT_THAT(r.output, HasSubstr(part));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("mitori-perception"))) << "the vision PC's, not this host's";
}

TEST_F(Launch, UnknownHostNamesTheFilesHosts) {
  const auto file = write_deployment(kCameraAndMonitor);
  const auto r = run_command(kMitori + " launch " + file.string() + " --host nosuch");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("no host 'nosuch'"));
  EXPECT_THAT(r.output, HasSubstr("local"));
}

TEST_F(Launch, RestartsAKilledServiceAndStopsEverythingOnSigint) {
  const auto file = write_deployment(kCameraAndMonitor);
  mesh::Participant participant(testing::test_domain(), testing::shipped_qos());
  mesh::Reader<mitori_system_Health> health(participant, "health");
  const pid_t launcher = launch(file);

  const auto up = wait_launch_status(
      status_file(),
      [](const StatusMap& s) {
        return all_running(s, {"camera", "monitor"});
      },
      20s);
  ASSERT_TRUE(up) << processes_.log_of("launch");
  const pid_t first_monitor = up->at("monitor").pid;
  const pid_t camera = up->at("camera").pid;

  // Both reach this process over the generated config (it never saw CYCLONEDDS_URI).
  std::map<std::string, std::set<int32_t>> pids_on_health;
  auto collect = [&] {
    for (const auto& s : health.take(100ms))
      if (s.valid()) pids_on_health[s.data.service].insert(s.data.pid);
  };
  ASSERT_TRUE(mesh::wait_until(
      [&] {
        collect();
        return pids_on_health["camera"].count(camera) && pids_on_health["monitor"].count(first_monitor);
      },
      20s));

  ASSERT_EQ(kill(first_monitor, SIGKILL), 0);
  const auto again = wait_launch_status(
      status_file(),
      [&](const StatusMap& s) {
        const auto it = s.find("monitor");
        return it != s.end() && it->second.state == "running" && it->second.pid != first_monitor;
      },
      20s);
  ASSERT_TRUE(again) << processes_.log_of("launch");
  const pid_t second_monitor = again->at("monitor").pid;
  EXPECT_EQ(again->at("monitor").restarts, 1);
  EXPECT_THAT(again->at("monitor").last_exit, HasSubstr("SIGKILL"));
  EXPECT_EQ(again->at("camera").pid, camera) << "a peer's crash must not touch the others";
  ASSERT_TRUE(mesh::wait_until(
      [&] {
        collect();
        return pids_on_health["monitor"].count(second_monitor) > 0;
      },
      20s));

  // A second launcher for the same host and folder would start every service twice.
  const auto second =
      run_command(kMitori + " launch " + file.string() + " --host local --log-dir " + log_dir().string());
  EXPECT_EQ(second.exit_code, 1) << second.output;
  EXPECT_THAT(second.output, HasSubstr("another mitori launch already runs host 'local'"));

  // Status on request, from the running launcher and from the status file.
  kill(launcher, SIGUSR1);
  ASSERT_TRUE(mesh::wait_until([&] { return processes_.log_of("launch").find("SERVICE") != std::string::npos; }, 10s))
      << "no status table after SIGUSR1";
  const auto table =
      run_command(kMitori + " launch " + file.string() + " --host local --status --log-dir " + log_dir().string());
  EXPECT_EQ(table.exit_code, 0) << table.output;
  EXPECT_THAT(table.output, HasSubstr("monitor"));
  EXPECT_THAT(table.output, HasSubstr("running"));

  processes_.signal(launcher, SIGINT);
  const auto code = processes_.wait_exit(launcher, 15s);
  ASSERT_TRUE(code.has_value()) << "the launcher did not stop";
  EXPECT_EQ(*code, 0) << processes_.log_of("launch");
  EXPECT_FALSE(process_alive(camera));
  EXPECT_FALSE(process_alive(second_monitor));

  const std::string console = processes_.log_of("launch");
  EXPECT_THAT(console, HasSubstr("camera  | "));
  std::ifstream camera_log(log_dir() / "camera.log");
  const std::string camera_text((std::istreambuf_iterator<char>(camera_log)), std::istreambuf_iterator<char>());
  EXPECT_THAT(camera_text, HasSubstr("running"));
  EXPECT_THAT(camera_text, HasSubstr("stopped"));
}

TEST_F(Launch, GivesUpOnAServiceThatKeepsCrashing) {
  const auto file = write_deployment(
      "      - name: broken\n        program: frame_source\n        args: [--no-such-option]\n"
      "        restart: {initial_delay_s: 0.1, max_delay_s: 0.2, max_restarts: 2}\n");
  const pid_t launcher = launch(file);
  const auto code = processes_.wait_exit(launcher, 20s);
  ASSERT_TRUE(code.has_value()) << "the launcher kept a dead service for ever";
  EXPECT_EQ(*code, 1);
  const auto s = testing::read_launch_status(status_file());
  ASSERT_TRUE(s.count("broken"));
  EXPECT_EQ(s.at("broken").state, "failed");
  EXPECT_EQ(s.at("broken").restarts, 2);
  EXPECT_THAT(processes_.log_of("launch"), HasSubstr("crashed too often"));
  std::ifstream log(log_dir() / "broken.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_THAT(text, HasSubstr("--no-such-option"));
}

TEST_F(Launch, KilledLauncherLeavesNoOrphans) {
  const auto file = write_deployment(kCameraAndMonitor);
  const pid_t launcher = launch(file);
  const auto up = wait_launch_status(
      status_file(),
      [](const StatusMap& s) {
        return all_running(s, {"camera", "monitor"});
      },
      20s);
  ASSERT_TRUE(up) << processes_.log_of("launch");
  processes_.signal(launcher, SIGKILL);
  ASSERT_TRUE(processes_.wait_exit(launcher, 5s).has_value());
  for (const char* name : {"camera", "monitor"}) {
    const pid_t pid = up->at(name).pid;
    EXPECT_TRUE(mesh::wait_until([&] { return !process_alive(pid); }, 10s)) << name << " outlived its launcher";
  }
}

}  // namespace
}  // namespace mitori
