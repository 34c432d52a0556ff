#include "child_process.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace mitori::tools {

namespace {

// write() is async-signal-safe; the message goes to the service's log like its own output.
void child_report(int fd, const char* what, int error) {
  const char* reason = strerrordesc_np(error);
  if (reason == nullptr) reason = "unknown error";
  const char prefix[] = "mitori launch: ";
  (void)!write(fd, prefix, sizeof prefix - 1);
  (void)!write(fd, what, strlen(what));
  (void)!write(fd, ": ", 2);
  (void)!write(fd, reason, strlen(reason));
  (void)!write(fd, "\n", 1);
}

std::vector<char*> c_strings(const std::vector<std::string>& strings) {
  std::vector<char*> out;
  out.reserve(strings.size() + 1);
  for (const auto& s : strings) out.push_back(const_cast<char*>(s.c_str()));
  out.push_back(nullptr);
  return out;
}

}  // namespace

pid_t spawn_child(const ChildCommand& command, int output_fd, const sigset_t& child_mask) {
  std::vector<char*> argv = c_strings(command.argv);
  std::vector<char*> envp = c_strings(command.env);
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  for (const int cpu : command.cpu_affinity) CPU_SET(static_cast<size_t>(cpu), &cpus);
  sched_param rt{};
  rt.sched_priority = command.realtime_priority;
  const int null_fd = open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (null_fd < 0) throw std::runtime_error(std::string("open /dev/null: ") + strerror(errno));
  const pid_t parent = getpid();

  const pid_t pid = fork();
  if (pid < 0) {
    const int error = errno;
    close(null_fd);
    throw std::runtime_error(std::string("fork: ") + strerror(error));
  }
  if (pid > 0) {
    // The child does the same; whichever runs first, the group exists before the launcher
    // signals it (kill(-pid) on a group not made yet would be lost).
    setpgid(pid, pid);
    close(null_fd);
    return pid;
  }
  // The child.
  setpgid(0, 0);
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(127);  // the launcher died before prctl took effect
  dup2(null_fd, STDIN_FILENO);
  dup2(output_fd, STDOUT_FILENO);
  dup2(output_fd, STDERR_FILENO);
  // Nothing else the launcher holds (or inherited from whoever started it) goes to a service.
  close_range(3, ~0U, 0);
  if (!command.cpu_affinity.empty() && sched_setaffinity(0, sizeof cpus, &cpus) != 0) {
    child_report(STDERR_FILENO, "cannot pin to the configured CPUs", errno);
    _exit(127);
  }
  // Checked by the launcher first (realtime_allowed); a failure here still only costs the
  // priority, not the service.
  if (command.realtime_priority > 0 && sched_setscheduler(0, SCHED_FIFO, &rt) != 0)
    child_report(STDERR_FILENO, "SCHED_FIFO not set, running with the normal scheduler", errno);
  // Ignored signals stay ignored across exec: whatever the launcher ignores (SIGPIPE) or
  // inherited ignored (nohup, `&`) must not reach the service that way.
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  for (const int s : {SIGPIPE, SIGINT, SIGQUIT, SIGTERM, SIGHUP, SIGTTIN, SIGTTOU, SIGCHLD})
    sigaction(s, &default_action, nullptr);
  sigprocmask(SIG_SETMASK, &child_mask, nullptr);
  execve(command.executable.c_str(), argv.data(), envp.data());
  child_report(STDERR_FILENO, command.executable.c_str(), errno);
  _exit(127);
}

bool realtime_allowed(int priority) {
  if (geteuid() == 0) return true;
  rlimit limit{};
  if (getrlimit(RLIMIT_RTPRIO, &limit) != 0) return false;
  return limit.rlim_cur == RLIM_INFINITY || static_cast<rlim_t>(priority) <= limit.rlim_cur;
}

std::vector<int> usable_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> out;
  if (sched_getaffinity(0, sizeof set, &set) != 0) return out;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
    if (CPU_ISSET(static_cast<size_t>(cpu), &set)) out.push_back(cpu);
  return out;
}

}  // namespace mitori::tools
