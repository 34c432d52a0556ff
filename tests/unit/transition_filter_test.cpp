// The contact-state sequence filter (thesis 3.5) on per-frame relations of the thesis's
// peg-in-hole, with flicker and impossible jumps mixed in as vision noise would.
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <utility>

#include "mitori/contact/detection.hpp"
#include "mitori/task_recognition/task_model.hpp"
#include "mitori/task_recognition/transition_filter.hpp"
#include "support/peg_in_hole.hpp"

namespace mitori::task_recognition {
namespace {

using contact::ContactRelation;
using V = Eigen::Vector3d;

Eigen::Isometry3d at(const V& peg_in_block) {
  Eigen::Isometry3d block_T_peg = Eigen::Isometry3d::Identity();
  block_T_peg.translation() = peg_in_block;
  return block_T_peg;
}

ContactRelation relation_at(const V& peg_in_block) {
  return contact::detect_contacts(testing::peg_model(), at(peg_in_block), testing::block_model(),
                                  Eigen::Isometry3d::Identity(), 1e-4);
}

// The thesis's states of the shipped pair: the peg in the air, on the top face, over the rim,
// entering the hole, at its bottom.
struct ThesisStates {
  ContactRelation free, top, rim, entering, bottom;
};
const ThesisStates& thesis_states() {
  static const ThesisStates s{relation_at(V(0.032, 0, 0.12)), relation_at(V(0.032, 0, 0.06)),
                              relation_at(V(0.025, 0, 0.06)), relation_at(V(0, 0, 0.04)), relation_at(V(0, 0, 0.02))};
  return s;
}

struct FrameRun {
  const ContactRelation* relation;
  int frames;
};

TEST(TransitionFilter, FlickerAndImpossibleJumpsDoNotBecomeStates) {
  const auto& [free, top, rim, entering, bottom] = thesis_states();
  TransitionFilter filter({3, 8, 5, 12});
  const FrameRun runs[] = {
      {&free, 5},      {&top, 1},  // a one-frame touch: flicker
      {&free, 4},      {&top, 6},  // the peg put down
      {&bottom, 2},                // two frames of nonsense: impossible and too short
      {&top, 3},       {&rim, 5},  // slid to the rim
      {&bottom, 4},                // four frames the camera made nothing of: the aligned state
      {&entering, 12},             // at the mouth, missed
      {&bottom, 5},
  };
  for (const auto& r : runs)
    for (int i = 0; i < r.frames; ++i) filter.add(*r.relation);

  const auto& states = filter.states();
  ASSERT_EQ(states.size(), 6u);
  const ContactRelation* expected[] = {&free, &top, &rim, &free, &entering, &bottom};
  for (size_t i = 0; i < states.size(); ++i)
    EXPECT_EQ(TransitionFilter::signature(states[i].relation), TransitionFilter::signature(*expected[i])) << i;
  EXPECT_FALSE(states[2].implied);
  EXPECT_TRUE(states[3].implied) << "rim -> entering passes the aligned state the camera missed: free";
  EXPECT_TRUE(states[4].after_impossible);
  EXPECT_FALSE(states[5].after_impossible);
  EXPECT_EQ(states[1].first_frame, 10u);  // the run of six that started at frame 10
  EXPECT_EQ(states[4].first_frame, states[3].first_frame + 1);
  EXPECT_EQ(filter.counts().frames, 47u);
  EXPECT_EQ(filter.counts().flicker_rejected, 2u);
  EXPECT_GE(filter.counts().impossible_rejected, 2u);
}

TEST(TransitionFilter, ABlindDropFromTheRimIntoTheHoleImpliesNoStateBetween) {
  // Slid blind over the hole, the peg drops in the moment it is over it: the rim's state goes
  // straight to the hole's, sharing no element (singular maintaining to constraining).
  const auto& [free, top, rim, entering, bottom] = thesis_states();
  // Part of the rim's elements: one of its corners just outside the tolerance.
  ContactRelation part_of_rim = rim;
  part_of_rim.contacts.pop_back();
  // Straight from one to the other, with three frames between that are neither (as the camera
  // gives while the peg drops), and with two of the rim seen less completely before those.
  for (const auto& [partly, between] : {std::pair{0, 0}, {0, 3}, {2, 3}}) {
    SCOPED_TRACE(std::to_string(partly) + " " + std::to_string(between));
    TransitionFilter filter({3, 8, 5, 12});
    for (const auto& [relation, frames] :
         {std::pair{&free, 5}, {&top, 6}, {&rim, 6}, {&part_of_rim, partly}, {&bottom, between}, {&entering, 10}})
      for (int i = 0; i < frames; ++i) filter.add(*relation);
    const auto& states = filter.states();
    ASSERT_EQ(states.size(), 4u);
    EXPECT_EQ(TransitionFilter::signature(states[3].relation), TransitionFilter::signature(entering));
    EXPECT_TRUE(states[3].after_impossible);
    EXPECT_EQ(states[3].first_frame, static_cast<uint64_t>(17 + partly + between));
  }
}

TEST(TransitionFilter, ElementsThatSwapAtAnInstantWhileThePartStaysInContactImplyNoStateBetween) {
  // Made-up elements: the same two corners on the top face before and after, a third corner on
  // it before and an edge on the rim's edge after (a corner crossing the rim while the peg's
  // bottom lies on the face).
  auto element = [](contact::ContactType type, int grasped, int environment) {
    contact::DetectedContact c;
    c.element.type = type;
    c.grasped_feature = grasped;
    c.environment_feature = environment;
    return c;
  };
  const ContactRelation free;
  ContactRelation on_face, over_the_rim;
  on_face.contacts = {element(contact::ContactType::kVertexFace, 0, 5),
                      element(contact::ContactType::kVertexFace, 1, 5),
                      element(contact::ContactType::kVertexFace, 2, 5)};
  over_the_rim.contacts = {element(contact::ContactType::kVertexFace, 1, 5),
                           element(contact::ContactType::kVertexFace, 2, 5),
                           element(contact::ContactType::kEdgeEdge, 0, 22)};
  TransitionFilter filter;
  for (const auto& [relation, frames] : {std::pair{&free, 5}, {&on_face, 10}, {&over_the_rim, 8}})
    for (int i = 0; i < frames; ++i) filter.add(*relation);
  const auto& states = filter.states();
  ASSERT_EQ(states.size(), 3u);
  EXPECT_EQ(TransitionFilter::signature(states[2].relation), TransitionFilter::signature(over_the_rim));
  EXPECT_TRUE(states[2].after_impossible);
  EXPECT_FALSE(states[1].implied);
}

TEST(TransitionFilter, AVoteOverTheWindowTakesAStateThroughFlicker) {
  const ContactRelation top = relation_at(V(0.032, 0, 0.06));
  const ContactRelation rim = relation_at(V(0.025, 0, 0.06));
  TransitionFilter filter({3, 8, 5, 12});
  for (int i = 0; i < 4; ++i) filter.add(top);
  // The rim seen in three of five frames, never twice in a row: taken at the third, from the
  // first of its votes.
  const ContactRelation* frames[] = {&rim, &top, &rim, &top, &rim};
  std::vector<AcceptedState> added;
  for (const auto* f : frames) added = filter.add(*f);
  ASSERT_EQ(added.size(), 1u);
  EXPECT_EQ(TransitionFilter::signature(added[0].relation), TransitionFilter::signature(rim));
  EXPECT_EQ(added[0].first_frame, 4u);
}

TEST(TransitionFilter, RejectsWindowsItCannotFill) {
  EXPECT_THROW(TransitionFilter({6, 8, 5, 12}), std::invalid_argument);
  EXPECT_THROW(TransitionFilter({3, 13, 5, 12}), std::invalid_argument);
  EXPECT_THROW(TransitionFilter({3, 8, 0, 12}), std::invalid_argument);
  EXPECT_NO_THROW(TransitionFilter({3, 0, 5, 12}));
}

// The thesis's sequence, rim straight into the hole (the filter would put the implied free
// state between them, which the thesis's demonstration did not have).
TEST(TaskModel, TheThesisDemonstrationGivesTheThesisSubSkills) {
  const V positions[] = {V(0.032, 0, 0.12), V(0.032, 0, 0.06), V(0.025, 0, 0.06), V(0, 0, 0.04), V(0, 0, 0.02)};
  std::vector<AcceptedState> states;
  std::vector<Eigen::Isometry3d> poses;
  for (const auto& p : positions) {
    states.push_back({relation_at(p), 12 * states.size(), false, false});
    poses.push_back(at(p));
  }
  const TaskModel model = build_task_model(states, poses);
  ASSERT_EQ(model.states.size(), 5u);
  ASSERT_EQ(model.transitions.size(), 4u);
  using contact::SubSkill;
  const SubSkill expected[] = {SubSkill::kMakeContactTranslation, SubSkill::kSlideTranslation,
                               SubSkill::kSingularMaintainingToConstraining, SubSkill::kMakeContactTranslation};
  const V directions[] = {V(0, 0, -1), V(-1, 0, 0), V(0, 0, -1), V(0, 0, -1)};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(model.transitions[i].plan.sub_skill, expected[i])
        << i << ": " << contact::to_string(model.transitions[i].plan.sub_skill);
    EXPECT_NEAR((model.transitions[i].plan.direction - directions[i]).norm(), 0.0, 1e-9) << i;
  }
  EXPECT_TRUE(model.states[2].analysis.singular);
  EXPECT_THROW(build_task_model(states, {}), std::invalid_argument);
}

TEST(TransitionFilter, WithoutOverrideAnImpossibleStateIsNeverTaken) {
  const ContactRelation top = relation_at(V(0.032, 0, 0.06));
  const ContactRelation bottom = relation_at(V(0, 0, 0.02));
  TransitionFilter filter({3, 0, 5, 12});
  for (int i = 0; i < 4; ++i) filter.add(top);
  for (int i = 0; i < 50; ++i) EXPECT_TRUE(filter.add(bottom).empty());
  ASSERT_EQ(filter.states().size(), 1u);
  EXPECT_EQ(filter.counts().impossible_rejected, 50u);
}

TEST(TransitionFilter, SignatureIgnoresTheOrderOfElements) {
  ContactRelation r = relation_at(V(0, 0, 0.02));
  ASSERT_GT(r.contacts.size(), 2u);
  const std::string before = TransitionFilter::signature(r);
  std::reverse(r.contacts.begin(), r.contacts.end());
  EXPECT_EQ(TransitionFilter::signature(r), before);
  EXPECT_EQ(TransitionFilter::signature(ContactRelation{}), "free");
}

// The hand that lets go pulls the peg's pose off the bottom for a few frames: the states go
// bottom > in the hole > bottom. The task model leaves such a brief return out, not a long one,
// and not a sequence that never comes back.
TEST(TransitionFilter, BriefExcursionsAreLeftOutOfTheTaskModel) {
  const ContactRelation free = relation_at(V(0.032, 0, 0.12));
  const ContactRelation top = relation_at(V(0.032, 0, 0.06));
  const ContactRelation entering = relation_at(V(0, 0, 0.04));
  const ContactRelation bottom = relation_at(V(0, 0, 0.02));
  const auto states = [](std::vector<std::pair<const ContactRelation*, uint64_t>> seq) {
    std::vector<AcceptedState> out;
    for (const auto& [r, frame] : seq) out.push_back({*r, frame, false, false});
    return out;
  };
  using Kept = std::vector<size_t>;
  EXPECT_EQ(without_excursions(states({{&free, 0}, {&entering, 10}, {&bottom, 30}, {&entering, 50}, {&bottom, 53}}), 8),
            (Kept{0, 1, 2}));
  // Two states away and back within the limit: both left out.
  EXPECT_EQ(without_excursions(states({{&free, 0}, {&bottom, 30}, {&entering, 50}, {&top, 52}, {&bottom, 55}}), 8),
            (Kept{0, 1}));
  // Away for longer: kept.
  EXPECT_EQ(without_excursions(states({{&free, 0}, {&bottom, 30}, {&entering, 50}, {&bottom, 58}}), 8),
            (Kept{0, 1, 2, 3}));
  // Never back: kept, however brief.
  EXPECT_EQ(without_excursions(states({{&free, 0}, {&top, 10}, {&entering, 12}, {&bottom, 14}}), 8),
            (Kept{0, 1, 2, 3}));
  // 0: everything kept.
  EXPECT_EQ(without_excursions(states({{&bottom, 0}, {&entering, 1}, {&bottom, 2}}), 0), (Kept{0, 1, 2}));
  EXPECT_THROW(TransitionFilter({3, 8, 5, 12, -1}), std::invalid_argument);
}

// Entering the hole, vision may miss the rim's corners on the peg's faces for a few frames: the
// walls alone allow the same motions. The task model takes it as the one state it is.
TEST(TaskModel, NestedStatesWithTheSameMotionsAreOneState) {
  const ContactRelation free = relation_at(V(0.032, 0, 0.12));
  const ContactRelation entering = relation_at(V(0, 0, 0.04));
  ContactRelation partly_seen = entering;
  // Four of the eight corner-on-face elements, as seen in a scored run (peg face, rim corner).
  std::erase_if(partly_seen.contacts, [](const contact::DetectedContact& c) {
    const std::pair<int, int> missed[] = {{2, 9}, {3, 9}, {4, 10}, {5, 8}};
    return c.element.type == contact::ContactType::kFaceVertex &&
           std::find(std::begin(missed), std::end(missed), std::pair{c.grasped_feature, c.environment_feature}) !=
               std::end(missed);
  });
  ASSERT_LT(partly_seen.contacts.size(), entering.contacts.size());
  const auto a = contact::state_dofs(contact::analyze_relation(partly_seen));
  const auto b = contact::state_dofs(contact::analyze_relation(entering));
  ASSERT_TRUE(a.translation == b.translation && a.rotation == b.rotation);
  const std::vector<AcceptedState> states{
      {free, 0, false, false}, {partly_seen, 10, false, false}, {entering, 14, false, false}};
  const auto model = build_task_model(states, {at(V(0.032, 0, 0.12)), at(V(0, 0, 0.045)), at(V(0, 0, 0.04))});
  ASSERT_EQ(model.states.size(), 2u);
  EXPECT_EQ(TransitionFilter::signature(model.states[1].relation), TransitionFilter::signature(entering));
  EXPECT_EQ(model.states[1].first_frame, 10u);
  ASSERT_EQ(model.transitions.size(), 1u);
}

}  // namespace
}  // namespace mitori::task_recognition
