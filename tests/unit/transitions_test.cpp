// Transitions and sub-skills (thesis 2.7-2.9, 3.5.2, 5.3), down to the peg-in-hole of the
// thesis built from the shipped models and real poses.
#include <gtest/gtest.h>

#include "mitori/contact/transitions.hpp"

namespace mitori::contact {
namespace {

using V = Eigen::Vector3d;

DofKinds k(std::initializer_list<std::pair<Dof, int>> entries) {
  DofKinds out{};
  for (const auto& [d, n] : entries) out[static_cast<size_t>(d)] = n;
  return out;
}

TEST(DofTransitions, EachPossibleTransitionGivesItsSubSkill) {
  using D = Dof;
  struct Case {
    DofKinds before, after;
    SubSkill translation;
  };
  const Case cases[] = {
      // class 1
      {k({{D::kMaintaining, 3}}), k({{D::kMaintaining, 2}, {D::kDetaching, 1}}), SubSkill::kMakeContactTranslation},
      {k({{D::kMaintaining, 2}, {D::kDetaching, 1}}),
       k({{D::kMaintaining, 1}, {D::kTrueSingularMaintaining, 1}, {D::kSingularDetaching, 1}}),
       SubSkill::kSlideTranslation},
      {k({{D::kMaintaining, 3}}), k({{D::kMaintaining, 2}, {D::kSingularDetaching, 1}}),
       SubSkill::kMakeContactTranslation},
      // class 2
      {k({{D::kTrueSingularMaintaining, 1}, {D::kMaintaining, 2}}), k({{D::kConstraining, 1}, {D::kMaintaining, 2}}),
       SubSkill::kSingularMaintainingToConstraining},
      {k({{D::kSingularDetaching, 1}, {D::kMaintaining, 2}}), k({{D::kConstraining, 1}, {D::kMaintaining, 2}}),
       SubSkill::kSingularDetachingToConstraining},
      {k({{D::kTrueSingularMaintaining, 1}, {D::kMaintaining, 2}}), k({{D::kDetaching, 1}, {D::kMaintaining, 2}}),
       SubSkill::kSingularMaintainingToDetaching},
      // the reverse of make-contact: leaving a contact
      {k({{D::kMaintaining, 2}, {D::kDetaching, 1}}), k({{D::kMaintaining, 3}}), SubSkill::kDetach},
      // nothing changed
      {k({{D::kMaintaining, 3}}), k({{D::kMaintaining, 3}}), SubSkill::kNone},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(sub_skill_for(dof_changes(c.before, c.after), false), c.translation);
  }
  // The same change in rotation names the rotation sub-skill.
  EXPECT_EQ(sub_skill_for(dof_changes(k({{D::kMaintaining, 3}}), k({{D::kMaintaining, 2}, {D::kDetaching, 1}})), true),
            SubSkill::kMakeContactRotation);
}

TEST(DofTransitions, ImpossibleDirectChangesAreNotPaired) {
  // Maintaining straight to constraining is not one of the eight transitions (Figure 2.14).
  const auto changes = dof_changes(k({{Dof::kMaintaining, 3}}), k({{Dof::kMaintaining, 2}, {Dof::kConstraining, 1}}));
  EXPECT_TRUE(changes.empty());
  EXPECT_EQ(sub_skill_for(changes, false), SubSkill::kNone);
}

ContactRelation relation(std::initializer_list<std::pair<int, int>> features) {
  ContactRelation r;
  for (const auto& [g, e] : features) {
    DetectedContact c;
    c.grasped_feature = g;
    c.environment_feature = e;
    r.contacts.push_back(c);
  }
  return r;
}

TEST(FastTransitionTest, SubsetsAreConnectedAndEverythingElseIsNot) {
  EXPECT_TRUE(transition_possible(relation({}), relation({{0, 1}})));
  EXPECT_TRUE(transition_possible(relation({{0, 1}, {2, 1}}), relation({{0, 1}})));  // A, B swapped
  EXPECT_FALSE(transition_possible(relation({{0, 1}}), relation({{2, 1}})));         // same size
  EXPECT_FALSE(transition_possible(relation({{0, 1}, {2, 1}}), relation({{0, 1}, {2, 1}})));
  EXPECT_FALSE(transition_possible(relation({{0, 1}, {3, 1}}), relation({{0, 1}, {2, 1}, {4, 4}})));
}

// ---- The thesis's peg-in-hole, from the shipped models ------------------------------------

struct State {
  const char* name;
  V peg_position;
};

TEST(PegInHoleTask, TheDemonstrationYieldsTheThesisSubSkills) {
  const auto peg = Polyhedron::load(std::string(MITORI_MODELS_DIR) + "/peg.off");
  const auto block = Polyhedron::load(std::string(MITORI_MODELS_DIR) + "/block.off");
  // The block somewhere on the table, turned; the peg's poses are given in the block's frame.
  Eigen::Isometry3d world_T_block = Eigen::Isometry3d::Identity();
  world_T_block.linear() = Eigen::AngleAxisd(0.4, V::UnitZ()).toRotationMatrix();
  world_T_block.translation() = V(0.6, -0.1, 0.75);
  const State states[] = {
      {"free", V(0.032, 0, 0.12)},
      {"on the top face", V(0.032, 0, 0.06)},
      {"slid to the hole's rim", V(0.025, 0, 0.06)},  // its end over the hole, held by the rim
      {"entering the hole", V(0, 0, 0.04)},
      {"at the bottom", V(0, 0, 0.02)},
  };
  std::vector<ContactRelation> relations;
  std::vector<RelationAnalysis> analyses;
  std::vector<Eigen::Isometry3d> poses;
  for (const auto& s : states) {
    Eigen::Isometry3d block_T_peg = Eigen::Isometry3d::Identity();
    block_T_peg.translation() = s.peg_position;
    relations.push_back(detect_contacts(peg, world_T_block * block_T_peg, block, world_T_block, 1e-4));
    analyses.push_back(analyze_relation(relations.back()));
    poses.push_back(world_T_block * block_T_peg);
  }
  EXPECT_TRUE(analyses[2].singular) << "a convex corner on the convex rim";
  for (size_t i : {0u, 1u, 3u, 4u}) EXPECT_FALSE(analyses[i].singular) << states[i].name;

  struct Expected {
    bool possible;
    SubSkill skill;
    V direction_in_block;
  };
  const Expected expected[] = {
      {true, SubSkill::kMakeContactTranslation, V(0, 0, -1)},  // put it down
      {true, SubSkill::kSlideTranslation, V(-1, 0, 0)},        // slide toward the hole
      // Not a direct transition: the peg passes through the aligned state at the hole's mouth.
      {false, SubSkill::kSingularMaintainingToConstraining, V(0, 0, -1)},  // insert
      {true, SubSkill::kMakeContactTranslation, V(0, 0, -1)},              // push to the bottom
  };
  for (size_t i = 0; i + 1 < relations.size(); ++i) {
    const auto plan = plan_transition(relations[i], analyses[i], relations[i + 1], analyses[i + 1],
                                      DemonstratedMotion{poses[i], poses[i + 1]});
    SCOPED_TRACE(std::string(states[i].name) + " -> " + states[i + 1].name);
    EXPECT_EQ(plan.possible, expected[i].possible);
    EXPECT_EQ(plan.sub_skill, expected[i].skill) << to_string(plan.sub_skill);
    const V want = world_T_block.linear() * expected[i].direction_in_block;
    EXPECT_NEAR((plan.direction - want).norm(), 0.0, 1e-9) << plan.direction.transpose();
  }
}

DetectedContact vertex_face(int vertex, int face, const V& p, const V& n) {
  DetectedContact c;
  c.element.point = p;
  c.element.normal = n;
  c.grasped_feature = vertex;
  c.environment_feature = face;
  return c;
}

TEST(TranslationDirection, DetachMovesAwayFromTheContactThatEnds) {
  // A block on the floor (face 0) with one corner against a wall (face 1, normal +x), pulled
  // away from the wall along the floor.
  ContactRelation before;
  before.contacts = {vertex_face(0, 0, V(0.1, 0, 0), V::UnitZ()), vertex_face(1, 0, V(0.1, 0.2, 0), V::UnitZ()),
                     vertex_face(0, 1, V(0.1, 0, 0), V::UnitX())};
  ContactRelation after;
  after.contacts = {before.contacts[0], before.contacts[1]};
  const auto plan = plan_transition(before, analyze_relation(before), after, analyze_relation(after));
  EXPECT_TRUE(plan.possible);
  EXPECT_EQ(plan.sub_skill, SubSkill::kDetach);
  EXPECT_NEAR((plan.direction - V::UnitX()).norm(), 0.0, 1e-9) << plan.direction.transpose();
}

TEST(TranslationDirection, WithoutADemonstrationALineIsFollowedTowardTheNewContact) {
  // Sliding in a groove (floor and a wall, the line along y) until the block meets an end
  // wall whose normal is -y: the direction is +y, into the new contact.
  ContactRelation before;
  before.contacts = {vertex_face(0, 0, V(0, 0, 0), V::UnitZ()), vertex_face(1, 0, V(0.1, 0, 0), V::UnitZ()),
                     vertex_face(2, 0, V(0, 0.1, 0), V::UnitZ()), vertex_face(0, 1, V(0, 0, 0), V::UnitX()),
                     vertex_face(2, 1, V(0, 0.1, 0), V::UnitX())};
  ContactRelation after = before;
  after.contacts.push_back(vertex_face(2, 2, V(0, 0.1, 0), -V::UnitY()));
  const auto plan = plan_transition(before, analyze_relation(before), after, analyze_relation(after));
  EXPECT_EQ(plan.sub_skill, SubSkill::kMakeContactTranslation);
  EXPECT_NEAR((plan.direction - V::UnitY()).norm(), 0.0, 1e-9) << plan.direction.transpose();
}

TEST(RotationSubSkills, TheAxisComesFromTheDemonstrationOrTheContacts) {
  // A bar on a table with one end against a wall, turned about the vertical axis through its
  // contact point until its side meets the wall: make-contact in rotation.
  auto vf = [](const V& p, const V& n) {
    DetectedContact c;
    c.element.point = p;
    c.element.normal = n;
    c.element.type = ContactType::kVertexFace;
    return c;
  };
  ContactRelation before;  // one vertex on the table
  before.contacts = {vf(V(0.1, 0.2, 0), V::UnitZ())};
  ContactRelation after = before;  // and one more vertex on the table
  after.contacts.push_back(vf(V(0.3, 0.2, 0), V::UnitZ()));
  const auto a = analyze_relation(before);
  const auto b = analyze_relation(after);
  const auto no_poses = plan_transition(before, a, after, b);
  EXPECT_EQ(no_poses.rotation_skill, SubSkill::kMakeContactRotation);
  // With one contact every axis turns both ways: the contacts alone do not fix one.
  EXPECT_TRUE(no_poses.rotation_axis.isZero());
  // The demonstration turned the bar by 0.3 rad about the line x = 0.1, y = 0.2 along y.
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  start.translation() = V(0.5, 0.5, 0.5);
  Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
  turn.translate(V(0.1, 0.2, 0)).rotate(Eigen::AngleAxisd(0.3, V::UnitY())).translate(-V(0.1, 0.2, 0));
  const auto with_poses = plan_transition(before, a, after, b, DemonstratedMotion{start, turn * start});
  EXPECT_NEAR(std::abs(with_poses.rotation_axis.dot(V::UnitY())), 1.0, 1e-9);
  // The point found is on the demonstrated axis.
  const V offset = with_poses.axis_point_m - V(0.1, 0.2, 0);
  EXPECT_NEAR((offset - offset.dot(V::UnitY()) * V::UnitY()).norm(), 0.0, 1e-9);
}

}  // namespace
}  // namespace mitori::contact
