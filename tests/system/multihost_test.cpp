// Three lab machines and a laptop on one machine: each "host" is a network namespace of its
// own (with its own hostname), joined by veth pairs to a bridge in a fifth namespace. The
// vision host's link cannot do multicast, so discovery to and from it goes by unicast peers.
// `mitori launch` runs each host's services from one deployment file; from the laptop,
// `mitori deploy verify` checks that every topic crosses hosts with its QoS, and
// `mitori record --all` records everything. Then the faults: the vision link is cut for 2 s,
// and a service is killed; the recording shows what crossed, and when.
//
// Needs root (or CAP_NET_ADMIN and CAP_SYS_ADMIN) for `ip netns add` and nsenter; skipped, saying why,
// where namespaces cannot be made. Nothing is added to the namespace the test runs in.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <thread>

#include "support/launch_status.hpp"
#include "support/process_group.hpp"
#include "support/scratch_dir.hpp"
#include "support/test_env.hpp"

namespace mitori {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using testing::process_alive;
using testing::ProcessGroup;
using testing::run_command;
using StatusMap = std::map<std::string, testing::LaunchedService>;

const std::string kMitori = MITORI_CLI_BIN;

struct LabHost {
  std::string name;
  std::string address;
  bool multicast;
};
const std::vector<LabHost> kHosts = {{"vision", "10.77.0.1", false},
                                     {"arm", "10.77.0.2", true},
                                     {"hand", "10.77.0.3", true},
                                     {"laptop", "10.77.0.4", true}};

int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string find_tool(const std::string& name) {
  for (const char* dir : {"/usr/sbin", "/sbin", "/usr/bin", "/bin"}) {
    const std::string path = std::string(dir) + "/" + name;
    if (access(path.c_str(), X_OK) == 0) return path;
  }
  return "";
}

// The namespaces of one test run, named after its pid, and removed whatever happens: by the
// destructor, and (for a run that was killed) by the next run, which removes namespaces
// whose owning pid is gone.
class NetnsLab {
 public:
  static constexpr const char* kPrefix = "mitori-t";

  NetnsLab() : tag_(std::string(kPrefix) + std::to_string(getpid()) + "-") {}
  ~NetnsLab() {
    for (auto it = made_.rbegin(); it != made_.rend(); ++it) run_command("ip netns delete " + *it);
  }
  NetnsLab(const NetnsLab&) = delete;
  NetnsLab& operator=(const NetnsLab&) = delete;

  static void remove_stale() {
    const auto list = run_command("ip netns list");
    std::istringstream lines(list.output);
    for (std::string line; std::getline(lines, line);) {
      const std::string name = line.substr(0, line.find(' '));
      if (name.rfind(kPrefix, 0) != 0) continue;
      const pid_t owner = static_cast<pid_t>(std::atol(name.c_str() + std::strlen(kPrefix)));
      if (owner > 0 && !process_alive(owner)) run_command("ip netns delete " + name);
    }
  }

  // Empty when made, else why not (for the skip message).
  std::string build() {
    const std::string sw = ns("switch");
    if (auto e = step("ip netns add " + sw); !e.empty()) return e;
    made_.push_back(sw);
    for (const auto& c : {in(sw) + "ip link add br0 type bridge", in(sw) + "ip link set br0 up"})
      if (auto e = step(c); !e.empty()) return e;
    for (const auto& h : kHosts) {
      const std::string n = ns(h.name);
      if (auto e = step("ip netns add " + n); !e.empty()) return e;
      made_.push_back(n);
      std::vector<std::string> cmds = {in(n) + "ip link set lo up",
                                       // Made inside the switch namespace, the far end moved straight into the host's.
                                       in(sw) + "ip link add " + port(h.name) + " type veth peer name eth0 netns " + n,
                                       in(sw) + "ip link set " + port(h.name) + " master br0 up",
                                       in(n) + "ip addr add " + h.address + "/24 dev eth0",
                                       in(n) + "ip link set eth0 up"};
      if (h.multicast)
        cmds.push_back(in(n) + "ip route add 224.0.0.0/4 dev eth0");
      else
        cmds.push_back(in(n) + "ip link set eth0 multicast off");
      for (const auto& c : cmds)
        if (auto e = step(c); !e.empty()) return e;
    }
    return "";
  }

