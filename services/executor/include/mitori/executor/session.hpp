// The skill executor service without DDS: commands queued one after another, each run by a
// SkillRunner on the arm's tool pose and the hand's fingertip wrenches, tared for the grasped
// object's weight when a sub-skill starts free; a command that comes before the arm's first
// state waits for it a while; a running sub-skill fails when the arm's state stops (the arm is
// gone). The node takes the samples, converts them and publishes what a step returns; the
// control-path benchmark and the offline execution step this same class.
// Pure: no clock (now is given), no allocation in a cycle that goes on.
//
// Frames: the arm's base and the task (the environment object, believed) in the world.
#pragma once

#include <Eigen/Geometry>

#include <chrono>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mitori/executor/skill_runner.hpp"
#include "mitori/robot/hand_model.hpp"
#include "mitori/session/note.hpp"
#include "mitori/skill/command.hpp"
#include "mitori/skill/status.hpp"
#include "mitori/spatial/spatial.hpp"

namespace mitori::executor {

using Clock = std::chrono::steady_clock;

struct SessionConfig {
  Eigen::Vector3d world_p_arm_base_m{-0.55, 0.0, 0.0};
  Eigen::Isometry3d world_T_task = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d tcp_T_object = Eigen::Isometry3d::Identity();  // the grasped object, believed
  robot::HandModel hand = robot::HandModel::right();
  double arm_lost_after_ms = 60.0;     // 3 leases of arm_state's 20 ms liveliness
  double first_arm_state_ms = 5000.0;  // a command before any arm state waits this long for one
  // While a sub-skill runs, its progress and measured wrench are reported this often: a tool
  // or the planner sees how far it is without the arm's 500 Hz streams.
  double progress_every_ms = 100.0;
  RunnerOptions runner;
};

// One hand state: each finger's joints and its fingertip sensor's wrench in the fingertip frame.
struct HandReading {
  std::span<const robot::FingerJoints> q_rad;
  std::span<const spatial::Wrench> fingertip_wrench;
};

struct SessionInputs {
  const Eigen::Isometry3d* arm_base_T_tcp = nullptr;  // a new arm state this cycle
  const HandReading* hand = nullptr;                  // a new hand state this cycle
};

using session::Note;

struct SessionOutputs {
  std::optional<Eigen::Isometry3d> base_T_tcp_setpoint;  // for the arm, this cycle
  std::vector<skill::Status> statuses;                   // to report, in order
  session::Notes notes;                                  // to log
};

class Session {
 public:
  explicit Session(SessionConfig config);

  // A command checked by the bridge joins the queue; the status to report now (accepted).
  skill::Status accept(uint64_t id, skill::SkillCommand command, Clock::time_point now);

  // One cycle. The result is valid until the next call.
  const SessionOutputs& step(const SessionInputs& in, Clock::time_point now);

  bool has_arm() const { return have_arm_; }
  bool has_hand() const { return have_hand_; }
  bool tared() const { return tared_; }
  bool running() const { return running_.has_value(); }
  uint64_t running_id() const { return running_id_; }
  uint64_t succeeded() const { return succeeded_; }
  uint64_t failed() const { return failed_; }
  const std::string& last_outcome() const { return last_outcome_; }
  // Of the sub-skill that ended last: how long it ran and the largest force it measured.
  double last_elapsed_s() const { return last_elapsed_s_; }
  double last_peak_force_n() const { return last_peak_force_n_; }
  // What the runner saw this cycle (none before the arm's first state).
  const std::optional<Measurement>& measurement() const { return measurement_; }
  // "2 succeeded, 0 failed; idle; last: ..."
  std::string summary() const;

 private:
  struct Pending {
    uint64_t id;
    skill::SkillCommand command;
    Clock::time_point accepted;
  };
  void measure();
  void report(uint64_t id, skill::State state, std::string reason, double progress = 0,
              const spatial::Wrench& measured = {});
  void finish(bool ok, std::string reason);

  SessionConfig config_;
  SessionOutputs out_;
  std::deque<Pending> queue_;
  Eigen::Isometry3d base_T_tcp_ = Eigen::Isometry3d::Identity();
  Clock::time_point arm_seen_{}, progress_reported_{};
  bool have_arm_ = false, have_hand_ = false, tared_ = false;
  spatial::Wrench tare_;        // the grasped object's weight, hand frame
  spatial::Wrench on_fingers_;  // the fingertips summed, last reading
  std::vector<robot::FingerJoints> finger_q_;
  std::vector<spatial::Wrench> finger_w_;
  std::optional<SkillRunner> running_;
  uint64_t running_id_ = 0;
  uint64_t succeeded_ = 0, failed_ = 0;
  std::string last_outcome_ = "no sub-skill yet";
  double last_elapsed_s_ = 0, last_peak_force_n_ = 0;
  std::optional<Measurement> measurement_;
};

}  // namespace mitori::executor
