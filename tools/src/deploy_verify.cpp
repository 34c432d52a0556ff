// `mitori deploy verify`: from one host of a deployment, is the mesh what the file says? Every
// service reports on health from its own host, and every topic a service writes reaches this
// host with the QoS its catalogue profile gives it.
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <ostream>
#include <set>

#include "deploy_cmd.hpp"
#include "deploy_common.hpp"
#include "live.hpp"
#include "mitori/idl/traits.hpp"
#include "mitori/mesh/reader.hpp"
#include "mitori/qos/policy_table.hpp"
#include "units.hpp"

namespace mitori::tools {

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::ordered_json;

struct SeenService {
  std::string host;  // as the service reports it (the deployment's name when launched)
  int32_t pid = 0;
  std::string state;
  std::string writer_key;  // its health writer: ties the service to its DDS participant
  // Set when the health writer's participant is another process than the one the health names:
  // `mitori play` replaying a recording, or another program speaking for the service.
  std::string not_its_own;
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

// The policies a remote writer's discovery data carries, each as the profile would write it.
std::vector<std::string> qos_differences(const qos::Policies& want, const qos::Policies& got) {
  std::vector<std::string> out;
  for (const auto& policy : qos::kPolicies)
    if (policy.advertised && !qos::same_policy(policy.id, want, got))
      out.push_back(std::string(policy.key) + ": " + qos::policy_text(policy.id, got) +
                    " (profile: " + qos::policy_text(policy.id, want) + ")");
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
  std::string profile;
  std::optional<qos::TopicKind> kind;  // when the catalogue has the topic
  std::vector<WriterReport> writers;
  std::vector<mesh::EndpointInfo> endpoints;  // the writers' discovery data
  std::set<std::string> reader_hosts;         // hosts with a reader of the topic, this one excluded
};

// What the file says: each service's host and spec.
struct Expected {
  std::map<std::string, std::string> host_of;
  std::map<std::string, const deploy::ServiceSpec*> spec_of;

