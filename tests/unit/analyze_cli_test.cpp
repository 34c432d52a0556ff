// `mitori analyze`: JSON in, the analysis out; malformed input names the field and fails.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "analyze.hpp"

namespace mitori::tools {
namespace {

using ::testing::HasSubstr;

struct Run {
  int code;
  std::string out;
  std::string err;
};

Run run(const std::string& json_text) {
  const std::string path = ::testing::TempDir() + "/analyze_input.json";
  std::ofstream(path) << json_text;
  std::ostringstream out;
  std::ostringstream err;
  const int code = analyze(path, out, err);
  return {code, out.str(), err.str()};
}

TEST(AnalyzeCli, PrintsTheAnalysisOfABlockOnATable) {
  const auto r = run(R"({"contacts": [
    {"type": "vertex-face", "point": [0, 0, 0], "normal": [0, 0, 1]},
    {"type": "vertex-face", "point": [0.1, 0, 0], "normal": [0, 0, 1]},
    {"type": "vertex-face", "point": [0, 0.1, 0], "normal": [0, 0, 1]}]})");
  ASSERT_EQ(r.code, 0) << r.err;
  // The key order of nlohmann's output is sorted; compare the parts that matter.
  EXPECT_THAT(r.out, HasSubstr(R"("translation": {
    "constraining": 0,
    "detaching": 1,
    "maintaining": 2
  })"));
  EXPECT_THAT(r.out, HasSubstr(R"("rotation": {
    "constraining": 0,
    "detaching": 2,
    "maintaining": 1
  })"));
  EXPECT_THAT(r.out, HasSubstr(R"("singular": false)"));
}

TEST(AnalyzeCli, SingularGroupsMakeASingularAnalysis) {
  // A convex corner on a convex edge: two vertex-face elements, one of which must hold.
  const auto r = run(R"({"contacts": [
    {"type": "vertex-face", "point": [0, 0, 0], "normal": [0, 0, 1], "singular_group": 0},
    {"type": "vertex-face", "point": [0, 0, 0], "normal": [1, 0, 0], "singular_group": 0}]})");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr(R"("singular": true)"));
  EXPECT_THAT(r.out, HasSubstr(R"("true_singular_maintaining")"));
  const auto bad = run(R"({"contacts": [
    {"type": "vertex-face", "point": [0, 0, 0], "normal": [0, 0, 1], "singular_group": -1}]})");
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.err, HasSubstr("$.contacts[0].singular_group: expected a non-negative integer"));
}

TEST(AnalyzeCli, EdgeEdgeNeedsBothEdges) {
  const auto ok = run(R"({"contacts": [{"type": "edge-edge", "point": [0, 0, 0],
      "edge1": [1, 0, 0], "edge2": [0, 1, 0], "normal": [0, 0, 1]}]})");
  EXPECT_EQ(ok.code, 0) << ok.err;
  const auto missing = run(R"({"contacts": [{"type": "edge-edge", "point": [0, 0, 0],
      "edge1": [1, 0, 0], "normal": [0, 0, 1]}]})");
  EXPECT_EQ(missing.code, 1);
  EXPECT_THAT(missing.err, HasSubstr("$.contacts[0].edge2: missing"));
}

