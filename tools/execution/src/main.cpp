// mitori-execution-report: the thesis's execution experiment, offline and scored. A
// demonstration's task model (the truth's, or the one the observation pipeline recognises) is
// planned and executed N times in the simulated cell, each run with fresh initial errors, and
// beside each the demonstrated trajectory replayed with position control only.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "mitori/execution/execution_run.hpp"
#include "mitori/observation/offline_run.hpp"
#include "mitori/observation/score.hpp"
#include "mitori/runtime/data_files.hpp"
#include "mitori/version.hpp"

namespace {

using namespace mitori;

struct Tally {
  int successes = 0;
  std::vector<double> peak_n, duration_s;
  void add(const execution::ExecutionResult& r) {
    successes += r.success ? 1 : 0;
    peak_n.push_back(r.peak_force_n);
    duration_s.push_back(r.duration_s);
  }
  void print(const char* name, int runs, double limit_n) const {
    const long over = std::count_if(peak_n.begin(), peak_n.end(), [&](double f) { return f > limit_n; });
    std::printf(
        "%-9s %3d of %3d at the bottom (%.0f%%); peak contact force p50 %.1f N, max %.1f N (%ld above %.0f N); "
        "time per insertion p50 %.2f s, max %.2f s\n",
        name, successes, runs, 100.0 * successes / std::max(runs, 1), observation::quantile(peak_n, 0.5),
        observation::quantile(peak_n, 1.0), over, limit_n, observation::quantile(duration_s, 0.5),
        observation::quantile(duration_s, 1.0));
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Plans and executes the peg-in-hole from a task model with random initial errors; scores against the "
      "truth beside a position-only replay of the demonstration",
      "mitori-execution-report"};
  app.set_version_flag("--version", std::string("mitori-execution-report ") + mitori::kVersionText);
  int runs = 20;
  uint64_t first_seed = 1, demonstration_seed = 1;
  bool recognised = false, baseline = true, verbose = false;
  int64_t trace_seed = -1;
  execution::ErrorBounds bounds;
  double force_limit_n = 40.0;
  std::string parts = mitori::runtime::kDefaultParts;
  std::string way_name(world::to_string(world::Way::kAligned));
  app.add_option("--runs", runs, "Executions, each with its own initial errors")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--first-seed", first_seed, "Seed of the first run's errors (then +1 per run)")->capture_default_str();
  app.add_option("--demonstration-seed", demonstration_seed, "The demonstration the task model is learned from")
      ->capture_default_str();
  app.add_flag("--recognised", recognised,
               "Learn the task model through the observation pipeline (perception, recognition) instead of the truth");
  app.add_flag("!--no-baseline", baseline, "Skip the position-only replay");
  app.add_option("--hole-error-m", bounds.hole_m, "Largest hole position error, m")->capture_default_str();
  app.add_option("--grasp-offset-m", bounds.grasp_offset_m, "Largest peg-in-grasp offset, m")->capture_default_str();
  // Its default is held in rad: said in the text, since the captured value would be rad.
  app.add_option("--grasp-angle-deg", bounds.grasp_angle_rad,
                 "Largest peg-in-grasp rotation, degrees (default: " +
                     std::to_string(static_cast<int>(std::lround(bounds.grasp_angle_rad * 180.0 / M_PI))) + ")")
      ->transform([](std::string s) { return std::to_string(std::stod(s) * M_PI / 180.0); });
  app.add_option("--force-limit-n", force_limit_n,
                 "The documented peak contact force limit the runs are counted against, N")
      ->capture_default_str();
  app.add_option("--parts", parts,
                 "The part pair: a pair of the models/ catalogue or a folder with peg.off and block.off")
      ->capture_default_str();
  app.add_option("--way", way_name, "The way the person demonstrates: aligned, blind or tilted")->capture_default_str();
  int delay_cycles = execution::OfflineCellOptions{}.sensor_delay_cycles;
  app.add_option("--sensor-delay-cycles", delay_cycles,
                 "Cycles the executor sees the sensors late (3: as over DDS; 0: in the same cycle)")
      ->check(CLI::Range(0, 50))
      ->capture_default_str();
  executor::RunnerOptions runner;
  app.add_option("--force-gain", runner.force_gain_m_per_n, "The executor's K of eq. 5.2, m per N per cycle")
      ->capture_default_str();
  app.add_option("--torque-compliance", runner.torque_compliance_rad_per_nm,
                 "The executor's compliance on torque-controlled axes, rad per N m")
      ->capture_default_str();
  app.add_option("--centring-gain", runner.centring_gain_m_per_nm,
                 "The executor's centring gain while held up on a rim, m per N m per cycle")
      ->capture_default_str();
  app.add_option("--press-limit", runner.press_limit_n, "A make-contact stops advancing at this counter-force, N")
      ->capture_default_str();
  app.add_flag("-v,--verbose", verbose, "Print every sub-skill of every run");
  app.add_option("--trace", trace_seed,
                 "Print every 20th cycle of the run with this seed: true peg pose, measured wrench, setpoint "
                 "(default: none)");
  app.footer(
      "Learns a task model from one simulated demonstration (its truth, or with --recognised what the\n"
      "observation pipeline recognises), then for each run draws initial errors (hole position, peg in\n"
      "the grasp) and plans and executes the peg-in-hole in the offline simulated cell with the executor's\n"
      "hybrid loop, and replays the demonstration's positions alone beside it. Prints per run and in sum:\n"
      "at the bottom or not, peak contact force (N) against --force-limit-n, time per insertion (s). No DDS.\n"
      "\n"
      "Examples:\n"
      "  mitori-execution-report --runs 100\n"
      "  mitori-execution-report --runs 20 --recognised --parts hex_peg --way tilted -v\n"
      "  mitori-execution-report --runs 5 --trace 3 --no-baseline\n"
      "\n"
      "Exit status: 0 the report was printed (whatever the runs' success); 1 an error (a part pair or way\n"
      "that does not load); another non-zero code: a usage error.");
  CLI11_PARSE(app, argc, argv);

