// The runtime end to end: real service processes on an isolated domain, observed only
// through a probe subscriber on the mesh.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <map>
#include <mutex>

#include "mitori/mesh/mesh.hpp"
#include "support/event_log.hpp"
#include "support/process_group.hpp"
#include "support/test_env.hpp"

namespace mitori {
namespace {

using namespace std::chrono_literals;
using testing::EventLog;
using testing::ProcessGroup;
using testing::shipped_qos;
using testing::test_domain;

// Subscribes to the health and stream_stats topics and keeps the newest sample of each.
class Probe {
 public:
  Probe()
      : participant_(test_domain(), shipped_qos()),
        health_(participant_, "health"),
        stats_(participant_, "stream_stats"),
        frames_(participant_, "depth_frames"),
        dispatcher_(participant_) {
    dispatcher_.on_data<mitori_system_Health>(health_, [this](const auto& h, const auto&) {
      std::lock_guard lock(mutex_);
      health_by_service_[h.service] = h;
      cv_.notify_all();
    });
    dispatcher_.on_data<mitori_system_StreamStats>(stats_, [this](const auto& s, const auto&) {
      std::lock_guard lock(mutex_);
      last_stats_ = s;
      cv_.notify_all();
    });
    dispatcher_.on_status(health_, health_events_.handler());
    dispatcher_.start();
  }

  bool wait_state(const std::string& service, mitori_system_ServiceState state, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] {
      auto it = health_by_service_.find(service);
      return it != health_by_service_.end() && it->second.state == state;
    });
  }

  std::optional<mitori_system_StreamStats> wait_stats(
      std::chrono::milliseconds timeout, const std::function<bool(const mitori_system_StreamStats&)>& pred) {
    std::unique_lock lock(mutex_);
    if (!cv_.wait_for(lock, timeout, [&] { return last_stats_ && pred(*last_stats_); })) return std::nullopt;
    return last_stats_;
  }

  std::optional<mitori_system_Health> health_of(const std::string& service) {
    std::lock_guard lock(mutex_);
    auto it = health_by_service_.find(service);
    if (it == health_by_service_.end()) return std::nullopt;
    return it->second;
  }

  EventLog& health_events() { return health_events_; }
  mesh::Reader<mitori_sensing_DepthFrame>& frames() { return frames_; }

 private:
  mesh::Participant participant_;
  mesh::Reader<mitori_system_Health> health_;
  mesh::Reader<mitori_system_StreamStats> stats_;
  mesh::Reader<mitori_sensing_DepthFrame> frames_;
  EventLog health_events_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::string, mitori_system_Health> health_by_service_;
  std::optional<mitori_system_StreamStats> last_stats_;
  mesh::Dispatcher dispatcher_;  // last: stopped before the readers go
};

class ServiceMesh : public ::testing::Test {
 protected:
  ServiceMesh()
      : logs_(std::filesystem::path(MITORI_TEST_OUTPUT_DIR) /
              ::testing::UnitTest::GetInstance()->current_test_info()->name()),
        processes_(logs_) {}

  std::vector<std::string> args(const char* binary, const std::string& name) {
    return {binary, "--domain", std::to_string(test_domain()), "--name", name};
  }
  pid_t start_source(const std::string& name = "source") {
    return processes_.spawn(name, args(MITORI_FRAME_SOURCE_BIN, name));
  }
  pid_t start_monitor(const std::string& name = "monitor") {
    return processes_.spawn(name, args(MITORI_FRAME_MONITOR_BIN, name));
  }
  void TearDown() override {
    if (HasFailure()) {
      for (const char* n : {"source", "monitor"})
        std::cerr << "---- " << n << " log ----\n" << processes_.log_of(n) << "\n";
    }
  }

  std::filesystem::path logs_;
  Probe probe_;  // outlives the processes it observes
  ProcessGroup processes_;
};

TEST_F(ServiceMesh, ServicesRunReportAndStopCleanlyOnSignals) {
  const pid_t source = start_source();
  const pid_t monitor = start_monitor();
  ASSERT_TRUE(probe_.wait_state("source", mitori_system_SERVICE_RUNNING, 10s));
  ASSERT_TRUE(probe_.wait_state("monitor", mitori_system_SERVICE_RUNNING, 10s));
  EXPECT_GT(probe_.health_of("source")->pid, 0);

  // The probe sees the frames themselves ...
  bool got_frame = false;
  for (int i = 0; i < 50 && !got_frame; ++i) {
    for (auto s : probe_.frames().take(100ms)) {
      if (!s.valid()) continue;
      EXPECT_EQ(s.data.width, 280u);
      EXPECT_EQ(s.data.height, 200u);
      EXPECT_EQ(s.data.depth._length, 280u * 200u);
      got_frame = true;
    }
  }
  EXPECT_TRUE(got_frame);
  // ... and the monitor's measurement of them: 15 Hz configured by default.
  const auto stats = probe_.wait_stats(10s, [](const auto& s) { return s.received >= 20; });
  ASSERT_TRUE(stats.has_value());
  EXPECT_NEAR(stats->rate_hz, 15.0, 1.5);
  EXPECT_EQ(stats->rejected, 0u);
  EXPECT_STREQ(stats->topic, "depth_frames");

  // SIGINT to one and SIGTERM to the other: both end with 0 within 1 s, saying goodbye.
  processes_.signal(source, SIGINT);
  processes_.signal(monitor, SIGTERM);
  EXPECT_EQ(processes_.wait_exit(source, 1000ms), 0);
  EXPECT_EQ(processes_.wait_exit(monitor, 1000ms), 0);
  EXPECT_TRUE(probe_.wait_state("source", mitori_system_SERVICE_STOPPING, 2s));
  EXPECT_TRUE(probe_.wait_state("monitor", mitori_system_SERVICE_STOPPING, 2s));
}

