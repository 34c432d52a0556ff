// `mitori deploy verify`: from one host of a deployment, is the mesh what the file says? Every
// service reports on health from its own host, and every topic a service writes reaches this
// host with the QoS its catalogue profile gives it.
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <set>

#include "deploy_cmd.hpp"
#include "deploy_common.hpp"
#include "live.hpp"
#include "mitori/idl/traits.hpp"
#include "mitori/mesh/reader.hpp"
#include "units.hpp"

namespace mitori::tools {

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::ordered_json;

struct SeenService {
  std::string host;
  int32_t pid = 0;
  std::string state;
};

std::string state_name(mitori_system_ServiceState s) {
  switch (s) {
    case mitori_system_SERVICE_STARTING: return "starting";
    case mitori_system_SERVICE_RUNNING: return "running";
    case mitori_system_SERVICE_DEGRADED: return "degraded";
    case mitori_system_SERVICE_STOPPING: return "stopping";
    case mitori_system_SERVICE_FAILED: return "failed";
  }
  return "unknown";
}

// The generated XML in a file of its own, removed when the probe ends.
class TempConfig {
 public:
  explicit TempConfig(const std::string& xml) {
    char name[] = "/tmp/mitori-verify-XXXXXX.xml";
    const int fd = mkstemps(name, 4);
    if (fd < 0) throw ToolError("cannot create a temporary DDS config in /tmp");
    close(fd);
    path_ = name;
    std::ofstream(path_) << xml;
  }
  ~TempConfig() { std::filesystem::remove(path_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// The policies a remote writer's discovery data carries and a profile decides.
std::vector<std::string> qos_differences(const qos::Policies& want, const qos::Policies& got) {
  std::vector<std::string> out;
  auto check = [&](const char* name, const std::string& w, const std::string& g) {
    if (w != g) out.push_back(std::string(name) + ": " + g + " (profile: " + w + ")");
  };
  check("reliability", qos::to_string(want.reliability), qos::to_string(got.reliability));
  check("durability", qos::to_string(want.durability), qos::to_string(got.durability));
  check("deadline", qos::to_string(want.deadline), qos::to_string(got.deadline));
  check("latency_budget", qos::to_string(want.latency_budget), qos::to_string(got.latency_budget));
  check("liveliness", qos::to_string(want.liveliness), qos::to_string(got.liveliness));
  check("lease_duration", qos::to_string(want.lease_duration), qos::to_string(got.lease_duration));
  check("lifespan", qos::to_string(want.lifespan), qos::to_string(got.lifespan));
  check("ownership", qos::to_string(want.ownership), qos::to_string(got.ownership));
  check("ownership_strength", std::to_string(want.ownership_strength), std::to_string(got.ownership_strength));
  check("destination_order", qos::to_string(want.destination_order), qos::to_string(got.destination_order));
  return out;
}

struct WriterReport {
  std::string service;
  std::string host;
  std::string key;
  uint64_t samples = 0;
  std::vector<std::string> qos_mismatches;
};

struct TopicReport {
  std::string topic;
  std::string profile;
  std::vector<WriterReport> writers;
  std::set<std::string> reader_hosts;  // hosts with a reader of the topic, this one excluded
};

}  // namespace

int deploy_verify(const VerifyOptions& o, std::ostream& out, std::ostream& err) {
  return run_tool(err, [&]() -> int {
    const deploy::Deployment d = load_deployment(o.file);
    const auto& here = select_host(d, o.host);
    std::unique_ptr<TempConfig> temp;
    LiveOptions live;
    live.domain = d.domain;
    live.dds_config = o.dds_config;
    if (live.dds_config.empty()) {
      temp = std::make_unique<TempConfig>(deploy::cyclone_xml(d, here.name));
      live.dds_config = temp->path();
    }
    install_stop_handlers();
    Session session(live);
    std::vector<std::string> problems;

    // 1. Every service alive, on its own host.
    std::map<std::string, std::string> expected_host;  // service -> host
    std::map<std::string, const deploy::ServiceSpec*> spec_of;
    for (const auto& h : d.hosts)
      for (const auto& s : h.services) {
        expected_host[s.name] = h.name;
        spec_of[s.name] = &s;
      }
    std::map<std::string, SeenService> seen;
    mesh::Reader<mitori_system_Health> health(session.participant(), "health");
    auto all_alive = [&] {
      for (const auto& [name, host] : expected_host) {
        const auto it = seen.find(name);
        if (it == seen.end() || it->second.host != host ||
            (it->second.state != "running" && it->second.state != "degraded"))
          return false;
      }
      return true;
    };
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(seconds(o.timeout_s));
    while (!all_alive() && Clock::now() < deadline && !stop_requested()) {
      for (const auto& s : health.take(std::chrono::milliseconds(100)))
        if (s.valid()) seen[s.data.service] = {s.data.host, s.data.pid, state_name(s.data.state)};
      session.discovery().update();
    }
    for (const auto& [name, host] : expected_host) {
      const auto it = seen.find(name);
      if (it == seen.end()) problems.push_back("service " + name + " (host " + host + ") never reported on health");
      else if (it->second.host != host)
        problems.push_back("service " + name + " reports from host " + it->second.host + ", not " + host);
      else if (it->second.state != "running" && it->second.state != "degraded")
        problems.push_back("service " + name + " is " + it->second.state);
    }

    // 2. Which service owns each writer: a participant's host and pid against health's.
    session.discovery().settle(std::chrono::milliseconds(500));
    auto& disc = session.discovery();
    std::map<std::string, std::string> service_of_participant;
    for (const auto& [key, p] : disc.participants())
      for (const auto& [name, s] : seen)
        if (p.host == s.host && p.pid == std::to_string(s.pid)) service_of_participant[key] = name;

    std::map<std::string, TopicReport> topics;
    std::map<std::string, std::vector<mesh::EndpointInfo>> writers_of;
    for (const auto& e : disc.endpoints()) {
      if (mesh::is_builtin_topic(e.topic)) continue;
      const auto* p = disc.participant(e.participant_key);
      const auto owner = service_of_participant.find(e.participant_key);
      if (e.side == mesh::Side::kReader) {
        if (p != nullptr && p->host != here.name) topics[e.topic].reader_hosts.insert(p->host);
        continue;
      }
      if (owner == service_of_participant.end()) continue;  // a tool, or not of this deployment
      TopicReport& t = topics[e.topic];
      t.topic = e.topic;
      WriterReport w{owner->second, p != nullptr ? p->host : "?", e.key, 0, {}};
      if (const auto* entry = session.qos_config().catalogue.find(e.topic)) {
        t.profile = entry->profile;
        const auto* spec = spec_of.at(owner->second);
        const auto overrides = spec->qos_overrides.empty() ? d.qos_overrides : spec->qos_overrides;
        const auto config = qos::QosConfig::load_default(overrides);
        w.qos_mismatches = qos_differences(config.profiles.resolve(entry->profile, qos::Role::kWriter), e.policies);
      } else {
        w.qos_mismatches.push_back("topic not in the catalogue (qos/topics.yaml)");
      }
      t.writers.push_back(w);
      writers_of[e.topic].push_back(e);
    }
    for (auto it = topics.begin(); it != topics.end();)
      it = it->second.writers.empty() ? topics.erase(it) : std::next(it);

    // 3. Samples of each writer arriving here.
    std::vector<std::unique_ptr<mesh::RawReader>> readers;
    DataWait wait(session.participant());
    for (const auto& [topic, writers] : writers_of) {
      const auto matching = mesh::reader_qos_matching(writers);
      readers.push_back(std::make_unique<mesh::RawReader>(session.participant(), writers.front().type_name,
                                                          true, topic, matching.qos));
      wait.add(*readers.back());
    }
    std::map<dds_instance_handle_t, std::string> writer_key_of;
    const auto listen_end = Clock::now() + std::chrono::duration_cast<Clock::duration>(seconds(o.listen_s));
    while (Clock::now() < listen_end && !stop_requested()) {
      wait.wait(std::chrono::milliseconds(100));
      for (auto& r : readers) {
        r->take([&](std::span<const std::byte>, const mesh::RawSampleInfo& info) {
          if (!info.valid_data) return;
          auto key = writer_key_of.find(info.publication_handle);
          if (key == writer_key_of.end()) {
            const auto k = mesh::matched_writer_key(r->handle(), info.publication_handle);
            key = writer_key_of.emplace(info.publication_handle, k.value_or("")).first;
          }
          for (auto& w : topics[r->topic()].writers)
            if (w.key == key->second) ++w.samples;
        });
      }
    }
    for (const auto& [topic, t] : topics)
      for (const auto& w : t.writers) {
        if (w.samples == 0)
          problems.push_back(topic + " from " + w.service + "@" + w.host + ": no sample reached " + here.name);
        for (const auto& m : w.qos_mismatches)
          problems.push_back(topic + " from " + w.service + "@" + w.host + ": " + m);
      }

    if (o.json) {
      ordered_json j;
      j["ok"] = problems.empty();
      j["deployment"] = d.name;
      j["probe_host"] = here.name;
      j["services"] = ordered_json::array();
      for (const auto& [name, host] : expected_host) {
        const auto it = seen.find(name);
        ordered_json s{{"name", name}, {"host", host}};
        s["seen_host"] = it == seen.end() ? "" : it->second.host;
        s["pid"] = it == seen.end() ? 0 : it->second.pid;
        s["state"] = it == seen.end() ? "missing" : it->second.state;
        j["services"].push_back(s);
      }
      j["topics"] = ordered_json::array();
      for (const auto& [topic, t] : topics) {
        ordered_json jt{{"topic", topic}, {"profile", t.profile}, {"writers", ordered_json::array()}};
        for (const auto& w : t.writers)
          jt["writers"].push_back({{"service", w.service}, {"host", w.host}, {"samples", w.samples},
                                   {"qos_ok", w.qos_mismatches.empty()}, {"qos_mismatches", w.qos_mismatches}});
        jt["reader_hosts"] = t.reader_hosts;
        j["topics"].push_back(jt);
      }
      j["problems"] = problems;
      out << j.dump() << "\n";
    } else {
      out << "deployment " << d.name << ", probed from host " << here.name << " (domain " << d.domain << ")\n";
      out << "services:\n";
      for (const auto& [name, host] : expected_host) {
        const auto it = seen.find(name);
        char line[256];
        std::snprintf(line, sizeof line, "  %-20s %-12s %s\n", name.c_str(), host.c_str(),
                      it == seen.end() ? "MISSING"
                                       : (it->second.state + " (pid " + std::to_string(it->second.pid) +
                                          (it->second.host == host ? "" : ", on " + it->second.host) + ")").c_str());
        out << line;
      }
      out << "topics reaching " << here.name << " (samples in " << o.listen_s << " s):\n";
      for (const auto& [topic, t] : topics) {
        std::string read_on;
        for (const auto& h : t.reader_hosts) read_on += (read_on.empty() ? "" : ",") + h;
        out << "  " << topic << " [" << t.profile << "]" << (read_on.empty() ? "" : ", read on " + read_on) << "\n";
        for (const auto& w : t.writers)
          out << "    from " << w.service << "@" << w.host << ": " << w.samples << " samples, QoS "
              << (w.qos_mismatches.empty() ? "as profiled" : "DIFFERS") << "\n";
      }
      if (problems.empty()) out << "ok\n";
      for (const auto& p : problems) out << "PROBLEM: " << p << "\n";
    }
    return problems.empty() ? 0 : 1;
  });
}

}  // namespace mitori::tools
