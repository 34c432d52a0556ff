// Runs one host's services as child processes and keeps them running: restarts a service
// that crashed, with back-off as its policy says; on SIGINT, SIGTERM or SIGHUP stops every
// service (SIGTERM to its process group, SIGKILL after its stop timeout); a second signal
// kills them at once. SIGUSR1, or Enter on the terminal, prints a status table; the same table
// is kept in a status file. Single-threaded: one poll() over a signalfd and the output pipes.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "mitori/deploy/deployment.hpp"
#include "restart_backoff.hpp"
#include "service_log.hpp"

namespace mitori::tools {

struct SupervisedService {
  std::string name;
  std::string program;
  ChildCommand command;
  deploy::Restart restart;
  double stop_timeout_s = 5.0;
  std::filesystem::path log_file;
};

struct SupervisorOptions {
  bool colour = false;
  bool keyboard = false;               // Enter on stdin prints the status table
  std::filesystem::path status_file;   // rewritten on every change; empty: none
  std::filesystem::path launcher_log;  // the launcher's own messages; empty: console only
  std::FILE* console = stdout;
};

class Supervisor {
 public:
  Supervisor(std::vector<SupervisedService> services, SupervisorOptions options);
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;
  ~Supervisor();  // kills (SIGKILL) whatever still runs, if run() did not finish

  // Until stopped by a signal, or until no service runs or waits for a restart. Exit code: 0
  // when every service ended cleanly, 1 when one failed (or had to be killed).
  int run();

  std::string status_table() const;

 private:
  enum class State { waiting, running, backoff, stopping, exited, failed, stopped };
  using Clock = std::chrono::steady_clock;
  struct Child {
    Child(SupervisedService s, std::unique_ptr<ServiceLog> l)
        : spec(std::move(s)), log(std::move(l)), backoff(spec.restart) {}
    SupervisedService spec;
    std::unique_ptr<ServiceLog> log;
    RestartBackoff backoff;
    State state = State::waiting;
    pid_t pid = -1;
    int output_fd = -1;
    Clock::time_point started{};
    Clock::time_point next_action{};  // restart time (backoff) or kill time (stopping)
    int restarts = 0;
    std::string last_exit;
    bool killed = false;
  };

  void start(Child& child);
  void on_exit(pid_t pid, int wait_status);
  void drain(Child& child);
  void begin_stop(const char* why);
  void kill_all_now();
  // To the service's process group; false when neither it nor the process is there.
  static bool signal_child(pid_t pid, int sig);
  void on_timer(Clock::time_point now);
  bool finished() const;
  int wait_timeout_ms(Clock::time_point now) const;
  void say(const std::string& text);
  void write_status_file() const;
  static const char* state_name(State s);

  std::vector<Child> children_;
  SupervisorOptions options_;
  std::FILE* launcher_log_ = nullptr;
  sigset_t child_mask_{};
  sigset_t old_mask_{};
  int signal_fd_ = -1;
  bool stopping_ = false;
  bool failed_ = false;
  mutable Clock::time_point status_written_{};
};

}  // namespace mitori::tools
