// Reading what `mitori launch` says about its services: its status file (one row per service)
// and the output of short commands the tests run.
#pragma once

#include <signal.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

namespace mitori::testing {

struct LaunchedService {
  std::string state;
  pid_t pid = -1;
  int restarts = 0;
  std::string last_exit;
};

// SERVICE PROGRAM STATE PID UPTIME RESTARTS LAST-EXIT, after a "#" line; empty if not written yet.
inline std::map<std::string, LaunchedService> read_launch_status(const std::filesystem::path& file) {
  std::map<std::string, LaunchedService> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("SERVICE", 0) == 0) continue;
    std::istringstream row(line);
    std::string name, program, state, pid, uptime;
    LaunchedService s;
    row >> name >> program >> state >> pid >> uptime >> s.restarts;
    std::getline(row, s.last_exit);
    s.state = state;
    s.pid = pid == "-" ? -1 : static_cast<pid_t>(std::stol(pid));
    out[name] = s;
  }
  return out;
}

// Polls the status file until `pred` holds for it.
template <class Pred>
std::optional<std::map<std::string, LaunchedService>> wait_launch_status(const std::filesystem::path& file, Pred pred,
                                                                         std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    auto s = read_launch_status(file);
    if (pred(s)) return s;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return std::nullopt;
}

inline bool process_alive(pid_t pid) {
  if (pid <= 0 || kill(pid, 0) != 0) return false;
  // A zombie is dead for our purposes: it only waits for its parent to reap it.
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string content((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const auto close_paren = content.rfind(')');
  return close_paren == std::string::npos || content.size() < close_paren + 3 || content[close_paren + 2] != 'Z';
}

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

// Runs a short shell command to its end (setup steps, one-shot CLI calls).
inline CommandResult run_command(const std::string& command) {
  CommandResult r;
  std::FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

}  // namespace mitori::testing
