#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mitori/runtime/config.hpp"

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
