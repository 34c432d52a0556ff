#include "supervisor.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/signalfd.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace mitori::tools {

namespace {

constexpr int kHousekeepingMs = 1000;  // the status file's uptimes stay this fresh

sigset_t supervised_signals() {
  sigset_t set;
  sigemptyset(&set);
  for (const int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGCHLD}) sigaddset(&set, s);
  return set;
}

std::string describe_exit(int wait_status) {
  if (WIFEXITED(wait_status)) return "exit code " + std::to_string(WEXITSTATUS(wait_status));
  if (WIFSIGNALED(wait_status)) {
    const char* name = sigabbrev_np(WTERMSIG(wait_status));
    return std::string("killed by SIG") + (name != nullptr ? name : std::to_string(WTERMSIG(wait_status)));
  }
  return "ended";
}

std::string format_duration(std::chrono::steady_clock::duration d) {
  const auto s = std::chrono::duration_cast<std::chrono::seconds>(d).count();
  char buf[32];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%llds", static_cast<long long>(s));
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%lldm%02llds", static_cast<long long>(s / 60), static_cast<long long>(s % 60));
  else
    std::snprintf(buf, sizeof buf, "%lldh%02lldm", static_cast<long long>(s / 3600),
                  static_cast<long long>((s / 60) % 60));
  return buf;
}

std::string wall_clock() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &tm);
  return buf;
}

std::string seconds_text(std::chrono::milliseconds ms) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", static_cast<double>(ms.count()) / 1000.0);
  return buf;
}

}  // namespace

Supervisor::Supervisor(std::vector<SupervisedService> services, SupervisorOptions options)
    : options_(std::move(options)) {
  size_t width = 6;
  for (const auto& s : services) width = std::max(width, s.name.size());
  size_t index = 0;
  for (auto& s : services) {
    std::string prefix = colour_for(index++, options_.colour) + s.name + std::string(width - s.name.size(), ' ') +
                         " |" + colour_reset(options_.colour) + " ";
    auto log = std::make_unique<ServiceLog>(s.log_file, std::move(prefix), options_.console);
    children_.emplace_back(std::move(s), std::move(log));
  }
  if (!options_.launcher_log.empty()) launcher_log_ = std::fopen(options_.launcher_log.c_str(), "ae");

  // Inherited SIG_IGN on SIGCHLD would make the kernel reap the services itself, and a
  // console that went away (`| tee` ended by Ctrl-C) must not end the launcher by SIGPIPE.
  std::signal(SIGCHLD, SIG_DFL);
  std::signal(SIGPIPE, SIG_IGN);
  const sigset_t signals = supervised_signals();
  sigprocmask(SIG_BLOCK, &signals, &old_mask_);
  child_mask_ = old_mask_;
  for (const int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGCHLD}) sigdelset(&child_mask_, s);
  signal_fd_ = signalfd(-1, &signals, SFD_CLOEXEC | SFD_NONBLOCK);
  if (signal_fd_ < 0) throw std::runtime_error(std::string("signalfd: ") + strerror(errno));
}

Supervisor::~Supervisor() {
  for (auto& c : children_) {
    if (c.pid > 0 && signal_child(c.pid, SIGKILL)) waitpid(c.pid, nullptr, 0);
    if (c.output_fd >= 0) close(c.output_fd);
  }
  if (signal_fd_ >= 0) close(signal_fd_);
  if (launcher_log_ != nullptr) std::fclose(launcher_log_);
  sigprocmask(SIG_SETMASK, &old_mask_, nullptr);
}

void Supervisor::say(const std::string& text) {
  const std::string bold = options_.colour ? "\033[1m" : "";
  std::fprintf(options_.console, "%slaunch |%s %s\n", bold.c_str(), colour_reset(options_.colour).c_str(),
               text.c_str());
  std::fflush(options_.console);
  if (launcher_log_ != nullptr) {
    std::fprintf(launcher_log_, "%s %s\n", wall_clock().c_str(), text.c_str());
    std::fflush(launcher_log_);
  }
}

void Supervisor::start(Child& c) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + strerror(errno));
  try {
    c.pid = spawn_child(c.spec.command, fds[1], child_mask_);
  } catch (...) {
    close(fds[0]);
    close(fds[1]);
    throw;
  }
  close(fds[1]);
  fcntl(fds[0], F_SETFL, O_NONBLOCK);
  c.output_fd = fds[0];
  c.state = State::running;
  c.started = Clock::now();
  c.killed = false;
  c.log->note(wall_clock() + " started pid " + std::to_string(c.pid) + ": " + c.spec.command.executable);
  write_status_file();
}

