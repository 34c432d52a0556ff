// mitori-observation-report: the observation pipeline (world, depth camera, perception, task
// recognition; their cores, no DDS) run on randomised demonstrations and scored against the
// truth. Prints one line per demonstration and a summary; writes each run's trajectories
// (true, perceived, corrected) as an SVG picture into the output folder.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "mitori/contact/solid.hpp"
#include "mitori/observation/score.hpp"
#include "mitori/runtime/data_files.hpp"
#include "mitori/version.hpp"

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : " > ") + (s.empty() ? std::string("free") : s);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mitori;
  observation::RunOptions options;
  int seeds = 20;
  uint64_t first_seed = 1;
  bool no_fingers = false;
  int require = -1;
  std::string out_dir = "observation-report";
  std::string parts = mitori::runtime::kDefaultParts;
  CLI::App app{"Score the observation pipeline against the world's truth on randomised demonstrations"};
  app.set_version_flag("--version", std::string("mitori-observation-report ") + mitori::kVersionText);
  app.add_option("--seeds", seeds, "demonstrations to run")->capture_default_str()->check(CLI::Range(1, 10000));
  app.add_option("--first-seed", first_seed, "seed of the first; the others follow")->capture_default_str();
  app.add_option("--width", options.width, "depth image width")->capture_default_str()->check(CLI::Range(32, 4096));
  app.add_option("--height", options.height, "depth image height")->capture_default_str()->check(CLI::Range(32, 4096));
  app.add_option("--fps", options.fps, "frame rate")->capture_default_str()->check(CLI::Range(1.0, 120.0));
  app.add_flag("--no-fingers", no_fingers, "without the demonstrator's fingers in view");
  app.add_option("--point-stride", options.perception.point_stride,
                 "every n-th pixel becomes a point (0: about 140 columns whatever the resolution)")
      ->capture_default_str();
  app.add_option("--out", out_dir, "folder for the trajectory pictures (created)")->capture_default_str();
  app.add_option("--parts", parts, "The part pair: a pair of the models/ catalogue or a folder with peg.off and block.off")
      ->capture_default_str();
  bool trace = false;
  app.add_flag("--trace", trace, "print every frame: errors and the true, measured and filtered relations");
  app.add_option("--require-matches", require,
                 "exit 1 unless at least this many demonstrations are recognised as the truth");
  CLI11_PARSE(app, argc, argv);
  options.fingers = !no_fingers;

  try {
    const auto models =
        world::PegInHoleModels::load(runtime::parts_dir(parts));
    std::filesystem::create_directories(out_dir);
    const auto peg_same = contact::symmetries(models.peg);
    std::printf("observation pipeline at %ux%u, %.0f fps, fingers %s, %d demonstrations from seed %llu\n",
                options.width, options.height, options.fps, options.fingers ? "on" : "off", seeds,
                static_cast<unsigned long long>(first_seed));
    std::printf("%5s %6s %6s %7s | %-16s | %-16s | %8s %6s | %-15s %s\n", "seed", "match", "elems", "states",
                "raw mm / deg", "corrected mm/deg", "block mm", "seen", "percept ms p50/99", "recog ms p50");
    observation::ScoreSummary all;
    std::vector<std::string> mismatches;
    for (int i = 0; i < seeds; ++i) {
      options.seed = first_seed + static_cast<uint64_t>(i);
      std::fprintf(stderr, "\rseed %llu (%d of %d)...", static_cast<unsigned long long>(options.seed), i + 1, seeds);
      const auto run = observation::run_observation(models, options);
      const auto s = observation::score_run(run, models);
      if (trace)
        for (const auto& f : run.frames) {
          if (f.t_s < 0) continue;
          const auto raw = f.peg ? observation::pose_error(f.peg->fit.world_T_model, f.true_peg, peg_same)
                                 : observation::PoseError{};
          const auto& ev = f.peg ? f.peg->evidence : perception::FreeSpaceEvidence{};
          std::printf(
              "  t %5.2f %-9s peg %s %6.2f mm %5.2f deg (points on %d, occluded %d, seen through %d, outside %d, far "
              "%d; pixels grasped %d, of them the peg's %d, the peg's %d) | true: %s | measured: %s | filtered: %s%s\n",
              f.t_s, f.phase.c_str(), f.peg ? "seen" : "----", raw.position_mm, raw.angle_deg, ev.on_surface,
              ev.occluded, ev.seen_through, ev.outside, ev.far, f.grasped_pixels, f.grasped_on_peg, f.peg_pixels,
              observation::state_name(f.true_relation).c_str(),
              f.corrected_peg ? observation::state_name(f.measured_relation).c_str() : "-",
              f.corrected_peg ? (observation::state_name(f.exact_relation) + " " +
                                 task_recognition::TransitionFilter::signature(f.exact_relation))
                                    .c_str()
                              : "-",
              f.recognition_error.empty() ? "" : (" | error: " + f.recognition_error).c_str());
        }
      all.add(s);
      std::fprintf(stderr, "\r%40s\r", "");
      std::printf("%5llu %6s %6s %3zu/%-3zu | %7.2f / %5.2f  | %7.2f / %5.2f  | %8.2f %5.0f%% | %6.1f / %6.1f  %6.2f\n",
                  static_cast<unsigned long long>(options.seed), s.states_match ? "yes" : "NO",
                  s.elements_match ? "yes" : "NO", s.recognised_states.size(), s.true_states.size(), s.raw.position_mm,
                  s.raw.angle_deg, s.corrected.position_mm, s.corrected.angle_deg, s.block_mm, 100 * s.peg_seen,
                  s.perception_ms.p50, s.perception_ms.p99, s.recognition_ms.p50);
      std::fflush(stdout);
      if (!s.states_match)
        mismatches.push_back(
            "  seed " + std::to_string(options.seed) + ":\n    recognised: " + join(s.recognised_states) +
            "\n      skills: " + join(s.recognised_skills) + "\n      elements: " + join(s.recognised_elements) +
            "\n    true:       " + join(s.true_states) + "\n      skills: " + join(s.true_skills) +
            "\n      elements: " + join(s.true_elements));
      const auto svg_path =
          std::filesystem::path(out_dir) / ("trajectories-seed-" + std::to_string(options.seed) + ".svg");
      std::ofstream(svg_path) << observation::trajectories_svg(
          run, "peg position, seed " + std::to_string(options.seed) + ": true, perceived, corrected by the contacts");
    }
    std::printf("\nrecognised as the truth: %d of %d (states by their contact elements: %d of %d)\n", all.matches,
                seeds, all.element_matches, seeds);
    std::printf("peg pose error while in contact, median of the runs' medians:\n");
    std::printf("  perceived: %.2f mm, %.2f deg\n  corrected: %.2f mm, %.2f deg\n", observation::median(all.raw_mm),
                observation::median(all.raw_deg), observation::median(all.corrected_mm),
                observation::median(all.corrected_deg));
    std::printf(
        "perception per frame: p50 %.1f ms, p99 %.1f ms (medians over the runs); task recognition p50 %.2f ms\n",
        observation::median(all.perception_p50), observation::median(all.perception_p99),
        observation::median(all.recognition_p50));
    if (!mismatches.empty()) {
      std::printf("\nnot recognised as the truth ('>' separates states; a state is its contact elements):\n");
      for (const auto& m : mismatches) std::printf("%s\n", m.c_str());
    }
    std::printf("\npictures: %s/trajectories-seed-*.svg\n", out_dir.c_str());
    return require >= 0 && all.matches < require ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mitori-observation-report: %s\n", e.what());
    return 2;
  }
}
