#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "deploy_test_support.hpp"

namespace mitori::deploy {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

const char* const kLab = R"(mitori_deployment: 1
name: lab
domain: 7
qos_overrides: qos-lab.yaml
dds:
  lease_duration_s: 2.5
  socket_receive_buffer: 2 MiB
  max_participants: 80
hosts:
  - name: vision
    interface: enp3s0
    address: 192.168.10.11
    services:
      - name: camera
        program: frame_source
        config: config/frame_source.yaml
        args: [--rate, 30]
        env: {SPDLOG_LEVEL: debug, MITORI_X: 1}
        cpu_affinity: [2, 3]
      - name: monitor
        program: frame_monitor
        log_level: warn
        restart:
          policy: always
          initial_delay_s: 1
          max_delay_s: 20
          reset_after_s: 60
          max_restarts: 3
  - name: arm
    address: 192.168.10.12
    multicast: false
    services:
      - name: arm_monitor
        program: frame_monitor
        realtime_priority: 80
        stop_timeout_s: 8.5
  - name: laptop
    address: 10.0.0.3
)";

class DeployParse : public ::testing::Test {
 protected:
  void SetUp() override {
    files_.write("qos-lab.yaml", "profiles: {}\n");
    files_.write("config/frame_source.yaml", "rate_hz: 30\n");
  }
  test::DeployFiles files_;
};

TEST_F(DeployParse, ReadsEveryFieldOfAValidFile) {
  const Deployment d = files_.parse(kLab);

  EXPECT_EQ(d.file, files_.dir() / "lab.yaml");
  EXPECT_EQ(d.name, "lab");
  EXPECT_EQ(d.domain, 7);
  EXPECT_EQ(d.qos_overrides, files_.dir() / "qos-lab.yaml");
  EXPECT_TRUE(d.log_dir.empty());
  EXPECT_EQ(d.dds.lease_duration_s, 2.5);
  EXPECT_EQ(d.dds.socket_receive_buffer, "2 MiB");
  EXPECT_EQ(d.dds.max_participants, 80);
  ASSERT_EQ(d.hosts.size(), 3u);
  EXPECT_EQ(d.host_names(), (std::vector<std::string>{"vision", "arm", "laptop"}));

  const HostSpec& vision = d.hosts[0];
  EXPECT_EQ(vision.interface, "enp3s0");
  EXPECT_EQ(vision.address, "192.168.10.11");
  EXPECT_TRUE(vision.multicast);
  ASSERT_EQ(vision.services.size(), 2u);
  const ServiceSpec& camera = vision.services[0];
  EXPECT_EQ(camera.name, "camera");
  EXPECT_EQ(camera.program, "frame_source");
  EXPECT_EQ(camera.config, files_.dir() / "config" / "frame_source.yaml");
  EXPECT_THAT(camera.args, ElementsAre("--rate", "30"));
  EXPECT_EQ(camera.env, (std::map<std::string, std::string>{{"SPDLOG_LEVEL", "debug"}, {"MITORI_X", "1"}}));
  EXPECT_THAT(camera.cpu_affinity, ElementsAre(2, 3));

  const Restart& restart = vision.services[1].restart;
  EXPECT_EQ(vision.services[1].log_level, "warn");
  EXPECT_EQ(restart.policy, RestartPolicy::always);
  EXPECT_EQ(restart.initial_delay_s, 1.0);
  EXPECT_EQ(restart.max_delay_s, 20.0);
  EXPECT_EQ(restart.reset_after_s, 60.0);
  EXPECT_EQ(restart.max_restarts, 3);

  const HostSpec& arm = d.hosts[1];
  EXPECT_FALSE(arm.multicast);
  EXPECT_TRUE(arm.interface.empty());
  EXPECT_EQ(arm.services.at(0).realtime_priority, 80);
  EXPECT_EQ(arm.services.at(0).stop_timeout_s, 8.5);

  EXPECT_EQ(d.hosts[2].address, "10.0.0.3");
  EXPECT_TRUE(d.hosts[2].services.empty());
  EXPECT_EQ(d.find_host("arm"), &d.hosts[1]);
  EXPECT_EQ(d.find_host("nobody"), nullptr);
}

