#include "mitori/world/truth.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mitori::world {

namespace {

contact::ContactRelation to_world(contact::ContactRelation relation, const Eigen::Isometry3d& world_T_block) {
  const Eigen::Matrix3d r = world_T_block.linear();
  for (auto& c : relation.contacts) {
    c.element.point = world_T_block * c.element.point;
    c.element.normal = r * c.element.normal;
    c.element.edge_grasped = r * c.element.edge_grasped;
    c.element.edge_environment = r * c.element.edge_environment;
  }
  return relation;
}

// Leaves out the runs shorter than `min_dwell_s` and joins the neighbours that then meet in the
// same state. The first frame of a run counts for a whole frame period, so that a state seen in
// one frame lasts 1 / rate, not 0.
std::vector<ContactRun> without_passages(std::vector<ContactRun> runs, double frame_rate_hz, double min_dwell_s) {
  if (runs.size() < 2) return runs;
  std::vector<ContactRun> kept;
  for (auto& run : runs) {
    if (static_cast<double>(run.frames) / frame_rate_hz < min_dwell_s) continue;
    if (!kept.empty() && kept.back().key == run.key) {
      kept.back().last_s = run.last_s;
      kept.back().frames += run.frames;
      continue;
    }
    kept.push_back(std::move(run));
  }
  // A demonstration too short for any state to last stands as it is (nothing was moved out).
  return kept.empty() ? std::move(runs) : kept;
}

}  // namespace

ContactKey contact_key(const contact::ContactRelation& relation) {
  ContactKey key;
  key.reserve(relation.contacts.size());
  for (const auto& c : relation.contacts)
    key.emplace_back(static_cast<int>(c.element.type), c.grasped_feature, c.environment_feature, c.singular_group >= 0);
  std::sort(key.begin(), key.end());
  return key;
}

std::string dof_signature(const ContactRun& run) { return dof_signature(run.dofs, run.analysis.singular); }

std::string dof_signature(const contact::StateDofs& dofs, bool singular) {
  static constexpr const char* kNames[] = {"m", "d", "c", "tsm", "sd", "sc"};
  auto part = [](const contact::DofKinds& kinds) {
    std::string out;
    for (size_t i = 0; i < contact::kDofKinds; ++i) {
      if (kinds[i] == 0) continue;
      if (!out.empty()) out += ' ';
      out += kNames[i] + std::to_string(kinds[i]);
    }
    return out;
  };
  std::string out = "T " + part(dofs.translation) + " | R " + part(dofs.rotation);
  if (singular) out += " singular";
  return out;
}

double truth_tolerance_m(const PairGeometry& geometry) { return kContactToleranceM + geometry.play_m; }

std::vector<ContactRun> truth_contact_sequence(const Demonstration& demonstration, const PegInHoleModels& models,
                                               double frame_rate_hz, double tolerance_m, double min_dwell_s) {
  if (tolerance_m == 0) tolerance_m = truth_tolerance_m(models.geometry);
  if (!(frame_rate_hz > 0) || !std::isfinite(frame_rate_hz))
    throw std::invalid_argument("truth_contact_sequence: frame rate " + std::to_string(frame_rate_hz) +
                                " Hz must be finite and > 0");
  if (!(tolerance_m > 0) || !std::isfinite(tolerance_m))
    throw std::invalid_argument("truth_contact_sequence: tolerance " + std::to_string(tolerance_m) +
                                " m must be finite and > 0");
  if (!(min_dwell_s >= 0) || !std::isfinite(min_dwell_s))
    throw std::invalid_argument("truth_contact_sequence: dwell " + std::to_string(min_dwell_s) +
                                " s must be finite and >= 0");
  std::vector<ContactRun> runs;
  const auto frames = static_cast<size_t>(std::floor(demonstration.duration_s() * frame_rate_hz)) + 1;
  for (size_t k = 0; k < frames; ++k) {
    const double t = static_cast<double>(k) / frame_rate_hz;
    const Sample s = demonstration.at(t);
    // Detected in the block's frame: the relation depends on the relative pose only, and
    // there it does not depend on where the block stands (see truth.hpp).
    auto relation =
        contact::detect_contacts(models.peg, s.block_T_peg, models.block, Eigen::Isometry3d::Identity(), tolerance_m);
    auto key = contact_key(relation);
    if (!runs.empty() && runs.back().key == key) {
      runs.back().last_s = t;
      ++runs.back().frames;
      continue;
    }
    ContactRun run;
    run.key = std::move(key);
    run.analysis = contact::analyze_relation(relation);
    run.dofs = contact::state_dofs(run.analysis);
    run.relation = to_world(std::move(relation), s.world_T_block);
    run.first_s = run.last_s = t;
    run.frames = 1;
    run.phase = s.phase;
    runs.push_back(std::move(run));
  }
  return without_passages(std::move(runs), frame_rate_hz, min_dwell_s);
}

}  // namespace mitori::world
