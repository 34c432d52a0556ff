// The observation pipeline run offline against the world's truth: the demonstration of one
// seed played as the world service plays it (an empty table, then the block alone, then the
// peg in the fingers), each frame rendered with the depth camera's renderer and noise model,
// perceived by perception's FramePerception and recognised by task recognition's Recognizer:
// the services' own code paths, without DDS, so that every stage can be compared with the
// truth frame by frame and a run is reproducible from its seed.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mitori/depth_camera/stereo_noise.hpp"
#include "mitori/perception/frame_perception.hpp"
#include "mitori/task_recognition/recognizer.hpp"
#include "mitori/world/demonstration.hpp"
#include "mitori/world/geometry.hpp"

namespace mitori::observation {

struct RunOptions {
  uint64_t seed = 1;  // the demonstration's and the sensor noise's
  world::Way way = world::Way::kAligned;
  uint32_t width = 280;  // the depth camera's defaults
  uint32_t height = 200;
  double fps = 15.0;
  double horizontal_fov_rad = 0.7;
  bool fingers = true;   // the demonstrator's fingers occlude the peg
  double empty_s = 1.0;  // the world service's: the empty table, then the block alone
  double lead_in_s = 2.5;
  // Perception restarted at this demonstration time (s), as the launcher restarts a crashed
  // service: a new FramePerception that gets the kept background back, nothing else.
  std::optional<double> restart_perception_at_s;
  depth_camera::StereoNoiseConfig noise;
  perception::PerceptionOptions perception;
  task_recognition::RecognizerOptions recognition;
};

struct FrameRecord {
  double t_s = 0;     // demonstration time (negative before the peg appears)
  std::string phase;  // the demonstration's phase, or "empty" / "lead-in"
  Eigen::Isometry3d true_peg = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d true_block = Eigen::Isometry3d::Identity();
  bool true_contact = false;  // the true poses touch (libs/contact at 0.1 mm)
  std::optional<perception::Sighting> peg, block;
  // Where task recognition ran (both poses seen): the corrected peg pose, and whether the
  // measured relation had contacts to correct by.
  std::optional<Eigen::Isometry3d> corrected_peg;
  bool corrected_by_contacts = false;
  std::string recognition_error;  // what libs/contact threw on this frame's relation
  // The relations, for tracing: the true one, the one at the measured poses, and the one the
  // transition filter was given (at the corrected pose).
  contact::ContactRelation true_relation, measured_relation, exact_relation;
  double perception_ms = 0;
  double recognition_ms = 0;
  // Segmentation against the renderer's object ids: pixels labelled grasped, of those the
  // peg's, and the peg's valid pixels.
  int grasped_pixels = 0, grasped_on_peg = 0, peg_pixels = 0;
};

struct RunResult {
  std::vector<FrameRecord> frames;
  task_recognition::TaskModel recognised;  // from the perceived poses
  task_recognition::TaskModel truth;       // the same analysis of the true poses' states
};

// The truth's states analysed as task recognition analyses its own: the runs of the true
// contact relation at the camera's rate, each with the true peg pose where it began.
task_recognition::TaskModel true_task_model(uint64_t seed, const world::PegInHoleModels& models, double fps,
                                            world::Way way = world::Way::kAligned);

// Called after each frame is perceived and recognised, with its record and the perception
// (its points and classes), e.g. to run a baseline matcher on the same points.
using FrameHook = std::function<void(const FrameRecord&, const perception::FramePerception&)>;

// Runs one demonstration. `progress` (optional) is called with the fraction done.
RunResult run_observation(const world::PegInHoleModels& models, const RunOptions& options,
                          const std::function<void(double)>& progress = {}, const FrameHook& on_frame = {});

}  // namespace mitori::observation