TEST_F(DeployParse, LeftOutFieldsTakeTheirDefaults) {
  const Deployment d = files_.parse(R"(mitori_deployment: 1
name: tiny
hosts:
  - name: here
    services:
      - {name: source, program: frame_source}
)");
  EXPECT_EQ(d.domain, 0);
  EXPECT_TRUE(d.qos_overrides.empty());
  const DdsSettings defaults;
  EXPECT_EQ(d.dds.lease_duration_s, defaults.lease_duration_s);
  EXPECT_EQ(d.dds.socket_receive_buffer, "10MB");
  EXPECT_EQ(d.dds.socket_send_buffer, "2MB");
  EXPECT_EQ(d.dds.max_message_size, "65500B");
  EXPECT_EQ(d.dds.fragment_size, "62000B");
  EXPECT_EQ(d.dds.max_participants, 60);
  const HostSpec& host = d.hosts.at(0);
  EXPECT_TRUE(host.multicast);
  EXPECT_TRUE(host.interface.empty() && host.address.empty());
  const ServiceSpec& s = host.services.at(0);
  EXPECT_TRUE(s.config.empty() && s.qos_overrides.empty());
  EXPECT_EQ(s.log_level, "info");
  EXPECT_TRUE(s.args.empty() && s.env.empty() && s.cpu_affinity.empty());
  EXPECT_EQ(s.restart.policy, RestartPolicy::on_failure);
  EXPECT_EQ(s.restart.initial_delay_s, 0.5);
  EXPECT_EQ(s.restart.max_delay_s, 10.0);
  EXPECT_EQ(s.restart.reset_after_s, 30.0);
  EXPECT_EQ(s.restart.max_restarts, 0);
  EXPECT_EQ(s.realtime_priority, 0);
  EXPECT_EQ(s.stop_timeout_s, 5.0);
}

TEST_F(DeployParse, RelativePathsResolveAgainstTheFilesFolder) {
  files_.write("shared/qos.yaml", "profiles: {}\n");
  const Deployment d = files_.parse(R"(mitori_deployment: 1
name: lab
log_dir: ./logs/../logs
hosts:
  - name: here
    services:
      - name: camera
        program: frame_source
        config: ../config/./frame_source.yaml
        qos_overrides: ../shared/qos.yaml
)",
                                    "sub/lab.yaml");
  EXPECT_EQ(d.file, files_.dir() / "sub" / "lab.yaml");
  EXPECT_EQ(d.log_dir, files_.dir() / "sub" / "logs");
  const ServiceSpec& s = d.hosts.at(0).services.at(0);
  EXPECT_EQ(s.config, files_.dir() / "config" / "frame_source.yaml");
  EXPECT_EQ(s.qos_overrides, files_.dir() / "shared" / "qos.yaml");
}

TEST_F(DeployParse, AbsolutePathsStayAndTheFileIsMadeAbsolute) {
  const auto config = (files_.dir() / "config" / "frame_source.yaml").string();
  const Deployment d = deploy::parse(R"(mitori_deployment: 1
name: lab
log_dir: /var/log/mitori/lab
hosts:
  - name: here
    services: [{name: camera, program: frame_source, config: )" +
                                         config + "}]\n",
                                     "relative/lab.yaml");
  EXPECT_TRUE(d.file.is_absolute());
  EXPECT_EQ(d.file, fs::current_path() / "relative" / "lab.yaml");
  EXPECT_EQ(d.log_dir, "/var/log/mitori/lab");
  EXPECT_EQ(d.hosts.at(0).services.at(0).config, config);
}

TEST_F(DeployParse, LoadReadsTheFileAndKeepsItsPath) {
  const auto file = files_.write("lab.yaml", kLab);
  const Deployment d = load(file);
  EXPECT_EQ(d.file, file);
  EXPECT_EQ(d.hosts.size(), 3u);
}

TEST_F(DeployParse, LoadReportsAMissingFileAsOneProblem) {
  const auto missing = files_.dir() / "nope.yaml";
  try {
    load(missing);
    FAIL() << "expected a DeploymentError";
  } catch (const DeploymentError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].file, missing.string());
    EXPECT_EQ(e.problems()[0].line, 0);
    EXPECT_THAT(e.what(), HasSubstr("No such file"));
    EXPECT_EQ(e.problems()[0].to_string().rfind(missing.string() + ": ", 0), 0u) << e.what();
  }
  EXPECT_THROW(load(files_.dir()), DeploymentError);
}