  explicit Expected(const deploy::Deployment& d) {
    for (const auto& h : d.hosts)
      for (const auto& s : h.services) {
        host_of[s.name] = h.name;
        spec_of[s.name] = &s;
      }
  }
};

bool alive(const SeenService& s) { return s.not_its_own.empty() && (s.state == "running" || s.state == "degraded"); }

// The health of a live service comes from the service's own participant: the process Cyclone
// announces for the health writer (its __Pid) is the pid the health names.
std::string not_its_own(const mesh::Discovery& disc, const SeenService& s) {
  for (const auto& e : disc.endpoints()) {
    if (e.key != s.writer_key) continue;
    const auto* p = disc.participant(e.participant_key);
    if (p == nullptr || p->pid.empty() || p->pid == "?" || p->pid == std::to_string(s.pid)) return "";
    return "its health names pid " + std::to_string(s.pid) + " but comes from " + p->process + " (pid " + p->pid +
           ") on " + p->host + ": replayed, or not the service's own";
  }
  return "";
}

// Health until every service of the file reports running from its own host, or the timeout.
std::map<std::string, SeenService> wait_for_services(Session& session, const Expected& expected, double timeout_s) {
  std::map<std::string, SeenService> seen;
  mesh::Reader<mitori_system_Health> health(session.participant(), "health");
  auto all_alive = [&] {
    return std::all_of(expected.host_of.begin(), expected.host_of.end(), [&](const auto& e) {
      const auto it = seen.find(e.first);
      return it != seen.end() && it->second.host == e.second && alive(it->second);
    });
  };
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(seconds(timeout_s));
  while (!all_alive() && Clock::now() < deadline && !stop_requested()) {
    for (const auto& s : health.take(std::chrono::milliseconds(100)))
      if (s.valid())
        seen[s.data.service] = {s.data.host, s.data.pid, state_name(s.data.state),
                                mesh::matched_writer_key(health.handle(), s.info.publication_handle).value_or(""), ""};
    session.discovery().update();
    for (auto& [name, s] : seen)
      if (s.not_its_own.empty()) s.not_its_own = not_its_own(session.discovery(), s);
  }
  return seen;
}

void service_problems(const Expected& expected, const std::map<std::string, SeenService>& seen,
                      std::vector<std::string>& problems) {
  for (const auto& [name, host] : expected.host_of) {
    const auto it = seen.find(name);
    if (it == seen.end())
      problems.push_back("service " + name + " (host " + host + ") never reported on health");
    else if (it->second.host != host)
      problems.push_back("service " + name + " reports from host " + it->second.host + ", not " + host);
    else if (!it->second.not_its_own.empty())
      problems.push_back("service " + name + ": " + it->second.not_its_own);
    else if (!alive(it->second))
      problems.push_back("service " + name + " is " + it->second.state);
  }
}

// The writers of the deployment's services by topic, each checked against its profile. A
// writer belongs to a service when it shares a participant with the service's health writer;
// a reader's host is its service's, or the machine name Cyclone gives (a tool).
std::map<std::string, TopicReport> service_writers(Session& session, const deploy::Deployment& d,
                                                   const Expected& expected,
                                                   const std::map<std::string, SeenService>& seen,
                                                   const std::string& here) {
  session.discovery().settle(std::chrono::milliseconds(500));
  const auto& disc = session.discovery();
  std::map<std::string, std::string> service_of_participant;
  for (const auto& e : disc.endpoints())
    for (const auto& [name, s] : seen)
      if (!s.writer_key.empty() && e.key == s.writer_key) service_of_participant[e.participant_key] = name;
  auto host_of = [&](const std::string& participant_key) -> std::string {
    if (const auto it = service_of_participant.find(participant_key); it != service_of_participant.end())
      if (const auto h = expected.host_of.find(it->second); h != expected.host_of.end()) return h->second;
    const auto* p = disc.participant(participant_key);
    return p != nullptr ? p->host : "?";
  };

  std::map<std::string, TopicReport> topics;
  for (const auto& e : disc.endpoints()) {
    if (mesh::is_builtin_topic(e.topic)) continue;
    if (e.side == mesh::Side::kReader) {
      if (const auto host = host_of(e.participant_key); host != here) topics[e.topic].reader_hosts.insert(host);
      continue;
    }
    const auto owner = service_of_participant.find(e.participant_key);
    // A tool, or a service of another deployment on the same domain.
    if (owner == service_of_participant.end() || expected.spec_of.count(owner->second) == 0) continue;
    TopicReport& t = topics[e.topic];
    WriterReport w{owner->second, host_of(e.participant_key), e.key, 0, {}};
    if (const auto* entry = session.qos_config().catalogue.find(e.topic)) {
      t.profile = entry->profile;
      t.kind = entry->kind;
      const auto* spec = expected.spec_of.at(owner->second);
      const auto config =
          qos::QosConfig::load_default(spec->qos_overrides.empty() ? d.qos_overrides : spec->qos_overrides);
      w.qos_mismatches = qos_differences(config.profiles.resolve(entry->profile, qos::Role::kWriter), e.policies);
    } else {
      w.qos_mismatches.push_back("topic not in the catalogue (qos/topics.yaml)");
    }
    t.writers.push_back(std::move(w));
    t.endpoints.push_back(e);
  }
  std::erase_if(topics, [](const auto& t) { return t.second.writers.empty(); });
  return topics;
}

// Counts, for `listen_s`, the samples of each writer that arrive here.
void count_samples(Session& session, std::map<std::string, TopicReport>& topics, double listen_s) {
  std::vector<std::unique_ptr<mesh::RawReader>> readers;
  DataWait wait(session.participant());
  for (const auto& [topic, t] : topics) {
    const auto matching = mesh::reader_qos_matching(t.endpoints);
    readers.push_back(std::make_unique<mesh::RawReader>(session.participant(), t.endpoints.front().type_name, true,
                                                        topic, matching.qos));
    wait.add(*readers.back());
  }
  std::map<dds_instance_handle_t, std::string> writer_key_of;
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(seconds(listen_s));
  while (Clock::now() < end && !stop_requested()) {
    wait.wait(std::chrono::milliseconds(100));
    for (auto& r : readers)
      r->take([&](std::span<const std::byte>, const mesh::RawSampleInfo& info) {
        if (!info.valid_data) return;
        auto key = writer_key_of.find(info.publication_handle);
        if (key == writer_key_of.end())
          key = writer_key_of
                    .emplace(info.publication_handle,
                             mesh::matched_writer_key(r->handle(), info.publication_handle).value_or(""))
                    .first;
        for (auto& w : topics[r->topic()].writers)
          if (w.key == key->second) ++w.samples;
      });
  }
}

void topic_problems(const std::map<std::string, TopicReport>& topics, const std::string& here,
                    std::vector<std::string>& problems) {
  for (const auto& [topic, t] : topics)
    for (const auto& w : t.writers) {
      // A stream always has samples; an event or a state may have had none yet in this phase
      // (a demonstration not started, a plan not made), and a latched state reaches a late
      // reader only once written.
      if (w.samples == 0 && t.kind != qos::TopicKind::kEvent && t.kind != qos::TopicKind::kState)
        problems.push_back(topic + " from " + w.service + "@" + w.host + ": no sample reached " + here);
      for (const auto& m : w.qos_mismatches) problems.push_back(topic + " from " + w.service + "@" + w.host + ": " + m);
    }
}

struct Verdict {
  const deploy::Deployment& deployment;
  const std::string& here;
  const Expected& expected;
  const std::map<std::string, SeenService>& seen;
  const std::map<std::string, TopicReport>& topics;
  const std::vector<std::string>& problems;
  double listen_s;
};

void print_json(const Verdict& v, std::ostream& out) {
  ordered_json j;
  j["ok"] = v.problems.empty();
  j["deployment"] = v.deployment.name;
  j["probe_host"] = v.here;
  j["services"] = ordered_json::array();
  for (const auto& [name, host] : v.expected.host_of) {
    const auto it = v.seen.find(name);
    const bool found = it != v.seen.end();
    j["services"].push_back({{"name", name},
                             {"host", host},
                             {"seen_host", found ? it->second.host : ""},
                             {"pid", found ? it->second.pid : 0},
                             {"state", found ? it->second.state : "missing"},
                             {"not_its_own", found ? it->second.not_its_own : ""}});
  }
  j["topics"] = ordered_json::array();
  for (const auto& [topic, t] : v.topics) {
    ordered_json jt{{"topic", topic},
                    {"profile", t.profile},
                    {"kind", t.kind ? qos::to_string(*t.kind) : "?"},
                    {"writers", ordered_json::array()}};
    for (const auto& w : t.writers)
      jt["writers"].push_back({{"service", w.service},
                               {"host", w.host},
                               {"samples", w.samples},
                               {"qos_ok", w.qos_mismatches.empty()},
                               {"qos_mismatches", w.qos_mismatches}});
    jt["reader_hosts"] = t.reader_hosts;
    j["topics"].push_back(jt);
  }
  j["problems"] = v.problems;
  out << j.dump() << "\n";
}

void print_text(const Verdict& v, std::ostream& out) {
  out << "deployment " << v.deployment.name << ", probed from host " << v.here << " (domain " << v.deployment.domain
      << ")\nservices:\n";
  for (const auto& [name, host] : v.expected.host_of) {
    const auto it = v.seen.find(name);
    std::string state = "MISSING";
    if (it != v.seen.end())
      state = it->second.not_its_own.empty() ? it->second.state + " (pid " + std::to_string(it->second.pid) +
                                                   (it->second.host == host ? "" : ", on " + it->second.host) + ")"
                                             : "NOT ITS OWN (" + it->second.not_its_own + ")";
    char line[256];
    std::snprintf(line, sizeof line, "  %-20s %-16s %s\n", name.c_str(), host.c_str(), state.c_str());
    out << line;
  }
  out << "topics reaching " << v.here << " (samples in " << v.listen_s << " s):\n";
  for (const auto& [topic, t] : v.topics) {
    std::string read_on;
    for (const auto& h : t.reader_hosts) read_on += (read_on.empty() ? "" : ",") + h;
    out << "  " << topic << " [" << t.profile << ", " << (t.kind ? qos::to_string(*t.kind) : "?") << "]"
        << (read_on.empty() ? "" : ", read on " + read_on) << "\n";
    for (const auto& w : t.writers)
      out << "    from " << w.service << "@" << w.host << ": " << w.samples << " samples, QoS "
          << (w.qos_mismatches.empty() ? "as profiled" : "DIFFERS") << "\n";
  }
  out << (v.problems.empty() ? "ok\n" : "");
  for (const auto& p : v.problems) out << "PROBLEM: " << p << "\n";
}

}  // namespace

int deploy_verify(const VerifyOptions& o, std::ostream& out, std::ostream& err) {
  return run_tool(err, [&]() -> int {
    deploy::Deployment d = load_deployment(o.file);
    if (o.domain >= 0) d.domain = o.domain;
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
    const Expected expected(d);
    std::vector<std::string> problems;
    const auto seen = wait_for_services(session, expected, o.timeout_s);
    service_problems(expected, seen, problems);
    auto topics = service_writers(session, d, expected, seen, here.name);
    count_samples(session, topics, o.listen_s);
    topic_problems(topics, here.name, problems);
    const Verdict verdict{d, here.name, expected, seen, topics, problems, o.listen_s};
    if (o.json)
      print_json(verdict, out);
    else
      print_text(verdict, out);
    return problems.empty() ? 0 : 1;
  });
}

}  // namespace mitori::tools
