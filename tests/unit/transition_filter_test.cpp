// The contact-state sequence filter (thesis 3.5) on per-frame relations of the thesis's
// peg-in-hole, with flicker and impossible jumps mixed in as vision noise would.
#include <gtest/gtest.h>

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

struct FrameRun {
  const ContactRelation* relation;
  int frames;
};

TEST(TransitionFilter, FlickerAndImpossibleJumpsDoNotBecomeStates) {
  const ContactRelation free = relation_at(V(0.032, 0, 0.12));
  const ContactRelation top = relation_at(V(0.032, 0, 0.06));
  const ContactRelation rim = relation_at(V(0.025, 0, 0.06));
  const ContactRelation entering = relation_at(V(0, 0, 0.04));
  const ContactRelation bottom = relation_at(V(0, 0, 0.02));
  TransitionFilter filter({3, 10});
  const FrameRun runs[] = {
      {&free, 5},     {&top, 1},       // a one-frame touch: flicker
      {&free, 2},     {&top, 6},       // the peg put down
      {&bottom, 2},                    // two frames of nonsense: impossible and too short
      {&top, 3},      {&rim, 5},       // slid to the rim
      {&entering, 12},                 // the aligned state at the mouth was too short to see
      {&bottom, 5},
  };
  for (const auto& r : runs)
    for (int i = 0; i < r.frames; ++i) filter.add(*r.relation);

  const auto& states = filter.states();
  ASSERT_EQ(states.size(), 5u);
  const ContactRelation* expected[] = {&free, &top, &rim, &entering, &bottom};
  for (size_t i = 0; i < states.size(); ++i)
    EXPECT_EQ(TransitionFilter::signature(states[i].relation), TransitionFilter::signature(*expected[i])) << i;
  EXPECT_FALSE(states[1].after_impossible);
  EXPECT_FALSE(states[2].after_impossible);
  EXPECT_TRUE(states[3].after_impossible) << "rim -> entering skips the aligned state";
  EXPECT_FALSE(states[4].after_impossible);
  EXPECT_EQ(states[1].first_frame, 8u);  // the run of six that started at frame 8
  EXPECT_EQ(filter.counts().frames, 41u);
  EXPECT_EQ(filter.counts().flicker_rejected, 2u);
  EXPECT_GE(filter.counts().impossible_rejected, 2u);
}

TEST(TaskModel, TheFilteredDemonstrationGivesTheThesisSubSkills) {
  const V positions[] = {V(0.032, 0, 0.12), V(0.032, 0, 0.06), V(0.025, 0, 0.06), V(0, 0, 0.04), V(0, 0, 0.02)};
  TransitionFilter filter;
  std::vector<Eigen::Isometry3d> poses;
  for (const auto& p : positions)
    for (int i = 0; i < 12; ++i)
      if (filter.add(relation_at(p))) poses.push_back(at(p));
  const TaskModel model = build_task_model(filter.states(), poses);
  ASSERT_EQ(model.states.size(), 5u);
  ASSERT_EQ(model.transitions.size(), 4u);
  using contact::SubSkill;
  const SubSkill expected[] = {SubSkill::kMakeContactTranslation, SubSkill::kSlideTranslation,
                               SubSkill::kSingularMaintainingToConstraining, SubSkill::kMakeContactTranslation};
  const V directions[] = {V(0, 0, -1), V(-1, 0, 0), V(0, 0, -1), V(0, 0, -1)};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(model.transitions[i].plan.sub_skill, expected[i]) << i << ": " << contact::to_string(model.transitions[i].plan.sub_skill);
    EXPECT_NEAR((model.transitions[i].plan.direction - directions[i]).norm(), 0.0, 1e-9) << i;
  }
  EXPECT_TRUE(model.states[2].analysis.singular);
  EXPECT_THROW(build_task_model(filter.states(), {}), std::invalid_argument);
}

TEST(TransitionFilter, WithoutOverrideAnImpossibleStateIsNeverTaken) {
  const ContactRelation top = relation_at(V(0.032, 0, 0.06));
  const ContactRelation bottom = relation_at(V(0, 0, 0.02));
  TransitionFilter filter({3, 0});
  for (int i = 0; i < 4; ++i) filter.add(top);
  for (int i = 0; i < 50; ++i) EXPECT_FALSE(filter.add(bottom).has_value());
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

}  // namespace
}  // namespace mitori::task_recognition
