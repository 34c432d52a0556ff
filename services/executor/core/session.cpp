#include "mitori/executor/session.hpp"

#include <algorithm>
#include <cstdio>

namespace mitori::executor {

namespace {

double ms_between(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

}  // namespace

Session::Session(SessionConfig config) : config_(std::move(config)) {
  finger_q_.resize(config_.hand.fingers.size());  // sized once: a cycle does not allocate
  finger_w_.resize(config_.hand.fingers.size());
}

skill::Status Session::accept(uint64_t id, skill::SkillCommand command, Clock::time_point now) {
  queue_.push_back({id, std::move(command), now});
  return {id, skill::State::kAccepted, 0, {}, {}};
}

void Session::report(uint64_t id, skill::State state, std::string reason, double progress,
                     const spatial::Wrench& measured) {
  out_.statuses.push_back({id, state, progress, measured, std::move(reason)});
}

void Session::measure() {
  if (!have_arm_) return;
  Measurement& m = measurement_.emplace();
  const Eigen::Isometry3d world_T_tcp = Eigen::Translation3d(config_.world_p_arm_base_m) * base_T_tcp_;
  m.task_T_tcp = config_.world_T_task.inverse() * world_T_tcp;
  if (have_hand_) m.contact_wrench = (on_fingers_ - tare_).rotated(m.task_T_tcp.linear());
}

void Session::finish(bool ok, std::string reason) {
  last_outcome_ = reason;
  last_elapsed_s_ = running_->elapsed_s();
  last_peak_force_n_ = running_->peak_force_n();
  out_.notes.push_back({ok ? Note::kInfo : Note::kWarn,
                        "sub-skill " + std::to_string(running_id_) + (ok ? " succeeded: " : " failed: ") + reason});
  ++(ok ? succeeded_ : failed_);
}

const SessionOutputs& Session::step(const SessionInputs& in, Clock::time_point now) {
  out_.base_T_tcp_setpoint.reset();
  out_.statuses.clear();
  out_.notes.clear();
  if (in.arm_base_T_tcp) {
    base_T_tcp_ = *in.arm_base_T_tcp;
    have_arm_ = true;
    arm_seen_ = now;
  }
  if (in.hand) {
    const size_t n = std::min({finger_q_.size(), in.hand->q_rad.size(), in.hand->fingertip_wrench.size()});
    std::copy_n(in.hand->q_rad.begin(), n, finger_q_.begin());
    std::copy_n(in.hand->fingertip_wrench.begin(), n, finger_w_.begin());
    on_fingers_ = robot::sum_fingertips(config_.hand, finger_q_, finger_w_);
    have_hand_ = true;
  }
  measure();
  auto& m = measurement_;
  if (!running_) {
    if (queue_.empty()) return out_;
    // Services started together discover each other in some hundred milliseconds.
    if (!m && ms_between(queue_.front().accepted, now) <= config_.first_arm_state_ms) return out_;
    Pending next = std::move(queue_.front());
    queue_.pop_front();
    if (!m) {
      const std::string why = "no arm state: is the arm service running?";
      report(next.id, skill::State::kFailed, why);
      out_.notes.push_back({Note::kWarn, "sub-skill " + std::to_string(next.id) + " failed: no arm state within " +
                                             std::to_string(static_cast<int>(config_.first_arm_state_ms)) +
                                             " ms of the command"});
      last_outcome_ = why;
      ++failed_;
      return out_;
    }
    if (next.command.starts_free && have_hand_) {
      // Touching nothing, the fingertips feel the object's weight alone: that is the tare.
      tare_ = on_fingers_;
      tared_ = true;
      m->contact_wrench = spatial::Wrench::zero();
    }
    running_.emplace(std::move(next.command), config_.runner, config_.tcp_T_object);
    running_->start(*m);
    running_id_ = next.id;
    report(running_id_, skill::State::kRunning, "", 0, m->contact_wrench);
    progress_reported_ = now;
  }
  const double silent_ms = ms_between(arm_seen_, now);
  if (silent_ms > config_.arm_lost_after_ms) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "arm lost: no arm_state for %.0f ms (3 liveliness leases)", silent_ms);
    report(running_id_, skill::State::kFailed, buf, 0, m->contact_wrench);
    finish(false, buf);
    running_.reset();
    return out_;
  }
  const CycleOutput cycle = running_->cycle(*m);
  out_.base_T_tcp_setpoint =
      Eigen::Translation3d(-config_.world_p_arm_base_m) * config_.world_T_task * cycle.task_T_tcp_setpoint;
  if (cycle.outcome == Outcome::kRunning) {
    if (ms_between(progress_reported_, now) >= config_.progress_every_ms) {
      report(running_id_, skill::State::kRunning, "", cycle.progress, m->contact_wrench);
      progress_reported_ = now;
    }
    return out_;
  }
  const bool ok = cycle.outcome == Outcome::kSucceeded;
  report(running_id_, ok ? skill::State::kSucceeded : skill::State::kFailed, running_->reason(), cycle.progress,
         m->contact_wrench);
  finish(ok, running_->reason());
  running_.reset();
  return out_;
}

std::string Session::summary() const {
  std::string s = std::to_string(succeeded_) + " succeeded, " + std::to_string(failed_) + " failed; " +
                  (running_ ? "running " + std::to_string(running_id_) : std::string("idle")) +
                  "; last: " + last_outcome_;
  if (!have_hand_)
    s += "; no hand state (forces read as zero)";
  else if (!tared_)
    s += "; not tared yet (no sub-skill started free)";
  return s;
}

}  // namespace mitori::executor
