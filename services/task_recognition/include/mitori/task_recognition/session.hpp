// The task recognition service without DDS: the poses of the grasped and the environment
// object arrive one by one, those of one depth frame (one seq) are paired, and each pair goes
// through the recognizer; each new contact state is given out with the frame it began in, and
// at the end of a demonstration (its ENDED event, or no pair for end_after_idle_s once two or
// more states are known) the task model. A STARTED event drops what came before. The node
// converts what it takes, checks what the data model cannot (a pose's numbers), and publishes
// what a step gives; the logic and its texts are here. Pure: no clock (now is given).
#pragma once

#include <Eigen/Geometry>

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mitori/contact/polyhedron.hpp"
#include "mitori/session/note.hpp"
#include "mitori/task_recognition/recognizer.hpp"

namespace mitori::task_recognition {

using Clock = std::chrono::steady_clock;
using session::Note;

struct SessionConfig {
  std::string grasped_object = "peg";
  std::string environment_object = "holed_block";
  std::string task_id = "peg_in_hole";  // the task model's key
  RecognizerOptions recognizer;
  double end_after_idle_s = 3.0;  // 0: only an ENDED event ends a demonstration
  // A pose whose partner has not come within this is dropped, and at most this many frames
  // wait for their partner: a lost sample costs one frame, never memory.
  std::chrono::nanoseconds pair_timeout = std::chrono::seconds(2);
  size_t max_pending = 64;
};

struct PoseInput {
  std::string object_id;
  uint64_t seq = 0;  // the depth frame's
  int64_t stamp_ns = 0;
  Eigen::Isometry3d world_T_object = Eigen::Isometry3d::Identity();
  double fit_error_m = 0;
};

struct EventInput {
  enum Kind { kStarted, kEnded } kind = kStarted;
  std::string demonstration_id;
};

struct SessionInputs {
  const PoseInput* pose = nullptr;
  const EventInput* event = nullptr;
};

struct NewState {
  size_t index = 0;  // in the demonstration's states
  AcceptedState state;
  contact::RelationAnalysis analysis;
  uint64_t began_seq = 0;  // the frame its vote began in
  int64_t began_stamp_ns = 0;
};

struct ModelOutput {
  TaskModel model;
  Eigen::Isometry3d world_T_environment = Eigen::Isometry3d::Identity();  // as last seen
  std::string why;                                                        // what ended the demonstration
};

struct SessionOutputs {
  std::optional<std::string> rejected;  // the pose was not used, and why
  std::vector<NewState> states;         // to publish, in order
  std::optional<ModelOutput> model;     // to publish; tell model_written() how it went
  bool failed = false;                  // the recognizer threw on this frame (said in a note)
  session::Notes notes;                 // to log
};

class Session {
 public:
  // The models must outlive the session.
  Session(const contact::Polyhedron& grasped, const contact::Polyhedron& environment, SessionConfig config);

  // One input, or none (a tick: the idle end is checked). The result is valid until the next call.
  const SessionOutputs& step(const SessionInputs& in, Clock::time_point now);
  // Whether the model the last step gave out was published: while it was not, the idle end
  // gives it again (once per idle spell).
  void model_written(bool ok);

  size_t state_count() const { return recognizer_.states().size(); }
  uint64_t pairs() const { return pairs_; }
  // The recent vision errors the correction removed: "correction rms ... last, ... median".
  std::string correction_summary() const;
  const SessionConfig& config() const { return config_; }

 private:
  struct PendingPair {  // the poses of one depth frame, as they arrive
    std::optional<Eigen::Isometry3d> grasped, environment;
    int64_t stamp_ns = 0;
    Clock::time_point arrived;
  };

  void on_pose(const PoseInput& p, Clock::time_point now);
  void on_pair(uint64_t seq, const PendingPair& pair, Clock::time_point now);
  void on_event(const EventInput& e);
  void give_model(std::string why, bool idle);
  void reset();

  SessionConfig config_;
  Recognizer recognizer_;
  SessionOutputs out_;
  std::map<uint64_t, PendingPair> pending_;                 // by seq
  std::deque<std::pair<uint64_t, int64_t>> recent_stamps_;  // seq -> stamp, for where a state began
  std::optional<Clock::time_point> last_pair_;
  bool model_current_ = false;  // the published model has every state seen so far
  uint64_t pairs_ = 0;
  Eigen::Isometry3d world_T_environment_ = Eigen::Isometry3d::Identity();  // as last seen
  std::deque<double> rms_before_m_;
};

}  // namespace mitori::task_recognition
