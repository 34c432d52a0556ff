// mitori-bench-control-path: the control path measured end to end over real DDS between real
// processes, one role per process:
//
//   hand      a fixed-rate loop (absolute deadlines) publishing HandState on hand_state: the
//             fingertip wrenches of a grasp, stamped with the cycle number and the time;
//   executor  woken by a waitset on hand_state: one executor cycle on the newest sample (the
//             fingertips summed into a task-frame wrench, one SkillRunner cycle, as the
//             executor service does), then an ArmSetpoint on arm_setpoint;
//   arm       woken by a waitset on arm_setpoint: one step of the arm service's own ArmSession
//             (safety checks, IK, limited step, the simulated driver written and read), then
//             arm_state as the arm service publishes it. It measures latency = applied - the hand sample's stamp and counts
//             the hand cycles that were not applied within one period;
//   cdr-size  prints the serialized size of a HandState, for ddsperf's `size`.
//
// The setpoint carries the hand sample's stamp (seq and time): it is the age of the measurement
// the arm acts on, which is what the control loop cares about. (The executor service stamps its
// setpoints when it writes them; the difference is the executor's work, a few microseconds.)
// bench/control_path_vs_ddsperf.sh runs the roles, with and without depth frames flowing, next
// to ddsperf ping-pong, and checks the goals.
#include <CLI/CLI.hpp>
#include <sys/prctl.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "mitori/arm/arm_session.hpp"
#include "mitori/executor/session.hpp"
#include "mitori/robot/grasp.hpp"
#include "mitori/idl/control.h"
#include "mitori/bridge/control.hpp"
#include "mitori/bridge/geometry.hpp"
#include "mitori/mesh/dynamic.hpp"
#include "mitori/mesh/mesh.hpp"
#include "mitori/robot/hand_model.hpp"
#include "mitori/robot/kinematics.hpp"
#include "mitori/version.hpp"

namespace {

using namespace std::chrono_literals;
namespace mesh = mitori::mesh;
namespace robot = mitori::robot;
namespace spatial = mitori::spatial;
namespace executor = mitori::executor;
namespace arm = mitori::arm;
using HandState = mitori_control_HandState;
using ArmSetpoint = mitori_control_ArmSetpoint;
using ArmState = mitori_control_ArmState;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

struct Options {
  std::string role;
  int domain = 0;
  double rate_hz = 500;
  double duration_s = 60;
  double warmup_s = 2;
};

// The run as every role sees it: hand cycles 1 .. warmup are warm-up (discovery, caches, the
// first page faults), warmup+1 .. warmup+measured are measured. Every role derives the same
// numbers from the same options, so the arm knows which cycles it should have seen.
struct Schedule {
  int64_t period_ns;
  uint64_t warmup_cycles;
  uint64_t measured_cycles;
  uint64_t last_seq() const { return warmup_cycles + measured_cycles; }
  bool measured(uint64_t seq) const { return seq > warmup_cycles && seq <= last_seq(); }
};

Schedule schedule_of(const Options& o) {
  return {std::llround(1e9 / o.rate_hz), static_cast<uint64_t>(std::llround(o.warmup_s * o.rate_hz)),
          static_cast<uint64_t>(std::llround(o.duration_s * o.rate_hz))};
}

int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void sleep_until_monotonic(int64_t deadline_ns) {
  const timespec ts{static_cast<time_t>(deadline_ns / 1'000'000'000), static_cast<long>(deadline_ns % 1'000'000'000)};
  // EINTR: a stop signal; the caller's loop sees g_stop.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR && !g_stop) {}
}

double us(int64_t ns) { return static_cast<double>(ns) * 1e-3; }

// Nearest-rank percentiles of a set of durations in microseconds.
struct Spread {
  double p50 = 0, p99 = 0, p999 = 0, max = 0;
  size_t n = 0;
};

Spread spread_of(std::vector<double>& v) {
  Spread s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double p) {
    const auto rank = static_cast<size_t>(std::ceil(p * static_cast<double>(v.size())));
    return v[std::clamp<size_t>(rank, 1, v.size()) - 1];
  };
  s.p50 = at(0.50);
  s.p99 = at(0.99);
  s.p999 = at(0.999);
  s.max = v.back();
  return s;
}

