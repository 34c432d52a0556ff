// The one table of the programs mitori ships: what launch runs for each, what it reads and
// writes on the mesh, and which shared files it reads. `mitori deploy check`, launch and the
// systemd units all take a program's facts from here; it grows with every service.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "mitori/deploy/deployment.hpp"

namespace mitori::deploy {

namespace {

TopicUse topic(const char* name) {
  TopicUse use;
  use.topic = name;
  return use;
}

// Read only when the service's config has key: value (`fallback` when it does not say).
TopicUse topic_when(const char* name, const char* key, const char* value, const char* fallback) {
  TopicUse use = topic(name);
  use.only_when = {key, value, fallback};
  return use;
}

// world_truth carries one instance per world (its world_id): the demonstration world ("sim")
// and the robot cell's ("cell"). A depth camera renders the one its config names.
TopicUse world_truth(TopicUse use, const char* default_world) {
  use.topic = "world_truth";
  use.instance = {"world_id", default_world};
  return use;
}

Program program(const char* executable, std::vector<TopicUse> reads, std::vector<TopicUse> writes,
                SharedFiles files = SharedFiles()) {
  Program p;
  p.executable = executable;
  p.reads = std::move(reads);
  p.writes = std::move(writes);
  p.files = files;
  return p;
}

constexpr SharedFiles kParts{true, false, false}, kPartsCalibration{true, true, false}, kPartsCell{true, false, true},
    kCell{false, false, true};

}  // namespace

const std::map<std::string, Program>& programs() {
  // Health and the tools' topics are left out; `reads` are the topics without which a service
  // does nothing (optional inputs, such as a hand's setpoints, are not listed).
  static const std::map<std::string, Program> table = {
      {"frame_source", program("mitori-frame-source", {}, {topic("depth_frames")})},
      {"frame_monitor", program("mitori-frame-monitor", {topic("depth_frames")}, {topic("stream_stats")})},
      {"world", program("mitori-world", {}, {world_truth({}, "sim"), topic("demonstration_events")}, kPartsCell)},
      {"sim_cell", program("mitori-sim-cell", {topic("arm_state")},
                           {topic("hand_contact"), world_truth({}, "cell"), topic("peg_placement")}, kPartsCell)},
      // Renders the world it names; playing a recorded folder it reads nothing.
      {"depth_camera",
       program("mitori-depth-camera", {world_truth(topic_when("", "source", "render", "render"), "sim")},
               {topic("depth_frames")}, kPartsCalibration)},
      {"perception", program("mitori-perception", {topic("depth_frames")}, {topic("object_poses")}, kPartsCalibration)},
      {"task_recognition", program("mitori-task-recognition", {topic("object_poses")},
                                   {topic("contact_state"), topic("task_model")}, kParts)},
      {"arm", program("mitori-arm", {}, {topic("arm_state")}, kCell)},
      // Its simulated driver's fingertips feel the robot cell's contact.
      {"hand",
       program("mitori-hand", {topic_when("hand_contact", "driver", "simulated", "simulated")}, {topic("hand_state")})},
      {"planner", program("mitori-planner", {topic("task_model"), topic("skill_status")},
                          {topic("skill_plan"), topic("skill_command"), topic("plan_outcome")})},
      {"executor", program("mitori-executor", {topic("skill_command"), topic("arm_state"), topic("hand_state")},
                           {topic("skill_status"), topic("arm_setpoint")}, kCell)},
  };
  return table;
}

const Program* find_program(const std::string& program) {
  const auto it = programs().find(program);
  return it == programs().end() ? nullptr : &it->second;
}

// The control path (qos profiles control_stream and control_command): stamped every cycle and
// judged by its age at the other end, so the two ends' clocks must agree.
const std::vector<std::string>& control_topics() {
  static const std::vector<std::string> topics = {"arm_setpoint", "arm_state", "hand_setpoint", "hand_state",
                                                  "hand_contact"};
  return topics;
}

}  // namespace mitori::deploy
