// The pure parts of the live tools: rate statistics, sequence tracking, recorded QoS.
#include <gtest/gtest.h>

#include "live.hpp"
#include "rate_window.hpp"
#include "recorded_qos.hpp"
#include "seq_tracker.hpp"

namespace mitori::tools {
namespace {

TEST(RateWindow, ExactRateAndPeriodsOfAKnownStream) {
  RateWindow w(10000);
  for (int i = 0; i < 20000; ++i) w.add(int64_t{i} * 100'000, 1000);  // 10 kHz, 1000 B
  const auto s = w.stats();
  EXPECT_EQ(s.samples, 10000u);
  EXPECT_NEAR(s.rate_hz, 10000.0, 1e-6);
  EXPECT_NEAR(s.period_min_s, 1e-4, 1e-12);
  EXPECT_NEAR(s.period_max_s, 1e-4, 1e-12);
  EXPECT_NEAR(s.period_std_s, 0.0, 1e-12);
  EXPECT_NEAR(s.bytes_per_s, 1e7, 1e-3);
  EXPECT_EQ(w.total(), 20000u);
}

TEST(RateWindow, JitterShowsInTheSpreadNotTheRate) {
  RateWindow w(1000);
  for (int i = 0; i < 1001; ++i) w.add(int64_t{i} * 1'000'000 + (i % 2 == 0 ? 0 : 200'000), 10);
  const auto s = w.stats();
  EXPECT_NEAR(s.rate_hz, 1000.0, 1.0);
  EXPECT_NEAR(s.period_min_s, 0.8e-3, 1e-9);
  EXPECT_NEAR(s.period_max_s, 1.2e-3, 1e-9);
  EXPECT_GT(s.period_std_s, 1.9e-4);
}

TEST(SeqTracker, CountsGapsAndFillsThemWhenLateSamplesArrive) {
  SeqTracker t;
  auto stamp = [](uint64_t s) { return static_cast<int64_t>(s) * 1000; };
  for (uint64_t s : {1u, 2u, 3u, 7u, 8u}) EXPECT_EQ(t.add(s, stamp(s)), SeqTracker::Verdict::kNew);
  EXPECT_EQ(t.missing(), 3u);
  EXPECT_EQ(t.add(5, stamp(5)), SeqTracker::Verdict::kNew);
  EXPECT_EQ(t.missing(), 2u);
  EXPECT_EQ(t.add(2, stamp(2)), SeqTracker::Verdict::kDuplicate);
  EXPECT_EQ(t.add(5, stamp(5)), SeqTracker::Verdict::kDuplicate);
  EXPECT_EQ(t.duplicates(), 2u);
  EXPECT_EQ(t.missing(), 2u);
}

TEST(SeqTracker, TheCycloneBurstPatternKeepsEverySampleOnce) {
  // What a reader matched during a burst was handed: 64..128, then 1..299 again.
  SeqTracker t;
  uint64_t kept = 0;
  for (uint64_t s = 64; s <= 128; ++s) kept += t.add(s, static_cast<int64_t>(s)) == SeqTracker::Verdict::kNew;
  for (uint64_t s = 1; s <= 299; ++s) kept += t.add(s, static_cast<int64_t>(s)) == SeqTracker::Verdict::kNew;
  EXPECT_EQ(kept, 299u);
  EXPECT_EQ(t.duplicates(), 65u);
  EXPECT_EQ(t.missing(), 0u);
}

TEST(SeqTracker, AWriterThatRepeatsItsNumberIsNotJudgedByIt) {
  SeqTracker t;
  EXPECT_EQ(t.add(0, 10), SeqTracker::Verdict::kNew);
  EXPECT_EQ(t.add(0, 20), SeqTracker::Verdict::kUnsequenced);
  EXPECT_EQ(t.add(0, 30), SeqTracker::Verdict::kUnsequenced);
  EXPECT_TRUE(t.unsequenced());
  EXPECT_EQ(t.duplicates(), 0u);
}

TEST(SeqTracker, NumbersRestartedPerKeyAreKeptNotDropped) {
  // One writer, two keys, each numbered 0..9: the second run is other samples.
  SeqTracker t;
  int64_t now = 0;
  size_t dropped = 0;
  for (int key = 0; key < 2; ++key)
    for (uint64_t s = 0; s < 10; ++s) dropped += t.add(s, ++now) == SeqTracker::Verdict::kDuplicate;
  EXPECT_EQ(dropped, 0u);
  EXPECT_TRUE(t.unsequenced());
}

TEST(SeqTracker, AJumpBeyondTheWindowIsCountedOnce) {
  SeqTracker t;
  t.add(1, 1);
  t.add(1 + 3 * SeqTracker::kWindow, 2);
  EXPECT_EQ(t.missing(), 3 * SeqTracker::kWindow - 1);
  EXPECT_EQ(t.add(2, 3), SeqTracker::Verdict::kTooOld);
}

TEST(SeqTracker, AWriterHeardFromItsFirstNumberMissedNothingBeforeTheMatch) {
  SeqTracker t;
  for (uint64_t s = 1; s <= 3; ++s) t.add(s, static_cast<int64_t>(s));
  EXPECT_EQ(t.missed_before_first(), 0u);
  EXPECT_EQ(t.missing(), 0u);
}

TEST(SeqTracker, AWriterFirstHeardAtFiveMissedFourBeforeTheMatchApartFromItsGaps) {
  SeqTracker t;
  for (uint64_t s : {5u, 6u, 8u}) t.add(s, static_cast<int64_t>(s));
  EXPECT_EQ(t.missed_before_first(), 4u);
  EXPECT_EQ(t.missing(), 1u) << "7 is a gap after the match";
  // A sample from before the first one received (reordered on the way) was not missed: 1 and 2
  // still were, and 4 is a gap now.
  EXPECT_EQ(t.add(3, 3), SeqTracker::Verdict::kNew);
  EXPECT_EQ(t.missed_before_first(), 2u);
  EXPECT_EQ(t.missing(), 2u);
  EXPECT_EQ(t.add(3, 3), SeqTracker::Verdict::kDuplicate);
  EXPECT_EQ(t.missed_before_first(), 2u);
}

TEST(SeqTracker, AnUnsequencedWriterMissedNothingWeCanCount) {
  SeqTracker t;
  t.add(40, 1);
  EXPECT_EQ(t.missed_before_first(), 39u);
  t.add(40, 2);  // the same number for another sample: numbers say nothing
  EXPECT_EQ(t.missed_before_first(), 0u);
}

TEST(RecordedQos, PoliciesSurviveTheChannelMetadata) {
  qos::Policies p = qos::default_policies(qos::Role::kWriter);
  p.reliability = qos::Reliability::kReliable;
  p.history = {qos::HistoryKind::kKeepLast, 64};
  p.durability = qos::Durability::kTransientLocal;
  p.durability_service.history.depth = 5;
  p.deadline = std::chrono::milliseconds(100);
  p.lease_duration = std::chrono::seconds(1);
  p.ownership = qos::Ownership::kExclusive;
  p.ownership_strength = 7;
  p.lifespan = std::chrono::seconds(2);
  mesh::TypeBlobs blobs{"a::B", {std::byte{1}, std::byte{2}, std::byte{3}, std::byte{250}}, {std::byte{9}}, true};
  const auto meta = channel_metadata(p, {"lab", ""}, blobs);
  const auto back = read_channel_metadata("t", meta);
  EXPECT_EQ(back.policies.reliability, p.reliability);
  EXPECT_EQ(back.policies.history, p.history);
  EXPECT_EQ(back.policies.durability, p.durability);
  EXPECT_EQ(back.policies.durability_service.history.depth, 5);
  EXPECT_EQ(back.policies.deadline, p.deadline);
  EXPECT_EQ(back.policies.lease_duration, p.lease_duration);
  EXPECT_EQ(back.policies.ownership, p.ownership);
  EXPECT_EQ(back.policies.ownership_strength, 7);
  EXPECT_EQ(back.policies.lifespan, p.lifespan);
  EXPECT_EQ(back.partitions, (std::vector<std::string>{"lab", ""}));
  EXPECT_EQ(back.type.type_name, "a::B");
  EXPECT_EQ(back.type.type_information, blobs.type_information);
  EXPECT_EQ(back.type.type_mapping, blobs.type_mapping);
  EXPECT_TRUE(back.type.keyed);
}

TEST(RecordedQos, RecordingsFromBeforeThePolicyTableStillRestore) {
  const auto old = nlohmann::json::parse(R"({"reliability": "reliable", "max_blocking_time_ns": 50000000,
      "history": "keep_last", "history_depth": 64, "durability": "transient_local",
      "durability_service_history": "keep_last", "durability_service_depth": 5, "deadline_ns": 100000000,
      "latency_budget_ns": 0, "lifespan_ns": "infinite", "liveliness": "manual_by_topic",
      "lease_duration_ns": 1000000000, "ownership": "exclusive", "ownership_strength": 7,
      "destination_order": "by_source_timestamp", "transport_priority": 2})");
  const qos::Policies p = policies_from_json(old);
  EXPECT_EQ(p.reliability, qos::Reliability::kReliable);
  EXPECT_EQ(p.max_blocking_time, std::chrono::milliseconds(50));
  EXPECT_EQ(p.history, (qos::History{qos::HistoryKind::kKeepLast, 64}));
  EXPECT_EQ(p.durability, qos::Durability::kTransientLocal);
  EXPECT_EQ(p.durability_service.history, (qos::History{qos::HistoryKind::kKeepLast, 5}));
  EXPECT_EQ(p.deadline, std::chrono::milliseconds(100));
  EXPECT_EQ(p.lifespan, qos::kInfinite);
  EXPECT_EQ(p.liveliness, qos::Liveliness::kManualByTopic);
  EXPECT_EQ(p.lease_duration, std::chrono::seconds(1));
  EXPECT_EQ(p.ownership, qos::Ownership::kExclusive);
  EXPECT_EQ(p.ownership_strength, 7);
  EXPECT_EQ(p.destination_order, qos::DestinationOrder::kBySourceTimestamp);
  EXPECT_EQ(p.transport_priority, 2);
}

TEST(RecordedQos, Base64RoundTripsEveryLengthAndRejectsGarbage) {
  for (size_t n = 0; n < 20; ++n) {
    std::vector<std::byte> data;
    for (size_t i = 0; i < n; ++i) data.push_back(static_cast<std::byte>(i * 37 + 11));
    EXPECT_EQ(base64_decode(base64_encode(data)), data) << n;
  }
  EXPECT_THROW(base64_decode("ab$d"), ToolError);
  auto meta = channel_metadata(qos::default_policies(qos::Role::kWriter), {}, {});
  meta.erase(kMetaQos);
  EXPECT_THROW(read_channel_metadata("t", meta), ToolError);
}

}  // namespace
}  // namespace mitori::tools
