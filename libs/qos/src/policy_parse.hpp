// The YAML side of the policy table, for the profile loader.
#pragma once

#include <functional>
#include <string_view>

#include "mitori/qos/policy_table.hpp"
#include "yaml_errors.hpp"

namespace mitori::qos::detail {

// Sets what one policy entry of a file names; fields it leaves out keep their value.
using PolicyStep = std::function<void(Policies&)>;

PolicyStep parse_policy(PolicyId id, const Context& c, const YAML::Node& n);

// The table entry with this key, or null.
const PolicyInfo* find_policy(std::string_view key);

}  // namespace mitori::qos::detail
