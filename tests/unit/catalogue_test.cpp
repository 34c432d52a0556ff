#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mitori/idl/traits.hpp"
#include "mitori/qos/catalogue.hpp"

namespace mitori::qos {
namespace {

using ::testing::HasSubstr;

const QosConfig& shipped() {
  static const QosConfig config = QosConfig::load_default();
  return config;
}

TEST(Catalogue, EveryTopicHasAKnownTypeAndProfile) {
  const auto& config = shipped();
  ASSERT_FALSE(config.catalogue.topics().empty());
  for (const auto& [name, entry] : config.catalogue.topics()) {
    EXPECT_NE(idl::find_descriptor(entry.type_name), nullptr)
        << "topic " << name << ": type " << entry.type_name << " is not generated from idl/";
    EXPECT_TRUE(config.profiles.contains(entry.profile)) << name;
  }
}

TEST(Catalogue, WriterAndReaderOfEveryTopicMatch) {
  const auto& config = shipped();
  for (const auto& [name, entry] : config.catalogue.topics()) {
    const auto& w = config.profiles.resolve(entry.profile, Role::kWriter);
    const auto& r = config.profiles.resolve(entry.profile, Role::kReader);
    for (const auto& bad : incompatibilities(w, r)) {
      ADD_FAILURE() << "topic " << name << " (profile " << entry.profile << "): " << bad.policy << " writer "
                    << bad.writer_value << " vs reader " << bad.reader_value;
    }
  }
}

TEST(Catalogue, EveryTopicTypeOfTheDataModelHasATopic) {
  const auto& config = shipped();
  for (const auto* d : idl::kAllTopicDescriptors) {
    bool used = false;
    for (const auto& [name, entry] : config.catalogue.topics()) used |= entry.type_name == d->m_typename;
    EXPECT_TRUE(used) << d->m_typename << " has no topic in qos/topics.yaml";
  }
}

TEST(Catalogue, ControlPathKeepsItsInvariants) {
  // These are the properties the control path depends on; a profile edit that breaks one
  // should fail here, not on the robot.
  const auto& config = shipped();
  for (const char* topic : {"arm_setpoint", "arm_state", "hand_setpoint", "hand_state"}) {
    const auto& e = config.catalogue.topic(topic);
    const auto& w = config.profiles.resolve(e.profile, Role::kWriter);
    EXPECT_EQ(w.reliability, Reliability::kBestEffort) << topic;
    EXPECT_EQ(w.history, (History{HistoryKind::kKeepLast, 1})) << topic;
    EXPECT_EQ(w.latency_budget.count(), 0) << topic;
    EXPECT_NE(w.deadline, kInfinite) << topic;
  }
  for (const char* topic : {"arm_setpoint", "hand_setpoint"}) {
    const auto& e = config.catalogue.topic(topic);
    EXPECT_EQ(config.profiles.resolve(e.profile, Role::kReader).ownership, Ownership::kExclusive);
  }
  const auto& frames = config.profiles.resolve(config.catalogue.topic("depth_frames").profile, Role::kWriter);
  EXPECT_EQ(frames.reliability, Reliability::kBestEffort);
  EXPECT_EQ(frames.history.depth, 1);
}

TEST(Catalogue, UnknownProfileIsAnError) {
  const ProfileSet profiles = ProfileSet::parse("profiles:\n  p: {}\n", "p.yaml");
  try {
    Catalogue::parse("topics:\n  t: {type: a::B, profile: q}\n", "topics.yaml", profiles);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("topics.yaml:2"));
    EXPECT_THAT(e.what(), HasSubstr("topic 't'"));
    EXPECT_THAT(e.what(), HasSubstr("field 'profile'"));
    EXPECT_THAT(e.what(), HasSubstr("value 'q'"));
  }
}

TEST(Catalogue, MissingTypeAndBadNamesAreErrors) {
  const ProfileSet profiles = ProfileSet::parse("profiles:\n  p: {}\n", "p.yaml");
  EXPECT_THROW(Catalogue::parse("topics:\n  t: {profile: p}\n", "x", profiles), ConfigError);
  EXPECT_THROW(Catalogue::parse("topics:\n  t: {type: Bad, profile: p}\n", "x", profiles), ConfigError);
  EXPECT_THROW(Catalogue::parse("topics:\n  9t: {type: a::B, profile: p}\n", "x", profiles), ConfigError);
  EXPECT_THROW(Catalogue::parse("topics:\n  t: {type: a::B, profile: p, qos: x}\n", "x", profiles), ConfigError);
}

TEST(Catalogue, EveryTopicHasAKindThatSaysWhatCountsAsLoss) {
  const ProfileSet profiles = ProfileSet::parse("profiles:\n  p: {}\n", "p.yaml");
  try {
    Catalogue::parse("topics:\n  t: {type: a::B, profile: p}\n", "topics.yaml", profiles);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("field 'kind'"));
    EXPECT_THAT(e.what(), HasSubstr("stream, state or event"));
  }
  EXPECT_THROW(Catalogue::parse("topics:\n  t: {type: a::B, profile: p, kind: sometimes}\n", "x", profiles),
               ConfigError);
  const auto& c = shipped().catalogue;
  EXPECT_EQ(c.topic("depth_frames").kind, TopicKind::kStream);
  EXPECT_EQ(c.topic("contact_state").kind, TopicKind::kState);
  EXPECT_EQ(c.topic("skill_command").kind, TopicKind::kEvent);
  // The contact state's header.seq is the camera frame it began in: its gaps are not loss.
  EXPECT_FALSE(sequence_gaps_are_loss(c.find("contact_state")));
  EXPECT_TRUE(sequence_gaps_are_loss(c.find("skill_status")));
  EXPECT_TRUE(sequence_gaps_are_loss(nullptr)) << "a topic outside the catalogue keeps the Header's contract";
}

TEST(Catalogue, LookupOfAnUnknownTopicNamesIt) {
  try {
    shipped().catalogue.topic("no_such_topic");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no_such_topic"));
  }
}

}  // namespace
}  // namespace mitori::qos
