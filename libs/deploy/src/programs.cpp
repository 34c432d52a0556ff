#include <map>
#include <set>
#include <string>

#include "mitori/deploy/deployment.hpp"

namespace mitori::deploy {

// Grows with every service mitori ships; launch runs the executable from the install's bin/.
const std::map<std::string, std::string>& known_programs() {
  static const std::map<std::string, std::string> programs = {
      {"frame_source", "mitori-frame-source"},
      {"frame_monitor", "mitori-frame-monitor"},
      {"world", "mitori-world"},
      {"sim_cell", "mitori-sim-cell"},
      {"depth_camera", "mitori-depth-camera"},
      {"perception", "mitori-perception"},
      {"task_recognition", "mitori-task-recognition"},
      {"arm", "mitori-arm"},
      {"hand", "mitori-hand"},
      {"planner", "mitori-planner"},
      {"executor", "mitori-executor"},
  };
  return programs;
}

bool program_uses_parts(const std::string& program) {
  static const std::set<std::string> readers = {"world", "sim_cell", "depth_camera", "perception", "task_recognition"};
  return readers.count(program) > 0;
}

}  // namespace mitori::deploy