  std::string ns(const std::string& host) const { return tag_ + host; }
  // Enters only the network namespace (not `ip -n` / `ip netns exec`, which also remount /sys
  // in a mount namespace of their own and fail where / is not a mount point, as in a chroot).
  static std::string in(const std::string& netns) { return "nsenter --net=/run/netns/" + netns + " "; }
  static std::string port(const std::string& host) { return "p-" + host; }
  void set_link(const std::string& host, bool up) {
    const auto r = run_command(in(ns("switch")) + "ip link set " + port(host) + (up ? " up" : " down"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }

  // argv that runs `command` in the host's namespace under the host's own hostname.
  std::vector<std::string> in_host(const std::string& host, const std::string& command) const {
    return {find_tool("nsenter"),
            "--net=/run/netns/" + ns(host),
            find_tool("unshare"),
            "--uts",
            "/bin/sh",
            "-c",
            "hostname " + host + " && exec " + command};
  }

 private:
  static std::string step(const std::string& command) {
    const auto r = run_command(command);
    return r.exit_code == 0 ? "" : "`" + command + "` failed: " + r.output;
  }
  std::string tag_;
  std::vector<std::string> made_;
};

class MultiHost : public ::testing::Test {
 protected:
  MultiHost() : scratch_("multihost"), processes_(scratch_.path() / "processes") {}

  void SetUp() override {
    if (geteuid() != 0)
      GTEST_SKIP() << "network namespaces need root; run the test as root to cover multi-host deployments";
    if (find_tool("ip").empty() || find_tool("unshare").empty() || find_tool("nsenter").empty())
      GTEST_SKIP() << "ip (iproute2), or unshare and nsenter (util-linux), are not installed";
    NetnsLab::remove_stale();
    if (const auto why = lab_.build(); !why.empty()) GTEST_SKIP() << "cannot make network namespaces here: " << why;
  }

  std::filesystem::path write_deployment() {
    const auto dir = scratch_.path();
    std::ofstream(dir / "camera.yaml") << "rate_hz: 30\nwidth: 160\nheight: 120\n";
    std::ofstream(dir / "monitor.yaml") << "report_period_s: 0.5\n";
    std::ostringstream y;
    y << "mitori_deployment: 1\nname: nstest\ndomain: " << testing::test_domain() << "\nhosts:\n";
    for (const auto& h : kHosts) {
      y << "  - name: " << h.name << "\n    interface: eth0\n    address: " << h.address
        << "\n    multicast: " << (h.multicast ? "true" : "false") << "\n";
      if (h.name == "vision")
        y << "    services:\n      - {name: camera, program: frame_source, config: camera.yaml}\n";
      if (h.name == "arm" || h.name == "hand")
        y << "    services:\n      - name: " << h.name << "_monitor\n        program: frame_monitor\n"
          << "        config: monitor.yaml\n        restart: {initial_delay_s: 0.2}\n";
    }
    const auto file = dir / "nstest.yaml";
    std::ofstream(file) << y.str();
    return file;
  }

  std::filesystem::path log_dir(const std::string& host) const { return scratch_.path() / "logs" / host; }

  // Runs a mitori command to its end inside a host.
  testing::CommandResult mitori_in(const std::string& host, const std::string& args) {
    std::string cmd;
    for (const auto& a : lab_.in_host(host, kMitori + " " + args)) cmd += "'" + a + "' ";
    return run_command(cmd);
  }

  testing::ScratchDir scratch_;
  NetnsLab lab_;
  ProcessGroup processes_;
};

// One recorded message of `mitori bag cat`.
struct Message {
  std::string topic;
  int64_t log_ns = 0;
  int64_t publish_ns = 0;
  json data;
};

std::vector<Message> read_bag(const std::string& output) {
  std::vector<Message> out;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] != '{') continue;
    const json j = json::parse(line);
    out.push_back({j["topic"], j["log_time"], j["publish_time"], j.value("data", json())});
  }
  return out;
}

double seconds_between(int64_t from_ns, int64_t to_ns) { return static_cast<double>(to_ns - from_ns) / 1e9; }

