// A service under a systemd Type=notify unit, with the test in systemd's place: the test owns
// the notify socket, a real service process talks to it. The service says READY=1 once set up,
// pings the watchdog from its loop while WATCHDOG_USEC and WATCHDOG_PID ask for it (and only
// then), and says STOPPING=1 when told to stop.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "support/process_group.hpp"
#include "support/scratch_dir.hpp"
#include "support/test_env.hpp"

namespace mitori {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using testing::ProcessGroup;
using testing::ScratchDir;
using testing::test_domain;

// A datagram socket bound where NOTIFY_SOCKET says, as systemd listens for its services.
class NotifySocket {
 public:
  explicit NotifySocket(const std::filesystem::path& path) : path_(path) {
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    const std::string p = path.string();
    if (fd_ < 0 || p.size() >= sizeof addr.sun_path) throw std::runtime_error("notify socket: " + p);
    std::memcpy(addr.sun_path, p.c_str(), p.size() + 1);
    if (bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0)
      throw std::runtime_error("bind " + p + ": " + std::strerror(errno));
  }
  ~NotifySocket() { close(fd_); }
  NotifySocket(const NotifySocket&) = delete;
  NotifySocket& operator=(const NotifySocket&) = delete;

  // The assignments ("READY=1", "STATUS=...") of the datagrams received until `until`.
  std::vector<std::string> receive_until(Clock::time_point until) {
    std::vector<std::string> out;
    for (auto now = Clock::now(); now < until; now = Clock::now()) {
      pollfd p{fd_, POLLIN, 0};
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - now).count();
      if (poll(&p, 1, static_cast<int>(left) + 1) <= 0) continue;
      char buf[4096];
      const ssize_t n = recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) continue;
      std::istringstream lines(std::string(buf, static_cast<size_t>(n)));
      for (std::string line; std::getline(lines, line);) out.push_back(line);
    }
    return out;
  }

  // Receives until an assignment starting with `prefix` comes (true) or the timeout passes;
  // every assignment received meanwhile is appended to `seen`.
  bool wait_for(const std::string& prefix, std::chrono::milliseconds timeout, std::vector<std::string>& seen) {
    const auto until = Clock::now() + timeout;
    while (Clock::now() < until) {
      const auto got = receive_until(std::min(until, Clock::now() + 100ms));
      seen.insert(seen.end(), got.begin(), got.end());
      for (const auto& a : got)
        if (a.rfind(prefix, 0) == 0) return true;
    }
    return false;
  }

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

long count_of(const std::vector<std::string>& assignments, const std::string& wanted) {
  return std::count(assignments.begin(), assignments.end(), wanted);
}

class SystemdNotify : public ::testing::Test {
 protected:
  // Starts the frame monitor with this notify environment (nullptr: unset).
  pid_t start_monitor(const char* watchdog_usec, const char* watchdog_pid) {
    // The child inherits the environment at fork; the test's own threads do not read it.
    setenv("NOTIFY_SOCKET", socket_.path().c_str(), 1);
    watchdog_usec != nullptr ? setenv("WATCHDOG_USEC", watchdog_usec, 1) : unsetenv("WATCHDOG_USEC");
    watchdog_pid != nullptr ? setenv("WATCHDOG_PID", watchdog_pid, 1) : unsetenv("WATCHDOG_PID");
    const pid_t pid = group_.spawn("frame_monitor", {MITORI_FRAME_MONITOR_BIN, "--domain",
                                                     std::to_string(test_domain()), "--name", "notify_probe"});
    unsetenv("NOTIFY_SOCKET");
    unsetenv("WATCHDOG_USEC");
    unsetenv("WATCHDOG_PID");
    return pid;
  }

  ScratchDir dir_{"systemd_notify"};
  NotifySocket socket_{dir_.path() / "notify"};
  ProcessGroup group_{dir_.path()};
};

TEST_F(SystemdNotify, ServiceSaysReadyThenFeedsTheWatchdogUntilItStops) {
  const pid_t pid = start_monitor("400000", nullptr);  // 0.4 s: a ping every 0.2 s

  std::vector<std::string> seen;
  ASSERT_TRUE(socket_.wait_for("READY=1", 20s, seen)) << group_.log_of("frame_monitor");
  const std::vector<std::string> before_ready(seen.begin(), std::find(seen.begin(), seen.end(), "READY=1"));
  EXPECT_EQ(count_of(before_ready, "WATCHDOG=1"), 0) << "pings before the service was set up";
  EXPECT_THAT(seen, ::testing::Contains(::testing::StartsWith("STATUS=running")));

  const auto pings = socket_.receive_until(Clock::now() + 2s);
  EXPECT_GE(count_of(pings, "WATCHDOG=1"), 6) << "2 s at one ping per 0.2 s";

  group_.signal(pid, SIGTERM);
  std::vector<std::string> at_stop;
  EXPECT_TRUE(socket_.wait_for("STOPPING=1", 10s, at_stop));
  EXPECT_EQ(group_.wait_exit(pid, 10s), 0);
}

// With the watchdog not meant for the service: ready, then no pings for 1.5 s (7 would be due).
void expect_ready_and_no_pings(NotifySocket& socket, ProcessGroup& group, pid_t pid) {
  std::vector<std::string> seen;
  ASSERT_TRUE(socket.wait_for("READY=1", 20s, seen)) << group.log_of("frame_monitor");
  const auto after = socket.receive_until(Clock::now() + 1500ms);
  EXPECT_EQ(count_of(after, "WATCHDOG=1"), 0);
  group.signal(pid, SIGTERM);
  EXPECT_EQ(group.wait_exit(pid, 10s), 0);
}

TEST_F(SystemdNotify, NoWatchdogPingsWhenTheWatchdogIsAnotherProcesss) {
  // WATCHDOG_PID names a process other than the service (pid 1): the watchdog is not its own.
  expect_ready_and_no_pings(socket_, group_, start_monitor("400000", "1"));
}

TEST_F(SystemdNotify, NoWatchdogPingsWithoutAWatchdog) {
  expect_ready_and_no_pings(socket_, group_, start_monitor(nullptr, nullptr));
}

}  // namespace
}  // namespace mitori
