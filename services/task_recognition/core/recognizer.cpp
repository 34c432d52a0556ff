#include "mitori/task_recognition/recognizer.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "mitori/contact/motion_dofs.hpp"
#include "mitori/contact/solid.hpp"
#include "mitori/parts/pair_geometry.hpp"

namespace mitori::task_recognition {

namespace {

// Every element of `first` (by type and features) is also in `exact`.
bool keeps_all(const contact::ContactRelation& first, const contact::ContactRelation& exact) {
  std::set<std::tuple<int, int, int>> found;
  for (const auto& c : exact.contacts)
    found.emplace(static_cast<int>(c.element.type), c.grasped_feature, c.environment_feature);
  return std::all_of(first.contacts.begin(), first.contacts.end(), [&](const contact::DetectedContact& c) {
    return found.count({static_cast<int>(c.element.type), c.grasped_feature, c.environment_feature}) > 0;
  });
}

// A face-vertex element's normal is the grasped object's face normal at the corrected pose:
// where that face lies on a face of the environment object (a face-face contact, the peg's side
// on the hole's wall), vision leaves it off parallel by tenths of a degree (the correction
// cannot remove it where the contacts are singular: a corner on an edge fixes one of its two
// faces), and the DOF analysis, which decides at 1e-9, then finds the sliding direction
// constrained. Normals that close to an environment face's are that face's, as in the ideal
// state they stand for.
void snap_face_normals(contact::ContactRelation& relation, const contact::Polyhedron& environment, double angle_rad) {
  const double cos_limit = std::cos(angle_rad);
  for (auto& c : relation.contacts) {
    if (c.element.type != contact::ContactType::kFaceVertex) continue;
    for (const auto& face : environment.faces)
      if (-face.normal.dot(c.element.normal) >= cos_limit) {
        c.element.normal = -face.normal;
        break;
      }
  }
}

}  // namespace

Recognizer::Recognizer(const contact::Polyhedron& grasped, const contact::Polyhedron& environment,
                       RecognizerOptions options)
    : grasped_(grasped),
      environment_(environment),
      options_(options),
      play_m_(parts::fit_play_m(grasped, environment)),
      filter_(options.filter),
      grasped_symmetries_(contact::symmetries(grasped)),
      environment_symmetries_(contact::symmetries(environment)) {}

void Recognizer::reset() {
  filter_ = TransitionFilter(options_.filter);
  recent_.clear();
  state_poses_.clear();
  environment_reference_.reset();
  grasped_reference_.reset();
}

RecognizedFrame Recognizer::add(const Eigen::Isometry3d& world_T_grasped, const Eigen::Isometry3d& world_T_environment,
                                uint64_t seq) {
  // Everything in the environment object's frame: the relation depends on the relative pose
  // only, and there the environment's faces are where its model has them, so faces that
  // coincide at a zero-clearance fit coincide exactly rather than to the rounding of a turned
  // world frame (which turns maintaining DOFs into constraining ones in the analysis).
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  // A symmetric part looks the same in several poses and perception may report another of
  // them after losing it (the square peg turned end for end, the block a quarter): the same
  // contacts, numbered otherwise, which the filter would take for another state. Each pose is
  // taken as the one alike nearest where it was when the frames last showed the state; free,
  // as held to go in along the environment's z (its hole opens upward).
  const Eigen::Isometry3d world_T_env =
      environment_reference_
          ? contact::nearest_alike(world_T_environment, environment_symmetries_, *environment_reference_)
          : world_T_environment;
  Eigen::Isometry3d env_T_grasped = world_T_env.inverse() * world_T_grasped;
  // While the part touches nothing there is no numbering to keep, and a wrong pose of the
  // approach (the hand taken for the part) must not decide which way up it is ever after.
  const bool touching = !filter_.states().empty() && !filter_.states().back().relation.contacts.empty();
  env_T_grasped = grasped_reference_ && touching
                      ? contact::nearest_alike(env_T_grasped, grasped_symmetries_, *grasped_reference_)
                      : contact::upright_alike(env_T_grasped, grasped_symmetries_, Eigen::Vector3d::UnitZ());
  RecognizedFrame out;
  out.measured =
      contact::detect_contacts(grasped_, env_T_grasped, environment_, identity, options_.contact_tolerance_m + play_m_);
  // Detection within a tolerance also pairs edges that are parallel or nearly so (the peg's
  // bottom edge lying along the rim's, a fraction of a millimetre above it): such an element
  // has no well-defined contact normal, and the vertices at the edge's ends, which detection
  // finds as well, say what it would.
  const double min_sin = std::sin(options_.min_edge_angle_rad);
  const auto degenerate = [min_sin](const contact::DetectedContact& c) {
    if (contact::element_problem(c.element)) return true;
    if (c.element.type != contact::ContactType::kEdgeEdge) return false;
    const auto& a = c.element.edge_grasped;
    const auto& b = c.element.edge_environment;
    return a.cross(b).norm() < min_sin * a.norm() * b.norm();
  };
  std::erase_if(out.measured.contacts, degenerate);
  out.correction = correct_pose(out.measured, grasped_, env_T_grasped, environment_, identity);
  // The corrected pose brings the object's other features to where they touch too (the rim's
  // corners onto the peg's faces, once its lower corners are on the hole's walls): what lies
  // within the growth tolerance there joins the relation, and the pose is corrected again by
  // all of it, until nothing more joins.
  contact::ContactRelation used = out.measured;
  for (int round = 0; round < options_.growth_rounds && !used.contacts.empty(); ++round) {
    auto grown = contact::detect_contacts(grasped_, out.correction.world_T_grasped, environment_, identity,
                                          options_.growth_tolerance_m);
    std::erase_if(grown.contacts, degenerate);
    if (grown.contacts.size() <= used.contacts.size() || !keeps_all(used, grown)) break;
    const auto again = correct_pose(grown, grasped_, out.correction.world_T_grasped, environment_, identity);
    if (!again.converged) break;
    out.correction.world_T_grasped = again.world_T_grasped;
    out.correction.rms_after_m = again.rms_after_m;
    used = std::move(grown);
  }
  out.exact = contact::detect_contacts(grasped_, out.correction.world_T_grasped, environment_, identity,
                                       kExactToleranceM + play_m_);
  std::erase_if(out.exact.contacts, degenerate);
  // A correction that lost an element of the measured relation did not converge onto it: the
  // measured relation is the better guess.
  if (!keeps_all(used, out.exact)) out.exact = used;
  snap_face_normals(out.exact, environment_, options_.snap_angle_rad);
  recent_.push_back({filter_.counts().frames, seq, out.correction.world_T_grasped});
  // The caller gets the corrected pose in the world, as it gave the measured one.
  out.correction.world_T_grasped = world_T_env * out.correction.world_T_grasped;
  const auto keep = static_cast<size_t>(std::max(options_.filter.window, options_.filter.override_window)) + 1;
  while (recent_.size() > keep) recent_.pop_front();
  out.new_states = filter_.add(out.exact);
  if (!grasped_reference_ ||
      TransitionFilter::signature(out.exact) == TransitionFilter::signature(filter_.states().back().relation)) {
    environment_reference_ = world_T_env;
    grasped_reference_ = env_T_grasped;
  }
  for (const auto& state : out.new_states) {
    const auto began = std::find_if(recent_.begin(), recent_.end(),
                                    [&](const Recent& r) { return r.filter_frame == state.first_frame; });
    const Recent& record = began != recent_.end() ? *began : recent_.back();
    state_poses_.push_back(record.environment_T_grasped);
    out.new_states_began.push_back(record.seq);
  }
  return out;
}

TaskModel Recognizer::model() const {
  std::vector<AcceptedState> states;
  std::vector<Eigen::Isometry3d> poses;
  for (const size_t i : without_excursions(filter_.states(), static_cast<uint64_t>(options_.filter.excursion_frames))) {
    states.push_back(filter_.states()[i]);
    poses.push_back(state_poses_[i]);
  }
  return build_task_model(states, poses);
}

}  // namespace mitori::task_recognition
