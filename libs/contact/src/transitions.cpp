#include "mitori/contact/transitions.hpp"

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>

namespace mitori::contact {

const char* to_string(Dof d) {
  switch (d) {
    case Dof::kMaintaining: return "maintaining";
    case Dof::kDetaching: return "detaching";
    case Dof::kConstraining: return "constraining";
    case Dof::kTrueSingularMaintaining: return "true singular maintaining";
    case Dof::kSingularDetaching: return "singular detaching";
    case Dof::kSingularConstraining: return "singular constraining";
  }
  return "?";
}

const char* to_string(SubSkill s) {
  switch (s) {
    case SubSkill::kNone: return "none";
    case SubSkill::kMakeContactTranslation: return "make-contact in translation";
    case SubSkill::kMakeContactRotation: return "make-contact in rotation";
    case SubSkill::kSlideTranslation: return "slide in translation";
    case SubSkill::kSlideRotation: return "slide in rotation";
    case SubSkill::kSingularMaintainingToConstraining: return "singular maintaining to constraining";
    case SubSkill::kSingularDetachingToConstraining: return "singular detaching to constraining";
    case SubSkill::kSingularMaintainingToDetaching: return "singular maintaining to detaching";
    case SubSkill::kDetach: return "detach";
  }
  return "?";
}

namespace {

size_t at(Dof d) { return static_cast<size_t>(d); }

DofKinds kinds(const DofCounts& c, bool singular, int true_singular_maintaining) {
  DofKinds k{};
  if (!singular) {
    k[at(Dof::kMaintaining)] = c.maintaining;
    k[at(Dof::kDetaching)] = c.detaching;
    k[at(Dof::kConstraining)] = c.constraining;
    return k;
  }
  const int ms = std::clamp(true_singular_maintaining, 0, c.maintaining);
  k[at(Dof::kMaintaining)] = c.maintaining - ms;
  k[at(Dof::kTrueSingularMaintaining)] = ms;
  k[at(Dof::kSingularDetaching)] = c.detaching;
  k[at(Dof::kSingularConstraining)] = c.constraining;
  return k;
}

// The possible transitions (Figure 2.15), both ways, in the order changes are paired.
constexpr std::pair<Dof, Dof> kPossible[] = {
    {Dof::kMaintaining, Dof::kDetaching},          {Dof::kMaintaining, Dof::kTrueSingularMaintaining},
    {Dof::kMaintaining, Dof::kSingularDetaching},  {Dof::kTrueSingularMaintaining, Dof::kConstraining},
    {Dof::kSingularDetaching, Dof::kConstraining}, {Dof::kTrueSingularMaintaining, Dof::kDetaching},
    {Dof::kSingularDetaching, Dof::kDetaching},    {Dof::kSingularConstraining, Dof::kConstraining},
    {Dof::kDetaching, Dof::kMaintaining},          {Dof::kTrueSingularMaintaining, Dof::kMaintaining},
    {Dof::kSingularDetaching, Dof::kMaintaining},  {Dof::kConstraining, Dof::kTrueSingularMaintaining},
    {Dof::kConstraining, Dof::kSingularDetaching}, {Dof::kDetaching, Dof::kTrueSingularMaintaining},
    {Dof::kDetaching, Dof::kSingularDetaching},    {Dof::kConstraining, Dof::kSingularConstraining},
};

struct Key {
  ContactType type;
  int grasped;
  int environment;
  Eigen::Vector3d point;
  Eigen::Vector3d normal;

