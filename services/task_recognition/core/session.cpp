#include "mitori/task_recognition/session.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mitori/contact/transitions.hpp"

namespace mitori::task_recognition {

namespace {

constexpr size_t kMaxRmsHistory = 1000;

std::string text(const Eigen::Vector3d& v) {
  char buf[80];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f)", v.x(), v.y(), v.z());
  return buf;
}

std::string text(const contact::DofCounts& d) {
  return std::to_string(d.maintaining) + "/" + std::to_string(d.detaching) + "/" + std::to_string(d.constraining);
}

}  // namespace

Session::Session(const contact::Polyhedron& grasped, const contact::Polyhedron& environment, SessionConfig config)
    : config_(std::move(config)), recognizer_(grasped, environment, config_.recognizer) {}

const SessionOutputs& Session::step(const SessionInputs& in, Clock::time_point now) {
  out_ = {};
  if (in.pose != nullptr) on_pose(*in.pose, now);
  if (in.event != nullptr) on_event(*in.event);
  if (config_.end_after_idle_s > 0 && !model_current_ && last_pair_ && state_count() >= 2 &&
      std::chrono::duration<double>(now - *last_pair_).count() >= config_.end_after_idle_s) {
    char why[64];
    std::snprintf(why, sizeof why, "no object poses for %.1f s", config_.end_after_idle_s);
    give_model(why, true);
  }
  return out_;
}

void Session::on_pose(const PoseInput& p, Clock::time_point now) {
  const bool grasped = p.object_id == config_.grasped_object;
  if (!grasped && p.object_id != config_.environment_object) {
    out_.rejected = "unknown object id '" + p.object_id + "'";
    return;
  }
  if (!std::isfinite(p.fit_error_m) || p.fit_error_m < 0) {
    out_.rejected = p.object_id + " seq " + std::to_string(p.seq) + " has fit error " + std::to_string(p.fit_error_m);
    return;
  }
  std::erase_if(pending_, [&](const auto& e) { return now - e.second.arrived > config_.pair_timeout; });
  auto [it, inserted] = pending_.try_emplace(p.seq);
  if (inserted) it->second.arrived = now;
  (grasped ? it->second.grasped : it->second.environment) = p.world_T_object;
  it->second.stamp_ns = p.stamp_ns;
  if (it->second.grasped && it->second.environment) {
    const uint64_t seq = it->first;
    const PendingPair pair = it->second;
    pending_.erase(pending_.begin(), std::next(it));  // older frames will never complete
    on_pair(seq, pair, now);
  } else if (pending_.size() > config_.max_pending) {
    pending_.erase(pending_.begin());
  }
}

void Session::on_pair(uint64_t seq, const PendingPair& pair, Clock::time_point now) {
  ++pairs_;
  world_T_environment_ = *pair.environment;
  last_pair_ = now;
  recent_stamps_.emplace_back(seq, pair.stamp_ns);
  if (recent_stamps_.size() > config_.max_pending) recent_stamps_.pop_front();
  RecognizedFrame frame;
  try {
    frame = recognizer_.add(*pair.grasped, *pair.environment, seq);
  } catch (const std::exception& e) {
    out_.failed = true;
    out_.notes.push_back({Note::kWarn, "frame seq " + std::to_string(seq) + ": " + e.what()});
    return;
  }
  if (!frame.measured.contacts.empty()) {
    rms_before_m_.push_back(frame.correction.rms_before_m);
    if (rms_before_m_.size() > kMaxRmsHistory) rms_before_m_.pop_front();
  }
  const size_t first_index = state_count() - frame.new_states.size();
  for (size_t i = 0; i < frame.new_states.size(); ++i) {
    NewState n;
    n.index = first_index + i;
    n.state = frame.new_states[i];
    n.analysis = contact::analyze_relation(n.state.relation);
    n.began_seq = frame.new_states_began[i];
    const auto stamp = std::find_if(recent_stamps_.begin(), recent_stamps_.end(),
                                    [&](const auto& r) { return r.first == n.began_seq; });
    n.began_stamp_ns = stamp != recent_stamps_.end() ? stamp->second : recent_stamps_.back().second;
    model_current_ = false;
    const auto& dofs = n.analysis.dofs;
    out_.notes.push_back(
        {Note::kInfo, "state " + std::to_string(n.index) + " from frame seq " + std::to_string(n.began_seq) + ": " +
                          std::to_string(n.state.relation.contacts.size()) + " contacts" +
                          (n.analysis.singular ? ", singular" : "") +
                          (n.state.implied ? ", implied (not seen: the common contacts of its neighbours)" : "") +
                          ", translation m/d/c " + text(dofs.translation) + ", rotation " + text(dofs.rotation) +
                          ", motion " + text(dofs.motion)});
    out_.states.push_back(std::move(n));
  }
}

void Session::on_event(const EventInput& e) {
  if (e.kind == EventInput::kStarted) {
    out_.notes.push_back({Note::kInfo, "demonstration " + e.demonstration_id +
                                           " started: " + std::to_string(state_count()) + " earlier state(s) dropped"});
    reset();
  } else {
    give_model("demonstration " + e.demonstration_id + " ended", false);
  }
}

void Session::give_model(std::string why, bool idle) {
  if (state_count() < 2) {  // would replace a latched model with one that has no transition
    out_.notes.push_back(
        {Note::kWarn, why + " with " + std::to_string(state_count()) + " contact state(s): no task model"});
    return;
  }
  ModelOutput m{recognizer_.model(), world_T_environment_, std::move(why)};
  out_.notes.push_back({Note::kInfo, m.why + ": task model " + config_.task_id + " with " +
                                         std::to_string(m.model.states.size()) + " states"});
  for (const auto& t : m.model.transitions) {
    const auto& p = t.plan;
    out_.notes.push_back(
        {Note::kInfo,
         "  " + std::to_string(t.from_state) + " -> " + std::to_string(t.to_state) + ": " +
             contact::to_string(p.sub_skill) + ", direction " + text(p.direction) +
             (p.rotation_axis.isZero() ? "" : ", axis " + text(p.rotation_axis) + " through " + text(p.axis_point_m))});
  }
  out_.model = std::move(m);
  if (idle) model_current_ = true;  // also when it fails: once per idle spell, not every tick
}

void Session::model_written(bool ok) {
  if (ok) model_current_ = true;
}

void Session::reset() {
  recognizer_.reset();
  recent_stamps_.clear();
  pending_.clear();
  last_pair_.reset();
  model_current_ = false;
}

std::string Session::correction_summary() const {
  if (rms_before_m_.empty()) return "no contacts yet";
  std::vector<double> sorted(rms_before_m_.begin(), rms_before_m_.end());
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  char buf[96];
  std::snprintf(buf, sizeof buf, "correction rms %.2f mm last, %.2f mm median", rms_before_m_.back() * 1e3,
                sorted[sorted.size() / 2] * 1e3);
  return buf;
}

}  // namespace mitori::task_recognition