void Supervisor::drain(Child& c) {
  if (c.output_fd < 0) return;
  char buf[8192];
  // A bounded pass: a service that writes without pause must not keep the loop from signals,
  // exits and the other services' output.
  for (int pass = 0; pass < 8; ++pass) {
    const ssize_t n = read(c.output_fd, buf, sizeof buf);
    if (n > 0) {
      c.log->feed(buf, static_cast<size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) return;
    // EOF or a real error: the process has closed its output.
    close(c.output_fd);
    c.output_fd = -1;
    c.log->finish_partial_line();
    return;
  }
}

void Supervisor::on_exit(pid_t pid, int wait_status) {
  auto it = std::find_if(children_.begin(), children_.end(), [&](const Child& c) { return c.pid == pid; });
  if (it == children_.end()) return;  // not ours (a grandchild re-parented to us)
  Child& c = *it;
  drain(c);
  if (c.output_fd >= 0) {
    close(c.output_fd);
    c.output_fd = -1;
  }
  c.log->finish_partial_line();
  c.pid = -1;
  const auto ran = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - c.started);
  c.last_exit = describe_exit(wait_status) + " after " + seconds_text(ran);
  const bool clean = WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0;

  if (c.state == State::stopping) {
    c.state = State::stopped;
    // Ended by the SIGTERM it was sent (before its runner took the signal over) is a stop too.
    const bool stopped_by_us = WIFSIGNALED(wait_status) && WTERMSIG(wait_status) == SIGTERM;
    if (!clean && !stopped_by_us) failed_ = true;
    c.log->note(std::string(c.killed ? "killed: " : "stopped: ") + c.last_exit);
    write_status_file();
    return;
  }
  const auto delay = c.backoff.on_exit(!clean, ran);
  if (delay) {
    c.state = State::backoff;
    c.next_action = Clock::now() + *delay;
    c.log->note(c.last_exit + "; restarting in " + seconds_text(*delay) + " (crash " +
                std::to_string(c.backoff.crashes_in_a_row()) + " in a row)");
  } else {
    c.state = clean ? State::exited : State::failed;
    if (!clean) failed_ = true;
    c.log->note(c.last_exit + (c.backoff.gave_up() ? "; crashed too often, not restarting"
                                                   : "; not restarting (policy " +
                                                         std::string(deploy::to_string(c.spec.restart.policy)) + ")"));
  }
  write_status_file();
}

void Supervisor::begin_stop(const char* why) {
  if (stopping_) {
    say(std::string(why) + " again: killing every service now");
    kill_all_now();
    return;
  }
  stopping_ = true;
  say(std::string(why) + ": stopping every service (again to kill them at once)");
  const auto now = Clock::now();
  for (auto& c : children_) {
    if (c.state == State::running) {
      signal_child(c.pid, SIGTERM);
      c.state = State::stopping;
      c.next_action = now + std::chrono::milliseconds(static_cast<int64_t>(c.spec.stop_timeout_s * 1000));
    } else if (c.state == State::backoff || c.state == State::waiting) {
      c.state = State::stopped;
    }
  }
  write_status_file();
}

void Supervisor::kill_all_now() {
  for (auto& c : children_) {
    if (c.pid > 0) {
      c.killed = signal_child(c.pid, SIGKILL);
      c.state = State::stopping;
    }
  }
}

bool Supervisor::signal_child(pid_t pid, int sig) {
  if (kill(-pid, sig) == 0) return true;
  return kill(pid, sig) == 0;  // its group not there (yet): the process itself
}

void Supervisor::on_timer(Clock::time_point now) {
  for (auto& c : children_) {
    if (c.state == State::backoff && now >= c.next_action && !stopping_) {
      ++c.restarts;
      try {
        start(c);
      } catch (const std::exception& e) {
        // Out of processes or descriptors for now: a failed start is a crash, with back-off.
        c.log->note(std::string("could not restart: ") + e.what());
        const auto delay = c.backoff.on_exit(true, std::chrono::milliseconds(0));
        c.state = delay ? State::backoff : State::failed;
        if (delay)
          c.next_action = now + *delay;
        else
          failed_ = true;
      }
    } else if (c.state == State::stopping && !c.killed && now >= c.next_action) {
      c.log->note("did not stop within " +
                  seconds_text(std::chrono::milliseconds(static_cast<int64_t>(c.spec.stop_timeout_s * 1000))) +
                  ": SIGKILL");
      c.killed = signal_child(c.pid, SIGKILL);
    }
  }
}

bool Supervisor::finished() const {
  return std::all_of(children_.begin(), children_.end(), [](const Child& c) {
    return c.state == State::exited || c.state == State::failed || c.state == State::stopped;
  });
}

int Supervisor::wait_timeout_ms(Clock::time_point now) const {
  auto next = now + std::chrono::milliseconds(kHousekeepingMs);
  for (const auto& c : children_)
    if ((c.state == State::backoff || (c.state == State::stopping && !c.killed)) && c.next_action < next)
      next = c.next_action;
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(next - now).count();
  return static_cast<int>(std::clamp<int64_t>(ms + 1, 0, kHousekeepingMs));
}