// Samples of a measured run, preallocated: recording never allocates in the loops.
std::vector<double> reserved(const Schedule& s) {
  std::vector<double> v;
  v.reserve(s.measured_cycles + 16);
  return v;
}

// Grasp geometry shared by hand and executor: the right hand (4 fingers) half closed round
// the object. The executor's cell (the executor service's defaults): arm base at
// (-0.55, 0, 0) in the world, the task frame at the world origin, the grasped object's origin
// 55 mm beyond the grasp centre, the hand pointing down at it.
const robot::FingerJoints kGraspRad{0.5, 0.6, 0.4};
const Eigen::Vector3d kWorldPArmBaseM{-0.55, 0.0, 0.0};
constexpr double kGraspDepthM = 0.055;
constexpr double kToolLengthM = 0.15;  // the arm service's default

// ---- hand -------------------------------------------------------------------------------------

// What the fingertip sensors read in cycle k: the grasped object's weight, constant, plus a
// 1 N, 1 Hz sideways push on the object (the hand frame's x). The executor tares the weight
// away and its force loop follows the push back and forth, so the setpoints move (the arm's
// IK has work to do) and stay within a few millimetres of the start.
class FingertipSignal {
 public:
  FingertipSignal(const robot::HandModel& hand, double rate_hz) : hand_(hand), rate_hz_(rate_hz) {
    const std::vector<robot::FingerJoints> q(hand.fingers.size(), kGraspRad);
    spatial::Wrench weight = spatial::Wrench::zero();
    weight.force_n.z() = 0.2 * 9.81;  // 200 g, along the hand's z (the hand points down)
    spatial::Wrench push = spatial::Wrench::zero();
    push.force_n.x() = 1.0;
    // share_among_fingertips is linear in the wrench: the per-cycle readings are
    // weight + s * push without calling it (and allocating) in the loop.
    weight_ = robot::share_among_fingertips(hand, q, weight);
    push_ = robot::share_among_fingertips(hand, q, push);
  }

  void fill(uint64_t cycle, HandState& s) const {
    const double t_s = static_cast<double>(cycle) / rate_hz_;
    const double push_scale = std::sin(2 * M_PI * 1.0 * t_s);
    s.finger_count = static_cast<uint8_t>(hand_.fingers.size());
    for (size_t i = 0; i < hand_.fingers.size(); ++i) {
      auto& f = s.fingers[i];
      for (size_t j = 0; j < robot::kFingerJoints; ++j) f.joint_position_rad[j] = kGraspRad[j];
      const spatial::Wrench w = weight_[i] + push_scale * push_[i];
      f.fingertip_wrench = mitori::bridge::to_idl(w);
      f.in_contact = true;
    }
  }

 private:
  const robot::HandModel& hand_;
  double rate_hz_;
  std::vector<spatial::Wrench> weight_, push_;
};

