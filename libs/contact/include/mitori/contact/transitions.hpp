// Transitions between contact states and the sub-skills that achieve them (thesis 2.7-2.9,
// 3.5.2, 5.3).
//
// A state's DOFs, per component (translation, rotation), are counted in six kinds. A
// non-singular state has maintaining / detaching / constraining; a singular one has, from the
// analysis without its singular contacts (2.19), singular detaching and singular constraining,
// and its singular maintaining DOFs split into the true singular maintaining ones (2.21: the
// object cannot move in them keeping the relation) and the rest, which still maintain.
// Of the 15 pairs of kinds, 8 are possible transitions (Figure 2.15): the 3 among the singular
// kinds and the 4 from (non-singular) maintaining or detaching straight to constraining are
// not. A transition's DOF changes are paired in that order and give the sub-skill:
//   maintaining -> detaching or singular detaching    make-contact     (class 1)
//   maintaining -> true singular maintaining          slide            (class 1, corrected rule)
//   true singular maintaining -> constraining         class 2
//   singular detaching -> constraining                class 2
//   true singular maintaining -> detaching            class 2
//   detaching -> maintaining                          detach (the reverse of make-contact)
#pragma once

#include <Eigen/Core>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "mitori/contact/detection.hpp"

namespace mitori::contact {

enum class Dof {
  kMaintaining,
  kDetaching,
  kConstraining,
  kTrueSingularMaintaining,
  kSingularDetaching,
  kSingularConstraining,
};
inline constexpr size_t kDofKinds = 6;
using DofKinds = std::array<int, kDofKinds>;

const char* to_string(Dof d);

enum class SubSkill {
  kNone,
  kMakeContactTranslation,
  kMakeContactRotation,
  kSlideTranslation,
  kSlideRotation,
  kSingularMaintainingToConstraining,
  kSingularDetachingToConstraining,
  kSingularMaintainingToDetaching,
  kDetach,
};

const char* to_string(SubSkill s);

struct StateDofs {
  DofKinds translation{};
  DofKinds rotation{};
};

StateDofs state_dofs(const RelationAnalysis& a);

struct DofChange {
  Dof from;
  Dof to;
  int count;
  bool operator==(const DofChange&) const = default;
};

// The DOF changes of one component, paired in the order of the possible transitions.
std::vector<DofChange> dof_changes(const DofKinds& before, const DofKinds& after);

// The sub-skill the changes of one component call for (2.9), or kNone.
SubSkill sub_skill_for(const std::vector<DofChange>& changes, bool rotation);

// The fast algorithm of 3.5.2 (Propositions 1-3): a direct transition needs one relation's
// elements to be a proper subset of the other's. Elements are the same when their type and
// features match (or, without features, their point and normal within 1e-6).
bool transition_possible(const ContactRelation& a, const ContactRelation& b);

struct TransitionPlan {
  bool possible = false;
  std::vector<DofChange> translation_changes;
  std::vector<DofChange> rotation_changes;
  SubSkill translation_skill = SubSkill::kNone;
  SubSkill rotation_skill = SubSkill::kNone;
  SubSkill sub_skill = SubSkill::kNone;  // the translation one if any, else the rotation one
  // The translation direction (eqs. 5.3-5.5), unit, or zero when nothing decides it. With
  // the demonstrated displacement known, the direction is that displacement within the
  // directions the current contacts leave free (the thesis's line, when the contacts fix one,
  // only takes its sign from it); without it, the formula's direction points into the new
  // contacts.
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  // For a rotation sub-skill (5.4): the rotation axis (unit) and a point on it, or zero.
  // From the demonstrated rotation when the poses are known, else the single both-ways axis
  // of the current contacts through their centroid (the contact point for one contact, 5.4.1).
  Eigen::Vector3d rotation_axis = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_point_m = Eigen::Vector3d::Zero();
};

// The grasped object's poses in the two states of a demonstration.
struct DemonstratedMotion {
  Eigen::Isometry3d world_T_before;
  Eigen::Isometry3d world_T_after;
};

// Plans the transition from `before` to `after`, using the demonstrated motion when known.
TransitionPlan plan_transition(const ContactRelation& before, const RelationAnalysis& before_dofs,
                               const ContactRelation& after, const RelationAnalysis& after_dofs,
                               const std::optional<DemonstratedMotion>& motion = std::nullopt);

}  // namespace mitori::contact