TEST(AnalyzeCli, MalformedInputNamesTheField) {
  struct Case {
    const char* json;
    const char* message;
  };
  for (const auto& c : {
           Case{"{not json", "not valid JSON"},
           Case{R"([1, 2])", "expected an object"},
           Case{R"({"contacts": 3})", "$.contacts: expected an array"},
           Case{R"({"contacts": [{"type": "vertex-edge", "point": [0,0,0], "normal": [0,0,1]}]})",
                "$.contacts[0].type: unknown contact type 'vertex-edge'"},
           Case{R"({"contacts": [{"type": "vertex-face", "normal": [0,0,1]}]})", "$.contacts[0].point: missing"},
           Case{R"({"contacts": [{"type": "vertex-face", "point": [0,0,0], "normal": [0,0,0]}]})",
                "$.contacts[0].normal: zero vector"},
           Case{R"({"contacts": [{"type": "vertex-face", "point": [0,"a",0], "normal": [0,0,1]}]})",
                "$.contacts[0].point[1]: expected a number"},
           Case{R"({"contacts": [{"type": "edge-edge", "point": [0,0,0], "edge1": [1,0,0],
                "edge2": [2,0,0], "normal": [0,0,1]}]})",
                "parallel"},
           Case{R"({"states": []})", "$.states: expected a non-empty array"},
           Case{R"({"states": [{"poses": {}}]})", "needs \"models\""},
           Case{R"({"models": {"grasped": "/nonexistent.off", "environment": "x.off"}, "poses": {}})",
                "$.models.grasped: /nonexistent.off: cannot open"},
           Case{R"({"nothing": 1})", "expected \"contacts\", \"states\""},
       }) {
    const auto r = run(c.json);
    EXPECT_EQ(r.code, 1) << c.json;
    EXPECT_THAT(r.err, HasSubstr(c.message)) << c.json;
    EXPECT_TRUE(r.out.empty()) << "nothing is printed for bad input: " << r.out;
  }
}

TEST(AnalyzeCli, StatesGiveEachAnalysisAndEachTransition) {
  const auto r = run(R"({"states": [
    {"contacts": []},
    {"contacts": [{"type": "vertex-face", "point": [0, 0, 0], "normal": [0, 0, 1]}]}]})");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr(R"("possible": true)"));
  EXPECT_THAT(r.out, HasSubstr(R"("sub_skill": "make-contact in translation")"));
}

TEST(AnalyzeCli, ModelsAndPosesAreDetectedFirst) {
  const std::string models = std::string(R"("models": {"grasped": ")") + MITORI_MODELS_DIR +
                             R"(/peg.off", "environment": ")" + MITORI_MODELS_DIR + R"(/block.off"})";
  const auto one = run("{" + models + R"(, "poses": {
      "grasped": {"position": [0, 0, 0.02], "orientation": [1, 0, 0, 0]},
      "environment": {"position": [0, 0, 0], "orientation": [1, 0, 0, 0]}}})");
  ASSERT_EQ(one.code, 0) << one.err;
  EXPECT_THAT(one.out, HasSubstr(R"("contacts": [)"));
  EXPECT_THAT(one.out, HasSubstr(R"("translation": {
    "constraining": 2,
    "detaching": 1,
    "maintaining": 0
  })"));
  const auto seq = run("{" + models + R"(, "states": [
      {"poses": {"grasped": {"position": [0, 0, 0.04], "orientation": [1, 0, 0, 0]},
                 "environment": {"position": [0, 0, 0], "orientation": [1, 0, 0, 0]}}},
      {"poses": {"grasped": {"position": [0, 0, 0.02], "orientation": [1, 0, 0, 0]},
                 "environment": {"position": [0, 0, 0], "orientation": [1, 0, 0, 0]}}}]})");
  ASSERT_EQ(seq.code, 0) << seq.err;
  EXPECT_THAT(seq.out, HasSubstr(R"("sub_skill": "make-contact in translation")"));
  const auto bad_pose = run("{" + models + R"(, "poses": {
      "grasped": {"position": [0, 0, 0.02], "orientation": [2, 0, 0, 0]},
      "environment": {"position": [0, 0, 0], "orientation": [1, 0, 0, 0]}}})");
  EXPECT_EQ(bad_pose.code, 1);
  EXPECT_THAT(bad_pose.err, HasSubstr("$.poses.grasped.orientation: not a unit quaternion"));
}

TEST(AnalyzeCli, AMissingFileIsAnError) {
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_EQ(analyze("/nonexistent/relation.json", out, err), 1);
  EXPECT_THAT(err.str(), HasSubstr("cannot open"));
}

}  // namespace
}  // namespace mitori::tools
