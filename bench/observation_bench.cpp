// Perception against truth without DDS: the world's demonstration rendered frame by frame by
// the depth camera's renderer and noise model, segmented and matched as the perception service
// does, with each object's pose error and the time per frame, by phase of the demonstration.
//   mitori-bench-observation [--width 280 --height 200 --fps 15 --seed 1 --no-hand]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>

#include "mitori/depth_camera/camera.hpp"
#include "mitori/depth_camera/cell.hpp"
#include "mitori/depth_camera/depth_renderer.hpp"
#include "mitori/depth_camera/shapes.hpp"
#include "mitori/depth_camera/stereo_noise.hpp"
#include "mitori/perception/object_tracker.hpp"
#include "mitori/perception/segmentation.hpp"
#include "mitori/world/demonstration.hpp"

namespace {

using namespace mitori;
using Clock = std::chrono::steady_clock;

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  uint32_t width = 280, height = 200;
  double fps = 15.0;
  uint64_t seed = 1;
  bool no_hand = false;
  CLI::App app{"Perception accuracy and time per frame against the world's truth (no DDS)"};
  app.add_option("--width", width)->capture_default_str();
  app.add_option("--height", height)->capture_default_str();
  app.add_option("--fps", fps)->capture_default_str();
  app.add_option("--seed", seed)->capture_default_str();
  app.add_flag("--no-hand", no_hand, "without the demonstrator's fingers");
  CLI11_PARSE(app, argc, argv);

  const auto models = world::PegInHoleModels::load(MITORI_MODELS_DIR);
  const world::Demonstration demo(world::DemonstrationConfig{}, seed, models.geometry);
  const auto k = depth_camera::Intrinsics::from_fov(width, height, 0.7);
  const auto world_T_camera = depth_camera::look_at(depth_camera::kDefaultEye, depth_camera::kDefaultTarget, Eigen::Vector3d::UnitZ());
  depth_camera::DepthRenderer renderer(k);
  renderer.add_object(depth_camera::make_box(1.2, 1.2, 0.05, "table"), Eigen::Isometry3d(Eigen::Translation3d(0, 0, -0.05)));
  const int block = renderer.add_object(models.block);
  const int peg = renderer.add_object(models.peg);
  const auto hand_size = demo.at(0).hand.size_m;
  const int hand = renderer.add_object(depth_camera::make_box(hand_size.x(), hand_size.y(), hand_size.z(), "hand"));
  depth_camera::StereoNoise noise(k, depth_camera::StereoNoiseConfig{}, seed);
  std::vector<float> true_m(k.pixel_count());
  std::vector<int32_t> object_of(k.pixel_count());
  std::vector<uint16_t> mm(k.pixel_count());
  perception::Segmenter segmenter(static_cast<int>(width), static_cast<int>(height));
  perception::TrackerOptions peg_options;
  peg_options.tilts_rad = {-0.15, 0.0, 0.15};
  perception::TrackerOptions block_options;
  block_options.stands_on_table = true;
  perception::ObjectTracker peg_tracker(models.peg, peg_options), block_tracker(models.block, block_options);
  std::vector<perception::PixelClass> classes(k.pixel_count());
  const Eigen::Vector3d camera = world_T_camera.translation();

  struct Stats {
    std::vector<double> peg_mm, block_mm, grasped_precision, grasped_recall;
    int frames = 0, peg_seen = 0;
  };
  std::map<std::string, Stats> by_phase;
  std::vector<double> frame_ms;
  const double dt = 1.0 / fps;
  const double lead_in_s = 2.5, empty_s = 1.0;
  for (double t = -lead_in_s - empty_s; t <= demo.duration_s(); t += dt) {
    const auto s = demo.at(std::max(0.0, t));
    renderer.set_visible(block, t >= -lead_in_s);
    renderer.set_pose(block, s.world_T_block);
    renderer.set_visible(peg, t >= 0.0);
    renderer.set_pose(peg, s.world_T_peg);
    renderer.set_visible(hand, !no_hand && t >= 0.0);
    renderer.set_pose(hand, s.hand.world_T_box * Eigen::Translation3d(0, 0, -s.hand.size_m.z() / 2));
    renderer.render(world_T_camera, true_m, object_of);
    noise.apply(true_m, mm);

    const auto start = Clock::now();
    if (!segmenter.has_background()) {
      segmenter.add_background_frame(mm);
      if (t + dt >= -lead_in_s) segmenter.finish_background();
      continue;
    }
    segmenter.classify(mm, classes);
    std::vector<Eigen::Vector3d> peg_points, block_points;
    int grasped_px = 0, grasped_on_peg = 0, peg_px = 0;
    for (size_t i = 0; i < classes.size(); ++i) {
      if (classes[i] == perception::PixelClass::kGrasped) {
        ++grasped_px;
        grasped_on_peg += object_of[i] == peg;
      }
      peg_px += object_of[i] == peg && mm[i] != 0;
    }
    const auto stride = static_cast<uint32_t>(perception::point_stride_for(static_cast<int>(width)));
    for (uint32_t v = 0; v < height; v += stride)
      for (uint32_t u = 0; u < width; u += stride) {
        const size_t i = v * width + u;
        if (classes[i] != perception::PixelClass::kGrasped && classes[i] != perception::PixelClass::kEnvironment) continue;
        const Eigen::Vector3d p = world_T_camera * k.back_project(u, v, mm[i] * 0.001);
        (classes[i] == perception::PixelClass::kGrasped ? peg_points : block_points).push_back(p);
      }
    const auto block_fit = block_tracker.update(block_points, camera);
    const auto peg_fit = segmenter.ready() ? peg_tracker.update(peg_points, camera) : std::nullopt;
    frame_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());

    auto& st = by_phase[t < 0 ? "lead-in" : std::string(world::to_string(s.phase))];
    ++st.frames;
    if (grasped_px > 0) st.grasped_precision.push_back(static_cast<double>(grasped_on_peg) / grasped_px);
    if (peg_px > 0) st.grasped_recall.push_back(static_cast<double>(grasped_on_peg) / peg_px);
    if (block_fit) st.block_mm.push_back((block_fit->world_T_model.translation() - s.world_T_block.translation()).norm() * 1e3);
    if (peg_fit && t >= 0) {
      ++st.peg_seen;
      st.peg_mm.push_back((peg_fit->world_T_model.translation() - s.world_T_peg.translation()).norm() * 1e3);
    }
  }
  std::printf("perception at %ux%u, %.0f fps, seed %llu, fingers %s: %zu frames, time per frame p50 %.2f ms p99 %.2f ms\n",
              width, height, fps, static_cast<unsigned long long>(seed), no_hand ? "off" : "on", frame_ms.size(),
              percentile(frame_ms, 0.5), percentile(frame_ms, 0.99));
  // Segmentation: of the pixels labelled grasped, how many are the peg's (precision), and of
  // the peg's valid pixels, how many are labelled grasped (recall), medians per phase.
  std::printf("%-10s %7s %10s %12s %12s %12s %10s %10s\n", "phase", "frames", "peg seen", "peg mm p50", "peg mm p90",
              "block mm p50", "seg prec", "seg recall");
  for (const auto& [phase, st] : by_phase)
    std::printf("%-10s %7d %10d %12.2f %12.2f %12.2f %10.2f %10.2f\n", phase.c_str(), st.frames, st.peg_seen,
                percentile(st.peg_mm, 0.5), percentile(st.peg_mm, 0.9), percentile(st.block_mm, 0.5),
                percentile(st.grasped_precision, 0.5), percentile(st.grasped_recall, 0.5));
  return 0;
}
