// What a deployment generates per host: the Cyclone DDS XML and the systemd units.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <regex>
#include <sstream>
#include <stdexcept>

#include "deploy_test_support.hpp"

namespace mitori::deploy {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const char* const kLab = R"(mitori_deployment: 1
name: lab
domain: 7
dds: {lease_duration_s: 2.5, max_participants: 80, socket_send_buffer: 4 MiB}
hosts:
  - name: vision
    interface: enp3s0
    address: 192.168.10.11
    services:
      - {name: camera, program: frame_source, env: {SPDLOG_LEVEL: "50% \"x\""}}
      - name: monitor
        program: frame_monitor
        stop_timeout_s: 3
        restart: {policy: always, initial_delay_s: 0.2, max_restarts: 4, reset_after_s: 20}
  - name: arm
    address: 192.168.10.12
    multicast: false
    services:
      - {name: arm_control, program: frame_monitor, realtime_priority: 80, cpu_affinity: [1, 3],
         stop_timeout_s: 8.5, restart: {policy: never}}
  - name: hand
    address: 192.168.10.13
    multicast: false
  - name: laptop
    address: 192.168.10.50
)";

// Tags open and close in order; comments and the declaration aside. Returns what is wrong.
std::string tag_balance_problem(const std::string& xml) {
  std::vector<std::string> open;
  std::size_t at = 0;
  while ((at = xml.find('<', at)) != std::string::npos) {
    if (xml.compare(at, 4, "<!--") == 0) {
      const auto end = xml.find("-->", at + 4);
      if (end == std::string::npos) return "unterminated comment";
      if (xml.substr(at + 4, end - at - 4).find("--") != std::string::npos) return "'--' inside a comment";
      at = end + 3;
      continue;
    }
    const auto end = xml.find('>', at);
    if (end == std::string::npos) return "unterminated tag";
    const std::string tag = xml.substr(at + 1, end - at - 1);
    at = end + 1;
    if (tag.front() == '?') continue;
    const bool closing = tag.front() == '/';
    const std::string body = closing ? tag.substr(1) : tag;
    const std::string name = body.substr(0, body.find_first_of(" /"));
    if (closing) {
      if (open.empty() || open.back() != name) return "</" + name + "> closes nothing open";
      open.pop_back();
    } else if (tag.back() != '/') {
      open.push_back(name);
    }
  }
  return open.empty() ? "" : "<" + open.back() + "> is never closed";
}

std::string peers_of(const std::string& xml) {
  std::smatch match;
  return std::regex_search(xml, match, std::regex("<Peers>.*</Peers>")) ? match.str() : "";
}

class DeployGenerate : public ::testing::Test {
 protected:
  test::DeployFiles files_;
  Deployment lab_ = files_.parse(kLab);
  SystemdOptions options_{"/opt/mitori", "mitori", ""};
};

TEST_F(DeployGenerate, UnicastHostListsEveryHostAsPeerItselfIncluded) {
  const std::string xml = cyclone_xml(lab_, "arm");
  EXPECT_EQ(tag_balance_problem(xml), "");
  EXPECT_THAT(xml, HasSubstr("<AllowMulticast>false</AllowMulticast>"));
  EXPECT_EQ(peers_of(xml),
            "<Peers><Peer Address=\"192.168.10.11\"/><Peer Address=\"192.168.10.12\"/>"
            "<Peer Address=\"192.168.10.13\"/><Peer Address=\"192.168.10.50\"/></Peers>");
  // No interface name: Cyclone picks the interface by the host's address.
  EXPECT_THAT(xml, HasSubstr("<Interfaces><NetworkInterface address=\"192.168.10.12\"/></Interfaces>"));
}

TEST_F(DeployGenerate, MulticastHostListsOnlyTheUnicastHosts) {
  const std::string xml = cyclone_xml(lab_, "vision");
  EXPECT_EQ(tag_balance_problem(xml), "");
  EXPECT_THAT(xml, HasSubstr("<AllowMulticast>true</AllowMulticast>"));
  EXPECT_EQ(peers_of(xml), "<Peers><Peer Address=\"192.168.10.12\"/><Peer Address=\"192.168.10.13\"/></Peers>");
  EXPECT_THAT(xml, HasSubstr("<Interfaces><NetworkInterface name=\"enp3s0\"/></Interfaces>"));
}

