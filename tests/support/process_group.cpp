#include "support/process_group.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>

namespace mitori::testing {

ProcessGroup::ProcessGroup(std::filesystem::path log_dir) : log_dir_(std::move(log_dir)) {
  std::filesystem::create_directories(log_dir_);
}

ProcessGroup::~ProcessGroup() {
  for (auto& [pid, child] : children_) {
    if (!child.reaped) ::kill(pid, SIGTERM);
  }
  for (auto& [pid, child] : children_) {
    if (child.reaped) continue;
    if (!wait_exit(pid, std::chrono::seconds(3))) {
      ::kill(pid, SIGKILL);
      reap(pid, true);
    }
  }
}

pid_t ProcessGroup::spawn(const std::string& name, const std::vector<std::string>& argv) {
  // Everything the child needs is prepared before fork: between fork and exec a child of a
  // multi-threaded process may only make async-signal-safe calls.
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const std::string log_path = (log_dir_ / (name + ".log")).string();
  const int log_fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) throw std::system_error(errno, std::generic_category(), log_path);
  const pid_t parent = ::getpid();
  sigset_t none;
  sigemptyset(&none);

  const pid_t pid = ::fork();
  if (pid < 0) throw std::system_error(errno, std::generic_category(), "fork");
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl took effect
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
    // Cyclone's sockets are not close-on-exec: without this the child would hold the test's
    // DDS ports open.
    ::close_range(3, ~0U, 0);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  ::close(log_fd);
  children_[pid] = Child{name};
  return pid;
}

void ProcessGroup::signal(pid_t pid, int sig) {
  if (children_.contains(pid) && !children_[pid].reaped) ::kill(pid, sig);
}

bool ProcessGroup::reap(pid_t pid, bool block) {
  auto it = children_.find(pid);
  if (it == children_.end()) return true;
  if (it->second.reaped) return true;
  int status = 0;
  const pid_t r = ::waitpid(pid, &status, block ? 0 : WNOHANG);
  if (r != pid) return false;
  it->second.reaped = true;
  it->second.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return true;
}

std::optional<int> ProcessGroup::wait_exit(pid_t pid, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (reap(pid, false)) return children_.at(pid).exit_code;
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

bool ProcessGroup::running(pid_t pid) { return !reap(pid, false); }

std::string ProcessGroup::log_of(const std::string& name) const {
  std::ifstream in(log_dir_ / (name + ".log"));
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace mitori::testing
