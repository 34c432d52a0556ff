// mitori-task-recognition: the contact states and the task model of a demonstration.
#include "mitori/runtime/runner.hpp"
#include "task_recognition_node.hpp"

int main(int argc, char** argv) {
  using namespace mitori;
  return runtime::run(
      argc, argv,
      {"task_recognition",
       "Task recognition: contact states and the task model from object poses (reads object_poses; writes "
       "contact_state, task_model)",
       true},
      [](runtime::ConfigMap& config) {
        return std::make_unique<task_recognition::TaskRecognitionNode>(
            task_recognition::TaskRecognitionConfig::from(config));
      });
}
