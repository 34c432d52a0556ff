// What each shipped program needs from the mesh and writes to it, for `mitori deploy check`:
// a file whose camera renders a world nobody runs, or whose planner waits for a task model no
// service makes, is caught before anything starts. Health and the tools' topics are left out;
// "needs" are the topics without which a service does nothing (optional inputs are not listed).
#include <yaml-cpp/yaml.h>

#include <map>
#include <set>
#include <string>
#include <vector>

#include "mitori/deploy/deployment.hpp"

namespace mitori::deploy {

namespace {

struct ProgramTopics {
  std::vector<std::string> needs, writes;
};

const std::map<std::string, ProgramTopics>& program_topics() {
  static const std::map<std::string, ProgramTopics> table = {
      {"frame_source", {{}, {"depth_frames"}}},
      {"frame_monitor", {{"depth_frames"}, {"stream_stats"}}},
      {"world", {{}, {"world_truth", "demonstration_events"}}},
      {"sim_cell", {{"arm_state"}, {"hand_contact", "world_truth", "peg_placement"}}},
      {"depth_camera", {{"world_truth"}, {"depth_frames"}}},  // world_truth: with source: render
      {"perception", {{"depth_frames"}, {"object_poses"}}},
      {"task_recognition", {{"object_poses"}, {"contact_state", "task_model"}}},
      {"arm", {{}, {"arm_state"}}},
      {"hand", {{"hand_contact"}, {"hand_state"}}},  // hand_contact: with the simulated driver
      {"planner", {{"task_model", "skill_status"}, {"skill_plan", "skill_command", "plan_outcome"}}},
      {"executor", {{"skill_command", "arm_state", "hand_state"}, {"skill_status", "arm_setpoint"}}},
  };
  return table;
}

// A top-level scalar of the service's config, or `fallback` (no config, no such key, or a file
// that does not read: deploy check reports config files on its own).
std::string config_value(const ServiceSpec& s, const std::string& key, const std::string& fallback) {
  if (s.config.empty()) return fallback;
  try {
    const YAML::Node root = YAML::LoadFile(s.config.string());
    if (root.IsMap() && root[key] && root[key].IsScalar()) return root[key].Scalar();
  } catch (const YAML::Exception&) {}
  return fallback;
}

std::vector<std::string> needs_of(const ServiceSpec& s) {
  const auto it = program_topics().find(s.program);
  if (it == program_topics().end()) return {};
  std::vector<std::string> needs = it->second.needs;
  std::erase_if(needs, [&](const std::string& topic) {
    if (s.program == "depth_camera" && topic == "world_truth") return config_value(s, "source", "render") != "render";
    if (s.program == "hand" && topic == "hand_contact") return config_value(s, "driver", "simulated") != "simulated";
    return false;
  });
  return needs;
}

}  // namespace

std::vector<std::string> topic_graph_problems(const Deployment& d) {
  std::map<std::string, std::vector<std::string>> writers;  // topic -> services
  for (const auto& h : d.hosts)
    for (const auto& s : h.services)
      if (const auto it = program_topics().find(s.program); it != program_topics().end())
        for (const auto& topic : it->second.writes) writers[topic].push_back(s.name);
  const std::set<std::string> external(d.external_topics.begin(), d.external_topics.end());
  std::vector<std::string> problems;
  for (const auto& h : d.hosts)
    for (const auto& s : h.services)
      for (const auto& topic : needs_of(s))
        if (!writers.contains(topic) && !external.contains(topic))
          problems.push_back("service " + s.name + " (host " + h.name + ", " + s.program + ") needs " + topic +
                             ", which no service of the file writes: add its writer, or list it under "
                             "external_topics when a program outside the file writes it");
  return problems;
}

}  // namespace mitori::deploy
