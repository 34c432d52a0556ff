// Task recognition's session without DDS: the poses of one frame are paired whatever their
// order, a pose without its partner costs one frame and no memory, bad input is rejected with
// its reason, each new state comes out once with the frame it began in, and the task model
// comes at the demonstration's end (its event, or an idle spell) and again only when something
// changed or its publication failed.
#include <gtest/gtest.h>

#include "mitori/task_recognition/session.hpp"
#include "support/peg_in_hole.hpp"

namespace mitori::task_recognition {
namespace {

using namespace std::chrono_literals;
using V = Eigen::Vector3d;
using testing::pose;

class TaskRecognitionSession : public ::testing::Test {
 protected:
  TaskRecognitionSession() : session_(testing::peg_model(), testing::block_model(), config()) {}

  static SessionConfig config() {
    SessionConfig c;
    c.end_after_idle_s = 3.0;
    return c;
  }

  // The block's pose then the peg's, of frame `seq`, 33 ms apart; what the second step gave.
  const SessionOutputs& frame(const Eigen::Isometry3d& block_T_peg, bool peg_first = false) {
    ++seq_;
    now_ += 33ms;
    const PoseInput block{"holed_block", seq_, stamp(), block_, 0.0002};
    const PoseInput peg{"peg", seq_, stamp(), block_ * block_T_peg, 0.0003};
    session_.step({.pose = peg_first ? &peg : &block}, now_);
    return session_.step({.pose = peg_first ? &block : &peg}, now_);
  }
  int64_t stamp() const { return static_cast<int64_t>(seq_) * 33'000'000; }
  // Free above the block, then at the hole's bottom: two states.
  void demonstrate() {
    for (int i = 0; i < 10; ++i) frame(pose(V(0.032, 0, 0.12)));
    for (int i = 0; i < 10; ++i) frame(at_bottom_, i % 2 == 0);
    ASSERT_EQ(session_.state_count(), 2u);
  }