  bool same(const Key& o) const {
    if (type != o.type) return false;
    if (grasped >= 0 && environment >= 0 && o.grasped >= 0 && o.environment >= 0)
      return grasped == o.grasped && environment == o.environment;
    return (point - o.point).norm() < 1e-6 && (normal - o.normal).norm() < 1e-6;
  }
};

Key key_of(const DetectedContact& c) {
  return {c.element.type, c.grasped_feature, c.environment_feature, c.element.point, c.element.normal};
}

std::vector<Key> keys(const ContactRelation& r) {
  std::vector<Key> out;
  for (const auto& c : r.contacts) {
    const Key k = key_of(c);
    if (std::none_of(out.begin(), out.end(), [&](const Key& x) { return x.same(k); })) out.push_back(k);
  }
  return out;
}

bool contains(const std::vector<Key>& set, const Key& k) {
  return std::any_of(set.begin(), set.end(), [&](const Key& x) { return x.same(k); });
}

// The translation constraint of an element: its row's translation part.
Eigen::Vector3d constraint_normal(const ContactElement& e) {
  return e.type == ContactType::kFaceVertex ? Eigen::Vector3d(-e.normal) : e.normal;
}

int rank_of(const std::vector<Eigen::Vector3d>& normals) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(normals.size()), 3);
  for (size_t i = 0; i < normals.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = normals[i].transpose();
  return numerical_rank(m);
}

// Eqs. 5.3-5.5: a direction keeping the current contacts, or, when they leave more than a
// line free, the one toward the new contacts.
Eigen::Vector3d translation_direction(const std::vector<Eigen::Vector3d>& current,
                                      const std::vector<Eigen::Vector3d>& added) {
  const int r = rank_of(current);
  if (r >= 3) return Eigen::Vector3d::Zero();
  if (r == 2) {
    Eigen::Vector3d into = Eigen::Vector3d::Zero();
    for (const auto& n : added) into += n;
    for (size_t i = 0; i < current.size(); ++i)
      for (size_t j = i + 1; j < current.size(); ++j) {
        const Eigen::Vector3d c = current[i].cross(current[j]);
        if (c.norm() <= 1e-6) continue;
        // Along the line, toward the new contacts (against their constraint normals).
        return c.dot(into) > 0 ? Eigen::Vector3d(-c.normalized()) : Eigen::Vector3d(c.normalized());
      }
    return Eigen::Vector3d::Zero();
  }
  // Type 1 new normals: independent of the current ones.
  std::vector<Eigen::Vector3d> all = current;
  for (const auto& n : added) {
    all.push_back(n);
    if (rank_of(all) == r) {
      all.pop_back();
      continue;
    }
    if (r == 0) return -n.normalized();  // toward the new contact
    const Eigen::Vector3d& n1 = current.front().norm() > 0 ? current.front() : current.back();
    const Eigen::Vector3d along = n - n1.normalized().dot(n) * n1.normalized();
    if (rank_of(all) == 2 && along.norm() > 1e-9) return -along.normalized();
    break;
  }
  return Eigen::Vector3d::Zero();
}

// The part of v in the null space of the normals (the directions that keep every contact).
Eigen::Vector3d free_part(const std::vector<Eigen::Vector3d>& normals, const Eigen::Vector3d& v) {
  if (normals.empty()) return v;
  Eigen::MatrixXd m(static_cast<Eigen::Index>(normals.size()), 3);
  for (size_t i = 0; i < normals.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = normals[i].transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m, Eigen::ComputeFullV);
  const int r = numerical_rank(m);
  const Eigen::MatrixXd basis = svd.matrixV().rightCols(3 - r);
  return basis * (basis.transpose() * v);
}

void rotation_axis(const ContactRelation& before, const std::optional<DemonstratedMotion>& motion, TransitionPlan& p) {
  if (motion) {
    // The relative motion x -> R x + t of the demonstration: its axis, and the point on the
    // axis closest to the origin, (I - R) c = t projected off the axis (least squares).
    const Eigen::Isometry3d rel = motion->world_T_after * motion->world_T_before.inverse();
    const Eigen::AngleAxisd aa(rel.linear());
    if (std::abs(aa.angle()) > 1e-9) {
      p.rotation_axis = aa.axis();
      const Eigen::Matrix3d m = Eigen::Matrix3d::Identity() - rel.linear();
      const Eigen::Vector3d t = rel.translation() - aa.axis().dot(rel.translation()) * aa.axis();
      p.axis_point_m = m.completeOrthogonalDecomposition().solve(t);
      return;
    }
  }
  std::vector<ContactElement> regular;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& c : before.contacts) {
    if (c.singular_group >= 0) continue;
    regular.push_back(c.element);
    centroid += c.element.point;
  }
  const Eigen::MatrixXd axes = both_way_axes(regular);
  if (axes.cols() != 1) return;  // no single axis: the contacts alone do not decide it
  p.rotation_axis = axes.col(0).normalized();
  p.axis_point_m = regular.empty() ? centroid : Eigen::Vector3d(centroid / static_cast<double>(regular.size()));
}

}  // namespace

StateDofs state_dofs(const RelationAnalysis& a) {
  StateDofs s;
  const int ms_t = a.true_singular_maintaining_translation;
  const int ms_r = a.true_singular_maintaining_motion - a.true_singular_maintaining_translation;
  s.translation = kinds(a.dofs.translation, a.singular, ms_t);
  s.rotation = kinds(a.dofs.rotation, a.singular, ms_r);
  return s;
}

std::vector<DofChange> dof_changes(const DofKinds& before, const DofKinds& after) {
  DofKinds lost{};
  DofKinds gained{};
  for (size_t i = 0; i < kDofKinds; ++i) {
    lost[i] = std::max(0, before[i] - after[i]);
    gained[i] = std::max(0, after[i] - before[i]);
  }
  std::vector<DofChange> out;
  for (const auto& [from, to] : kPossible) {
    const int k = std::min(lost[at(from)], gained[at(to)]);
    if (k == 0) continue;
    out.push_back({from, to, k});
    lost[at(from)] -= k;
    gained[at(to)] -= k;
  }
  return out;
}