int Supervisor::run() {
  for (auto& c : children_) {
    try {
      start(c);
    } catch (const std::exception& e) {
      c.state = State::failed;
      c.last_exit = e.what();
      failed_ = true;
      c.log->note(std::string("could not start: ") + e.what());
    }
  }
  while (!finished()) {
    std::vector<pollfd> fds;
    fds.push_back({signal_fd_, POLLIN, 0});
    // Only while in the terminal's foreground: a background launcher reading the terminal
    // would be stopped (SIGTTIN) with its services' output piling up behind it.
    const bool keyboard = options_.keyboard && tcgetpgrp(STDIN_FILENO) == getpgrp();
    if (keyboard) fds.push_back({STDIN_FILENO, POLLIN, 0});
    std::vector<Child*> owners;
    for (auto& c : children_) {
      if (c.output_fd < 0) continue;
      fds.push_back({c.output_fd, POLLIN, 0});
      owners.push_back(&c);
    }
    const int ready = poll(fds.data(), fds.size(), wait_timeout_ms(Clock::now()));
    if (ready < 0 && errno != EINTR) throw std::runtime_error(std::string("poll: ") + strerror(errno));
    const size_t first_pipe = keyboard ? 2 : 1;
    for (size_t i = first_pipe; i < fds.size(); ++i)
      if (fds[i].revents != 0) drain(*owners[i - first_pipe]);
    if (keyboard && (fds[1].revents & (POLLIN | POLLHUP)) != 0) {
      char buf[256];
      const ssize_t n = read(STDIN_FILENO, buf, sizeof buf);
      if (n <= 0)
        options_.keyboard = false;  // stdin closed: stop watching it
      else
        std::fputs(status_table().c_str(), options_.console);
    }
    if ((fds[0].revents & POLLIN) != 0) {
      signalfd_siginfo info{};
      while (read(signal_fd_, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
        const int sig = static_cast<int>(info.ssi_signo);
        if (sig == SIGCHLD) continue;  // reaped below, whatever the count
        if (sig == SIGUSR1) {
          std::fputs(status_table().c_str(), options_.console);
          std::fflush(options_.console);
        } else {
          begin_stop(sigabbrev_np(sig) != nullptr ? (std::string("SIG") + sigabbrev_np(sig)).c_str() : "signal");
        }
      }
    }
    int status = 0;
    pid_t pid;
    while ((pid = waitpid(-1, &status, WNOHANG)) > 0) on_exit(pid, status);
    const auto now = Clock::now();
    on_timer(now);
    if (now - status_written_ >= std::chrono::milliseconds(kHousekeepingMs)) write_status_file();
  }
  std::fputs(status_table().c_str(), options_.console);
  std::fflush(options_.console);
  return failed_ ? 1 : 0;
}

const char* Supervisor::state_name(State s) {
  switch (s) {
    case State::waiting: return "waiting";
    case State::running: return "running";
    case State::backoff: return "restarting";
    case State::stopping: return "stopping";
    case State::exited: return "exited";
    case State::failed: return "failed";
    case State::stopped: return "stopped";
  }
  return "?";
}

std::string Supervisor::status_table() const {
  const auto now = Clock::now();
  size_t name_w = 7, program_w = 7;
  for (const auto& c : children_) {
    name_w = std::max(name_w, c.spec.name.size());
    program_w = std::max(program_w, c.spec.program.size());
  }
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof line, "%-*s  %-*s  %-10s  %7s  %8s  %8s  %s\n", static_cast<int>(name_w), "SERVICE",
                static_cast<int>(program_w), "PROGRAM", "STATE", "PID", "UPTIME", "RESTARTS", "LAST EXIT");
  out << line;
  for (const auto& c : children_) {
    const bool up = c.pid > 0;
    std::string uptime = up ? format_duration(now - c.started) : "-";
    if (c.state == State::backoff)
      uptime = "in " + format_duration(c.next_action - now + std::chrono::milliseconds(999));
    std::snprintf(line, sizeof line, "%-*s  %-*s  %-10s  %7s  %8s  %8d  %s\n", static_cast<int>(name_w),
                  c.spec.name.c_str(), static_cast<int>(program_w), c.spec.program.c_str(), state_name(c.state),
                  up ? std::to_string(c.pid).c_str() : "-", uptime.c_str(), c.restarts,
                  c.last_exit.empty() ? "-" : c.last_exit.c_str());
    out << line;
  }
  return out.str();
}

void Supervisor::write_status_file() const {
  if (options_.status_file.empty()) return;
  status_written_ = Clock::now();
  // Written whole and renamed, so a reader never sees half a table.
  const auto tmp = options_.status_file.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    f << "# mitori launch, pid " << getpid() << ", at " << wall_clock() << "\n" << status_table();
  }
  std::rename(tmp.c_str(), options_.status_file.c_str());
}

}  // namespace mitori::tools