  try {
    const auto models = world::PegInHoleModels::load(runtime::parts_dir(parts));
    world::DemonstrationConfig demonstration_config;
    demonstration_config.way = world::parse_way(way_name);
    constexpr double kFps = 100.0;
    task_recognition::TaskModel model;
    if (recognised) {
      observation::RunOptions ro;
      ro.seed = demonstration_seed;
      ro.way = demonstration_config.way;
      std::printf("watching demonstration %llu ...\n", static_cast<unsigned long long>(demonstration_seed));
      model = observation::run_observation(models, ro).recognised;
    } else {
      model = observation::true_task_model(demonstration_seed, models, kFps, demonstration_config.way);
    }
    std::printf("task model of demonstration %llu, %s way (%s): %zu states\n",
                static_cast<unsigned long long>(demonstration_seed), way_name.c_str(),
                recognised ? "recognised" : "truth", model.states.size());
    for (size_t i = 0; i < model.states.size(); ++i) {
      const Eigen::Vector3d p = model.states[i].environment_T_grasped.translation() * 1e3;
      std::printf("  state %zu: %zu contacts%s, begins with the peg at (%.1f, %.1f, %.1f) mm\n", i,
                  model.states[i].relation.contacts.size(), model.states[i].analysis.singular ? " (singular)" : "",
                  p.x(), p.y(), p.z());
    }
    for (const auto& t : model.transitions)
      std::printf("  %zu -> %zu  %-38s direction (%+.2f, %+.2f, %+.2f)%s\n", t.from_state, t.to_state,
                  contact::to_string(t.plan.sub_skill), t.plan.direction.x(), t.plan.direction.y(),
                  t.plan.direction.z(), t.plan.possible ? "" : "  (not possible directly)");
    execution::ExecutionOptions options;
    options.cell.sensor_delay_cycles = delay_cycles;
    options.runner = runner;
    // The recognised model's frames are the camera's (15 fps); the truth's are at kFps.
    const auto task = execution::planned_task(model, recognised ? 15.0 : kFps, options.approach_m);
    const planner::Plan plan = planner::plan_task(task.states, task.transitions, options.planner);
    std::printf("plan:\n");
    for (const auto& c : plan.steps) std::printf("  %zu. %s\n", c.transition_index + 1, skill::describe(c).c_str());
    const world::Demonstration demonstration(demonstration_config, demonstration_seed, models.geometry);

    Tally hybrid, replay;
    const auto started = std::chrono::steady_clock::now();
    for (int i = 0; i < runs; ++i) {
      const auto scenario = execution::draw_scenario(first_seed + static_cast<uint64_t>(i), bounds);
      execution::TraceHook trace;
      if (static_cast<int64_t>(scenario.seed) == trace_seed)
        trace = [n = 0](size_t skill, const execution::OfflineCell& cell, const executor::Session& session,
                        const Eigen::Isometry3d& sp) mutable {
          if (n++ % 10 != 0) return;
          const auto& m = cell.reading();
          const Eigen::Vector3d p = m.true_block_T_peg.translation() * 1e3;
          const double tilt = std::acos(std::clamp(m.true_block_T_peg.linear()(2, 2), -1.0, 1.0)) * 180 / M_PI;
          const spatial::Wrench f = session.measurement() ? session.measurement()->contact_wrench : spatial::Wrench{};
          std::printf(
              "  t %6.3f skill %zu  peg (%7.2f %7.2f %7.2f) mm tilt %5.2f  F (%6.2f %6.2f %6.2f) T (%6.3f %6.3f %6.3f) "
              " "
              "sp (%7.2f %7.2f %7.2f)  true %5.1f N\n",
              cell.time_s(), skill + 1, p.x(), p.y(), p.z(), tilt, f.force_n.x(), f.force_n.y(), f.force_n.z(),
              f.torque_nm.x(), f.torque_nm.y(), f.torque_nm.z(), sp.translation().x() * 1e3, sp.translation().y() * 1e3,
              sp.translation().z() * 1e3, m.true_contact_force_n);
        };
      const auto r = execution::execute_plan(models, plan, task, scenario, options, trace);
      hybrid.add(r);
      std::printf("run %4llu  %-44s  hybrid %-4s %5.1f N (sensed %4.1f N, at %4.1f mm in %zu) %5.2f s  %s\n",
                  static_cast<unsigned long long>(scenario.seed), scenario.describe().c_str(),
                  r.success ? "ok" : "FAIL", r.peak_force_n, r.sensed_peak_force_n, r.peak_depth_m * 1e3,
                  r.peak_in_skill + 1, r.duration_s, r.success ? "" : r.verdict.c_str());
      if (verbose)
        for (const auto& s : r.skills)
          std::printf("      %-8s %.2f s %5.1f N  %s | %s\n",
                      s.outcome == executor::Outcome::kSucceeded ? "ended" : "failed", s.duration_s, s.peak_force_n,
                      s.reason.c_str(), s.description.c_str());
      if (baseline) {
        const auto b = execution::replay_position_only(models, demonstration, task, scenario, options);
        replay.add(b);
        std::printf("          %-44s  replay %-4s %5.1f N %5.2f s  %s\n", "", b.success ? "ok" : "FAIL", b.peak_force_n,
                    b.duration_s, b.success ? "" : b.verdict.c_str());
      }
      std::fflush(stdout);
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    std::printf("\n");
    hybrid.print("hybrid", runs, force_limit_n);
    if (baseline) replay.print("replay", runs, force_limit_n);
    std::printf("computed in %.1f s (%.2f s per run%s)\n", wall_s, wall_s / runs, baseline ? " and its replay" : "");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mitori-execution-report: %s\n", e.what());
    return 1;
  }
}
