// mitori-sim-cell: the robot cell of the thesis's execution experiment, simulated
// (world::CellSimulation: the block off by this run's hole error, the peg in the fingers from the
// first arm_state on, off by this run's grasp error). Every arm_state (every arm cycle) steps the
// contact physics with the hand's new pose, and the fingertips' feel goes out on hand_contact for
// the simulated hand driver to report; the true poses go out on world_truth at rate_hz, and where
// the peg stands against the hole is logged and published on peg_placement (latched) as it
// changes and when the service stops. HAND_RELEASE in hand_state lets it go.
#pragma once

#include <Eigen/Geometry>

#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "mitori/idl/control.h"
#include "mitori/idl/sim.h"
#include "mitori/mesh/reader.hpp"
#include "mitori/mesh/writer.hpp"
#include "mitori/robot/hand_model.hpp"
#include "mitori/runtime/config.hpp"
#include "mitori/runtime/rejection_log.hpp"
#include "mitori/runtime/service.hpp"
#include "mitori/world/cell_simulation.hpp"

namespace mitori::world {

struct SimCellConfig {
  std::string world_id = "cell";
  std::filesystem::path parts_dir;  // the part pair (runtime::parts_dir)
  uint32_t arm_id = 0;
  uint32_t hand_id = 0;
  Eigen::Vector3d world_p_arm_base_m{-0.55, 0.0, 0.0};
  uint64_t seed = 1;  // of the initial errors
  ErrorBounds errors;
  double rate_hz = 60.0;  // world_truth samples per second
  CellSimulationConfig cell;

  static SimCellConfig from(runtime::ConfigMap& map);
};

class SimCellNode final : public runtime::Service {
 public:
  explicit SimCellNode(SimCellConfig config);

  void configure(runtime::Context& ctx) override;
  void tick(std::chrono::steady_clock::time_point now) override;
  std::chrono::nanoseconds tick_period() const override;
  void deactivate() override;
  runtime::ServiceHealth health() const override;

 private:
  void on_arm_state(const mitori_control_ArmState& state);
  void publish_touch(const std::vector<spatial::Wrench>& fingertips);  // in each fingertip's frame
  void publish_placement(bool ended);

  SimCellConfig config_;
  PegInHoleModels models_;
  robot::HandModel hand_;
  Eigen::Isometry3d world_T_base_;
  CellSimulation cell_;
  std::optional<mesh::Reader<mitori_control_ArmState>> arm_states_;
  std::optional<mesh::Reader<mitori_control_HandState>> hand_states_;
  std::optional<mesh::Writer<mitori_sim_HandContact>> touch_writer_;
  std::optional<mesh::Writer<mitori_sim_WorldTruth>> truth_writer_;
  std::optional<mesh::Writer<mitori_sim_PegPlacement>> placement_writer_;
  spdlog::logger* log_ = nullptr;

  mutable std::mutex mutex_;  // arm_state's handler steps the physics, the tick publishes the truth
  mitori_control_HandState hand_sample_{};
  bool have_hand_ = false;
  std::vector<robot::FingerJoints> fingers_;
  runtime::RejectionLog rejections_;
  mitori_sim_HandContact touch_{};
  mitori_sim_WorldTruth truth_{};
  mitori_sim_ObjectTruth objects_[2]{};
  mitori_sim_PegPlacement placement_sample_{};
  uint64_t write_failures_ = 0;
};

}  // namespace mitori::world
