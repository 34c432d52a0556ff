// The contact-state sequence filter (thesis 3.5) on per-frame relations of the thesis's
// peg-in-hole, with flicker and impossible jumps mixed in as vision noise would.
#include <gtest/gtest.h>

#include "mitori/contact/detection.hpp"
#include "mitori/task_recognition/transition_filter.hpp"

namespace mitori::task_recognition {
namespace {

using contact::ContactRelation;
using contact::Polyhedron;
using V = Eigen::Vector3d;

ContactRelation relation_at(const V& peg_in_block) {
  static const Polyhedron peg = Polyhedron::load(std::string(MITORI_MODELS_DIR) + "/peg.off");
  static const Polyhedron block = Polyhedron::load(std::string(MITORI_MODELS_DIR) + "/holed_block.off");
  Eigen::Isometry3d block_T_peg = Eigen::Isometry3d::Identity();
  block_T_peg.translation() = peg_in_block;
  return contact::detect_contacts(peg, block_T_peg, block, Eigen::Isometry3d::Identity(), 1e-4);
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