TEST_F(DeployGenerate, XmlCarriesTheDeploymentsSettings) {
  const std::string xml = cyclone_xml(lab_, "laptop");
  EXPECT_THAT(xml, HasSubstr("<?xml version=\"1.0\" encoding=\"UTF-8\"?>"));
  EXPECT_THAT(xml, HasSubstr("<CycloneDDS xmlns=\"https://cdds.io/config\">"));
  EXPECT_THAT(xml, HasSubstr("<Domain Id=\"any\">"));
  EXPECT_THAT(xml, HasSubstr("domain 7 in this deployment"));
  EXPECT_THAT(xml, HasSubstr("Generated"));
  EXPECT_THAT(xml, HasSubstr(lab_.file.string()));
  EXPECT_THAT(xml, HasSubstr("host 'laptop'"));
  EXPECT_THAT(xml, HasSubstr("<MaxMessageSize>65500B</MaxMessageSize>"));
  EXPECT_THAT(xml, HasSubstr("<FragmentSize>62000B</FragmentSize>"));
  EXPECT_THAT(xml, HasSubstr("<ParticipantIndex>auto</ParticipantIndex>"));
  EXPECT_THAT(xml, HasSubstr("<MaxAutoParticipantIndex>80</MaxAutoParticipantIndex>"));
  EXPECT_THAT(xml, HasSubstr("<LeaseDuration>2.5 s</LeaseDuration>"));
  EXPECT_THAT(xml, HasSubstr("<SocketReceiveBufferSize min=\"default\" max=\"10MB\"/>"));
  EXPECT_THAT(xml, HasSubstr("<SocketSendBufferSize min=\"default\" max=\"4 MiB\"/>"));
  EXPECT_THAT(xml, HasSubstr("<SynchronousDeliveryPriorityThreshold>1</SynchronousDeliveryPriorityThreshold>"));
  EXPECT_THAT(xml, HasSubstr("<WriterLingerDuration>200 ms</WriterLingerDuration>"));
  EXPECT_EQ(tag_balance_problem(xml), "");
}

TEST_F(DeployGenerate, AllMulticastNeedsNoPeersAndNoInterface) {
  const Deployment d = files_.parse("mitori_deployment: 1\nname: lab\nhosts: [{name: a}, {name: b}]\n");
  const std::string xml = cyclone_xml(d, "a");
  EXPECT_EQ(peers_of(xml), "");
  EXPECT_THAT(xml, Not(HasSubstr("<Interfaces>")));
  EXPECT_THAT(xml, HasSubstr("<LeaseDuration>5 s</LeaseDuration>"));
  EXPECT_THAT(xml, HasSubstr("<Domain Id=\"any\">"));
  EXPECT_EQ(tag_balance_problem(xml), "");
}

TEST_F(DeployGenerate, XmlEscapesWhatItQuotes) {
  // Generators take any Deployment, not only parsed ones.
  Deployment d = lab_;
  d.file = "/tmp/a--b/lab.yaml";
  d.hosts[0].interface = "a\"<&>'b";
  const std::string xml = cyclone_xml(d, "vision");
  EXPECT_THAT(xml, HasSubstr("name=\"a&quot;&lt;&amp;&gt;&apos;b\""));
  EXPECT_EQ(tag_balance_problem(xml), "");
}

TEST_F(DeployGenerate, UnknownHostNamesTheKnownOnes) {
  try {
    cyclone_xml(lab_, "kitchen");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'kitchen'"));
    EXPECT_THAT(e.what(), HasSubstr("vision, arm, hand, laptop"));
  }
  EXPECT_THROW(systemd_units(lab_, "kitchen", options_), std::invalid_argument);
}

