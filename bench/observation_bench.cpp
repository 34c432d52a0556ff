// Perception against truth without DDS: one demonstration run through the observation
// pipeline offline (tools/observation: the world's demonstration rendered by the depth
// camera's renderer and noise model, perceived and recognised by the services' cores), with
// each object's pose error, the segmentation's precision and recall and the time per frame,
// by phase of the demonstration.
//   mitori-bench-observation [--pair square_peg --way aligned --width 280 --height 200 --fps 15
//                             --seed 1 --no-fingers]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <map>

#include "mitori/contact/solid.hpp"
#include "mitori/observation/score.hpp"
#include "mitori/runtime/data_files.hpp"
#include "mitori/version.hpp"
#include "mitori/world/demonstration.hpp"

int main(int argc, char** argv) {
  using namespace mitori;
  observation::RunOptions options;
  bool no_fingers = false;
  std::string pair = runtime::kDefaultParts, way = "aligned";
  CLI::App app{"Perception accuracy and time per frame against the world's truth (no DDS)", "mitori-bench-observation"};
  app.set_version_flag("--version", std::string("mitori-bench-observation ") + mitori::kVersionText);
  app.add_option("--pair,--parts", pair, "part pair: of the models/ catalogue, or a folder with peg.off and block.off")
      ->capture_default_str();
  app.add_option("--way", way, "way of demonstrating: aligned, blind or tilted")->capture_default_str();
  app.add_option("--width", options.width, "depth image width, pixels")->capture_default_str();
  app.add_option("--height", options.height, "depth image height, pixels")->capture_default_str();
  app.add_option("--fps", options.fps, "depth frames per second of the demonstration, Hz")->capture_default_str();
  app.add_option("--seed", options.seed, "the demonstration's seed")->capture_default_str();
  app.add_flag("--no-fingers", no_fingers, "without the demonstrator's fingers");
  app.footer(
      "Examples:\n"
      "  mitori-bench-observation\n"
      "  mitori-bench-observation --no-fingers --width 640 --height 480\n"
      "  mitori-bench-observation --pair l_peg --way blind --width 640 --height 480");
  CLI11_PARSE(app, argc, argv);
  options.fingers = !no_fingers;

  world::PegInHoleModels models;
  observation::RunResult run;
  try {
    options.way = world::parse_way(way);
    models = world::PegInHoleModels::load(runtime::parts_dir(pair));
    run = observation::run_observation(models, options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mitori-bench-observation: %s\n", e.what());
    return 2;
  }
  const auto peg_same = contact::symmetries(models.peg);  // a turned peg is not an error

  struct Stats {
    std::vector<double> peg_mm, block_mm, precision, recall, ms;
    int frames = 0, peg_seen = 0;
  };
  std::map<std::string, Stats> by_phase;
  std::vector<double> frame_ms, recognition_ms;
  for (const auto& f : run.frames) {
    if (f.phase == "empty") continue;
    frame_ms.push_back(f.perception_ms);
    if (f.corrected_peg) recognition_ms.push_back(f.recognition_ms);
    auto& st = by_phase[f.phase];
    ++st.frames;
    st.ms.push_back(f.perception_ms);
    if (f.grasped_pixels > 0) st.precision.push_back(static_cast<double>(f.grasped_on_peg) / f.grasped_pixels);
    if (f.peg_pixels > 0) st.recall.push_back(static_cast<double>(f.grasped_on_peg) / f.peg_pixels);
    if (f.block) st.block_mm.push_back(observation::pose_error(f.block->fit.world_T_model, f.true_block).position_mm);
    if (f.peg && f.t_s >= 0) {
      ++st.peg_seen;
      st.peg_mm.push_back(observation::pose_error(f.peg->fit.world_T_model, f.true_peg, peg_same).position_mm);
    }
  }
  const auto time = observation::percentiles(frame_ms);
  const auto recognition = observation::percentiles(recognition_ms);
  std::printf(
      "perception of %s, %s way, at %ux%u, %.0f fps, seed %llu, fingers %s: %zu frames, time per frame p50 %.2f ms "
      "p99 %.2f ms; task recognition p50 %.3f ms p99 %.3f ms\n",
      pair.c_str(), way.c_str(), options.width, options.height, options.fps,
      static_cast<unsigned long long>(options.seed), options.fingers ? "on" : "off", time.count, time.p50, time.p99,
      recognition.p50, recognition.p99);
  // Segmentation: of the pixels labelled grasped, how many are the peg's (precision), and of
  // the peg's valid pixels, how many are labelled grasped (recall), medians per phase.
  std::printf("%-10s %7s %10s %12s %12s %12s %10s %10s %9s\n", "phase", "frames", "peg seen", "peg mm p50",
              "peg mm p90", "block mm p50", "seg prec", "seg recall", "ms p50");
  const auto pct = [](std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size())))];
  };
  for (const auto& [phase, st] : by_phase)
    std::printf("%-10s %7d %10d %12.2f %12.2f %12.2f %10.2f %10.2f %9.2f\n", phase.c_str(), st.frames, st.peg_seen,
                pct(st.peg_mm, 0.5), pct(st.peg_mm, 0.9), pct(st.block_mm, 0.5), pct(st.precision, 0.5),
                pct(st.recall, 0.5), pct(st.ms, 0.5));
  return 0;
}
