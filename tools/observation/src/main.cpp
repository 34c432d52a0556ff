// mitori-observation-report: the observation pipeline (world, depth camera, perception, task
// recognition; their cores, no DDS) run on randomised demonstrations and scored against the
// truth, for each part pair x depth image size asked for. Prints one line per demonstration, a
// summary per cell and, for more than one cell, the matrix; writes each run's trajectories
// (true, perceived, corrected) as an SVG picture into the output folder.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "mitori/contact/solid.hpp"
#include "mitori/execution/execution_run.hpp"
#include "mitori/observation/score.hpp"
#include "mitori/runtime/data_files.hpp"
#include "mitori/version.hpp"

namespace {

struct Resolution {
  uint32_t width = 0, height = 0;
};

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> out;
  size_t from = 0;
  while (from <= list.size()) {
    const size_t comma = std::min(list.find(',', from), list.size());
    if (comma > from) out.push_back(list.substr(from, comma - from));
    from = comma + 1;
  }
  return out;
}

// "640x480,280x200" -> sizes; throws std::invalid_argument naming the bad one.
std::vector<Resolution> parse_resolutions(const std::string& list) {
  std::vector<Resolution> out;
  for (const auto& item : split(list)) {
    unsigned w = 0, h = 0;
    char x = 0, rest = 0;
    if (std::sscanf(item.c_str(), "%u%c%u%c", &w, &x, &h, &rest) != 3 || x != 'x' || w < 32 || h < 32 || w > 4096 ||
        h > 4096)
      throw std::invalid_argument("--resolutions: '" + item + "' is not WIDTHxHEIGHT with each in [32, 4096]");
    out.push_back({w, h});
  }
  if (out.empty()) throw std::invalid_argument("--resolutions: empty");
  return out;
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : " > ") + (s.empty() ? std::string("free") : s);
  return out;
}

// Executions of a cell's recognised task models, each with its own initial errors.
struct ExecutionTally {
  int runs = 0, successes = 0, over_limit = 0;
  std::vector<double> peak_n;
};

// Run j executes the model of demonstration j (mod their number), planned as the planner
// would, with the initial errors of scenario seed first_seed + j.
ExecutionTally execute_cell(const mitori::world::PegInHoleModels& models,
                            const std::vector<mitori::task_recognition::TaskModel>& recognised, int runs,
                            uint64_t first_seed, double force_limit_n, double fps) {
  using namespace mitori;
  ExecutionTally t;
  const execution::ExecutionOptions options;
  for (int j = 0; j < runs && !recognised.empty(); ++j) {
    const auto& model = recognised[static_cast<size_t>(j) % recognised.size()];
    const auto task = execution::planned_task(model, fps, options.approach_m);
    const auto plan = planner::plan_task(task.states, task.transitions, options.planner);
    const auto scenario = execution::draw_scenario(first_seed + static_cast<uint64_t>(j), execution::ErrorBounds{});
    std::fprintf(stderr, "\rexecution %d of %d...", j + 1, runs);
    const auto r = execution::execute_plan(models, plan, task, scenario, options);
    ++t.runs;
    t.successes += r.success ? 1 : 0;
    t.over_limit += r.peak_force_n > force_limit_n ? 1 : 0;
    t.peak_n.push_back(r.peak_force_n);
  }
  std::fprintf(stderr, "\r%40s\r", "");
  return t;
}

