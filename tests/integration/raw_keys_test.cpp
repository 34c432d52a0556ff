// Raw-CDR endpoints key samples by the type's key members, as typed ones do: keep-last history,
// instances and exclusive ownership per key for the tools and for replay.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <thread>

#include "mitori/dyntype/cdr.hpp"
#include "mitori/mesh/dynamic.hpp"
#include "mitori/mesh/mesh.hpp"
#include "support/test_env.hpp"

namespace mitori::mesh {
namespace {

using namespace std::chrono_literals;
using testing::test_domain;

// object_poses' type, keyed by object_id.
class RawKeys : public ::testing::Test {
 protected:
  RawKeys() : participant_(test_domain(), testing::shipped_qos()) {}

  static Qos keep_last_1(qos::Role role) {
    qos::Policies p = qos::default_policies(role);
    p.reliability = qos::Reliability::kReliable;
    p.history = {qos::HistoryKind::kKeepLast, 1};
    return make_qos(p, role);
  }
  std::vector<std::byte> pose(const std::string& object, uint64_t seq) const {
    const nlohmann::ordered_json v = {{"object_id", object}, {"header", {{"seq", seq}}}};
    return dyn::encode(*type_->type(), v, dyn::default_encoding(*type_->type())).bytes;
  }
  // What a keep-last-1 reader holds once the writer's 2 x 3 samples are in: seq by object.
  std::map<std::string, std::vector<uint64_t>> held(RawReader& reader, RawWriter& writer) {
    EXPECT_TRUE(wait_until([&] { return writer.matched_readers() > 0; }, 10s));
    for (uint64_t seq = 1; seq <= 3; ++seq)
      for (const char* object : {"peg", "holed_block"}) EXPECT_TRUE(writer.write(pose(object, seq)));
    EXPECT_EQ(dds_wait_for_acks(writer.handle(), DDS_SECS(5)), DDS_RETCODE_OK);
    return taken(reader);
  }
  // The reader's samples, seq by object.
  std::map<std::string, std::vector<uint64_t>> taken(RawReader& reader) const {
    std::map<std::string, std::vector<uint64_t>> out;
    reader.take([&](std::span<const std::byte> cdr, const RawSampleInfo& info) {
      if (!info.valid_data) return;
      const auto v = dyn::decode(*type_->type(), cdr).value;
      out[v["object_id"].get<std::string>()].push_back(v["header"]["seq"].get<uint64_t>());
    });
    return out;
  }

  Participant participant_;
  std::shared_ptr<const DynamicType> type_ =
      DynamicType::of_descriptor(participant_, idl::TopicType<mitori_perception_ObjectPose>::descriptor());
};

TEST_F(RawKeys, AKeepLastOneReaderKeepsTheNewestSampleOfEachInstance) {
  RawWriter writer(participant_, type_->blobs(), "raw_keys_a", keep_last_1(qos::Role::kWriter), type_->type());
  RawReader reader(participant_, type_->name(), true, "raw_keys_a", keep_last_1(qos::Role::kReader), type_->type());
  const auto got = held(reader, writer);
  EXPECT_EQ(got, (std::map<std::string, std::vector<uint64_t>>{{"holed_block", {3}}, {"peg", {3}}}));
}

TEST_F(RawKeys, WithoutTheTypeEverySampleIsOneInstance) {
  RawWriter writer(participant_, type_->blobs(), "raw_keys_b", keep_last_1(qos::Role::kWriter), type_->type());
  RawReader reader(participant_, type_->name(), true, "raw_keys_b", keep_last_1(qos::Role::kReader));
  const auto got = held(reader, writer);
  EXPECT_EQ(got, (std::map<std::string, std::vector<uint64_t>>{{"holed_block", {3}}}));
}

TEST_F(RawKeys, ExclusiveOwnershipIsDecidedPerInstance) {
  qos::Policies w = qos::default_policies(qos::Role::kWriter);
  w.reliability = qos::Reliability::kReliable;
  w.ownership = qos::Ownership::kExclusive;
  qos::Policies r = qos::default_policies(qos::Role::kReader);
  r.reliability = qos::Reliability::kReliable;
  r.history = {qos::HistoryKind::kKeepAll, 1};
  r.ownership = qos::Ownership::kExclusive;
  w.ownership_strength = 10;
  RawWriter strong(participant_, type_->blobs(), "raw_keys_c", make_qos(w, qos::Role::kWriter), type_->type());
  w.ownership_strength = 1;
  RawWriter weak(participant_, type_->blobs(), "raw_keys_c", make_qos(w, qos::Role::kWriter), type_->type());
  RawReader reader(participant_, type_->name(), true, "raw_keys_c", make_qos(r, qos::Role::kReader), type_->type());
  ASSERT_TRUE(wait_until([&] { return strong.matched_readers() > 0 && weak.matched_readers() > 0; }, 10s));
  // The strong writer owns "peg" only: "holed_block", which it never writes, is the weak one's.
  ASSERT_TRUE(strong.write(pose("peg", 1)));
  ASSERT_EQ(dds_wait_for_acks(strong.handle(), DDS_SECS(5)), DDS_RETCODE_OK);
  ASSERT_TRUE(weak.write(pose("peg", 2)));
  ASSERT_TRUE(weak.write(pose("holed_block", 3)));
  ASSERT_EQ(dds_wait_for_acks(weak.handle(), DDS_SECS(5)), DDS_RETCODE_OK);
  EXPECT_EQ(taken(reader), (std::map<std::string, std::vector<uint64_t>>{{"holed_block", {3}}, {"peg", {1}}}));
}

// A recorder takes in batches; the time it logs must still be when each sample came in.
TEST_F(RawKeys, ASampleKeepsTheTimeItWasReceivedAtNotWhenItIsTaken) {
  RawWriter writer(participant_, type_->blobs(), "raw_keys_d", keep_last_1(qos::Role::kWriter), type_->type());
  RawReader reader(participant_, type_->name(), true, "raw_keys_d", keep_last_1(qos::Role::kReader), type_->type());
  ASSERT_TRUE(wait_until([&] { return writer.matched_readers() > 0; }, 10s));
  const int64_t before = dds_time();
  ASSERT_TRUE(writer.write(pose("peg", 1)));
  ASSERT_EQ(dds_wait_for_acks(writer.handle(), DDS_SECS(5)), DDS_RETCODE_OK);
  const int64_t acked = dds_time();
  std::this_thread::sleep_for(50ms);
  const int64_t taking = dds_time();
  int64_t received = 0;
  ASSERT_EQ(reader.take(
                [&](std::span<const std::byte>, const RawSampleInfo& info) { received = info.reception_timestamp_ns; }),
            1u);
  EXPECT_GE(received, before);
  EXPECT_LE(received, acked);
  EXPECT_LT(received, taking);
}

}  // namespace
}  // namespace mitori::mesh