int run_hand(const mesh::Participant& pp, const Options& o) {
  const Schedule sch = schedule_of(o);
  mesh::Writer<HandState> writer(pp, "hand_state");
  if (!writer.wait_for_readers(1, 20s)) {
    std::fprintf(stderr, "hand: no executor within 20 s\n");
    return 1;
  }
  const robot::HandModel hand = robot::HandModel::right();
  const FingertipSignal signal(hand, o.rate_hz);
  HandState sample{};
  sample.hand_id = 0;
  sample.mode = mitori_control_HAND_GRASP;
  // Timer slack (50 us by default for normal threads) would add up to that much to every
  // wake-up; a real-time loop wants its deadlines as given.
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);

  std::vector<double> lateness_us = reserved(sch);
  uint64_t skipped = 0, write_failures = 0;
  const int64_t start_ns = monotonic_ns() + sch.period_ns;
  for (uint64_t cycle = 1; cycle <= sch.last_seq() && !g_stop;) {
    const int64_t deadline_ns = start_ns + static_cast<int64_t>(cycle - 1) * sch.period_ns;
    sleep_until_monotonic(deadline_ns);
    const int64_t late_ns = monotonic_ns() - deadline_ns;
    if (sch.measured(cycle)) lateness_us.push_back(us(late_ns));
    if (late_ns >= sch.period_ns) {
      // Woken a whole period late or more: the cycles whose time has passed never happen (a
      // sensor loop does not read twice to catch up). The arm sees them as gaps, i.e. misses.
      const auto behind = static_cast<uint64_t>(late_ns / sch.period_ns);
      for (uint64_t k = cycle; k < cycle + behind; ++k) skipped += sch.measured(k) ? 1U : 0U;
      cycle += behind;
      continue;
    }
    signal.fill(cycle, sample);
    sample.stamp.seq = cycle;
    sample.stamp.stamp_ns = dds_time();
    if (!writer.write(sample)) ++write_failures;
    ++cycle;
  }
  const Spread j = spread_of(lateness_us);
  // Jitter counts every wake-up, also those that came too late to run their cycle.
  std::printf(
      "control-hand rate_hz %.0f wakeups %llu skipped %llu write_failures %llu "
      "jitter_p50_us %.1f jitter_p99_us %.1f jitter_p999_us %.1f jitter_max_us %.1f\n",
      o.rate_hz, static_cast<unsigned long long>(j.n), static_cast<unsigned long long>(skipped),
      static_cast<unsigned long long>(write_failures), j.p50, j.p99, j.p999, j.max);
  return g_stop ? 1 : 0;
}

// ---- executor ---------------------------------------------------------------------------------

// A sub-skill that lasts the whole run: every axis force-controlled to a zero wrench (the hand
// gives way to whatever the fingertips feel), no end condition. The runner does the same
// arithmetic per cycle as for a real press or slide. It starts free: the first reading is the
// grasped object's weight, the tare.
mitori::skill::SkillCommand compliant_hold() {
  mitori::skill::SkillCommand c;
  c.kind = mitori::contact::SubSkill::kMakeContactTranslation;
  c.direction = Eigen::Vector3d(0, 0, -1);
  c.axes.force_controlled.rotation.fill(true);
  c.axes.force_controlled.translation.fill(true);
  c.speed_m_s = 0.01;
  c.timeout_s = 1e9;
  c.starts_free = true;
  return c;
}

// The executor service's own session (what ExecutorNode::tick steps) on each hand sample, and
// the ArmSetpoint it sends, stamped with the hand cycle it answers (the arm's side counts
// cycles by it).
class ExecutorCycle {
 public:
  explicit ExecutorCycle(double period_s) : session_(config(period_s)) {
    const size_t n = session_config_.hand.fingers.size();
    q_.resize(n);  // sized once: the loop only assigns
    w_.resize(n);
    setpoint_.arm_id = 0;
    setpoint_.mode = mitori_control_ARM_CARTESIAN_POSE;
    session_.accept(1, compliant_hold(), executor::Clock::now());
  }

  void see_arm(const ArmState& s) {
    base_T_tcp_ = mitori::bridge::from_idl(s.base_T_tcp);
    have_new_arm_ = true;
  }

