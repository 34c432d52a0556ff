// Every kind of mistake in a deployment file is reported with its place: the path in the
// document and the line, and all of a file's mistakes at once.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "deploy_test_support.hpp"

namespace mitori::deploy {
namespace {

using test::expect_problem;
using ::testing::HasSubstr;

class DeployErrors : public ::testing::Test {
 protected:
  void SetUp() override { files_.write("config/frame_source.yaml", "rate_hz: 30\n"); }

  std::vector<Problem> problems(const std::string& yaml) const { return files_.problems(yaml); }
  // A valid deployment whose one service has the given extra lines (from line 7 on).
  std::vector<Problem> service_problems(const std::string& lines) const {
    return problems(
        "mitori_deployment: 1\nname: lab\nhosts:\n  - name: here\n    services:\n"
        "      - name: camera\n" +
        lines + "        program: frame_source\n");
  }
  // A valid deployment with the given dds: lines (from line 4 on).
  std::vector<Problem> dds_problems(const std::string& lines) const {
    return problems("mitori_deployment: 1\nname: lab\ndds:\n" + lines + "hosts: [{name: here}]\n");
  }

  test::DeployFiles files_;
};

TEST_F(DeployErrors, SyntaxErrorIsOneProblemWithItsLine) {
  const auto found = problems("mitori_deployment: 1\nname: lab\nhosts: [unclosed\n");
  ASSERT_EQ(found.size(), 1u) << test::listing(found);
  EXPECT_GE(found[0].line, 3);
  EXPECT_THAT(found[0].message, HasSubstr("not valid YAML"));
  EXPECT_EQ(found[0].file, (files_.dir() / "lab.yaml").string());
}

TEST_F(DeployErrors, TopLevelMustBeAMap) {
  auto found = problems("- mitori_deployment: 1\n");
  ASSERT_EQ(found.size(), 1u);
  EXPECT_THAT(found[0].message, HasSubstr("not a map"));
  found = problems("");
  ASSERT_EQ(found.size(), 1u);
  EXPECT_THAT(found[0].message, HasSubstr("empty"));
}

TEST_F(DeployErrors, SchemaVersionIsRequiredAndMustBeOne) {
  expect_problem(problems("name: lab\nhosts: [{name: here}]\n"), "mitori_deployment", 0,
                 {"required", "mitori_deployment"});
  expect_problem(problems("mitori_deployment: 2\nname: lab\nhosts: [{name: here}]\n"), "mitori_deployment", 1,
                 {"'2'", "version 1"});
}

TEST_F(DeployErrors, RequiredKeysAreReportedAtTheMapMissingThem) {
  const auto found = problems(R"(mitori_deployment: 1
name: lab
hosts:
  - interface: eth0
    services:
      - program: frame_source
      - name: monitor
)");
  expect_problem(found, "hosts[0].name", 4, {"required key 'name'"});
  expect_problem(found, "hosts[0].services[0].name", 6, {"required"});
  expect_problem(found, "hosts[0].services[1].program", 7, {"required key 'program'"});
  const auto top = problems("mitori_deployment: 1\n");
  expect_problem(top, "name", 0, {"required"});
  expect_problem(top, "hosts", 0, {"required"});
}

TEST_F(DeployErrors, UnknownKeysAtEveryLevelNameTheKeyAndTheAllowedOnes) {
  const auto found = problems(R"(mitori_deployment: 1
name: lab
colour: blue
dds: {lease: 3}
hosts:
  - name: here
    adress: 10.0.0.1
    services:
      - name: camera
        program: frame_source
        confg: x.yaml
        restart: {polcy: never}
)");
  expect_problem(found, "colour", 3, {"unknown key 'colour'", "name, domain", "hosts"});
  expect_problem(found, "dds.lease", 4, {"'lease'", "lease_duration_s"});
  expect_problem(found, "hosts[0].adress", 7, {"'adress'", "address"});
  expect_problem(found, "hosts[0].services[0].confg", 11, {"'confg'", "config", "stop_timeout_s"});
  expect_problem(found, "hosts[0].services[0].restart.polcy", 12, {"'polcy'", "policy"});
  EXPECT_EQ(found.size(), 5u) << test::listing(found);
}

TEST_F(DeployErrors, RepeatedKeysAreReported) {
  expect_problem(problems("mitori_deployment: 1\nname: lab\nname: lab2\nhosts: [{name: h}]\n"), "name", 3,
                 {"twice", "line 2"});
}

TEST_F(DeployErrors, WrongTypesAreReported) {
  const auto found = problems(R"(mitori_deployment: 1
name: [lab]
domain: zero
dds: [1, 2]
hosts:
  - name: here
    multicast: maybe
    services: {name: camera}
  - name: there
    services:
      - [name, camera]
)");
  expect_problem(found, "name", 2, {"'[lab]'", "single value", "list"});
  expect_problem(found, "domain", 3, {"'zero'", "whole number"});
  expect_problem(found, "dds", 4, {"expected a map"});
  expect_problem(found, "hosts[0].multicast", 7, {"'maybe'", "true or false"});
  expect_problem(found, "hosts[0].services", 8, {"expected a list", "map"});
  expect_problem(found, "hosts[1].services[0]", 11, {"expected a map", "list"});
  expect_problem(problems("mitori_deployment: 1\nname: lab\nhosts: {name: here}\n"), "hosts", 3, {"expected a list"});
  expect_problem(problems("mitori_deployment: 1\nname: lab\nhosts: []\n"), "hosts", 3, {"at least one host"});
}

TEST_F(DeployErrors, NamesFollowTheirPatterns) {
  const auto found = problems(R"(mitori_deployment: 1
name: my lab
hosts:
  - name: vision/1
    services:
      - name: camera.front
        program: frame_source
      - name: a_service_name_that_is_far_too_long_to_be_useful_x
        program: frame_source
  - name: arm.lab-3
)");
  expect_problem(found, "name", 2, {"'my lab'", "1 to 32", "letters, digits _ -"});
  expect_problem(found, "hosts[0].name", 4, {"'vision/1'", "1 to 64"});
  expect_problem(found, "hosts[0].services[0].name", 6, {"'camera.front'", "1 to 48"});
  expect_problem(found, "hosts[0].services[1].name", 8, {"1 to 48"});
  EXPECT_EQ(found.size(), 4u) << test::listing(found);  // arm.lab-3 is a fine host name
  expect_problem(problems("mitori_deployment: 1\nname: " + std::string(33, 'a') + "\nhosts: [{name: h}]\n"), "name", 2,
                 {"1 to 32"});
}

TEST_F(DeployErrors, DomainIsBetween0And232) {
  expect_problem(problems("mitori_deployment: 1\nname: lab\ndomain: 233\nhosts: [{name: h}]\n"), "domain", 3,
                 {"'233'", "between 0 and 232"});
  expect_problem(problems("mitori_deployment: 1\nname: lab\ndomain: -1\nhosts: [{name: h}]\n"), "domain", 3,
                 {"between 0 and 232"});
  EXPECT_EQ(files_.parse("mitori_deployment: 1\nname: lab\ndomain: 232\nhosts: [{name: h}]\n").domain, 232);
}

TEST_F(DeployErrors, DuplicateNamesPointAtTheFirstUse) {
  const auto found = problems(R"(mitori_deployment: 1
name: lab
hosts:
  - name: vision
    services:
      - {name: camera, program: frame_source}
  - name: arm
    services:
      - {name: camera, program: frame_monitor}
  - name: vision
)");
  expect_problem(found, "hosts[1].services[0].name", 9, {"'camera'", "already used by hosts[0].services[0]", "line 6"});
  expect_problem(found, "hosts[2].name", 10, {"'vision'", "already used by hosts[0]", "line 4"});
}

TEST_F(DeployErrors, UnknownProgramListsTheKnownOnes) {
  expect_problem(problems("mitori_deployment: 1\nname: lab\nhosts:\n  - name: here\n"
                          "    services: [{name: camera, program: frame_sauce}]\n"),
                 "hosts[0].services[0].program", 5, {"'frame_sauce'", "frame_monitor, frame_source"});
}

TEST_F(DeployErrors, ReferencedFilesMustExist) {
  const auto found = problems(R"(mitori_deployment: 1
name: lab
qos_overrides: qos-missing.yaml
hosts:
  - name: here
    services:
      - name: camera
        program: frame_source
        config: config/nope.yaml
        qos_overrides: config
)");
  expect_problem(found, "qos_overrides", 3, {"no such file", (files_.dir() / "qos-missing.yaml").string()});
  expect_problem(found, "hosts[0].services[0].config", 9,
                 {"'config/nope.yaml'", "no such file", (files_.dir() / "config/nope.yaml").string()});
  expect_problem(found, "hosts[0].services[0].qos_overrides", 10, {"not a file"});
}

TEST_F(DeployErrors, InterfaceNamesFollowLinuxRules) {
  const auto interface = [&](const std::string& name) {
    return problems("mitori_deployment: 1\nname: lab\nhosts:\n  - name: here\n    interface: '" + name + "'\n");
  };
  expect_problem(interface("192.168.10.11"), "hosts[0].interface", 5, {"looks like an address", "address:"});
  expect_problem(interface("fe80::1"), "hosts[0].interface", 5, {"looks like an address"});
  expect_problem(interface("enp3s0f0np0-long"), "hosts[0].interface", 5, {"1 to 15"});
  expect_problem(interface(""), "hosts[0].interface", 5, {"1 to 15"});
  for (const char* bad : {"eth0:1", "eth 0", "a/b", "wl\tan"})
    expect_problem(interface(bad), "hosts[0].interface", 5, {"letters, digits _ . - @"});
  for (const char* bad : {".", ".."})
    expect_problem(interface(bad), "hosts[0].interface", 5, {"not an interface name"});
  for (const char* good : {"lo", "enp3s0", "eth0.100", "veth@if3", "br-lab_1"})
    EXPECT_NO_THROW(
        files_.parse("mitori_deployment: 1\nname: lab\nhosts:\n  - name: here\n"
                     "    interface: " +
                     std::string(good) + "\n"))
        << good;
}

TEST_F(DeployErrors, AddressesAreIpv4) {
  const auto address = [&](const std::string& text) {
    return "mitori_deployment: 1\nname: lab\nhosts:\n  - name: here\n    address: '" + text + "'\n";
  };
  for (const char* bad : {"300.1.1.1", "192.168.1", "vision.local", "fe80::1%eth0", ""})
    expect_problem(problems(address(bad)), "hosts[0].address", 5, {"not an IPv4 address"});
  // The generated config is UDP over IPv4: an IPv6 address would fail every service at start.
  for (const char* v6 : {"::1", "fe80::1", "2001:db8::17"})
    expect_problem(problems(address(v6)), "hosts[0].address", 5, {"IPv6", "IPv4"});
  for (const char* good : {"10.0.0.1", "127.0.0.1", "192.168.10.11"})
    EXPECT_NO_THROW(files_.parse(address(good))) << good;
}

TEST_F(DeployErrors, MulticastOffNeedsAnAddressOnEveryHost) {
  const auto found = problems(R"(mitori_deployment: 1
name: lab
hosts:
  - name: vision
    address: 10.0.0.1
  - name: arm
    multicast: false
  - name: laptop
)");
  expect_problem(found, "hosts[1].address", 6, {"host 'arm' has multicast off"});
  expect_problem(found, "hosts[2].address", 8, {"host 'arm' has multicast off"});
  EXPECT_EQ(found.size(), 2u) << test::listing(found);
  // With multicast everywhere, addresses stay optional.
  EXPECT_NO_THROW(files_.parse("mitori_deployment: 1\nname: lab\nhosts: [{name: a}, {name: b}]\n"));
}

TEST_F(DeployErrors, ServiceEnumsAreChecked) {
  auto found = service_problems("        log_level: verbose\n        restart: {policy: sometimes}\n");
  expect_problem(found, "hosts[0].services[0].log_level", 7,
                 {"'verbose'", "trace, debug, info, warn, error, critical, off"});
  expect_problem(found, "hosts[0].services[0].restart.policy", 8, {"'sometimes'", "never, on-failure, always"});
}

TEST_F(DeployErrors, RestartDelaysArePositiveAndOrdered) {
  auto found = service_problems(R"(        restart:
          initial_delay_s: 0
          max_delay_s: -1
          reset_after_s: soon
          max_restarts: -1
)");
  expect_problem(found, "hosts[0].services[0].restart.initial_delay_s", 8, {"more than 0"});
  expect_problem(found, "hosts[0].services[0].restart.max_delay_s", 9, {"more than 0"});
  expect_problem(found, "hosts[0].services[0].restart.reset_after_s", 10, {"'soon'", "number"});
  expect_problem(found, "hosts[0].services[0].restart.max_restarts", 11, {"0 or more"});
  // A larger initial delay than the default maximum is the initial delay's fault.
  found = service_problems("        restart: {initial_delay_s: 20}\n");
  expect_problem(found, "hosts[0].services[0].restart.initial_delay_s", 7,
                 {"max_delay_s (10) is less than initial_delay_s (20)"});
  found = service_problems("        restart: {initial_delay_s: 2, max_delay_s: 1.5}\n");
  expect_problem(found, "hosts[0].services[0].restart.max_delay_s", 7, {"(1.5)", "(2)"});
}

TEST_F(DeployErrors, SchedulingFieldsAreInRange) {
  const auto found = service_problems(R"(        cpu_affinity: [0, 1024, 3, 3]
        realtime_priority: 100
        stop_timeout_s: 0
)");
  expect_problem(found, "hosts[0].services[0].cpu_affinity[1]", 7, {"'1024'", "between 0 and 1023"});
  expect_problem(found, "hosts[0].services[0].cpu_affinity[3]", 7, {"CPU 3 is listed twice"});
  expect_problem(found, "hosts[0].services[0].realtime_priority", 8, {"between 0 and 99"});
  expect_problem(found, "hosts[0].services[0].stop_timeout_s", 9, {"more than 0"});
  expect_problem(service_problems("        realtime_priority: 1.5\n"), "hosts[0].services[0].realtime_priority", 7,
                 {"whole number"});
  expect_problem(service_problems("        cpu_affinity: 2\n"), "hosts[0].services[0].cpu_affinity", 7,
                 {"expected a list"});
}

TEST_F(DeployErrors, EnvAndArgsHoldSingleValues) {
  const auto found = service_problems(R"(        env:
          GOOD_NAME: 1
          1BAD: x
          BAD-DASH: y
          LISTED: [a, b]
        args: [--ok, [nested], {a: 1}]
)");
  expect_problem(found, "hosts[0].services[0].env.1BAD", 9, {"environment variable name"});
  expect_problem(found, "hosts[0].services[0].env.BAD-DASH", 10, {"environment variable name"});
  expect_problem(found, "hosts[0].services[0].env.LISTED", 11, {"single value"});
  expect_problem(found, "hosts[0].services[0].args[1]", 12, {"single value"});
  expect_problem(found, "hosts[0].services[0].args[2]", 12, {"single value"});
  EXPECT_EQ(found.size(), 5u) << test::listing(found);
  expect_problem(service_problems("        env: [A]\n"), "hosts[0].services[0].env", 7, {"expected a map"});
  expect_problem(service_problems("        args: {a: 1}\n"), "hosts[0].services[0].args", 7, {"expected a list"});
}

TEST_F(DeployErrors, EnvCannotOverrideWhatLaunchSets) {
  // A second CYCLONEDDS_URI in the environment would silently lose to the launcher's.
  for (const char* reserved : {"CYCLONEDDS_URI", "MITORI_HOST", "MITORI_DOMAIN"})
    expect_problem(service_problems("        env: {" + std::string(reserved) + ": x}\n"),
                   "hosts[0].services[0].env." + std::string(reserved), 7, {"set by mitori launch"});
}

TEST_F(DeployErrors, DdsSizesTakeCyclonesUnits) {
  const auto found = dds_problems(R"(  socket_receive_buffer: 10mb
  socket_send_buffer: 65500
  max_message_size: 64KiB
  fragment_size: 0B
)");
  expect_problem(found, "dds.socket_receive_buffer", 4, {"'10mb'", "65500B", "KiB"});
  expect_problem(found, "dds.socket_send_buffer", 5, {"'65500'", "expected a size"});
  // A UDP datagram over IPv4 carries at most 65507 bytes.
  expect_problem(found, "dds.max_message_size", 6, {"between 1B and 65507B"});
  expect_problem(dds_problems("  socket_receive_buffer: 3 GiB\n"), "dds.socket_receive_buffer", 4,
                 {"between 1B and 2147483647B"});
  expect_problem(found, "dds.fragment_size", 7, {"between 1B and 65535B"});
  for (const char* bad : {"MB", "1.2.3MB", "1,5MB", "-1MB", "2 TiB", "10 MB "})
    expect_problem(dds_problems("  socket_send_buffer: '" + std::string(bad) + "'\n"), "dds.socket_send_buffer", 4,
                   {"expected a size"});
  for (const char* good : {"10MB", "65500B", "2 MiB", "512kB", "64KiB", "1GB", "1.5MB", ".5MB"})
    EXPECT_NO_THROW(files_.parse("mitori_deployment: 1\nname: lab\ndds:\n  socket_receive_buffer: " +
                                 std::string(good) + "\nhosts: [{name: here}]\n"))
        << good;
}

TEST_F(DeployErrors, FragmentMustFitInAMessage) {
  expect_problem(dds_problems("  fragment_size: 65100B\n"), "dds.fragment_size", 4, {"65100B", "65500B", "minus 500B"});
  expect_problem(dds_problems("  max_message_size: 32kB\n"), "dds.max_message_size", 4, {"fragment_size (62000B)"});
  EXPECT_NO_THROW(
      files_.parse("mitori_deployment: 1\nname: lab\ndds: {fragment_size: 65000B}\n"
                   "hosts: [{name: here}]\n"));
}

TEST_F(DeployErrors, DdsNumbersAreInRange) {
  auto found = dds_problems("  max_participants: 0\n  lease_duration_s: 0\n");
  expect_problem(found, "dds.max_participants", 4, {"between 1 and 120"});
  expect_problem(found, "dds.lease_duration_s", 5, {"more than 0"});
  expect_problem(dds_problems("  max_participants: 121\n"), "dds.max_participants", 4, {"between 1 and 120"});
  expect_problem(dds_problems("  lease_duration_s: .inf\n"), "dds.lease_duration_s", 4, {"number"});
}

TEST_F(DeployErrors, EveryProblemOfAFileIsReportedOnePerLine) {
  const std::string yaml = R"(mitori_deployment: 1
name: lab
domain: 999
hosts:
  - name: vision
    interface: 10.0.0.1
    services:
      - name: camera
        program: nope
        log_level: loud
        cpu_affinity: [2000]
)";
  try {
    files_.parse(yaml);
    FAIL() << "expected a DeploymentError";
  } catch (const DeploymentError& e) {
    const auto& found = e.problems();
    ASSERT_EQ(found.size(), 5u) << e.what();
    expect_problem(found, "domain", 3, {"999"});
    expect_problem(found, "hosts[0].interface", 6, {"looks like an address"});
    expect_problem(found, "hosts[0].services[0].program", 9, {"nope"});
    expect_problem(found, "hosts[0].services[0].log_level", 10, {"loud"});
    expect_problem(found, "hosts[0].services[0].cpu_affinity[0]", 11, {"2000"});
    // In file order, one per line, each with file:line.
    std::string expected;
    for (const auto& p : found) expected += (expected.empty() ? "" : "\n") + p.to_string();
    EXPECT_EQ(std::string(e.what()), expected);
    for (std::size_t i = 1; i < found.size(); ++i) EXPECT_LE(found[i - 1].line, found[i].line);
    EXPECT_THAT(e.what(), HasSubstr((files_.dir() / "lab.yaml").string() + ":3: domain: "));
  }
}

}  // namespace
}  // namespace mitori::deploy