// The unit of that name among a host's, or a test failure.
std::string unit_named(const std::vector<UnitFile>& units, const std::string& name) {
  for (const auto& u : units)
    if (u.name == name) return u.text;
  ADD_FAILURE() << "no unit " << name;
  return "";
}

// The values of every `key=` line of a unit, in order.
std::vector<std::string> settings(const std::string& unit, const std::string& key) {
  std::vector<std::string> out;
  std::istringstream in(unit);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + "=", 0) == 0) out.push_back(line.substr(key.size() + 1));
  return out;
}

TEST_F(DeployGenerate, SystemdGivesEachServiceAUnitAndATargetGroupsThem) {
  const auto units = systemd_units(lab_, "vision", options_);
  std::vector<std::string> names;
  for (const auto& u : units) names.push_back(u.name);
  EXPECT_THAT(names,
              ::testing::ElementsAre("mitori-lab-camera.service", "mitori-lab-monitor.service", "mitori-lab.target"));
  const std::string target = unit_named(units, "mitori-lab.target");
  EXPECT_THAT(settings(target, "Wants"),
              ::testing::ElementsAre("mitori-lab-camera.service", "mitori-lab-monitor.service"));
  EXPECT_THAT(settings(target, "WantedBy"), ::testing::ElementsAre("multi-user.target"));
  for (const char* name : {"mitori-lab-camera.service", "mitori-lab-monitor.service"}) {
    const std::string unit = unit_named(units, name);
    EXPECT_THAT(settings(unit, "PartOf"), ::testing::ElementsAre("mitori-lab.target")) << name;
    EXPECT_THAT(settings(unit, "WantedBy"), ::testing::ElementsAre("mitori-lab.target")) << name;
  }
}

TEST_F(DeployGenerate, SystemdServiceIsNotifiedSupervisedAndUnprivileged) {
  const std::string unit = unit_named(systemd_units(lab_, "vision", options_), "mitori-lab-camera.service");
  for (const char* line :
       {"[Unit]\n", "Description=mitori lab: camera (frame_source) on vision\n", "After=network-online.target\n",
        "[Service]\n", "Type=notify\n", "NotifyAccess=main\n", "User=mitori\n", "Group=mitori\n",
        "SyslogIdentifier=camera\n", "Restart=on-failure\n", "RestartSec=0.5\n", "TimeoutStopSec=5\n",
        "StartLimitIntervalSec=0\n", "NoNewPrivileges=yes\n", "[Install]\n"})
    EXPECT_THAT(unit, HasSubstr(line));
  EXPECT_LT(unit.find("[Unit]"), unit.find("[Service]"));
  EXPECT_LT(unit.find("[Service]"), unit.find("[Install]"));
  // The file's lease is 2.5 s; the watchdog never goes below 3 s.
  EXPECT_THAT(settings(unit, "WatchdogSec"), ::testing::ElementsAre("3"));
  EXPECT_THAT(unit, Not(HasSubstr("CPUAffinity")));
  EXPECT_THAT(unit, Not(HasSubstr("LimitRTPRIO")));
  EXPECT_THAT(unit, Not(HasSubstr("CPUScheduling")));
}

TEST_F(DeployGenerate, SystemdServiceRunsWhatLaunchRunsFromThePrefix) {
  const std::string unit = unit_named(systemd_units(lab_, "vision", options_), "mitori-lab-camera.service");
  const std::string xml = "/run/mitori-lab/camera/cyclone-vision.xml";
  const ServiceCommand command = service_command(lab_, lab_.hosts[0], lab_.hosts[0].services[0], xml);
  std::string exec = "/opt/mitori/bin/" + command.executable;
  for (const auto& a : command.args) exec += " " + a;
  EXPECT_THAT(settings(unit, "ExecStart"), ::testing::ElementsAre(exec));
  EXPECT_THAT(exec, HasSubstr("--name camera --domain 7 --dds-config " + xml + " --log-level info"));
  // The host's DDS config is made from the file at every start, into the service's own folder.
  EXPECT_THAT(settings(unit, "RuntimeDirectory"), ::testing::ElementsAre("mitori-lab/camera"));
  EXPECT_THAT(settings(unit, "ExecStartPre"),
              ::testing::ElementsAre("/opt/mitori/bin/mitori deploy config " + lab_.file.string() +
                                     " --host vision --output " + xml));
  // Specifiers are doubled, quotes escaped.
  EXPECT_THAT(settings(unit, "Environment"),
              ::testing::ElementsAre("\"CYCLONEDDS_URI=file://" + xml + "\"", "\"MITORI_HOST=vision\"",
                                     "\"SPDLOG_LEVEL=50%% \\\"x\\\"\""));
}