  // Null until the session has the arm's first state.
  const ArmSetpoint* step(const HandState& hand, int64_t period_ns) {
    for (size_t i = 0; i < q_.size(); ++i) {
      const auto& f = hand.fingers[i];
      for (size_t j = 0; j < robot::kFingerJoints; ++j) q_[i][j] = f.joint_position_rad[j];
      w_[i] = mitori::bridge::from_idl(f.fingertip_wrench);
    }
    const executor::HandReading reading{q_, w_};
    executor::SessionInputs in;
    in.hand = &reading;
    if (have_new_arm_) in.arm_base_T_tcp = &base_T_tcp_;
    have_new_arm_ = false;
    const executor::SessionOutputs& out = session_.step(in, executor::Clock::now());
    // It should never end; if it does, a new one starts (counted).
    if (!session_.running() && session_.has_arm()) {
      session_.accept(++restarts_ + 1, compliant_hold(), executor::Clock::now());
    }
    if (!out.base_T_tcp_setpoint) return nullptr;
    setpoint_.base_T_tcp = mitori::bridge::to_idl(*out.base_T_tcp_setpoint);
    setpoint_.stamp = hand.stamp;
    setpoint_.valid_until_ns = hand.stamp.stamp_ns + 2 * period_ns;
    return &setpoint_;
  }

  uint64_t restarts() const { return restarts_; }

 private:
  executor::SessionConfig config(double period_s) {
    session_config_.world_p_arm_base_m = kWorldPArmBaseM;
    session_config_.tcp_T_object = mitori::robot::nominal_tcp_T_object(kGraspDepthM);
    session_config_.runner.period_s = period_s;
    // The arm answers every hand cycle: silence this long is the arm gone, as in the service.
    session_config_.arm_lost_after_ms = 60.0;
    return session_config_;
  }

  executor::SessionConfig session_config_;
  executor::Session session_;
  std::vector<robot::FingerJoints> q_;
  std::vector<spatial::Wrench> w_;
  Eigen::Isometry3d base_T_tcp_ = Eigen::Isometry3d::Identity();
  bool have_new_arm_ = false;
  uint64_t restarts_ = 0;
  ArmSetpoint setpoint_{};
};

// Where the newest valid sample of a batch is, by the writer's clock.
template <class T>
std::optional<size_t> newest(const mesh::Samples<T>& batch) {
  std::optional<size_t> best;
  for (size_t i = 0; i < batch.size(); ++i) {
    const auto s = batch[i];
    if (s.valid() && (!best || s.info.source_timestamp >= batch[*best].info.source_timestamp)) best = i;
  }
  return best;
}

// Ends a data-driven role: the last cycle seen, the peer silent for a second after it started
// (or never heard of within 30 s), a stop signal, or far past the planned end.
class EndWatch {
 public:
  explicit EndWatch(const Options& o)
      : started_ns_(monotonic_ns()),
        give_up_ns_(started_ns_ + static_cast<int64_t>((o.warmup_s + o.duration_s + 60) * 1e9)) {}
  void saw(uint64_t seq, uint64_t last_seq) {
    last_data_ns_ = monotonic_ns();
    done_ = done_ || seq >= last_seq;
  }
  bool over() const {
    constexpr int64_t kSilentNs = 1'000'000'000, kNeverNs = 30'000'000'000;
    const int64_t now = monotonic_ns();
    const bool silent = last_data_ns_ == 0 ? now - started_ns_ > kNeverNs : now - last_data_ns_ > kSilentNs;
    return g_stop || done_ || silent || now > give_up_ns_;
  }

 private:
  int64_t started_ns_;
  int64_t give_up_ns_;
  int64_t last_data_ns_ = 0;
  bool done_ = false;
};

