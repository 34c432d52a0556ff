// Starting one supervised service process. Everything the child needs is prepared before
// fork(), because between fork() and exec() only async-signal-safe calls are allowed.
#pragma once

#include <signal.h>
#include <sys/types.h>

#include <string>
#include <vector>

namespace mitori::tools {

struct ChildCommand {
  std::string executable;         // absolute path
  std::vector<std::string> argv;  // argv[0] included
  std::vector<std::string> env;   // the whole environment, "KEY=value"
  std::vector<int> cpu_affinity;  // empty: inherit
  int realtime_priority = 0;      // SCHED_FIFO priority; 0: normal scheduler
};

// Forks and execs `command` with stdout and stderr on `output_fd` and stdin on /dev/null.
// The child runs in a process group of its own (so a terminal's Ctrl-C reaches only the
// launcher, which decides how to stop it), gets SIGTERM when the launcher dies however it
// dies (PR_SET_PDEATHSIG: no orphans), and starts with `child_mask` as its signal mask.
// Must be called from the main thread: PR_SET_PDEATHSIG fires when the forking thread exits.
// Returns the pid; failures after fork (exec, affinity) are reported on output_fd and end
// the child with 127.
pid_t spawn_child(const ChildCommand& command, int output_fd, const sigset_t& child_mask);

// Whether this process may use SCHED_FIFO at `priority` (root, CAP_SYS_NICE or RLIMIT_RTPRIO).
bool realtime_allowed(int priority);
// The CPUs this process may run on (what a child can be pinned to).
std::vector<int> usable_cpus();

}  // namespace mitori::tools