TEST_F(DeployGenerate, SystemdRestartFollowsTheFile) {
  const auto vision = systemd_units(lab_, "vision", options_);
  const std::string monitor = unit_named(vision, "mitori-lab-monitor.service");
  EXPECT_THAT(settings(monitor, "Restart"), ::testing::ElementsAre("always"));
  EXPECT_THAT(settings(monitor, "RestartSec"), ::testing::ElementsAre("0.2"));
  EXPECT_THAT(settings(monitor, "TimeoutStopSec"), ::testing::ElementsAre("3"));
  // Four restarts, each 0.2 s after a crash, within a healthy run's 20 s: then systemd gives up.
  EXPECT_THAT(settings(monitor, "StartLimitBurst"), ::testing::ElementsAre("5"));
  EXPECT_THAT(settings(monitor, "StartLimitIntervalSec"), ::testing::ElementsAre("25"));
  const std::string arm = unit_named(systemd_units(lab_, "arm", options_), "mitori-lab-arm_control.service");
  EXPECT_THAT(settings(arm, "Restart"), ::testing::ElementsAre("no"));
}

TEST_F(DeployGenerate, SystemdRaisesLimitsAndPinsOnlyWhereTheFileAsks) {
  const std::string unit = unit_named(systemd_units(lab_, "arm", options_), "mitori-lab-arm_control.service");
  EXPECT_THAT(settings(unit, "CPUSchedulingPolicy"), ::testing::ElementsAre("fifo"));
  EXPECT_THAT(settings(unit, "CPUSchedulingPriority"), ::testing::ElementsAre("80"));
  EXPECT_THAT(settings(unit, "LimitRTPRIO"), ::testing::ElementsAre("80"));
  EXPECT_THAT(settings(unit, "LimitMEMLOCK"), ::testing::ElementsAre("infinity"));
  EXPECT_THAT(settings(unit, "CPUAffinity"), ::testing::ElementsAre("1 3"));
  EXPECT_THAT(settings(unit, "TimeoutStopSec"), ::testing::ElementsAre("8.5"));
}

TEST_F(DeployGenerate, SystemdWritesNothingForAHostWithoutServices) {
  EXPECT_TRUE(systemd_units(lab_, "hand", options_).empty());
  EXPECT_TRUE(systemd_units(lab_, "laptop", options_).empty());
}

TEST_F(DeployGenerate, SystemdSetsUserAndGroupAndQuotesPaths) {
  Deployment d = lab_;
  d.file = "/srv/lab files/100%/lab.yaml";
  const SystemdOptions options{"/opt/mitori tools", "robot", "lab"};
  const std::string unit = unit_named(systemd_units(d, "vision", options), "mitori-lab-camera.service");
  EXPECT_THAT(settings(unit, "User"), ::testing::ElementsAre("robot"));
  EXPECT_THAT(settings(unit, "Group"), ::testing::ElementsAre("lab"));
  EXPECT_THAT(settings(unit, "ExecStart"),
              ::testing::ElementsAre(HasSubstr("\"/opt/mitori tools/bin/mitori-frame-source\" --name camera")));
  EXPECT_THAT(settings(unit, "ExecStartPre"),
              ::testing::ElementsAre(HasSubstr("\"/opt/mitori tools/bin/mitori\" deploy config "
                                               "\"/srv/lab files/100%%/lab.yaml\" --host vision")));
}

}  // namespace
}  // namespace mitori::deploy