int run_executor(const mesh::Participant& pp, const Options& o) {
  const Schedule sch = schedule_of(o);
  mesh::Reader<HandState> hands(pp, "hand_state");
  mesh::Reader<ArmState> arm_states(pp, "arm_state");
  mesh::Writer<ArmSetpoint> setpoints(pp, "arm_setpoint");
  if (!setpoints.wait_for_readers(1, 20s)) {
    std::fprintf(stderr, "executor: no arm within 20 s\n");
    return 1;
  }
  ExecutorCycle cycle(static_cast<double>(sch.period_ns) * 1e-9);
  HandState hand{};
  ArmState arm_state{};
  std::vector<double> hop_us = reserved(sch), work_us = reserved(sch);
  uint64_t cycles = 0, write_failures = 0;
  EndWatch end(o);
  while (!end.over()) {
    {
      auto batch = hands.take(100ms);  // the reader's waitset
      const auto i = newest(batch);
      if (!i) continue;
      hand = batch[*i].data;
    }
    const int64_t taken_ns = dds_time();
    mesh::SampleInfo info{};
    if (arm_states.take_latest_into(arm_state, info)) cycle.see_arm(arm_state);
    const ArmSetpoint* sp = cycle.step(hand, sch.period_ns);
    if (sp && !setpoints.write(*sp)) ++write_failures;
    const int64_t written_ns = dds_time();
    ++cycles;
    if (sch.measured(hand.stamp.seq)) {
      hop_us.push_back(us(taken_ns - hand.stamp.stamp_ns));
      work_us.push_back(us(written_ns - taken_ns));
    }
    end.saw(hand.stamp.seq, sch.last_seq());
  }
  const Spread hop = spread_of(hop_us), work = spread_of(work_us);
  std::printf(
      "control-executor rate_hz %.0f cycles %llu measured %zu write_failures %llu restarts %llu "
      "hop_p50_us %.1f hop_p99_us %.1f hop_max_us %.1f work_p50_us %.1f work_p99_us %.1f work_max_us %.1f\n",
      o.rate_hz, static_cast<unsigned long long>(cycles), hop.n, static_cast<unsigned long long>(write_failures),
      static_cast<unsigned long long>(cycle.restarts()), hop.p50, hop.p99, hop.max, work.p50, work.p99, work.max);
  return cycles > 0 ? 0 : 1;
}

// ---- arm --------------------------------------------------------------------------------------

// The arm service's own session (what ArmNode::tick steps) over the simulated driver, and the
// arm_state sample it publishes from each step.
std::unique_ptr<arm::ArmSession> arm_session(int64_t period_ns) {
  const robot::ArmModel model = robot::ArmModel::pa10(kToolLengthM);
  robot::SetpointTiming timing;
  timing.period_ns = period_ns;
  return arm::simulated_arm_session(model, timing, model.preferred_rad, dds_time());
}

// What became of every measured hand cycle, by seq: applied within one period, applied late,
// rejected by the arm's checks, or never seen (lost, skipped by the hand, or superseded).
class CycleLedger {
 public:
  enum Fate : uint8_t { kNeverSeen, kOnTime, kLate, kRejected };

  explicit CycleLedger(const Schedule& s) : first_seq_(s.warmup_cycles + 1), fates_(s.measured_cycles, kNeverSeen) {}

  void record(uint64_t seq, Fate fate) {
    if (seq >= first_seq_ && seq - first_seq_ < fates_.size()) fates_[seq - first_seq_] = fate;
  }

  struct Summary {
    uint64_t on_time = 0, late = 0, rejected = 0, never_seen = 0;
    uint64_t longest_miss_run = 0, runs_of_3 = 0;  // runs of >= 3 consecutive misses
    uint64_t missed() const { return late + rejected + never_seen; }
  };

  Summary summary() const {
    Summary s;
    uint64_t run = 0;
    auto end_run = [&] {
      if (run >= 3) ++s.runs_of_3;
      run = 0;
    };
    for (const Fate f : fates_) {
      if (f == kOnTime) {
        ++s.on_time;
        end_run();
        continue;
      }
      ++(f == kLate ? s.late : f == kRejected ? s.rejected : s.never_seen);
      s.longest_miss_run = std::max(s.longest_miss_run, ++run);
    }
    end_run();
    return s;
  }

 private:
  uint64_t first_seq_;
  std::vector<Fate> fates_;
};

