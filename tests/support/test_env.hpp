// What every mitori test process shares: its own DDS domain (from CTest) and the shipped QoS.
#pragma once

#include <dds/dds.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "mitori/qos/catalogue.hpp"

namespace mitori::testing {

// CTest gives every test executable a domain of its own (tests/CMakeLists.txt), so parallel
// tests never see each other; running a test binary by hand without it is a mistake we name.
inline dds_domainid_t test_domain() {
  const char* env = std::getenv("MITORI_TEST_DOMAIN");
  if (env == nullptr) {
    ADD_FAILURE() << "MITORI_TEST_DOMAIN is not set; run the test through ctest";
    std::abort();
  }
  return static_cast<dds_domainid_t>(std::stoul(env));
}

inline const qos::QosConfig& shipped_qos() {
  static const qos::QosConfig config = qos::QosConfig::load_default();
  return config;
}

}  // namespace mitori::testing
