// What a deployment generates per host: the Cyclone DDS XML and the systemd unit.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <regex>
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
      - {name: camera, program: frame_source}
      - {name: monitor, program: frame_monitor, stop_timeout_s: 3}
  - name: arm
    address: 192.168.10.12
    multicast: false
    services:
      - {name: arm_control, program: frame_monitor, realtime_priority: 80, stop_timeout_s: 8.5}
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
  SystemdOptions options_{"/usr/local/bin/mitori", "", "/var/log/mitori"};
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
  EXPECT_THROW(systemd_unit(lab_, "kitchen", options_), std::invalid_argument);
}

TEST_F(DeployGenerate, SystemdUnitLaunchesTheHost) {
  const std::string unit = systemd_unit(lab_, "vision", options_);
  EXPECT_THAT(unit, HasSubstr("\nExecStart=/usr/local/bin/mitori launch " + lab_.file.string() +
                              " --host vision --log-dir /var/log/mitori/lab/vision --no-color\n"));
  for (const char* line :
       {"[Unit]\n", "Description=mitori deployment lab on host vision\n", "Wants=network-online.target\n",
        "After=network-online.target\n", "[Service]\n", "Type=simple\n", "KillMode=mixed\n", "KillSignal=SIGTERM\n",
        "Restart=on-failure\n", "RestartSec=2\n", "StartLimitIntervalSec=0\n", "LogsDirectory=mitori/lab/vision\n",
        "LimitNOFILE=65536\n", "[Install]\n", "WantedBy=multi-user.target\n"})
    EXPECT_THAT(unit, HasSubstr(line));
  EXPECT_LT(unit.find("[Unit]"), unit.find("[Service]"));
  EXPECT_LT(unit.find("[Service]"), unit.find("[Install]"));
  // Its longest stop_timeout_s is the default 5 s, plus the launcher's margin.
  EXPECT_THAT(unit, HasSubstr("\nTimeoutStopSec=10\n"));
  EXPECT_THAT(unit, Not(HasSubstr("LimitRTPRIO")));
  EXPECT_THAT(unit, Not(HasSubstr("LimitMEMLOCK")));
  EXPECT_THAT(unit, Not(HasSubstr("User=")));
}

TEST_F(DeployGenerate, SystemdUnitRaisesLimitsOnlyForRealtimeServices) {
  const std::string unit = systemd_unit(lab_, "arm", options_);
  EXPECT_THAT(unit, HasSubstr("\nLimitRTPRIO=99\n"));
  EXPECT_THAT(unit, HasSubstr("\nLimitMEMLOCK=infinity\n"));
  EXPECT_THAT(unit, HasSubstr("\nTimeoutStopSec=14\n"));  // 8.5 + 5, rounded up
  const std::string hand = systemd_unit(lab_, "hand", options_);
  EXPECT_THAT(hand, Not(HasSubstr("LimitRTPRIO")));
  EXPECT_THAT(hand, HasSubstr("\nTimeoutStopSec=5\n"));  // no services: the margin only
}

TEST_F(DeployGenerate, SystemdUnitSetsUserAndQuotesPaths) {
  Deployment d = lab_;
  d.file = "/srv/lab files/100%/lab.yaml";
  SystemdOptions options{"/opt/mitori tools/bin/mitori", "robot", "/var/log/mitori"};
  const std::string unit = systemd_unit(d, "vision", options);
  EXPECT_THAT(unit, HasSubstr("\nUser=robot\n"));
  EXPECT_THAT(unit, HasSubstr("\nExecStart=\"/opt/mitori tools/bin/mitori\" launch "
                              "\"/srv/lab files/100%%/lab.yaml\" --host vision"));
}

TEST_F(DeployGenerate, SystemdUnitKeepsTheFilesOwnLogDir) {
  Deployment d = lab_;
  d.log_dir = "/data/logs/lab";
  EXPECT_THAT(systemd_unit(d, "vision", options_), HasSubstr(" --log-dir /data/logs/lab/vision --no-color\n"));
}

}  // namespace
}  // namespace mitori::deploy