  Eigen::Isometry3d block_ = pose(V(0.4, 0.1, 0.0), V(0, 0, 0.3));
  Eigen::Isometry3d at_bottom_ = pose(V(0, 0, 0.02));
  Session session_;
  uint64_t seq_ = 100;
  Clock::time_point now_{};
};

TEST_F(TaskRecognitionSession, EachNewStateComesOnceWithTheFrameItBeganIn) {
  std::vector<NewState> states;
  for (int i = 0; i < 10; ++i)
    for (const auto& s : frame(pose(V(0.032, 0, 0.12))).states) states.push_back(s);
  const uint64_t bottom_from = seq_ + 1;
  for (int i = 0; i < 10; ++i)
    for (const auto& s : frame(at_bottom_, i % 2 == 0).states) states.push_back(s);
  ASSERT_EQ(states.size(), 2u);
  EXPECT_EQ(states[0].index, 0u);
  EXPECT_EQ(states[0].began_seq, 101u);
  EXPECT_EQ(states[0].began_stamp_ns, 101 * 33'000'000LL);
  EXPECT_TRUE(states[0].state.relation.contacts.empty());
  EXPECT_EQ(states[1].index, 1u);
  EXPECT_EQ(states[1].began_seq, bottom_from);
  EXPECT_EQ(states[1].began_stamp_ns, static_cast<int64_t>(bottom_from) * 33'000'000LL);
  EXPECT_FALSE(states[1].state.relation.contacts.empty());
  EXPECT_EQ(session_.pairs(), 20u);
}

TEST_F(TaskRecognitionSession, BadPosesAreRejectedWithTheirReasonAndNeverPaired) {
  const PoseInput stranger{"screwdriver", 1, 0, block_, 0.0};
  auto out = session_.step({.pose = &stranger}, now_);
  ASSERT_TRUE(out.rejected);
  EXPECT_EQ(*out.rejected, "unknown object id 'screwdriver'");
  const PoseInput negative{"holed_block", 5, 0, block_, -0.001};
  out = session_.step({.pose = &negative}, now_);
  ASSERT_TRUE(out.rejected);
  EXPECT_EQ(*out.rejected, "holed_block seq 5 has fit error -0.001000");
  const PoseInput peg{"peg", 5, 0, block_ * at_bottom_, 0.0};
  out = session_.step({.pose = &peg}, now_);
  EXPECT_FALSE(out.rejected);
  EXPECT_EQ(session_.pairs(), 0u) << "the block's pose of frame 5 was rejected: no pair";
}

TEST_F(TaskRecognitionSession, APoseWithoutItsPartnerCostsOneFrameAndNoMemory) {
  // Grasped poses alone, thousands of frames: at most max_pending wait, none pair.
  for (uint64_t s = 0; s < 5000; ++s) {
    const PoseInput peg{"peg", s, 0, block_ * at_bottom_, 0.0};
    session_.step({.pose = &peg}, now_);
  }
  EXPECT_EQ(session_.pairs(), 0u);
  // A frame completed later pairs, and the older halves it passed are dropped, not paired.
  seq_ = 6000;
  frame(at_bottom_);
  EXPECT_EQ(session_.pairs(), 1u);
  const PoseInput late_block{"holed_block", 4999, 0, block_, 0.0};
  session_.step({.pose = &late_block}, now_);
  EXPECT_EQ(session_.pairs(), 1u) << "frame 4999's peg was dropped when frame 6001 completed";
  // A half older than the pair timeout is dropped too.
  const PoseInput peg{"peg", 7000, 0, block_ * at_bottom_, 0.0};
  session_.step({.pose = &peg}, now_);
  const PoseInput block{"holed_block", 7000, 0, block_, 0.0};
  session_.step({.pose = &block}, now_ + 3s);
  EXPECT_EQ(session_.pairs(), 1u);
}

TEST_F(TaskRecognitionSession, TheEndedEventGivesTheModelInTheBlocksFrameWithWhereTheBlockStood) {
  demonstrate();
  const EventInput ended{EventInput::kEnded, "demo-7"};
  const auto& out = session_.step({.event = &ended}, now_);
  ASSERT_TRUE(out.model);
  EXPECT_EQ(out.model->why, "demonstration demo-7 ended");
  EXPECT_EQ(out.model->model.states.size(), 2u);
  EXPECT_EQ(out.model->model.transitions.size(), 1u);
  EXPECT_TRUE(out.model->world_T_environment.isApprox(block_));
  ASSERT_FALSE(out.notes.empty());
  EXPECT_EQ(out.notes.front().text, "demonstration demo-7 ended: task model peg_in_hole with 2 states");
}

TEST_F(TaskRecognitionSession, AnIdleSpellEndsTheDemonstrationOnceEvenWhenItsModelWasNotPublished) {
  demonstrate();
  EXPECT_FALSE(session_.step({}, now_ + 2900ms).model) << "not idle long enough";
  const auto& out = session_.step({}, now_ + 3s);
  ASSERT_TRUE(out.model);
  EXPECT_EQ(out.model->why, "no object poses for 3.0 s");
  session_.model_written(false);
  EXPECT_FALSE(session_.step({}, now_ + 10s).model) << "once per idle spell, not every tick";
}

TEST_F(TaskRecognitionSession, AModelWhosePublicationFailedAtTheEndIsGivenAgainWhenIdle) {
  demonstrate();
  const EventInput ended{EventInput::kEnded, "demo"};
  ASSERT_TRUE(session_.step({.event = &ended}, now_).model);
  session_.model_written(false);
  EXPECT_TRUE(session_.step({}, now_ + 3s).model);
  session_.model_written(true);
  EXPECT_FALSE(session_.step({}, now_ + 6s).model);
}

TEST_F(TaskRecognitionSession, APublishedModelIsNotRepeatedUntilANewStateComes) {
  demonstrate();
  const EventInput ended{EventInput::kEnded, "demo"};
  ASSERT_TRUE(session_.step({.event = &ended}, now_).model);
  session_.model_written(true);
  EXPECT_FALSE(session_.step({}, now_ + 5s).model);
}

TEST_F(TaskRecognitionSession, StartedDropsWhatCameBeforeAndAnEndWithOneStateGivesNoModel) {
  demonstrate();
  const EventInput started{EventInput::kStarted, "demo-2"};
  auto out = session_.step({.event = &started}, now_);
  ASSERT_EQ(out.notes.size(), 1u);
  EXPECT_EQ(out.notes[0].text, "demonstration demo-2 started: 2 earlier state(s) dropped");
  EXPECT_EQ(session_.state_count(), 0u);
  for (int i = 0; i < 10; ++i) frame(at_bottom_);
  ASSERT_EQ(session_.state_count(), 1u);
  const EventInput ended{EventInput::kEnded, "demo-2"};
  out = session_.step({.event = &ended}, now_);
  EXPECT_FALSE(out.model) << "a model without a transition would replace the latched one";
  ASSERT_EQ(out.notes.size(), 1u);
  EXPECT_EQ(out.notes[0].level, Note::kWarn);
  EXPECT_EQ(out.notes[0].text, "demonstration demo-2 ended with 1 contact state(s): no task model");
  EXPECT_FALSE(session_.step({}, now_ + 10s).model) << "one state: no idle end either";
}

}  // namespace
}  // namespace mitori::task_recognition