// One cell of the matrix: `seeds` demonstrations of one pair at one size, printed as they run.
mitori::observation::ScoreSummary run_cell(const std::string& pair, const mitori::world::PegInHoleModels& models,
                                           mitori::observation::RunOptions options, int seeds, uint64_t first_seed,
                                           bool trace, const std::filesystem::path& out_dir,
                                           std::vector<mitori::task_recognition::TaskModel>* recognised) {
  using namespace mitori;
  std::filesystem::create_directories(out_dir);
  const auto peg_same = contact::symmetries(models.peg);
  std::printf("%s, %s way: observation pipeline at %ux%u, %.0f fps, fingers %s, %d demonstrations from seed %llu\n",
              pair.c_str(), std::string(mitori::world::to_string(options.way)).c_str(), options.width, options.height,
              options.fps, options.fingers ? "on" : "off", seeds, static_cast<unsigned long long>(first_seed));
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
        const auto raw =
            f.peg ? observation::pose_error(f.peg->fit.world_T_model, f.true_peg, peg_same) : observation::PoseError{};
        const auto corrected = f.corrected_peg ? observation::pose_error(*f.corrected_peg, f.true_peg, peg_same)
                                               : observation::PoseError{};
        const auto& ev = f.peg ? f.peg->evidence : perception::FreeSpaceEvidence{};
        std::printf(
            "  t %5.2f %-9s peg %s %6.2f mm %5.2f deg, corrected %6.2f mm %5.2f deg (points on %d, occluded %d, seen "
            "through %d, outside %d, far "
            "%d; pixels grasped %d, of them the peg's %d, the peg's %d) | true: %s | measured: %s | filtered: %s%s\n",
            f.t_s, f.phase.c_str(), f.peg ? "seen" : "----", raw.position_mm, raw.angle_deg, corrected.position_mm,
            corrected.angle_deg, ev.on_surface, ev.occluded, ev.seen_through, ev.outside, ev.far, f.grasped_pixels,
            f.grasped_on_peg, f.peg_pixels, observation::state_name(f.true_relation).c_str(),
            f.corrected_peg ? observation::state_name(f.measured_relation).c_str() : "-",
            f.corrected_peg ? (observation::state_name(f.exact_relation) + " " +
                               task_recognition::TransitionFilter::signature(f.exact_relation))
                                  .c_str()
                            : "-",
            f.recognition_error.empty() ? "" : (" | error: " + f.recognition_error).c_str());
      }
    all.add(s);
    recognised->push_back(run.recognised);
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
    const auto svg_path = out_dir / ("trajectories-seed-" + std::to_string(options.seed) + ".svg");
    std::ofstream(svg_path) << observation::trajectories_svg(
        run, "peg position, seed " + std::to_string(options.seed) + ": true, perceived, corrected by the contacts");
  }
  std::printf("\nrecognised as the truth: %d of %d (states by their contact elements: %d of %d)\n", all.matches, seeds,
              all.element_matches, seeds);
  std::printf("peg pose error while in contact, median of the runs' medians:\n");
  std::printf("  perceived: %.2f mm, %.2f deg\n  corrected: %.2f mm, %.2f deg\n", observation::median(all.raw_mm),
              observation::median(all.raw_deg), observation::median(all.corrected_mm),
              observation::median(all.corrected_deg));
  std::printf("perception per frame: p50 %.1f ms, p99 %.1f ms (medians over the runs); task recognition p50 %.2f ms\n",
              observation::median(all.perception_p50), observation::median(all.perception_p99),
              observation::median(all.recognition_p50));
  if (!mismatches.empty()) {
    std::printf("\nnot recognised as the truth ('>' separates states; a state is its contact elements):\n");
    for (const auto& m : mismatches) std::printf("%s\n", m.c_str());
  }
  return all;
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
  std::string pairs = runtime::kDefaultParts, ways = "aligned", resolutions;
  CLI::App app{
      "Score the observation pipeline against the world's truth on randomised demonstrations, for each part "
      "pair x way of demonstrating x depth image size",
      "mitori-observation-report"};
  app.set_version_flag("--version", std::string("mitori-observation-report ") + mitori::kVersionText);
  app.add_option("--seeds", seeds, "demonstrations per cell")->capture_default_str()->check(CLI::Range(1, 10000));
  app.add_option("--first-seed", first_seed, "seed of the first; the others follow")->capture_default_str();
  app.add_option("--pairs,--parts", pairs,
                 "part pairs, comma-separated: pairs of the models/ catalogue, folders with peg.off and block.off, or "
                 "'all' (the whole catalogue)")
      ->capture_default_str();
  app.add_option("--ways", ways, "ways of demonstrating, comma-separated: aligned, blind, tilted, or 'all'")
      ->capture_default_str();
  app.add_option("--resolutions", resolutions,
                 "depth image sizes, comma-separated WIDTHxHEIGHT (default: --width x --height)");
  app.add_option("--width", options.width, "depth image width, pixels")
      ->capture_default_str()
      ->check(CLI::Range(32, 4096));
  app.add_option("--height", options.height, "depth image height, pixels")
      ->capture_default_str()
      ->check(CLI::Range(32, 4096));
  app.add_option("--fps", options.fps, "depth frames per second of the demonstration, Hz")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 120.0));
  app.add_flag("--no-fingers", no_fingers, "without the demonstrator's fingers in view");
  app.add_option("--point-stride", options.perception.point_stride,
                 "every n-th pixel becomes a point (0: about 140 columns whatever the resolution)")
      ->capture_default_str();
  app.add_option("--out", out_dir, "folder for the trajectory pictures (created)")->capture_default_str();
  double restart_perception_at_s = -1;
  app.add_option("--restart-perception-at", restart_perception_at_s,
                 "restart perception this many seconds into each demonstration, as the launcher restarts a crashed "
                 "service (it keeps only the learnt background)")
      ->check(CLI::NonNegativeNumber);
  int execute = 0;
  uint64_t execution_seed = 1001;
  double force_limit_n = 40.0;
  app.add_option("--execute", execute,
                 "per cell, plan and execute the recognised task models this many times in the simulated cell (2 mm / "
                 "2 degree initial errors): the success and peak force columns")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  app.add_option("--execution-seed", execution_seed, "seed of the first execution's initial errors; the others follow")
      ->capture_default_str();
  app.add_option("--force-limit-n", force_limit_n, "peak contact force the executions are counted against, N")
      ->capture_default_str();
  bool trace = false;
  app.add_flag("--trace", trace, "print every frame: errors and the true, measured and filtered relations");
  app.add_option("--require-matches", require,
                 "exit 1 unless at least this many demonstrations of every cell are recognised as the truth "
                 "(default: no requirement)");
  app.footer(
      "Each cell (a part pair x a way of demonstrating x a depth image size) runs --seeds simulated\n"
      "demonstrations through perception and task recognition, offline (no DDS), and scores them against\n"
      "the world's truth: recognised as the truth or not, the peg's pose error (mm, degrees), perception\n"
      "and recognition time per frame (ms). With more than one cell, or --execute, it ends in a matrix.\n"
      "Trajectory pictures (SVG) go to --out.\n"
      "\n"
      "Examples:\n"
      "  mitori-observation-report --seeds 20 --out report/\n"
      "  mitori-observation-report --seeds 5 --first-seed 1001 --pairs all\n"
      "  mitori-observation-report --pairs all --resolutions 280x200,640x480 --seeds 5 --execute 10\n"
      "\n"
      "Exit status: 0 the report was printed; 1 --require-matches was not met; 2 an error (a pair, way or\n"
      "size that does not load); another non-zero code: a usage error.");
  CLI11_PARSE(app, argc, argv);
  options.fingers = !no_fingers;
  if (restart_perception_at_s >= 0) options.restart_perception_at_s = restart_perception_at_s;

  try {
    std::vector<std::string> pair_list = pairs == "all" ? runtime::catalogue_parts() : split(pairs);
    if (pair_list.empty()) throw std::invalid_argument("--pairs: empty");
    std::vector<world::Way> way_list;
    if (ways == "all")
      way_list.assign(std::begin(world::kWays), std::end(world::kWays));
    else
      for (const auto& way : split(ways)) way_list.push_back(world::parse_way(way));
    if (way_list.empty()) throw std::invalid_argument("--ways: empty");
    const std::vector<Resolution> sizes =
        resolutions.empty() ? std::vector<Resolution>{{options.width, options.height}} : parse_resolutions(resolutions);
    std::filesystem::create_directories(out_dir);
    struct Cell {
      std::string pair;
      world::Way way;
      Resolution size;
      observation::ScoreSummary summary;
      ExecutionTally executed;
      std::string error;  // the pair could not be set up
      std::string execution_error;
    };
    std::vector<Cell> cells;
    bool all_required = true;
    for (const auto& pair : pair_list)
      for (const auto way : way_list)
        for (const auto& size : sizes) {
          Cell cell{pair, way, size, {}, {}, "", ""};
          options.way = way;
          options.width = size.width;
          options.height = size.height;
          try {
            const auto models = world::PegInHoleModels::load(runtime::parts_dir(pair));
            const std::string folder = std::filesystem::path(pair).filename().string() + "-" +
                                       std::string(world::to_string(way)) + "-" + std::to_string(size.width) + "x" +
                                       std::to_string(size.height);
            std::vector<task_recognition::TaskModel> recognised;
            cell.summary = run_cell(pair, models, options, seeds, first_seed, trace,
                                    std::filesystem::path(out_dir) / folder, &recognised);
            // A plan the executor cannot run yet leaves the cell's recognition figures standing.
            try {
              cell.executed = execute_cell(models, recognised, execute, execution_seed, force_limit_n, options.fps);
            } catch (const std::exception& e) {
              cell.execution_error = e.what();
              std::printf("cannot execute: %s\n\n", e.what());
            }
            if (execute > 0 && cell.execution_error.empty())
              std::printf(
                  "executed %d times: %d at the bottom, peak contact force p50 %.1f N, max %.1f N (%d above "
                  "%.0f N)\n\n",
                  cell.executed.runs, cell.executed.successes, observation::quantile(cell.executed.peak_n, 0.5),
                  observation::quantile(cell.executed.peak_n, 1.0), cell.executed.over_limit, force_limit_n);
          } catch (const std::exception& e) {
            cell.error = e.what();
            std::printf("%s %s at %ux%u: cannot run: %s\n\n", pair.c_str(), std::string(world::to_string(way)).c_str(),
                        size.width, size.height, e.what());
          }
          if (require >= 0 && (!cell.error.empty() || cell.summary.matches < require)) all_required = false;
          cells.push_back(std::move(cell));
        }
    if (cells.size() > 1 || execute > 0) {
      std::printf("matrix: %d demonstrations per cell from seed %llu, %.0f fps, fingers %s\n", seeds,
                  static_cast<unsigned long long>(first_seed), options.fps, options.fingers ? "on" : "off");
      std::printf("%-20s %-8s %-9s | %-10s | %-18s | %-18s | %-10s | %s\n", "pair", "way", "size", "recognised",
                  "corrected mm / deg", "percept ms p50/p99", "executed", "peak N p50 / max");
      for (const auto& c : cells) {
        const std::string size = std::to_string(c.size.width) + "x" + std::to_string(c.size.height);
        if (!c.error.empty()) {
          std::printf("%-20s %-8s %-9s | cannot run: %s\n", c.pair.c_str(),
                      std::string(world::to_string(c.way)).c_str(), size.c_str(), c.error.c_str());
          continue;
        }
        const auto& a = c.summary;
        const auto& x = c.executed;
        const std::string executed = !c.execution_error.empty() ? "cannot run"
                                     : x.runs == 0              ? "-"
                                                   : std::to_string(x.successes) + " of " + std::to_string(x.runs);
        char force[48] = "-";
        if (x.runs > 0)
          std::snprintf(force, sizeof force, "%.1f / %.1f", observation::quantile(x.peak_n, 0.5),
                        observation::quantile(x.peak_n, 1.0));
        std::printf("%-20s %-8s %-9s | %4d of %-3d | %7.2f / %6.2f   | %7.1f / %7.1f   | %-10s | %s\n", c.pair.c_str(),
                    std::string(world::to_string(c.way)).c_str(), size.c_str(), a.matches, a.runs,
                    observation::median(a.corrected_mm), observation::median(a.corrected_deg),
                    observation::median(a.perception_p50), observation::median(a.perception_p99), executed.c_str(),
                    force);
      }
    }
    std::printf("\npictures: %s/<pair>-<way>-<size>/trajectories-seed-*.svg\n", out_dir.c_str());
    return all_required ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mitori-observation-report: %s\n", e.what());
    return 2;
  }
}