TEST(DeployProblem, ToStringOmitsAMissingLineAndPath) {
  EXPECT_EQ((Problem{"lab.yaml", 23, "hosts[1].services[0].program", "bad"}).to_string(),
            "lab.yaml:23: hosts[1].services[0].program: bad");
  EXPECT_EQ((Problem{"lab.yaml", 0, "name", "missing"}).to_string(), "lab.yaml: name: missing");
  EXPECT_EQ((Problem{"lab.yaml", 0, "", "cannot open"}).to_string(), "lab.yaml: cannot open");
}

TEST(DeployPrograms, MapsProgramsToTheirExecutables) {
  EXPECT_EQ(programs().at("frame_source").executable, "mitori-frame-source");
  EXPECT_EQ(programs().at("frame_monitor").executable, "mitori-frame-monitor");
  EXPECT_STREQ(to_string(RestartPolicy::on_failure), "on-failure");
  EXPECT_STREQ(to_string(RestartPolicy::never), "never");
  EXPECT_STREQ(to_string(RestartPolicy::always), "always");
}

// The schema block of deploy/README.md is what people copy: it has to parse.
TEST_F(DeployParse, TheReadmeSchemaExampleParses) {
  std::ifstream readme(MITORI_DEPLOY_README);
  ASSERT_TRUE(readme) << MITORI_DEPLOY_README;
  std::stringstream all;
  all << readme.rdbuf();
  const std::string text = all.str();
  const auto schema = text.find("## Schema");
  ASSERT_NE(schema, std::string::npos);
  const auto start = text.find("```yaml\n", schema);
  ASSERT_NE(start, std::string::npos);
  const auto body = start + std::string("```yaml\n").size();
  const auto end = text.find("```", body);
  ASSERT_NE(end, std::string::npos);
  files_.write("x.yaml", "profiles: {}\n");

  const Deployment d = files_.parse(text.substr(body, end - body));

  EXPECT_EQ(d.name, "lab");
  EXPECT_EQ(d.qos_overrides, files_.dir() / "qos-lab.yaml");
  ASSERT_EQ(d.hosts.size(), 1u);
  EXPECT_EQ(d.hosts[0].interface, "enp3s0");
  const ServiceSpec& s = d.hosts[0].services.at(0);
  EXPECT_EQ(s.qos_overrides, files_.dir() / "x.yaml");
  EXPECT_EQ(s.env.at("SPDLOG_LEVEL"), "info");
  EXPECT_EQ(s.realtime_priority, 80);
}

// Every deployment shipped in deploy/ loads (with the files it names in the tree).
TEST(DeployShipped, EveryShippedDeploymentLoads) {
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(MITORI_DEPLOY_README).parent_path())) {
    if (entry.path().extension() != ".yaml") continue;
    ++checked;
    try {
      load(entry.path());
    } catch (const DeploymentError& e) {
      ADD_FAILURE() << e.what();
    }
  }
  if (checked == 0) GTEST_SKIP() << "no deployment files in deploy/ yet";
}

// One pair for the whole deployment: a catalogue name as given, a folder of the lab's own
// resolved against the file's folder and checked for its two models now.
TEST_F(DeployParse, PartsNameAPairOfTheCatalogueOrAFolderWithBothModels) {
  const std::string head = "mitori_deployment: 1\nname: t\n";
  const std::string tail = "hosts:\n  - name: v\n    services:\n      - {name: w, program: world}\n";
  EXPECT_EQ(files_.parse(head + tail).parts, "");
  EXPECT_EQ(files_.parse(head + "parts: rect_peg\n" + tail).parts, "rect_peg");
  files_.write("ours/peg.off", "OFF\n");
  files_.write("ours/block.off", "OFF\n");
  EXPECT_EQ(files_.parse(head + "parts: ./ours\n" + tail).parts, (files_.dir() / "ours").string());
  files_.write("half/peg.off", "OFF\n");
  test::expect_problem(files_.problems(head + "parts: ./half\n" + tail), "parts", 3, {"no block.off", "half"});
  test::expect_problem(files_.problems(head + "parts: 'a pair'\n" + tail), "parts", 3,
                       {"a pair of the models/ catalogue"});
  EXPECT_TRUE(programs().at("perception").files.parts);
  EXPECT_FALSE(programs().at("arm").files.parts);
}

}  // namespace
}  // namespace mitori::deploy