TEST_F(ServiceMesh, AKilledServiceLosesLivelinessWithinTheLeaseAndTheOtherRunsOn) {
  const pid_t source = start_source();
  const pid_t monitor = start_monitor();
  ASSERT_TRUE(probe_.wait_state("source", mitori_system_SERVICE_RUNNING, 10s));
  ASSERT_TRUE(probe_.wait_state("monitor", mitori_system_SERVICE_RUNNING, 10s));
  ASSERT_TRUE(probe_.health_events()
                  .wait_for<mesh::LivelinessChangedEvent>(5s, [](const auto& e) { return e.alive == 2; })
                  .has_value());

  const auto lease = shipped_qos().profiles.resolve("health", qos::Role::kReader).lease_duration;
  const auto killed_at = std::chrono::steady_clock::now();
  processes_.signal(source, SIGKILL);
  // Detection may take up to the lease after the last assertion; allow for scheduling on a
  // loaded 2-core machine on top.
  const auto lost = probe_.health_events().wait_for<mesh::LivelinessChangedEvent>(
      std::chrono::duration_cast<std::chrono::milliseconds>(lease) + 500ms,
      [](const auto& e) { return e.not_alive_change > 0; });
  const auto detected_after = std::chrono::steady_clock::now() - killed_at;
  ASSERT_TRUE(lost.has_value()) << "no liveliness loss within the lease";
  std::cout << "liveliness loss seen " << std::chrono::duration_cast<std::chrono::milliseconds>(detected_after).count()
            << " ms after kill -9 (lease " << std::chrono::duration_cast<std::chrono::milliseconds>(lease).count()
            << " ms)\n";
  EXPECT_EQ(lost->alive, 1u);
  EXPECT_EQ(processes_.wait_exit(source, 1000ms), 128 + SIGKILL);

  // The monitor is untouched: still alive, still reporting.
  EXPECT_TRUE(processes_.running(monitor));
  const auto before = probe_.health_of("monitor")->header.seq;
  ASSERT_TRUE(mesh::wait_until([&] { return probe_.health_of("monitor")->header.seq > before + 2; }, 5s));
  EXPECT_EQ(probe_.health_of("monitor")->state, mitori_system_SERVICE_RUNNING);
}

TEST_F(ServiceMesh, ARestartedServiceIsSeenAgain) {
  const pid_t first = start_source();
  ASSERT_TRUE(probe_.wait_state("source", mitori_system_SERVICE_RUNNING, 10s));
  processes_.signal(first, SIGKILL);
  ASSERT_TRUE(processes_.wait_exit(first, 2000ms).has_value());
  const pid_t second = start_source();
  ASSERT_TRUE(mesh::wait_until(
      [&] {
        auto h = probe_.health_of("source");
        return h && h->pid == second && h->state == mitori_system_SERVICE_RUNNING;
      },
      10s));
}

TEST_F(ServiceMesh, UsageAndConfigErrorsExitWithTwoAndSayWhy) {
  const std::string bad_config = (logs_ / "bad.yaml").string();
  std::ofstream(bad_config) << "rate_hz: 15\nrat_hz: 30\n";
  const pid_t bad = processes_.spawn(
      "source", {MITORI_FRAME_SOURCE_BIN, "--domain", std::to_string(test_domain()), "--config", bad_config});
  EXPECT_EQ(processes_.wait_exit(bad, 5000ms), 2);
  EXPECT_THAT(processes_.log_of("source"), ::testing::HasSubstr("rat_hz"));

  const pid_t flag = processes_.spawn("monitor", {MITORI_FRAME_MONITOR_BIN, "--domian", "3"});
  EXPECT_EQ(processes_.wait_exit(flag, 5000ms), 2);

  // A Cyclone config for another domain would be ignored by Cyclone: refused instead.
  const std::string other_domain = (logs_ / "other-domain.xml").string();
  std::ofstream(other_domain) << "<CycloneDDS><Domain id=\"231\"></Domain></CycloneDDS>\n";
  const pid_t wrong = processes_.spawn(
      "source", {MITORI_FRAME_SOURCE_BIN, "--domain", std::to_string(test_domain()), "--dds-config", other_domain});
  EXPECT_EQ(processes_.wait_exit(wrong, 5000ms), 2);
  EXPECT_THAT(processes_.log_of("source"), ::testing::HasSubstr("would ignore this file"));

  const pid_t help = processes_.spawn("help", {MITORI_FRAME_MONITOR_BIN, "--help"});
  EXPECT_EQ(processes_.wait_exit(help, 5000ms), 0);
  EXPECT_THAT(processes_.log_of("help"), ::testing::HasSubstr("--domain"));
}

}  // namespace
}  // namespace mitori
