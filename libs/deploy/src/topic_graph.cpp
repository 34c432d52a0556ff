// The topic graph of a deployment, from the programs' table (programs.cpp) and each service's
// config: a file whose camera renders a world nobody runs, whose planner waits for a task model
// no service makes, or whose control loop is split across hosts whose clocks nobody keeps
// together, is caught before anything starts.
#include <algorithm>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "mitori/deploy/deployment.hpp"
#include "service_configs.hpp"
#include "yaml_fields.hpp"

namespace mitori::deploy {

namespace {

using Node = detail::ServiceNode;

std::string instance(const Node& n, const TopicUse& use) { return n.value(use.instance.key, use.instance.fallback); }

bool active(const Node& n, const TopicUse& use) {
  return use.only_when.key.empty() || n.value(use.only_when.key, use.only_when.fallback) == use.only_when.value;
}

std::vector<TopicUse> uses(const Node& n, bool reads) {
  const Program* program = find_program(n.service->program);
  if (program == nullptr) return {};
  std::vector<TopicUse> out;
  for (const auto& use : reads ? program->reads : program->writes)
    if (active(n, use)) out.push_back(use);
  return out;
}

struct Writer {
  size_t node;
  std::string instance;  // empty: every instance
};

// Every topic a service reads has a writer of the instance it reads.
void check_readers(const Deployment& d, const std::vector<Node>& nodes,
                   const std::map<std::string, std::vector<Writer>>& writers, std::vector<std::string>& problems) {
  const std::set<std::string> external(d.external_topics.begin(), d.external_topics.end());
  const std::string remedy =
      ": add its writer, or list it under external_topics when a program outside the file "
      "writes it";
  for (const auto& n : nodes)
    for (const auto& use : uses(n, true)) {
      if (external.contains(use.topic)) continue;
      const auto it = writers.find(use.topic);
      if (it == writers.end()) {
        problems.push_back("service " + n.label() + " reads " + use.topic + ", which no service of the file writes" +
                           remedy);
        continue;
      }
      const std::string wanted = instance(n, use);
      const bool served = wanted.empty() || std::any_of(it->second.begin(), it->second.end(), [&](const Writer& w) {
                            return w.instance.empty() || w.instance == wanted;
                          });
      if (served) continue;
      std::vector<std::string> written;
      for (const auto& w : it->second) written.push_back("'" + w.instance + "' by " + nodes[w.node].service->name);
      problems.push_back("service " + n.label() + " reads " + use.topic + " of " + use.instance.key + " '" + wanted +
                         "', which no service of the file writes (it has " + detail::join(written) + ")" + remedy);
    }
}

// Services linked by a control topic (one writes what the other reads) form one loop; a loop
// on several hosts compares stamps of different clocks.
void check_control_loops(const Deployment& d, const std::vector<Node>& nodes,
                         const std::map<std::string, std::vector<Writer>>& writers,
                         std::vector<std::string>& problems) {
  std::vector<size_t> parent(nodes.size());
  std::iota(parent.begin(), parent.end(), size_t{0});
  const auto root = [&](size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  std::set<size_t> in_loop;
  const auto& control = control_topics();
  for (size_t r = 0; r < nodes.size(); ++r)
    for (const auto& use : uses(nodes[r], true)) {
      if (std::find(control.begin(), control.end(), use.topic) == control.end()) continue;
      const auto it = writers.find(use.topic);
      if (it == writers.end()) continue;
      for (const auto& w : it->second) {
        parent[root(w.node)] = root(r);
        in_loop.insert(w.node);
        in_loop.insert(r);
      }
    }
  if (!d.clock_sync.empty()) return;
  std::map<size_t, std::vector<size_t>> loops;  // root -> members, in file order
  for (const size_t i : in_loop) loops[root(i)].push_back(i);
  for (const auto& [loop_root, members] : loops) {
    std::set<std::string> hosts;
    std::vector<std::string> labels;
    for (const size_t i : members) {
      hosts.insert(nodes[i].host->name);
      labels.push_back(nodes[i].service->name + " (" + nodes[i].host->name + ")");
    }
    if (hosts.size() < 2) continue;
    problems.push_back("the control loop of " + detail::join(labels) + " spans hosts " +
                       detail::join({hosts.begin(), hosts.end()}) +
                       ": its setpoints and states are judged by the age of their stamps, taken on different "
                       "clocks; put the loop on one host, or name how the clocks are kept together under "
                       "clock_sync (ptp or chrony)");
  }
}

}  // namespace

std::vector<std::string> topic_graph_problems(const Deployment& d) {
  const std::vector<Node> nodes = detail::service_nodes(d);
  std::map<std::string, std::vector<Writer>> writers;  // topic -> its writers
  for (size_t i = 0; i < nodes.size(); ++i)
    for (const auto& use : uses(nodes[i], false)) writers[use.topic].push_back({i, instance(nodes[i], use)});
  std::vector<std::string> problems;
  check_readers(d, nodes, writers, problems);
  check_control_loops(d, nodes, writers, problems);
  return problems;
}

}  // namespace mitori::deploy
