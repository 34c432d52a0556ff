// Starts real service processes for system tests and always reaps them: on destruction
// (test passed or failed) every child still running gets SIGTERM, then SIGKILL; and every
// child is started with PR_SET_PDEATHSIG, so it dies with the test process even when CTest
// kills that on a timeout. Spawn from the main thread: PR_SET_PDEATHSIG fires when the thread
// that forked exits, not only the process.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mitori::testing {

class ProcessGroup {
 public:
  // Child output goes to <log_dir>/<name>.log.
  explicit ProcessGroup(std::filesystem::path log_dir);
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;
  ~ProcessGroup();

  pid_t spawn(const std::string& name, const std::vector<std::string>& argv);
  void signal(pid_t pid, int sig);
  // The exit code (128 + signal number when killed), or nothing if still running at timeout.
  std::optional<int> wait_exit(pid_t pid, std::chrono::milliseconds timeout);
  bool running(pid_t pid);
  std::string log_of(const std::string& name) const;

 private:
  struct Child {
    std::string name;
    bool reaped = false;
    int exit_code = 0;
  };
  bool reap(pid_t pid, bool block);

  std::filesystem::path log_dir_;
  std::map<pid_t, Child> children_;
};

}  // namespace mitori::testing
