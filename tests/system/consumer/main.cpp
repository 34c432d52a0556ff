// Publishes one health sample through the installed mesh layer and reads it back.
#include <cstdio>
#include <string>

#include "mitori/mesh/mesh.hpp"

int main(int argc, char** argv) {
  using namespace std::chrono_literals;
  const auto domain = static_cast<dds_domainid_t>(argc > 1 ? std::stoi(argv[1]) : 0);
  const auto qos = mitori::qos::QosConfig::load_default();
  const mitori::mesh::Participant pp(domain, qos);
  mitori::mesh::Writer<mitori_system_Health> w(pp, "health");
  mitori::mesh::Reader<mitori_system_Health> r(pp, "health");
  mitori_system_Health h{};
  mitori::idl::copy_bounded(h.service, "consumer");
  if (!w.wait_for_readers(1, 5s) || !w.write(h)) return 1;
  for (auto s : r.take(5s)) {
    if (s.valid() && std::string(s.data.service) == "consumer") {
      std::puts("consumer: round trip through the installed package");
      return 0;
    }
  }
  return 1;
}
