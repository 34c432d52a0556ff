// How a sub-skill ends and how it fails (thesis 5.5-5.7), each condition a value of its own
// with its threshold, and the monitor that watches them with a confirmation count each: one
// counter shared by several conditions let cycles counted under one carry into another.
// Pure: no clock (the caller's readings are per cycle), no allocation while a sub-skill runs.
#pragma once

#include <string>
#include <variant>
#include <vector>

namespace mitori::skill {

// What the executor measures in one cycle, in the terms the conditions are stated in.
struct Reading {
  double force_n = 0;                // magnitude of the contact force on the grasped object
  double counter_force_n = 0;        // against the commanded direction
  double counter_torque_nm = 0;      // against the commanded turn, about its axis
  double pressed_n = 0;              // on the pressed axes, toward their desired force
  double wanted_n = 0;               // what the pressed axes want in all
  bool pressed_established = false;  // the press has held near its force for a while
  bool early = false;                // not yet half of the demonstrated travel
  bool at_target = false;            // the ideal trajectory is at the command's target position
  double travelled_m = 0;            // along the direction, by the ideal trajectory
  double pressed_in_m = 0;           // how far the pressed axes have followed their contacts in
  double expected_distance_m = 0;
};

// ---- how a sub-skill succeeds ----

// 5.5: the contact aimed at pushes back this hard, past half of the demonstrated travel.
struct CounterForce {
  double force_n = 4.0;
  bool operator==(const CounterForce&) const = default;
};
// 5.5 in rotation: the contact turned into pushes back about the axis this hard, past half of
// the demonstrated turn.
struct CounterTorque {
  double torque_nm = 0.02;
  bool operator==(const CounterTorque&) const = default;
};
// 5.6: the pressed face's reaction falls below this (the slide ran off its face).
struct NormalDrag {
  double force_n = 2.0;
  bool operator==(const NormalDrag&) const = default;
};
// The pressed axes followed their contact in this far: with the press held by force, 5.6's
// drag does not fall when the face gives way into a hole, the hand goes in after it.
struct PressGaveWay {
  double distance_m = 0.003;
  bool operator==(const PressGaveWay&) const = default;
};
// The ideal trajectory reached the command's target position.
struct AtTarget {
  double tolerance_m = 1e-5;
  bool operator==(const AtTarget&) const = default;
};
// The ideal trajectory went this far along the direction.
struct Travelled {
  double distance_m = 0;
  bool operator==(const Travelled&) const = default;
};
// The contact force fell below this: a detach has left its contact.
struct ContactLeft {
  double force_n = 0.5;
  bool operator==(const ContactLeft&) const = default;
};

using EndCondition =
    std::variant<CounterForce, NormalDrag, PressGaveWay, AtTarget, Travelled, ContactLeft, CounterTorque>;

// ---- how it fails (5.7: unexpected contact transitions, lost contacts) ----

// A counter-force this large before half of the demonstrated travel: it met something other
// than the contact it was to make (the face beside a hole it missed).
struct EarlyContact {
  double force_n = 25.0;
  bool operator==(const EarlyContact&) const = default;
};
// The pressed axes feel less than this share of what they press: the contact is gone.
struct PressLost {
  double fraction = 0.2;
  bool operator==(const PressLost&) const = default;
};
// Pushed back this hard against the motion (friction on the face at the press force is a third
// of 15 N; the grasp's spring left loaded by a make-contact adds more).
struct AgainstMotion {
  double force_n = 15.0;
  bool operator==(const AgainstMotion&) const = default;
};

using FailCondition = std::variant<EarlyContact, PressLost, AgainstMotion>;

// "counter-force 4.0 N", "normal drag below 2.0 N", ...
std::string describe(const EndCondition& c);
std::string describe(const FailCondition& c);
// Why a condition that is not a number a robot can use is refused (negative, not finite,
// a fraction outside (0, 1)), or empty.
std::string problem(const EndCondition& c);
std::string problem(const FailCondition& c);

// A condition that must hold `need` cycles in a row: counts `now` into `count`.
inline bool confirmed(bool now, int& count, int need) {
  count = now ? count + 1 : 0;
  return count >= need;
}

enum class Verdict { kRunning, kSucceeded, kFailed };

// Watches one sub-skill's conditions, each with its own state. The ends are checked before the
// failures, each list in its order; a condition that must be confirmed has to hold for
// `confirm_cycles` cycles in a row (sensor noise), the others count the first cycle they hold.
class ConditionMonitor {
 public:
  ConditionMonitor(const std::vector<EndCondition>& ends, const std::vector<FailCondition>& failures,
                   int confirm_cycles);

  // Not kRunning: `reason` says which condition and what was measured.
  Verdict check(const Reading& r, std::string& reason);

 private:
  struct EndWatch {
    EndCondition condition;
    int count = 0;
    bool armed = false;  // CounterForce: the start's contact has been let go
  };
  struct FailWatch {
    FailCondition condition;
    int count = 0;
  };
  bool holds(EndWatch& w, const Reading& r);
  bool holds(FailWatch& w, const Reading& r);

  std::vector<EndWatch> ends_;
  std::vector<FailWatch> failures_;
  int confirm_cycles_;
};

}  // namespace mitori::skill