int run_arm(const mesh::Participant& pp, const Options& o) {
  const Schedule sch = schedule_of(o);
  mesh::Reader<ArmSetpoint> setpoints(pp, "arm_setpoint");
  mesh::Writer<ArmState> states(pp, "arm_state");
  const std::unique_ptr<arm::ArmSession> session = arm_session(sch.period_ns);
  ArmState state{};
  CycleLedger ledger(sch);
  std::vector<double> latency_us = reserved(sch), hop_us = reserved(sch), work_us = reserved(sch);
  ArmSetpoint sp{};
  int64_t sent_ns = 0;
  uint64_t cycles = 0, state_write_failures = 0;
  const auto publish = [&](const arm::ArmStep& step) {
    state.stamp.stamp_ns = dds_time();
    ++state.stamp.seq;
    mitori::bridge::to_idl(step, state);
    if (!states.write(state)) ++state_write_failures;
  };
  EndWatch end(o);
  while (!end.over()) {
    {
      auto batch = setpoints.take(100ms);  // the reader's waitset
      const auto i = newest(batch);
      if (!i) {
        // No setpoint yet (or any more): hold and say where the arm is, as the service does every
        // cycle. The executor's session starts its sub-skill only on the arm's first state.
        publish(session->step(nullptr, dds_time()));
        continue;
      }
      sp = batch[*i].data;
      sent_ns = batch[*i].info.source_timestamp;  // when the executor wrote it
    }
    const int64_t taken_ns = dds_time();
    const arm::Setpoint setpoint = mitori::bridge::from_idl(sp);
    const arm::ArmStep& step = session->step(&setpoint, taken_ns);
    const bool accepted = step.cycle.accepted;
    const int64_t applied_ns = dds_time();
    ++cycles;
    const uint64_t seq = sp.stamp.seq;
    if (sch.measured(seq)) {
      const int64_t latency_ns = applied_ns - sp.stamp.stamp_ns;
      latency_us.push_back(us(latency_ns));
      hop_us.push_back(us(taken_ns - sent_ns));
      work_us.push_back(us(applied_ns - taken_ns));
      ledger.record(seq, !accepted                    ? CycleLedger::kRejected
                         : latency_ns > sch.period_ns ? CycleLedger::kLate
                                                      : CycleLedger::kOnTime);
    }
    publish(step);
    end.saw(seq, sch.last_seq());
  }
  const Spread lat = spread_of(latency_us), hop = spread_of(hop_us), work = spread_of(work_us);
  const CycleLedger::Summary m = ledger.summary();
  std::printf(
      "control-arm rate_hz %.0f period_us %.0f samples %llu applied %llu latency_p50_us %.1f latency_p99_us %.1f "
      "latency_p999_us %.1f latency_max_us %.1f missed %llu never_seen %llu late %llu rejected %llu "
      "longest_miss_run %llu runs3 %llu hop_p50_us %.1f hop_p99_us %.1f hop_max_us %.1f work_p50_us %.1f "
      "work_p99_us %.1f work_max_us %.1f state_write_failures %llu\n",
      o.rate_hz, us(sch.period_ns), static_cast<unsigned long long>(sch.measured_cycles),
      static_cast<unsigned long long>(lat.n), lat.p50, lat.p99, lat.p999, lat.max,
      static_cast<unsigned long long>(m.missed()), static_cast<unsigned long long>(m.never_seen),
      static_cast<unsigned long long>(m.late), static_cast<unsigned long long>(m.rejected),
      static_cast<unsigned long long>(m.longest_miss_run), static_cast<unsigned long long>(m.runs_of_3), hop.p50,
      hop.p99, hop.max, work.p50, work.p99, work.max, static_cast<unsigned long long>(state_write_failures));
  const robot::SetpointGuard& guard = session->controller().guard();
  if (guard.rejected() > 0)
    std::printf("control-arm rejections: %s; last: %s\n", guard.summary().c_str(), session->why().c_str());
  return cycles > 0 ? 0 : 1;
}

