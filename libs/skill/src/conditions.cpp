#include "mitori/skill/conditions.hpp"

#include <cmath>
#include <cstdio>

namespace mitori::skill {

namespace {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

std::string format(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

bool positive(double v) { return std::isfinite(v) && v > 0; }

}  // namespace

std::string describe(const EndCondition& c) {
  return std::visit(
      Overloaded{
          [](const CounterForce& x) { return format("%.1f N counter-force", x.force_n); },
          [](const NormalDrag& x) { return format("normal drag below %.1f N", x.force_n); },
          [](const PressGaveWay& x) { return format("the press giving way %.1f mm", x.distance_m * 1e3); },
          [](const AtTarget&) { return std::string("the demonstrated end"); },
          [](const Travelled& x) { return format("%.1f mm, as demonstrated", x.distance_m * 1e3); },
          [](const ContactLeft& x) { return format("the contact gone (below %.1f N)", x.force_n); },
          [](const CounterTorque& x) { return format("%.3f N m counter-torque", x.torque_nm); },
      },
      c);
}

std::string describe(const FailCondition& c) {
  return std::visit(Overloaded{
                        [](const EarlyContact& x) { return format("%.1f N before half the travel", x.force_n); },
                        [](const PressLost& x) { return format("the press below %.0f%%", x.fraction * 100); },
                        [](const AgainstMotion& x) { return format("%.1f N against the motion", x.force_n); },
                    },
                    c);
}

std::string problem(const EndCondition& c) {
  const bool ok = std::visit(Overloaded{
                                 [](const CounterForce& x) { return positive(x.force_n); },
                                 [](const NormalDrag& x) { return positive(x.force_n); },
                                 [](const PressGaveWay& x) { return positive(x.distance_m); },
                                 [](const AtTarget& x) { return positive(x.tolerance_m); },
                                 [](const Travelled& x) { return positive(x.distance_m); },
                                 [](const ContactLeft& x) { return positive(x.force_n); },
                                 [](const CounterTorque& x) { return positive(x.torque_nm); },
                             },
                             c);
  return ok ? std::string() : "end condition " + describe(c) + ": its value must be positive and finite";
}

std::string problem(const FailCondition& c) {
  const bool ok = std::visit(Overloaded{
                                 [](const EarlyContact& x) { return positive(x.force_n); },
                                 [](const PressLost& x) { return positive(x.fraction) && x.fraction < 1; },
                                 [](const AgainstMotion& x) { return positive(x.force_n); },
                             },
                             c);
  return ok ? std::string() : "failure condition " + describe(c) + ": its value is out of range";
}

ConditionMonitor::ConditionMonitor(const std::vector<EndCondition>& ends, const std::vector<FailCondition>& failures,
                                   int confirm_cycles)
    : confirm_cycles_(confirm_cycles) {
  for (const auto& e : ends) ends_.push_back({e});
  for (const auto& f : failures) failures_.push_back({f});
}

bool ConditionMonitor::holds(EndWatch& w, const Reading& r) {
  const int need = confirm_cycles_;
  return std::visit(Overloaded{
                        [&](const CounterForce& x) {
                          // One it started in (the spring still loaded by the sub-skill before)
                          // must first let go: the end is a contact it made.
                          if (r.counter_force_n < 0.5 * x.force_n) w.armed = true;
                          return confirmed(w.armed && !r.early && r.counter_force_n >= x.force_n, w.count, need);
                        },
                        [&](const NormalDrag& x) {
                          return confirmed(r.pressed_established && r.pressed_n < x.force_n, w.count, need);
                        },
                        [&](const PressGaveWay& x) { return r.pressed_established && r.pressed_in_m > x.distance_m; },
                        [&](const AtTarget&) { return r.at_target; },
                        [&](const Travelled& x) { return r.travelled_m >= x.distance_m; },
                        [&](const ContactLeft& x) { return confirmed(r.force_n < x.force_n, w.count, need); },
                        [&](const CounterTorque& x) {
                          if (r.counter_torque_nm < 0.5 * x.torque_nm) w.armed = true;
                          return confirmed(w.armed && !r.early && r.counter_torque_nm >= x.torque_nm, w.count, need);
                        },
                    },
                    w.condition);
}

bool ConditionMonitor::holds(FailWatch& w, const Reading& r) {
  const int need = confirm_cycles_;
  return std::visit(
      Overloaded{
          [&](const EarlyContact& x) { return confirmed(r.early && r.counter_force_n >= x.force_n, w.count, need); },
          [&](const PressLost& x) {
            return confirmed(r.pressed_established && r.wanted_n > 0 && r.pressed_n < x.fraction * r.wanted_n, w.count,
                             need);
          },
          [&](const AgainstMotion& x) { return confirmed(r.counter_force_n > x.force_n, w.count, need); },
      },
      w.condition);
}

Verdict ConditionMonitor::check(const Reading& r, std::string& reason) {
  // Every condition is stepped every cycle, so each count is of consecutive cycles.
  const EndWatch* ended = nullptr;
  for (auto& w : ends_)
    if (holds(w, r) && !ended) ended = &w;
  const FailWatch* failed = nullptr;
  for (auto& w : failures_)
    if (holds(w, r) && !failed) failed = &w;
  const double mm = r.travelled_m * 1e3;
  if (ended) {
    reason = std::visit(
        Overloaded{
            [&](const CounterForce&) { return format("counter-force %.1f N after %.1f mm", r.counter_force_n, mm); },
            [&](const NormalDrag&) { return format("normal drag %.1f N after %.1f mm", r.pressed_n, mm); },
            [&](const PressGaveWay&) {
              return format("the pressed contact gave way %.1f mm after %.1f mm", r.pressed_in_m * 1e3, mm);
            },
            [&](const AtTarget&) { return format("at the demonstrated end, %.1f mm along", mm); },
            [&](const Travelled&) { return format("at the demonstrated end, %.1f mm", mm); },
            [&](const ContactLeft&) { return format("contact left after %.1f mm", mm); },
            [&](const CounterTorque&) {
              return format("counter-torque %.3f N m after %.1f degrees", r.counter_torque_nm,
                            r.travelled_m * 180.0 / M_PI);
            },
        },
        ended->condition);
    return Verdict::kSucceeded;
  }
  if (failed) {
    reason = std::visit(
        Overloaded{
            [&](const EarlyContact&) {
              return format("unexpected contact: counter-force %.1f N after %.1f mm of a demonstrated %.1f mm",
                            r.counter_force_n, mm, r.expected_distance_m * 1e3);
            },
            [&](const PressLost&) {
              return format("pressed contact lost: %.1f N where %.1f N is pressed", r.pressed_n, r.wanted_n);
            },
            [&](const AgainstMotion&) {
              return format("unexpected contact: %.1f N against the motion after %.1f mm", r.counter_force_n, mm);
            },
        },
        failed->condition);
    return Verdict::kFailed;
  }
  return Verdict::kRunning;
}

}  // namespace mitori::skill
