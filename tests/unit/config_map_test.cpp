#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mitori/runtime/config.hpp"
#include "mitori/runtime/data_files.hpp"
#include "mitori/runtime/rejection_log.hpp"

namespace mitori::runtime {
namespace {

using ::testing::HasSubstr;

TEST(ConfigMap, ReadsTypedFieldsWithDefaults) {
  ConfigMap m = ConfigMap::parse("rate_hz: 30\nname: cam\nenabled: false\n", "c.yaml");
  EXPECT_DOUBLE_EQ(m.number("rate_hz", 15, 0, 100), 30);
  EXPECT_EQ(m.text("name", "x", 32), "cam");
  EXPECT_FALSE(m.flag("enabled", true));
  EXPECT_EQ(m.integer("width", 280, 1, 1000), 280);  // absent: the default
  EXPECT_NO_THROW(m.finish());
}

TEST(ConfigMap, TripleReadsThreeKeysEachWithItsFallback) {
  ConfigMap m = ConfigMap::parse("eye_x: 0.3\neye_z: 0.5\n", "c.yaml");
  const auto eye = m.triple("eye", {0.0, -0.4, 0.6}, -10, 10);
  EXPECT_DOUBLE_EQ(eye[0], 0.3);
  EXPECT_DOUBLE_EQ(eye[1], -0.4);  // absent: the fallback
  EXPECT_DOUBLE_EQ(eye[2], 0.5);
  EXPECT_NO_THROW(m.finish());
  ConfigMap far = ConfigMap::parse("eye_y: 20\n", "c.yaml");
  EXPECT_THROW(far.triple("eye", {0, 0, 0}, -10, 10), ConfigError);
}

TEST(ConfigMap, EmptyPathMeansDefaults) {
  ConfigMap m = ConfigMap::load("");
  EXPECT_DOUBLE_EQ(m.number("rate_hz", 15, 0, 100), 15);
  EXPECT_NO_THROW(m.finish());
}

TEST(ConfigMap, OutOfRangeNamesFileLineFieldAndValue) {
  ConfigMap m = ConfigMap::parse("a: 1\nrate_hz: 5000\n", "c.yaml");
  try {
    m.number("rate_hz", 15, 0, 100);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("c.yaml:2"));
    EXPECT_THAT(e.what(), HasSubstr("field 'rate_hz'"));
    EXPECT_THAT(e.what(), HasSubstr("value '5000'"));
  }
}

TEST(ConfigMap, NotANumberIsAnError) {
  ConfigMap m = ConfigMap::parse("rate_hz: fast\nwidth: 2.5\n", "c.yaml");
  EXPECT_THROW(m.number("rate_hz", 15, 0, 100), ConfigError);
  EXPECT_THROW(m.integer("width", 1, 0, 100), ConfigError);
}

TEST(ConfigMap, UnknownKeyIsAnErrorAtFinish) {
  ConfigMap m = ConfigMap::parse("rate_hz: 10\nrat_hz: 20\n", "c.yaml");
  m.number("rate_hz", 15, 0, 100);
  try {
    m.finish();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("c.yaml:2"));
    EXPECT_THAT(e.what(), HasSubstr("rat_hz"));
    EXPECT_THAT(e.what(), HasSubstr("rate_hz"));  // the known keys are listed
  }
}

TEST(ConfigMap, NonMapAndBadYamlAreErrors) {
  EXPECT_THROW(ConfigMap::parse("- a\n- b\n", "c.yaml"), ConfigError);
  EXPECT_THROW(ConfigMap::parse("a: [\n", "c.yaml"), ConfigError);
  EXPECT_THROW(ConfigMap::load("/nonexistent.yaml"), ConfigError);
}

}  // namespace
}  // namespace mitori::runtime

namespace mitori::runtime {
namespace {

TEST(RejectionLog, EachKindAtOnceThenOncePerPeriod) {
  RejectionLog log(std::chrono::seconds(2));
  const auto t0 = RejectionLog::Clock::time_point{} + std::chrono::hours(1);
  EXPECT_TRUE(log.note("frame 12: 4x3 but 10 values", t0));
  EXPECT_FALSE(log.note("frame 13: 4x3 but 10 values", t0 + std::chrono::milliseconds(100)));  // the same kind
  EXPECT_TRUE(log.note("fx -1.5 must be > 0", t0 + std::chrono::milliseconds(200)));           // a new kind: at once
  EXPECT_FALSE(log.note("frame 14: 5x3 but 10 values", t0 + std::chrono::seconds(1)));
  EXPECT_TRUE(log.note("frame 15: 4x3 but 11 values", t0 + std::chrono::milliseconds(2100)));
  EXPECT_EQ(log.unlogged(), 2u);
  EXPECT_EQ(log.count(), 5u);
  EXPECT_EQ(log.last(), "frame 15: 4x3 but 11 values");
  EXPECT_EQ(RejectionLog::kind_of("seq 12 has fit error -0.001"), "seq # has fit error #");
}

TEST(ConfigMap, AValueSetFromTheCommandLineWinsAndErrorsNameTheFlag) {
  ConfigMap m = ConfigMap::parse("parts: square_peg\nrate_hz: 5\n", "c.yaml");
  m.set("parts", "no_such_pair", "--parts");
  EXPECT_EQ(m.origin("parts"), "--parts");
  EXPECT_EQ(m.origin("rate_hz"), "c.yaml");
  try {
    read_parts(m);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--parts: parts: 'no_such_pair': no such pair"));
    EXPECT_THAT(e.what(), HasSubstr("square_peg"));  // the catalogue, to choose from
  }
  m.set("rate_hz", "-1", "--rate");
  try {
    m.number("rate_hz", 1, 0, 10);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--rate -1"));
  }
}

TEST(PartsDir, APairOfTheCatalogueOrAFolderWithBothModels) {
  EXPECT_TRUE(std::filesystem::exists(parts_dir(kDefaultParts) / "peg.off"));
  EXPECT_THAT(catalogue_parts(), ::testing::Contains(kDefaultParts));
  const auto shipped = parts_dir(kDefaultParts).string();
  EXPECT_EQ(parts_dir(shipped + "/"), std::filesystem::path(shipped + "/"));
  EXPECT_THROW(parts_dir("/nonexistent/pair"), std::invalid_argument);
  EXPECT_THROW(parts_dir(""), std::invalid_argument);
}

}  // namespace
}  // namespace mitori::runtime
