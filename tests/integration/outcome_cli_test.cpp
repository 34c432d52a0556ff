// `mitori outcome` against samples published in this process: its exit code is the run's
// verdict (0 the plan succeeded and the peg is at the bottom, 3 the run ended without that,
// 1 nothing came in time) and it says why in words.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "mitori/mesh/mesh.hpp"
#include "outcome.hpp"
#include "support/test_env.hpp"

namespace mitori::tools {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

class OutcomeCli : public ::testing::Test {
 protected:
  OutcomeCli() {
    options_.live.domain = static_cast<int>(testing::test_domain());
    options_.timeout_s = 10;
    options_.settle_s = 0.2;
  }

  mitori_skill_PlanOutcome plan_outcome(bool succeeded) {
    mitori_skill_PlanOutcome o{};
    idl::copy_bounded(o.task_id, "peg_in_hole");
    o.succeeded = succeeded;
    o.step_count = 6;
    o.steps_succeeded = succeeded ? 6 : 3;
    o.has_failed_step = !succeeded;
    o.failed_step = succeeded ? 0 : 3;
    o.failed_kind = mitori_task_SKILL_SLIDE_TRANSLATION;
    o.duration_s = 12.5;
    idl::copy_bounded(o.reason, succeeded ? "all 6 sub-skills succeeded in 12.5 s"
                                          : "sub-skill 4/6 (slide in translation) failed: pushed back 31 N");
    return o;
  }

  mitori_sim_PegPlacement placement(bool at_bottom) {
    mitori_sim_PegPlacement p{};
    idl::copy_bounded(p.world_id, "cell");
    p.header.stamp_ns = dds_time();
    p.grasped = p.held = true;
    p.at_bottom = at_bottom;
    p.height_above_bottom_m = at_bottom ? 0.0002 : 0.012;
    p.off_axis_m = 0.0003;
    p.peak_contact_force_n = 42.0;
    return p;
  }

  // Publishes (latched) before asking, as after a run that has ended.
  int ask(const mitori_skill_PlanOutcome* o, const mitori_sim_PegPlacement* p) {
    std::optional<mesh::Writer<mitori_skill_PlanOutcome>> ow;
    std::optional<mesh::Writer<mitori_sim_PegPlacement>> pw;
    if (o != nullptr) {
      EXPECT_TRUE(ow.emplace(participant_, "plan_outcome").write(*o));
    }
    if (p != nullptr) {
      EXPECT_TRUE(pw.emplace(participant_, "peg_placement").write(*p));
    }
    return outcome(options_, out_, err_);
  }

  mesh::Participant participant_{testing::test_domain(), testing::shipped_qos()};
  OutcomeOptions options_;
  std::ostringstream out_, err_;
};

TEST_F(OutcomeCli, APlanThatSucceededWithThePegAtTheBottomIsASuccess) {
  const auto o = plan_outcome(true);
  const auto p = placement(true);
  EXPECT_EQ(ask(&o, &p), kOutcomeReached) << err_.str();
  EXPECT_THAT(out_.str(), HasSubstr("plan succeeded: all 6 sub-skills succeeded"));
  EXPECT_THAT(out_.str(), HasSubstr("0.2 mm above the hole's bottom, 0.3 mm off its axis"));
  EXPECT_THAT(out_.str(), HasSubstr("(at the bottom)"));
}

TEST_F(OutcomeCli, AFailedStepEndsTheRunWithoutAndSaysWhy) {
  const auto o = plan_outcome(false);
  const auto p = placement(false);
  EXPECT_EQ(ask(&o, &p), kOutcomeMissed) << err_.str();
  EXPECT_THAT(out_.str(), HasSubstr("plan failed: sub-skill 4/6 (slide in translation) failed: pushed back 31 N"));
  EXPECT_THAT(out_.str(), HasSubstr("3 of 6 sub-skills succeeded"));
  EXPECT_THAT(out_.str(), HasSubstr("(not at the bottom)"));
}

TEST_F(OutcomeCli, APlanThatSucceededWithThePegElsewhereIsNotASuccess) {
  const auto o = plan_outcome(true);
  const auto p = placement(false);
  EXPECT_EQ(ask(&o, &p), kOutcomeMissed);
}

TEST_F(OutcomeCli, WithoutAPlacementTheRunIsNotASuccess) {
  const auto o = plan_outcome(true);
  EXPECT_EQ(ask(&o, nullptr), kOutcomeMissed);
  EXPECT_THAT(out_.str(), HasSubstr("no peg_placement on the mesh"));
}

TEST_F(OutcomeCli, NoOutcomeInTimeIsATimeout) {
  options_.timeout_s = 0.5;
  EXPECT_EQ(ask(nullptr, nullptr), kOutcomeTimedOut);
  EXPECT_THAT(err_.str(), HasSubstr("no plan_outcome within 0.5 s (0 writer(s) of plan_outcome on the mesh)"));
}

TEST_F(OutcomeCli, AnotherTasksOutcomeIsNotWaitedFor) {
  options_.timeout_s = 1;
  options_.task_id = "screw_in";
  const auto o = plan_outcome(true);
  const auto p = placement(true);
  EXPECT_EQ(ask(&o, &p), kOutcomeTimedOut);
  EXPECT_THAT(err_.str(), HasSubstr("no plan_outcome of task screw_in within 1 s"));
}

TEST_F(OutcomeCli, TheTaskModelIsPrintedWithItsSubSkills) {
  options_.task_model = true;
  mitori_task_Transition t{};
  t.from_state = 0;
  t.to_state = 1;
  t.sub_skill = mitori_task_SKILL_MAKE_CONTACT_TRANSLATION;
  t.direction = {0, 0, -1};
  mitori_task_TaskModel m{};
  idl::copy_bounded(m.task_id, "peg_in_hole");
  idl::borrow_sequence(m.transitions, std::span<mitori_task_Transition>(&t, 1));
  mesh::Writer<mitori_task_TaskModel> w(participant_, "task_model");
  ASSERT_TRUE(w.write(m));
  EXPECT_EQ(outcome(options_, out_, err_), kOutcomeReached) << err_.str();
  EXPECT_THAT(out_.str(), HasSubstr("task model peg_in_hole: 0 states, 1 transitions"));
  EXPECT_THAT(out_.str(), HasSubstr("0 -> 1: make-contact in translation, direction (0.00, 0.00, -1.00)"));
}

}  // namespace
}  // namespace mitori::tools