SubSkill sub_skill_for(const std::vector<DofChange>& changes, bool rotation) {
  for (const auto& c : changes) {
    if (c.from == Dof::kMaintaining && (c.to == Dof::kDetaching || c.to == Dof::kSingularDetaching))
      return rotation ? SubSkill::kMakeContactRotation : SubSkill::kMakeContactTranslation;
    if (c.from == Dof::kMaintaining && c.to == Dof::kTrueSingularMaintaining)
      return rotation ? SubSkill::kSlideRotation : SubSkill::kSlideTranslation;
    if (c.from == Dof::kTrueSingularMaintaining && c.to == Dof::kConstraining)
      return SubSkill::kSingularMaintainingToConstraining;
    if (c.from == Dof::kSingularDetaching && c.to == Dof::kConstraining)
      return SubSkill::kSingularDetachingToConstraining;
    if (c.from == Dof::kTrueSingularMaintaining && c.to == Dof::kDetaching)
      return SubSkill::kSingularMaintainingToDetaching;
    if (c.from == Dof::kDetaching && c.to == Dof::kMaintaining) return SubSkill::kDetach;
  }
  return SubSkill::kNone;
}

bool transition_possible(const ContactRelation& a_rel, const ContactRelation& b_rel) {
  auto a = keys(a_rel);
  auto b = keys(b_rel);
  if (a.size() == b.size()) return false;  // Propositions 1 and 2
  if (a.size() > b.size()) std::swap(a, b);
  return std::all_of(a.begin(), a.end(), [&](const Key& k) { return contains(b, k); });
}

TransitionPlan plan_transition(const ContactRelation& before, const RelationAnalysis& before_dofs,
                               const ContactRelation& after, const RelationAnalysis& after_dofs,
                               const std::optional<DemonstratedMotion>& motion) {
  TransitionPlan p;
  std::optional<Eigen::Vector3d> displacement_m;
  if (motion) displacement_m = motion->world_T_after.translation() - motion->world_T_before.translation();
  p.possible = transition_possible(before, after);
  const StateDofs b = state_dofs(before_dofs);
  const StateDofs a = state_dofs(after_dofs);
  p.translation_changes = dof_changes(b.translation, a.translation);
  p.rotation_changes = dof_changes(b.rotation, a.rotation);
  p.translation_skill = sub_skill_for(p.translation_changes, false);
  p.rotation_skill = sub_skill_for(p.rotation_changes, true);
  p.sub_skill = p.translation_skill != SubSkill::kNone ? p.translation_skill : p.rotation_skill;

  // Class 2 sub-skills move along what the new state leaves free (its contacts decide the
  // line); class 1 along what the current contacts leave free, toward the new ones.
  const bool class2 = p.translation_skill == SubSkill::kSingularMaintainingToConstraining ||
                      p.translation_skill == SubSkill::kSingularDetachingToConstraining ||
                      p.translation_skill == SubSkill::kSingularMaintainingToDetaching;
  const auto before_keys = keys(before);
  std::vector<Eigen::Vector3d> current;
  std::vector<Eigen::Vector3d> added;
  for (const auto& c : before.contacts)
    if (c.singular_group < 0) current.push_back(constraint_normal(c.element));
  for (const auto& c : after.contacts) {
    const Key k = key_of(c);
    if (!contains(before_keys, k)) added.push_back(constraint_normal(c.element));
  }
  if (class2) {
    current.clear();
    for (const auto& c : after.contacts) current.push_back(constraint_normal(c.element));
    added.clear();
  }
  if (p.translation_skill == SubSkill::kDetach) {
    // Away from the contacts that end, keeping the ones that stay: the removed constraint
    // normals (or the demonstrated displacement) within the directions the kept ones leave.
    const auto after_keys = keys(after);
    std::vector<Eigen::Vector3d> kept;
    Eigen::Vector3d away = Eigen::Vector3d::Zero();
    for (const auto& c : before.contacts) {
      const Key k = key_of(c);
      if (contains(after_keys, k)) {
        kept.push_back(constraint_normal(c.element));
      } else {
        away += constraint_normal(c.element);
      }
    }
    const Eigen::Vector3d d = free_part(kept, displacement_m ? *displacement_m : away);
    if (d.norm() > 1e-9) p.direction = d.normalized();
  } else if (p.translation_skill != SubSkill::kNone) {
    p.direction = translation_direction(current, added);
    if (displacement_m) {
      // The demonstration shows the way: its displacement, within the directions the
      // contacts leave free (5.3), is the motion; the formula's line only needs its sign.
      const Eigen::Vector3d free = free_part(current, *displacement_m);
      if (free.norm() > 1e-9 * std::max(1.0, displacement_m->norm()) &&
          (p.direction.isZero() || rank_of(current) < 2)) {
        p.direction = free.normalized();
      } else if (p.direction.dot(*displacement_m) < 0) {
        p.direction = -p.direction;
      }
    }
  }
  const bool rotation_skill =
      p.rotation_skill == SubSkill::kMakeContactRotation || p.rotation_skill == SubSkill::kSlideRotation;
  if (rotation_skill) rotation_axis(before, motion, p);
  return p;
}

}  // namespace mitori::contact
