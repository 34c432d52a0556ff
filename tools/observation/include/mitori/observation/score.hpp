// A run of the observation pipeline scored against its truth (offline_run.hpp): the pose
// error of the grasped object before and after the contact correction, while the truth is in
// contact; the recognised sequence of contact states and sub-skills against the truth's; the
// time per frame of each stage. And the picture of the trajectories, as thesis Figures 6.2/6.3.
#pragma once

#include <string>
#include <vector>

#include "mitori/observation/offline_run.hpp"

namespace mitori::observation {

struct PoseError {
  double position_mm = 0;  // of the model's origin
  double angle_deg = 0;    // of the relative rotation
};
// `symmetries`: the motions that map the model onto itself (contact::symmetries; the square
// peg's quarter turns and its turning end for end), so that those are not errors: the error
// is the least over the estimate moved by each. None: the estimate as it is.
PoseError pose_error(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth,
                     const std::vector<Eigen::Isometry3d>& symmetries = {});

// The middle value (the upper one of an even count); 0 for none.
double median(std::vector<double> values);
// The nearest-rank q-quantile (0: the least, 1: the largest); 0 for none. median is q = 0.5.
double quantile(std::vector<double> values, double q);

struct Percentiles {
  double p50 = 0, p99 = 0;
  size_t count = 0;
};
Percentiles percentiles(std::vector<double> values);

// A relation by what does not depend on how the models' features are numbered (the square
// peg turned a quarter is the same peg): "free", or its elements by type and its DOF kinds.
std::string state_name(const contact::ContactRelation& relation);

struct RunScore {
  // The states by their contact elements (type and features), and the transitions' sub-skills.
  std::vector<std::string> recognised_states, true_states;
  std::vector<std::string> recognised_skills, true_skills;
  // The states by their elements' features, the perceived ones renumbered by the motions of
  // the peg and the block onto themselves that make them the truth's, if any (a camera cannot
  // tell a square peg turned a quarter or end for end, nor the block turned a quarter); the
  // alternatives of a singular contact by their type only.
  std::vector<std::string> recognised_elements, true_elements;
  bool elements_match = false;  // the same states (by elements) in the same order
  bool states_match = false;    // ... and the same sub-skills
  // Medians over the frames where the truth is in contact and the correction had contacts to
  // correct by; the raw pose is the perceived one.
  size_t contact_frames = 0;
  PoseError raw, corrected;
  double block_mm = 0;  // the environment object's median position error
  double peg_seen = 0;  // fraction of the demonstration's frames with a peg pose
  Percentiles perception_ms, recognition_ms;
};
// `models`: the run's, for their symmetries.
RunScore score_run(const RunResult& run, const world::PegInHoleModels& models);

// The figures over several runs, as the report command and the scoring test give them: how
// many were recognised, and each run's medians and per-frame times, for medians over the runs.
struct ScoreSummary {
  int runs = 0, matches = 0, element_matches = 0;
  std::vector<double> raw_mm, raw_deg, corrected_mm, corrected_deg, perception_p50, perception_p99, recognition_p50;
  void add(const RunScore& s);
};

// The peg's x, y and z through the demonstration, true, perceived and corrected, in three
// panels sharing the time axis; contact frames shaded. A standalone SVG document.
std::string trajectories_svg(const RunResult& run, const std::string& title);

}  // namespace mitori::observation
