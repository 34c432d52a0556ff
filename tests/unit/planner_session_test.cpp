// The planner's session without DDS: a task model becomes a plan, sent one command at a time
// once the executor is there, each after the one before succeeded; a failure, a silent
// executor or a model that cannot be planned ends the plan with the reason.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mitori/planner/session.hpp"

namespace mitori::planner {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

// Free above the block, then down onto its top face: the approach and one make-contact.
ModelInput put_down(const std::string& id = "peg_in_hole") {
  ModelInput m;
  m.task_id = id;
  m.first_command_id = 100;
  m.task.states.resize(2);
  m.task.states[0].pose = Eigen::Isometry3d(Eigen::Translation3d(0.03, 0, 0.1));
  m.task.states[1].pose = Eigen::Isometry3d(Eigen::Translation3d(0.03, 0, 0.06));
  contact::DetectedContact c;
  c.element.point = Eigen::Vector3d(0.03, 0, 0.06);
  c.element.normal = Eigen::Vector3d::UnitZ();
  m.task.states[1].relation.contacts.push_back(c);
  m.task.transitions.resize(1);
  m.task.transitions[0].to_state = 1;
  m.task.transitions[0].plan.sub_skill = contact::SubSkill::kMakeContactTranslation;
  m.task.transitions[0].plan.direction = -Eigen::Vector3d::UnitZ();
  return m;
}

class PlannerSession : public ::testing::Test {
 protected:
  const SessionOutputs& step(const ModelInput* model = nullptr, const skill::Status* status = nullptr,
                             bool ready = true, std::chrono::milliseconds dt = 20ms) {
    now_ += dt;
    SessionInputs in;
    in.model = model;
    in.status = status;
    in.executor_ready = ready;
    return session_.step(in, now_);
  }
  const SessionOutputs& report(size_t step_index, skill::State state, const std::string& reason = "") {
    const skill::Status s{session_.command_id(step_index), state, 1.0, {}, reason};
    return step(nullptr, &s);
  }

  Session session_{SessionConfig{}};
  Clock::time_point now_{};
};

TEST_F(PlannerSession, APlanGoesOutOneCommandAtATimeOnceTheExecutorIsThere) {
  const ModelInput model = put_down();
  const SessionOutputs& planned = step(&model, nullptr, false);
  EXPECT_TRUE(planned.plan_ready);
  EXPECT_FALSE(planned.send);
  ASSERT_EQ(session_.steps().size(), 2u);  // to the start, then the make-contact
  EXPECT_TRUE(session_.steps()[0].starts_free);
  EXPECT_EQ(session_.stage(), Stage::kWaitingForExecutor);
  EXPECT_FALSE(step(nullptr, nullptr, false).send);
  EXPECT_EQ(step().send, std::optional<size_t>(0));
  EXPECT_EQ(session_.command_id(0), 100u);
  EXPECT_FALSE(report(0, skill::State::kRunning).send);
  EXPECT_EQ(report(0, skill::State::kSucceeded, "at the demonstrated end").send, std::optional<size_t>(1));
  const SessionOutputs& done = report(1, skill::State::kSucceeded, "counter-force 4.1 N");
  EXPECT_TRUE(done.finished);
  EXPECT_EQ(session_.stage(), Stage::kSucceeded);
  EXPECT_THAT(session_.outcome(), HasSubstr("all 2 sub-skills succeeded"));
}

TEST_F(PlannerSession, AFailedSubSkillEndsThePlanWithItsReason) {
  const ModelInput model = put_down();
  step(&model);
  report(0, skill::State::kSucceeded);
  const SessionOutputs& out = report(1, skill::State::kFailed, "unexpected contact");
  EXPECT_TRUE(out.finished);
  EXPECT_FALSE(out.send);
  EXPECT_EQ(session_.stage(), Stage::kFailed);
  EXPECT_THAT(session_.outcome(), HasSubstr("sub-skill 2/2 (make-contact"));
  EXPECT_THAT(session_.outcome(), HasSubstr("failed: unexpected contact"));
}

TEST_F(PlannerSession, AStatusOfAnotherCommandIsNotTheCurrentOnes) {
  const ModelInput model = put_down();
  step(&model);
  const skill::Status other{7, skill::State::kFailed, 0, {}, "not ours"};
  EXPECT_FALSE(step(nullptr, &other).finished);
  EXPECT_EQ(session_.stage(), Stage::kRunning);
}

TEST_F(PlannerSession, NoFinalStatusLongPastTheTimeoutEndsThePlan) {
  const ModelInput model = put_down();
  step(&model);
  const double limit_s = session_.steps()[0].timeout_s + session_.config().status_grace_s;
  EXPECT_FALSE(
      step(nullptr, nullptr, true, std::chrono::milliseconds(static_cast<int>(limit_s * 1000) - 100)).finished);
  EXPECT_TRUE(step(nullptr, nullptr, true, 200ms).finished);
  EXPECT_THAT(session_.outcome(), HasSubstr("no final status for sub-skill 1/2"));
}

TEST_F(PlannerSession, AModelThatCannotBePlannedEndsItAtOnce) {
  ModelInput model = put_down();
  model.task.states[1].pose.reset();  // the first contact's state has no pose: no start
  const SessionOutputs& out = step(&model);
  EXPECT_TRUE(out.finished);
  EXPECT_FALSE(out.plan_ready);
  EXPECT_THAT(session_.outcome(), HasSubstr("cannot be planned"));
}

TEST_F(PlannerSession, OnlyTheFirstModelOrTheNamedOneIsPlanned) {
  const ModelInput first = put_down("a"), second = put_down("b");
  step(&first);
  const SessionOutputs& out = step(&second);
  EXPECT_FALSE(out.plan_ready);
  ASSERT_FALSE(out.notes.empty());
  EXPECT_THAT(out.notes.back().text, HasSubstr("ignored: a plan is running"));
  SessionConfig named;
  named.task_id = "b";
  Session only_b(named);
  SessionInputs in;
  in.model = &first;
  EXPECT_FALSE(only_b.step(in, now_).plan_ready);
  in.model = &second;
  EXPECT_TRUE(only_b.step(in, now_).plan_ready);
}

}  // namespace
}  // namespace mitori::planner
