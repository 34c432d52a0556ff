#include <gtest/gtest.h>

#include <cmath>

#include "mitori/frame_monitor/stream_meter.hpp"

namespace mitori::frame_monitor {
namespace {

constexpr int64_t kMs = 1'000'000;

TEST(StreamMeter, MeasuresRatePeriodLatencyAndBandwidth) {
  StreamMeter m(10.0);
  // 11 samples 100 ms apart, each 2 ms in flight and 1000 bytes: 10 Hz, 80 kb/s.
  for (int i = 0; i <= 10; ++i) {
    const int64_t t = 1000 * kMs + i * 100 * kMs;
    m.add(static_cast<uint64_t>(i + 1), t - 2 * kMs, t, 1000);
  }
  const StreamFigures f = m.figures(2000 * kMs);
  EXPECT_NEAR(f.rate_hz, 10.0, 1e-9);
  EXPECT_NEAR(f.period_min_ms, 100.0, 1e-9);
  EXPECT_NEAR(f.period_max_ms, 100.0, 1e-9);
  EXPECT_NEAR(f.period_std_ms, 0.0, 1e-6);
  EXPECT_NEAR(f.latency_mean_ms, 2.0, 1e-9);
  EXPECT_NEAR(f.bandwidth_mbps, 0.08, 1e-9);
  EXPECT_EQ(f.received, 11u);
  EXPECT_EQ(f.lost, 0u);
}

TEST(StreamMeter, CountsSequenceGapsAsLoss) {
  StreamMeter m(1.0);
  for (uint64_t seq : {1u, 2u, 5u, 6u, 10u}) m.add(seq, 0, static_cast<int64_t>(seq) * kMs, 1);
  EXPECT_EQ(m.figures(10 * kMs).lost, 5u);  // 3, 4, 7, 8, 9
}

TEST(StreamMeter, WriterRestartIsNotLoss) {
  StreamMeter m(1.0);
  for (uint64_t seq : {7u, 8u, 1u, 2u}) m.add(seq, 0, static_cast<int64_t>(seq) * kMs, 1);
  EXPECT_EQ(m.figures(10 * kMs).lost, 0u);
}

TEST(StreamMeter, WindowForgetsOldArrivals) {
  StreamMeter m(1.0);
  m.add(1, 0, 0, 1);
  m.add(2, 0, 10 * kMs, 1);
  const StreamFigures f = m.figures(5000 * kMs);
  EXPECT_EQ(f.rate_hz, 0.0);
  EXPECT_EQ(f.received, 2u);
}

TEST(DepthFrameProblem, AcceptsAGoodFrame) {
  const DepthFrameView ok{280, 200, 300, 300, 139.5, 99.5, 0.001, 0.51, 1.01, 280 * 200};
  EXPECT_FALSE(depth_frame_problem(ok).has_value());
}

TEST(DepthFrameProblem, RejectsWhatCannotBeUsed) {
  const DepthFrameView ok{280, 200, 300, 300, 139.5, 99.5, 0.001, 0.51, 1.01, 280 * 200};
  auto wrong_size = ok;
  wrong_size.depth_values = 100;
  EXPECT_TRUE(depth_frame_problem(wrong_size).has_value());
  auto zero_fx = ok;
  zero_fx.fx = 0;
  EXPECT_TRUE(depth_frame_problem(zero_fx).has_value());
  auto nan_cx = ok;
  nan_cx.cx = std::nan("");
  EXPECT_TRUE(depth_frame_problem(nan_cx).has_value());
  auto bad_range = ok;
  bad_range.min_valid_m = 2.0;
  EXPECT_TRUE(depth_frame_problem(bad_range).has_value());
  auto no_unit = ok;
  no_unit.depth_unit_m = 0;
  EXPECT_TRUE(depth_frame_problem(no_unit).has_value());
  auto empty = ok;
  empty.width = 0;
  EXPECT_TRUE(depth_frame_problem(empty).has_value());
}

}  // namespace
}  // namespace mitori::frame_monitor
