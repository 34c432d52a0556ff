// The task recognition service (thesis 3.4, 3.5): pairs the grasped and environment object
// poses of each depth frame (object_poses), finds their contact relation, corrects the vision
// error of the grasped object's pose by it, and filters the per-frame relations into the
// demonstration's sequence of contact states. Each new state goes out on contact_state; at the
// end of the demonstration (demonstration_events ENDED, or no poses for a while) the task
// model, states and the sub-skill of each transition, goes out on task_model (latched).
//
// Config (YAML, every key optional):
//   parts: square_peg                # the part pair: a pair of models/ or a folder
//                                    # (runtime::parts_dir): <parts>/peg.off, <parts>/block.off
//   grasped_object: peg              # object_id of the grasped object (its model: peg.off)
//   environment_object: holed_block  # object_id of the environment object (block.off)
//   contact_tolerance_m: 0.001       # features this close at the measured poses are in contact
//                                    # (vision is off by tenths of a mm; the correction then
//                                    # makes the contacts exact)
//   min_frames: 3                    # frames of the last `window` showing a relation before a
//   window: 5                        # possible transition is taken
//   override_frames: 5               # ... of the last `override_window` before an impossible
//   override_window: 8               # one is, through the implied state between (0: never)
//   excursion_frames: 8              # the task model leaves out states that leave a state and
//                                    # come back to it within this many frames (0: keeps all)
// Contact states and the task model are expressed in the environment object's frame (their
// header's frame_id is its object id): the task is where the block is, wherever it stands.
//   task_id: peg_in_hole             # the task model's key
//   end_after_idle_s: 3.0            # no pose pair for this long after two or more states ends
//                                    # the demonstration without an ENDED event (0: never)
// A model file that does not load is not fatal: the service keeps running, says why in its log
// and health, rejects and counts the poses it cannot use, and tries the files again every few
// seconds (a lab fixes the file without restarting the mesh).
#pragma once

#include <chrono>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>

#include "mitori/contact/polyhedron.hpp"
#include "mitori/mesh/reader.hpp"
#include "mitori/mesh/writer.hpp"
#include "mitori/runtime/config.hpp"
#include "mitori/runtime/rejection_log.hpp"
#include "mitori/runtime/retried_setup.hpp"
#include "mitori/runtime/service.hpp"
#include "mitori/task_recognition/session.hpp"

namespace mitori::task_recognition {

struct TaskRecognitionConfig {
  std::filesystem::path parts_dir;  // runtime::parts_dir
  SessionConfig session;            // every other key

  static TaskRecognitionConfig from(runtime::ConfigMap& map);
};

class TaskRecognitionNode final : public runtime::Service {
 public:
  explicit TaskRecognitionNode(TaskRecognitionConfig config);

  void configure(runtime::Context& ctx) override;
  void tick(std::chrono::steady_clock::time_point now) override;
  runtime::ServiceHealth health() const override;

 private:
  // All below run with mutex_ held.
  void on_pose(const mitori_perception_ObjectPose& pose);
  void on_event(const mitori_sim_DemonstrationEvent& event);
  void handle(const SessionOutputs& out);
  void publish_state(const NewState& state);
  void publish_model(const ModelOutput& model);
  void reject(const std::string& why);
  bool ensure_models();  // false while a model file does not load

  // The two models and the session that refers to them, made together and never moved.
  struct Recognition {
    Recognition(contact::Polyhedron grasped, contact::Polyhedron environment, const SessionConfig& config);
    Recognition(const Recognition&) = delete;
    Recognition& operator=(const Recognition&) = delete;
    contact::Polyhedron grasped_model, environment_model;
    Session session;
  };

  TaskRecognitionConfig config_;
  std::optional<mesh::Reader<mitori_perception_ObjectPose>> pose_reader_;
  std::optional<mesh::Reader<mitori_sim_DemonstrationEvent>> event_reader_;
  std::optional<mesh::Writer<mitori_task_ContactState>> state_writer_;
  std::optional<mesh::Writer<mitori_task_TaskModel>> model_writer_;  // latched: kept alive
  spdlog::logger* log_ = nullptr;

  mutable std::mutex mutex_;                // poses and events arrive on the dispatcher, tick on the runner
  std::optional<Recognition> recognition_;  // empty while a model file does not load
  runtime::RetriedSetup model_setup_{"task recognition", "object poses are rejected"};
  runtime::RejectionLog rejections_;  // the first of each kind logged at once, then one per 2 s
  uint64_t failures_ = 0;             // analysis errors and failed writes
  uint64_t models_published_ = 0;
  uint64_t states_published_ = 0;
};

}  // namespace mitori::task_recognition
