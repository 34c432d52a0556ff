#include "mitori/observation/offline_run.hpp"

#include <algorithm>
#include <chrono>
#include <memory>

#include "mitori/contact/detection.hpp"
#include "mitori/camera/pinhole.hpp"
#include "mitori/cell/calibration.hpp"
#include "mitori/depth_camera/depth_renderer.hpp"
#include "mitori/depth_camera/shapes.hpp"
#include "mitori/world/demonstration.hpp"
#include "mitori/world/truth.hpp"

namespace mitori::observation {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

task_recognition::TaskModel true_model(const world::Demonstration& demo, const world::PegInHoleModels& models,
                                       double fps) {
  std::vector<task_recognition::AcceptedState> states;
  std::vector<Eigen::Isometry3d> poses;
  for (const auto& run : world::truth_contact_sequence(demo, models, fps)) {
    task_recognition::AcceptedState s;
    s.relation = run.relation;
    s.first_frame = static_cast<uint64_t>(run.first_s * fps + 0.5);
    states.push_back(std::move(s));
    poses.push_back(demo.at(run.first_s).world_T_peg);
  }
  return task_recognition::build_task_model(states, poses);
}

world::DemonstrationConfig demonstration_config(world::Way way) {
  world::DemonstrationConfig c;
  c.way = way;
  return c;
}

}  // namespace

task_recognition::TaskModel true_task_model(uint64_t seed, const world::PegInHoleModels& models, double fps,
                                            world::Way way) {
  return true_model(world::Demonstration(demonstration_config(way), seed, models.geometry), models, fps);
}

RunResult run_observation(const world::PegInHoleModels& models, const RunOptions& o,
                          const std::function<void(double)>& progress, const FrameHook& on_frame) {
  const world::Demonstration demo(demonstration_config(o.way), o.seed, models.geometry);
  const auto k = camera::Intrinsics::from_fov(o.width, o.height, o.horizontal_fov_rad);
  // Where the services' camera stands (the shipped calibration); the image size is the run's.
  const auto world_T_camera = cell::load_calibration(cell::shipped_config(cell::kCalibrationFile)).world_T_camera;
  depth_camera::DepthRenderer renderer(k);
  renderer.add_object(depth_camera::make_box(1.2, 1.2, 0.05, "table"),
                      Eigen::Isometry3d(Eigen::Translation3d(0, 0, -0.05)));
  const int block = renderer.add_object(models.block);
  const int peg = renderer.add_object(models.peg);
  const auto hand_size = demo.at(0).hand.size_m;
  const int hand = renderer.add_object(depth_camera::make_box(hand_size.x(), hand_size.y(), hand_size.z(), "hand"));
  depth_camera::StereoNoise noise(k, o.noise, o.seed);
  auto perception =
      std::make_unique<perception::FramePerception>(models.peg, models.block, world_T_camera, o.perception);
  std::optional<std::vector<uint16_t>> kept_background;
  task_recognition::Recognizer recognizer(models.peg, models.block, o.recognition);

  std::vector<float> true_m(k.pixel_count());
  std::vector<int32_t> object_of(k.pixel_count());
  std::vector<uint16_t> mm(k.pixel_count());
  RunResult result;
  const double dt = 1.0 / o.fps;
  const double first = -o.lead_in_s - o.empty_s;
  const auto frames = static_cast<uint64_t>((demo.duration_s() - first) / dt) + 1;
  for (uint64_t i = 0; i < frames; ++i) {
    const double t = first + static_cast<double>(i) * dt;
    const auto s = demo.at(std::max(0.0, t));
    renderer.set_visible(block, t >= -o.lead_in_s);
    renderer.set_pose(block, s.world_T_block);
    renderer.set_visible(peg, t >= 0.0);
    renderer.set_pose(peg, s.world_T_peg);
    renderer.set_visible(hand, o.fingers && t >= 0.0);
    renderer.set_pose(hand, s.hand.world_T_box * Eigen::Translation3d(0, 0, -s.hand.size_m.z() / 2));
    renderer.render(world_T_camera, true_m, object_of);
    noise.apply(true_m, mm);

    FrameRecord r;
    r.t_s = t;
    r.phase = t < -o.lead_in_s ? "empty" : t < 0 ? "lead-in" : std::string(world::to_string(s.phase));
    r.true_peg = s.world_T_peg;
    r.true_block = s.world_T_block;
    if (t >= 0)
      r.true_relation = contact::detect_contacts(models.peg, s.block_T_peg, models.block, Eigen::Isometry3d::Identity(),
                                                 world::truth_tolerance_m(models.geometry));
    r.true_contact = !r.true_relation.contacts.empty();
    if (o.restart_perception_at_s && !kept_background && t >= *o.restart_perception_at_s &&
        perception->segmenter() != nullptr && perception->segmenter()->has_background()) {
      kept_background = perception->segmenter()->background();
      perception =
          std::make_unique<perception::FramePerception>(models.peg, models.block, world_T_camera, o.perception);
    }
    auto start = Clock::now();
    const auto out = perception->process(mm, k, 0.001);
    if (out.restarted && kept_background) perception->segmenter()->set_background(*kept_background);
    r.perception_ms = ms_since(start);
    r.peg = out.grasped;
    r.block = out.environment;
    if (!out.background_frame) {
      const auto& classes = perception->classes();
      for (size_t p = 0; p < classes.size(); ++p) {
        if (classes[p] == perception::PixelClass::kGrasped) {
          ++r.grasped_pixels;
          r.grasped_on_peg += object_of[p] == peg;
        }
        r.peg_pixels += object_of[p] == peg && mm[p] != 0;
      }
    }
    if (r.peg && r.block) {
      start = Clock::now();
      try {
        const auto frame = recognizer.add(r.peg->fit.world_T_model, r.block->fit.world_T_model, i);
        r.corrected_peg = frame.correction.world_T_grasped;
        r.corrected_by_contacts = !frame.measured.contacts.empty();
        r.measured_relation = frame.measured;
        r.exact_relation = frame.exact;
      } catch (const std::exception& e) {
        r.recognition_error = e.what();  // as the service does: the frame is skipped
      }
      r.recognition_ms = ms_since(start);
    }
    if (on_frame) on_frame(r, *perception);
    result.frames.push_back(std::move(r));
    if (progress && i % 16 == 0) progress(static_cast<double>(i + 1) / static_cast<double>(frames));
  }
  result.recognised = recognizer.model();
  result.truth = true_model(demo, models, o.fps);
  return result;
}

}  // namespace mitori::observation
