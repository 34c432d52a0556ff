// Task recognition's per-frame path on poses of the thesis's peg and block: a symmetric part
// reported in another of its alike poses (as perception may after losing it) is the same
// state, and the task model of a demonstration comes out of poses alone.
#include <gtest/gtest.h>

#include "mitori/contact/solid.hpp"
#include "mitori/task_recognition/recognizer.hpp"
#include "support/peg_in_hole.hpp"

namespace mitori::task_recognition {
namespace {

using V = Eigen::Vector3d;
using testing::pose;

TEST(Recognizer, APegTurnedEndForEndOrABlockTurnedAQuarterIsTheSameState) {
  Recognizer recognizer(testing::peg_model(), testing::block_model());
  const Eigen::Isometry3d block = pose(V(0.4, 0.1, 0.0), V(0, 0, 0.3));
  const Eigen::Isometry3d peg_at_bottom = block * pose(V(0, 0, 0.02));
  uint64_t seq = 0;
  for (int i = 0; i < 10; ++i) recognizer.add(block * pose(V(0.032, 0, 0.12)), block, seq++);
  for (int i = 0; i < 10; ++i) recognizer.add(peg_at_bottom, block, seq++);
  ASSERT_EQ(recognizer.states().size(), 2u);
  const std::string bottom = TransitionFilter::signature(recognizer.states().back().relation);
  // The same surfaces, other poses: every motion of the peg onto itself, and the block turned.
  const auto peg_alike = contact::symmetries(testing::peg_model());
  const auto block_alike = contact::symmetries(testing::block_model());
  ASSERT_EQ(peg_alike.size(), 8u);
  for (const auto& s : peg_alike)
    for (const auto& b : block_alike) {
      const auto frame = recognizer.add(peg_at_bottom * s, block * b, seq++);
      EXPECT_EQ(TransitionFilter::signature(frame.exact), bottom);
    }
  EXPECT_EQ(recognizer.states().size(), 2u);
  EXPECT_EQ(recognizer.model().states.size(), 2u);
}

}  // namespace
}  // namespace mitori::task_recognition