// ---- cdr-size ---------------------------------------------------------------------------------

// The serialized size of the hand's sample as it goes on the wire, without the 4-byte
// encapsulation header (ddsperf's `size` counts the same way): a typed writer in one
// participant, a raw (CDR) reader in another.
int run_cdr_size(const mitori::qos::QosConfig& qos, const Options& o) {
  const auto domain = static_cast<dds_domainid_t>(o.domain);
  const mesh::Participant writer_pp(domain, qos), reader_pp(domain, qos);
  mesh::Writer<HandState> writer(writer_pp, "hand_state");
  const auto& policies = qos.profiles.resolve(qos.catalogue.topic("hand_state").profile, mitori::qos::Role::kReader);
  const mesh::Qos reader_qos = mesh::make_qos(policies, mitori::qos::Role::kReader);
  mesh::RawReader reader(reader_pp, std::string(mitori::idl::TopicType<HandState>::type_name()), true, "hand_state",
                         reader_qos);
  const robot::HandModel hand = robot::HandModel::right();
  HandState sample{};
  FingertipSignal(hand, o.rate_hz).fill(1, sample);
  size_t bytes = 0;
  auto take = [&] {
    reader.take([&](std::span<const std::byte> cdr, const mesh::RawSampleInfo& info) {
      if (info.valid_data) bytes = cdr.size();
    });
  };
  // Best effort: write every 10 ms until one arrives (the first ones may go before the match),
  // and look often: the profile's 4 ms lifespan removes a sample not taken by then.
  for (int i = 0; i < 500 && bytes == 0 && !g_stop; ++i) {
    sample.stamp.seq = static_cast<uint64_t>(i + 1);
    sample.stamp.stamp_ns = dds_time();
    static_cast<void>(writer.write(sample));
    for (int j = 0; j < 50 && bytes == 0; ++j) {
      std::this_thread::sleep_for(200us);
      take();
    }
  }
  if (bytes <= 4) {
    std::fprintf(stderr, "cdr-size: no sample received\n");
    return 1;
  }
  std::printf("control-cdr-size topic hand_state bytes %zu\n", bytes - 4);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{
      "The control path hand -> executor -> arm over DDS, one role per process "
      "(bench/control_path_vs_ddsperf.sh runs them)",
      "mitori-bench-control-path"};
  app.set_version_flag("--version", std::string("mitori-bench-control-path ") + mitori::kVersionText);
  app.add_option("--role", o.role,
                 "hand (the fixed-rate source), executor, arm, or cdr-size (print a HandState's size and exit)")
      ->required()
      ->check(CLI::IsMember({"hand", "executor", "arm", "cdr-size"}));
  app.add_option("--rate-hz", o.rate_hz, "hand cycles per second, Hz")
      ->check(CLI::Range(1.0, 10000.0))
      ->capture_default_str();
  app.add_option("--duration", o.duration_s, "measured time, s")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--warmup", o.warmup_s, "time of cycles before measuring, s")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--domain", o.domain, "DDS domain id ($MITORI_DOMAIN is not read)")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.footer(
      "Examples (bench/README.md):\n"
      "  bench/control_path_vs_ddsperf.sh --build build-bench --duration 60 --realtime 80 --cpus 1\n"
      "  mitori-bench-control-path --role cdr-size");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    const auto qos = mitori::qos::QosConfig::load_default();
    if (o.role == "cdr-size") return run_cdr_size(qos, o);
    const mesh::Participant pp(static_cast<dds_domainid_t>(o.domain), qos);
    if (o.role == "hand") return run_hand(pp, o);
    if (o.role == "executor") return run_executor(pp, o);
    return run_arm(pp, o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", o.role.c_str(), e.what());
    return 2;
  }
}
