// The Cyclone DDS configuration of one host, after deploy/cyclone/loopback.xml: the same
// delivery and linger settings, with the host's network, discovery and sizes filled in.
#include <sstream>
#include <string>
#include <vector>

#include "host_lookup.hpp"
#include "mitori/deploy/deployment.hpp"
#include "values.hpp"

namespace mitori::deploy {

namespace {

std::string escape_xml(const std::string& text) {
  std::string escaped;
  for (const char c : text) {
    switch (c) {
      case '&': escaped += "&amp;"; break;
      case '<': escaped += "&lt;"; break;
      case '>': escaped += "&gt;"; break;
      case '"': escaped += "&quot;"; break;
      case '\'': escaped += "&apos;"; break;
      default: escaped += c;
    }
  }
  return escaped;
}

// "--" may not appear inside an XML comment, and a path may well contain it.
std::string comment_safe(std::string text) {
  for (auto at = text.find("--"); at != std::string::npos; at = text.find("--", at)) text.replace(at, 2, "- -");
  return text;
}

// A unicast host is found only at the addresses it is given, its own included (Cyclone stops
// adding the local interface once Peers is set); a multicast host finds the others by
// multicast and needs only the unicast ones listed.
std::vector<std::string> peer_addresses(const Deployment& deployment, const HostSpec& host) {
  std::vector<std::string> peers;
  for (const auto& other : deployment.hosts) {
    if (other.address.empty() || (host.multicast && other.multicast)) continue;
    bool listed = false;
    for (const auto& peer : peers) listed = listed || peer == other.address;
    if (!listed) peers.push_back(other.address);
  }
  return peers;
}

void write_general(std::ostream& xml, const Deployment& deployment, const HostSpec& host) {
  xml << "    <General>\n";
  if (!host.interface.empty())
    xml << "      <Interfaces><NetworkInterface name=\"" << escape_xml(host.interface) << "\"/></Interfaces>\n";
  else if (!host.address.empty())
    xml << "      <Interfaces><NetworkInterface address=\"" << escape_xml(host.address) << "\"/></Interfaces>\n";
  if (!host.multicast) xml << "      <!-- This network cannot do multicast: discovery goes to the Peers below. -->\n";
  xml << "      <AllowMulticast>" << (host.multicast ? "true" : "false") << "</AllowMulticast>\n"
      << "      <!-- Large samples (depth frames) go in few datagrams, each fragment one DDSI\n"
      << "           submessage with room left for the headers. -->\n"
      << "      <MaxMessageSize>" << escape_xml(deployment.dds.max_message_size) << "</MaxMessageSize>\n"
      << "      <FragmentSize>" << escape_xml(deployment.dds.fragment_size) << "</FragmentSize>\n"
      << "    </General>\n";
}

void write_discovery(std::ostream& xml, const Deployment& deployment, const HostSpec& host) {
  xml << "    <Discovery>\n"
      << "      <!-- Unicast discovery reaches a process by its participant index; the default\n"
      << "           range admits only ~9 processes per host, a mesh plus tools needs more. -->\n"
      << "      <ParticipantIndex>auto</ParticipantIndex>\n"
      << "      <MaxAutoParticipantIndex>" << deployment.dds.max_participants << "</MaxAutoParticipantIndex>\n";
  const auto peers = peer_addresses(deployment, host);
  if (!peers.empty()) {
    const char* why = host.multicast ? "The hosts without multicast, so both sides find each other at once."
                                     : "Every host, this one included, for the other processes on it.";
    xml << "      <!-- " << why << " -->\n      <Peers>";
    for (const auto& peer : peers) xml << "<Peer Address=\"" << escape_xml(peer) << "\"/>";
    xml << "</Peers>\n";
  }
  xml << "      <!-- A silent peer is dropped after this long: longer than a link hiccup, shorter\n"
      << "           than an operator's patience. -->\n"
      << "      <LeaseDuration>" << detail::format_number(deployment.dds.lease_duration_s) << " s</LeaseDuration>\n"
      << "    </Discovery>\n";
}

void write_internal(std::ostream& xml, const Deployment& deployment) {
  xml << "    <Internal>\n"
      << "      <!-- Control writers use transport_priority 1 (qos/profiles.yaml): their\n"
      << "           samples are delivered on the receive thread, everything else through\n"
      << "           the delivery queue. -->\n"
      << "      <SynchronousDeliveryPriorityThreshold>1</SynchronousDeliveryPriorityThreshold>\n"
      << "      <!-- Room for depth frames in flight (the OS default is ~208 KB); the kernel\n"
      << "           caps what is asked for at net.core.rmem_max / wmem_max. -->\n"
      << "      <SocketReceiveBufferSize min=\"default\" max=\"" << escape_xml(deployment.dds.socket_receive_buffer)
      << "\"/>\n"
      << "      <SocketSendBufferSize min=\"default\" max=\"" << escape_xml(deployment.dds.socket_send_buffer)
      << "\"/>\n"
      << "      <!-- A deleted reliable writer waits this long for acknowledgements of what\n"
      << "           it wrote last (default 1 s); a stopping service must be gone within\n"
      << "           1 s. -->\n"
      << "      <WriterLingerDuration>200 ms</WriterLingerDuration>\n"
      << "    </Internal>\n";
}

}  // namespace

std::string cyclone_xml(const Deployment& deployment, const std::string& host_name) {
  const auto& host = detail::host_or_throw(deployment, host_name);
  std::ostringstream xml;
  const std::string header =
      "Generated by mitori for host '" + host.name + "' of deployment '" + deployment.name + "'\n     from " +
      deployment.file.string() +
      ".\n     Do not edit: change the deployment file instead. mitori launch writes a fresh one\n"
      "     at every start; mitori deploy config prints it.\n"
      "     For any domain (the services and tools say which: domain " +
      std::to_string(deployment.domain) +
      " in this deployment),\n     so a tool given this file without --domain still gets its network settings.";
  xml << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<!-- " << comment_safe(header) << " -->\n"
      << "<CycloneDDS xmlns=\"https://cdds.io/config\">\n"
      << "  <Domain Id=\"any\">\n";
  write_general(xml, deployment, host);
  write_discovery(xml, deployment, host);
  write_internal(xml, deployment);
  xml << "  </Domain>\n"
      << "</CycloneDDS>\n";
  return xml.str();
}

}  // namespace mitori::deploy