TEST_F(MultiHost, TopicsCrossHostsAndSurviveLinkCutsAndCrashes) {
  const auto file = write_deployment();
  ASSERT_EQ(run_command(kMitori + " deploy check " + file.string()).exit_code, 0);

  std::map<std::string, pid_t> launchers;
  for (const auto& h : kHosts) {
    if (h.name == "laptop") continue;
    // No --host: each namespace's hostname picks its part of the file.
    launchers[h.name] = processes_.spawn(
        "launch-" + h.name, lab_.in_host(h.name, kMitori + " launch " + file.string() + " --no-color --log-dir " +
                                                     log_dir(h.name).string()));
  }
  const auto laptop_xml = scratch_.path() / "laptop.xml";
  ASSERT_EQ(mitori_in("laptop", "deploy config " + file.string() + " -o " + laptop_xml.string()).exit_code, 0);
  const auto bag = scratch_.path() / "everything.mcap";
  const pid_t recorder = processes_.spawn(
      "record",
      lab_.in_host("laptop", kMitori + " record --all --quiet --flush 0.5 -o " + bag.string() + " --domain " +
                                 std::to_string(testing::test_domain()) + " --dds-config " + laptop_xml.string()));

  // 1. Every service alive on its host; every topic reaching the laptop with its profile's QoS.
  const auto verify = mitori_in("laptop", "deploy verify " + file.string() + " --json --timeout 40 --listen 3");
  ASSERT_EQ(verify.exit_code, 0) << verify.output << processes_.log_of("launch-vision");
  const json report = json::parse(verify.output.substr(verify.output.find('{')));
  for (const auto& s : report["services"]) EXPECT_EQ(s["seen_host"], s["host"]) << s.dump();
  std::map<std::string, json> topics;
  for (const auto& t : report["topics"]) topics[t["topic"]] = t;
  ASSERT_TRUE(topics.count("depth_frames") && topics.count("stream_stats") && topics.count("health")) << report.dump(2);
  EXPECT_THAT(topics["depth_frames"]["reader_hosts"].get<std::vector<std::string>>(),
              ::testing::IsSupersetOf({"arm", "hand"}));  // frames from vision reach both controllers
  EXPECT_EQ(topics["health"]["writers"].size(), 3u);
  for (const auto& [name, t] : topics)
    for (const auto& w : t["writers"]) {
      EXPECT_TRUE(w["qos_ok"].get<bool>()) << name << " " << w.dump();
      EXPECT_GT(w["samples"].get<int>(), 0) << name << " " << w.dump();
    }

  // 2. The vision link is cut for 2 s (within the participant lease: the peers keep each
  // other, reliable writers repair what the link dropped), then for 7 s (beyond the 5 s lease:
  // the peers forget each other and must discover each other again).
  auto cut_link = [&](std::chrono::seconds how_long) {
    const int64_t cut = wall_ns();
    lab_.set_link("vision", false);
    std::this_thread::sleep_for(how_long);
    lab_.set_link("vision", true);
    return std::make_pair(cut, wall_ns());
  };
  const auto [cut_ns, restored_ns] = cut_link(2s);
  std::this_thread::sleep_for(5s);
  const auto [long_cut_ns, long_restored_ns] = cut_link(7s);
  std::this_thread::sleep_for(8s);

  // 3. A service is killed: its launcher restarts it, and its peers see it back on health.
  const auto hand_status = log_dir("hand") / "status";
  const auto before = testing::read_launch_status(hand_status);
  ASSERT_TRUE(before.count("hand_monitor"));
  const pid_t killed = before.at("hand_monitor").pid;
  const int64_t kill_ns = wall_ns();
  ASSERT_EQ(kill(killed, SIGKILL), 0);
  const auto after = testing::wait_launch_status(
      hand_status,
      [&](const StatusMap& s) {
        return s.count("hand_monitor") && s.at("hand_monitor").state == "running" && s.at("hand_monitor").pid != killed;
      },
      20s);
  ASSERT_TRUE(after) << processes_.log_of("launch-hand");
  std::this_thread::sleep_for(4s);

  // Everything stops cleanly, leaving no process behind.
  std::vector<pid_t> services;
  for (const auto& [host, pid] : launchers)
    for (const auto& [name, s] : testing::read_launch_status(log_dir(host) / "status")) services.push_back(s.pid);
  for (const auto& [host, pid] : launchers) processes_.signal(pid, SIGTERM);
  for (const auto& [host, pid] : launchers) {
    const auto code = processes_.wait_exit(pid, 20s);
    ASSERT_TRUE(code.has_value()) << host << "'s launcher did not stop";
    EXPECT_EQ(*code, 0) << processes_.log_of("launch-" + host);
  }
  for (const pid_t pid : services)
    EXPECT_FALSE(process_alive(pid)) << "service pid " << pid << " outlived its launcher";
  processes_.signal(recorder, SIGINT);
  ASSERT_TRUE(processes_.wait_exit(recorder, 20s).has_value());

  // What the laptop recorded.
  const auto cat = run_command(kMitori + " bag cat " + bag.string() + " --topics health depth_frames stream_stats");
  ASSERT_EQ(cat.exit_code, 0) << cat.output.substr(0, 2000);
  const auto messages = read_bag(cat.output);
  auto health_of = [&](const std::string& service) {
    std::vector<const Message*> out;
    for (const auto& m : messages)
      if (m.topic == "health" && m.data.value("service", "") == service) out.push_back(&m);
    return out;
  };

  // Link cut: nothing from vision during it; health (reliable) loses nothing written after the
  // link came back; frames and health resume.
  const auto camera_health = health_of("camera");
  std::vector<uint64_t> seq_after;
  int64_t first_health_after = 0;
  for (const auto* m : camera_health)
    if (m->publish_ns >= restored_ns && m->publish_ns < long_cut_ns) {
      seq_after.push_back(m->data["header"]["seq"].get<uint64_t>());
      if (first_health_after == 0) first_health_after = m->log_ns;
    }
  ASSERT_GE(seq_after.size(), 10u) << "camera's health did not resume after the link came back";
  std::sort(seq_after.begin(), seq_after.end());
  EXPECT_EQ(seq_after.back() - seq_after.front() + 1, seq_after.size())
      << "a reliable sample written after the link came back was lost";
  auto first_after = [&](const std::string& topic, const std::string& service, int64_t from_ns) -> int64_t {
    for (const auto& m : messages)
      if (m.topic == topic && m.log_ns >= from_ns && (service.empty() || m.data.value("service", "") == service))
        return m.log_ns;
    return 0;
  };
  int64_t frames_during = 0;
  for (const auto& m : messages)
    if (m.topic == "depth_frames" && ((m.log_ns > cut_ns + 300'000'000 && m.log_ns < restored_ns) ||
                                      (m.log_ns > long_cut_ns + 300'000'000 && m.log_ns < long_restored_ns)))
      ++frames_during;
  EXPECT_EQ(frames_during, 0) << "frames crossed a cut link";
  const int64_t first_frame_after = first_after("depth_frames", "", restored_ns);
  const int64_t frame_after_long = first_after("depth_frames", "", long_restored_ns);
  const int64_t health_after_long = first_after("health", "camera", long_restored_ns);
  ASSERT_GT(first_frame_after, 0);
  ASSERT_GT(frame_after_long, 0) << "vision and the laptop did not rediscover each other after the long cut";
  ASSERT_GT(health_after_long, 0);

  // Crash: the restarted monitor is back on health, with its new pid, running.
  int64_t back_on_health = 0;
  for (const auto* m : health_of("hand_monitor"))
    if (m->data["pid"].get<int>() == after->at("hand_monitor").pid && m->data["state"] == "SERVICE_RUNNING" &&
        back_on_health == 0)
      back_on_health = m->log_ns;
  ASSERT_GT(back_on_health, 0) << "the laptop never saw the restarted hand_monitor running";

  const double frames_back = seconds_between(restored_ns, first_frame_after);
  const double health_back = seconds_between(restored_ns, first_health_after);
  const double restart_seen = seconds_between(kill_ns, back_on_health);
  std::printf(
      "FIGURE link cut 2 s: first depth frame at the laptop %.3f s after the link came back, "
      "first reliable health sample %.3f s after\n",
      frames_back, health_back);
  const double frames_rediscovered = seconds_between(long_restored_ns, frame_after_long);
  const double health_rediscovered = seconds_between(long_restored_ns, health_after_long);
  std::printf(
      "FIGURE link cut 7 s (lease 5 s, peers forgotten): first depth frame %.3f s, first health %.3f s "
      "after the link came back\n",
      frames_rediscovered, health_rediscovered);
  RecordProperty("frames_rediscovered_after_long_cut_s", std::to_string(frames_rediscovered));
  std::printf("FIGURE killed service: restarted and RUNNING on health at the laptop %.3f s after SIGKILL\n",
              restart_seen);
  RecordProperty("frames_back_after_link_s", std::to_string(frames_back));
  RecordProperty("health_back_after_link_s", std::to_string(health_back));
  RecordProperty("restart_seen_after_kill_s", std::to_string(restart_seen));
}

}  // namespace
}  // namespace mitori
