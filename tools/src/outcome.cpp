#include "outcome.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <thread>
#include <vector>

#include "mitori/bridge/skill.hpp"
#include "mitori/mesh/reader.hpp"
#include "units.hpp"

namespace mitori::tools {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// How long one wait on a reader lasts at most, so Ctrl-C and the deadline are seen promptly.
constexpr auto kPoll = 50ms;

std::string printf_string(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string printf_string(const char* format, ...) {
  va_list args, again;
  va_start(args, format);
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::string s(static_cast<size_t>(std::max(n, 0)), '\0');
  std::vsnprintf(s.data(), s.size() + 1, format, again);
  va_end(again);
  return s;
}

std::string text(const mitori_common_Vec3& v) { return printf_string("(%.2f, %.2f, %.2f)", v.x, v.y, v.z); }

const char* kind_name(mitori_task_SubSkillKind kind) {
  if (kind == mitori_task_SKILL_NONE) return "move";  // no contact to make or keep (to the start, as demonstrated)
  const auto k = bridge::from_idl(kind);
  return k ? contact::to_string(*k) : "an unknown sub-skill";
}

const char* state_name(mitori_skill_SkillState s) {
  const auto state = bridge::from_idl(s);
  return state ? skill::to_string(*state) : "in an unknown state";
}

bool is_final(mitori_skill_SkillState s) {
  const auto state = bridge::from_idl(s);
  return state && skill::is_final(*state);
}

class Deadline {
 public:
  // 0: no limit.
  static Deadline timeout(double s) { return Deadline(s > 0, s); }
  static Deadline after(double s) { return Deadline(true, s); }
  bool passed() const { return limited_ && Clock::now() >= end_; }
  // The next wait: kPoll, or what is left of the timeout if that is less.
  std::chrono::nanoseconds next_wait() const {
    if (!limited_) return kPoll;
    return std::clamp<std::chrono::nanoseconds>(end_ - Clock::now(), 0ns, kPoll);
  }

 private:
  Deadline(bool limited, double s)
      : limited_(limited), end_(Clock::now() + std::chrono::duration_cast<Clock::duration>(seconds(s))) {}
  bool limited_;
  Clock::time_point end_;
};

// Takes from `reader` until `use` accepts a sample (returns true), the deadline passes or
// Ctrl-C; `between` runs after every wait (to drain other readers).
template <class T, class Use, class Between>
bool wait_for(mesh::Reader<T>& reader, const Deadline& deadline, Use&& use, Between&& between) {
  while (!stop_requested() && !deadline.passed()) {
    for (auto s : reader.take(deadline.next_wait()))
      if (s.valid() && use(s.data)) return true;
    between();
  }
  return false;
}

bool wanted(const char* task_id, const std::string& want) { return want.empty() || want == task_id; }

// "no plan_outcome of task peg_in_hole within 30 s"
std::string not_seen(const char* what, const std::string& task_id, double timeout_s) {
  return std::string("mitori outcome: no ") + what + (task_id.empty() ? "" : " of task " + task_id) +
         (stop_requested() ? " before Ctrl-C" : printf_string(" within %g s", timeout_s));
}

// Waits for the first sample of `topic` of the task asked (any, when empty) and prints it.
template <class T>
bool print_first(Session& session, const char* topic, const std::string& task_id, const Deadline& deadline,
                 std::string (*describe)(const T&), const std::function<void()>& between, std::ostream& out) {
  mesh::Reader<T> reader(session.participant(), topic);
  auto use = [&](const T& sample) {
    if (!wanted(sample.task_id, task_id)) return false;
    out << describe(sample) << "\n";
    return true;
  };
  return wait_for(reader, deadline, use, between);
}

// The final status of one command, as far as the result needs it.
struct StepStatus {
  mitori_skill_SkillState state;
  std::string reason;
  double force_n;
};

// The plan's steps by command id, for naming the statuses.
struct PlanIndex {
  std::map<uint64_t, std::pair<size_t, mitori_task_SubSkillKind>> steps;
  size_t count = 0;
};

std::string describe_status(uint64_t command_id, const StepStatus& s, const PlanIndex& plan) {
  const auto it = plan.steps.find(command_id);
  const std::string step =
      it == plan.steps.end()
          ? printf_string("command %llu", static_cast<unsigned long long>(command_id))
          : printf_string("%zu/%zu (%s)", it->second.first + 1, plan.count, kind_name(it->second.second));
  return printf_string("sub-skill %s %s%s%s; measured force %.1f N", step.c_str(), state_name(s.state),
                       s.reason.empty() ? "" : ": ", s.reason.c_str(), s.force_n);
}

// The readers of the result, created before anything else is waited for so that no status
// of the run goes by unseen (skill_status is volatile).
class ResultWatch {
 public:
  ResultWatch(const mesh::Participant& pp, std::string task_id)
      : task_id_(std::move(task_id)),
        outcomes_(pp, "plan_outcome"),
        plans_(pp, "skill_plan"),
        statuses_(pp, "skill_status"),
        placements_(pp, "peg_placement") {}

  // Takes what has come without waiting.
  void drain() {
    for (auto s : plans_.take())
      if (s.valid() && wanted(s.data.task_id, task_id_)) {
        plan_ = {};
        plan_.count = s.data.steps._length;
        for (size_t i = 0; i < plan_.count; ++i)
          plan_.steps[s.data.steps._buffer[i].command_id] = {i, s.data.steps._buffer[i].kind};
      }
    for (auto s : statuses_.take())
      if (s.valid() && is_final(s.data.state)) {
        const auto& f = s.data.measured_wrench.force_n;
        finals_[s.data.command_id] = {s.data.state, s.data.reason, std::hypot(f.x, f.y, f.z)};
      }
    for (auto s : placements_.take())
      if (s.valid() && (!placement_ || s.data.header.stamp_ns >= placement_->header.stamp_ns)) placement_ = s.data;
  }

  int wait(const OutcomeOptions& o, const Deadline& deadline, std::ostream& out, std::ostream& err) {
    std::optional<mitori_skill_PlanOutcome> result;
    auto use = [&](const mitori_skill_PlanOutcome& p) {
      if (!wanted(p.task_id, task_id_)) return false;
      result = p;
      return true;
    };
    if (!wait_for(outcomes_, deadline, use, [this] { drain(); })) {
      err << not_seen("plan_outcome", task_id_, o.timeout_s) << " (" << outcomes_.matched_writers()
          << " writer(s) of plan_outcome on the mesh)\n";
      return kOutcomeTimedOut;
    }
    // The statuses and the placement that came with the end may still be on their way.
    const auto settled = Deadline::after(o.settle_s);
    do {
      std::this_thread::sleep_for(settled.next_wait());
      drain();
    } while (!settled.passed() && !stop_requested());
    out << "result of " << result->task_id << ":\n";
    for (const auto& [id, s] : finals_) out << "  " << describe_status(id, s, plan_) << "\n";
    out << "  " << describe_outcome(*result) << "\n";
    out << "  " << (placement_ ? describe_placement(*placement_) : std::string("peg: no peg_placement on the mesh"))
        << "\n";
    return run_succeeded(*result, placement_ ? &*placement_ : nullptr) ? kOutcomeReached : kOutcomeMissed;
  }

 private:
  std::string task_id_;
  mesh::Reader<mitori_skill_PlanOutcome> outcomes_;
  mesh::Reader<mitori_skill_SkillPlan> plans_;
  mesh::Reader<mitori_skill_SubSkillStatus> statuses_;
  mesh::Reader<mitori_sim_PegPlacement> placements_;
  PlanIndex plan_;
  std::map<uint64_t, StepStatus> finals_;  // by command id: the planner's order
  std::optional<mitori_sim_PegPlacement> placement_;
};

}  // namespace

std::string describe_task_model(const mitori_task_TaskModel& m) {
  std::string s =
      printf_string("task model %s: %u states, %u transitions", m.task_id, m.states._length, m.transitions._length);
  for (uint32_t i = 0; i < m.transitions._length; ++i) {
    const auto& t = m.transitions._buffer[i];
    s += printf_string("\n  %u -> %u: %s, direction %s", t.from_state, t.to_state, kind_name(t.sub_skill),
                       text(t.direction).c_str());
  }
  return s;
}

std::string describe_plan(const mitori_skill_SkillPlan& p) {
  std::string s = printf_string("plan of %s: %u sub-skills", p.task_id, p.steps._length);
  std::vector<skill::SkillCommand> steps;
  if (const auto why = bridge::from_idl(p, steps)) return s + " (that cannot be read: " + *why + ")";
  for (size_t i = 0; i < steps.size(); ++i) s += printf_string("\n  %zu. %s", i + 1, skill::describe(steps[i]).c_str());
  return s;
}

std::string describe_outcome(const mitori_skill_PlanOutcome& o) {
  if (o.succeeded) return std::string("plan succeeded: ") + o.reason;  // the reason has the count and time
  return printf_string("plan failed: %s (%u of %u sub-skills succeeded, %.1f s)", o.reason, o.steps_succeeded,
                       o.step_count, o.duration_s);
}

std::string describe_placement(const mitori_sim_PegPlacement& p) {
  if (!p.grasped) return "peg: never grasped (no arm_state reached the cell)";
  return printf_string(
      "peg: %.1f mm above the hole's bottom, %.1f mm off its axis, tilted %.1f deg (%s); peak "
      "contact force while held %.1f N%s",
      p.height_above_bottom_m * 1e3, p.off_axis_m * 1e3, p.tilt_rad * 180 / M_PI,
      p.at_bottom ? "at the bottom" : "not at the bottom", p.peak_contact_force_n,
      p.ended ? "; the cell has stopped" : "");
}

bool run_succeeded(const mitori_skill_PlanOutcome& outcome, const mitori_sim_PegPlacement* placement) {
  return outcome.succeeded && placement != nullptr && placement->grasped && placement->at_bottom;
}

int outcome(const OutcomeOptions& options, std::ostream& out, std::ostream& err) {
  OutcomeOptions o = options;
  if (!o.task_model && !o.plan && !o.result) o.result = true;
  return run_tool(err, [&] {
    install_stop_handlers();
    Session session(o.live);
    const Deadline deadline = Deadline::timeout(o.timeout_s);
    auto missing = [&](const char* what) {
      err << not_seen(what, o.task_id, o.timeout_s) << "\n";
      return kOutcomeTimedOut;
    };
    std::optional<ResultWatch> watch;
    if (o.result) watch.emplace(session.participant(), o.task_id);
    const std::function<void()> between = [&] {
      if (watch) watch->drain();
    };
    if (o.task_model && !print_first(session, "task_model", o.task_id, deadline, describe_task_model, between, out))
      return missing("task_model");
    if (o.plan && !print_first(session, "skill_plan", o.task_id, deadline, describe_plan, between, out))
      return missing("skill_plan");
    out.flush();
    return watch ? watch->wait(o, deadline, out, err) : kOutcomeReached;
  });
}

}  // namespace mitori::tools
