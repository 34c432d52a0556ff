// The rules for deployment values that are more than a number in a range: names, network
// interfaces and addresses, Cyclone memory sizes. Each says why a value is bad, or nothing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace mitori::deploy::detail {

// Names that end up in file names, unit names and command lines: letters, digits and a few
// punctuation characters that need no quoting anywhere.
struct NameRule {
  std::string_view punctuation;  // allowed besides letters and digits
  std::size_t max_length;
};
inline constexpr NameRule kDeploymentName{"_-", 32};
inline constexpr NameRule kHostName{"_.-", 64};  // what `hostname` prints
inline constexpr NameRule kServiceName{"_-", 48};

std::optional<std::string> name_problem(const std::string& name, const NameRule& rule);
std::optional<std::string> env_name_problem(const std::string& name);

bool is_ip_address(const std::string& text);  // IPv4 or IPv6, as inet_pton reads them
std::optional<std::string> address_problem(const std::string& text);
// Linux's rules (dev_valid_name), narrowed to the characters real interfaces use.
std::optional<std::string> interface_problem(const std::string& name);

// The shortest text that reads back as the same double: 5 -> "5", 2.5 -> "2.5".
std::string format_number(double value);

// A Cyclone memory size ("65500B", "512kB", "2 MiB") in bytes; nothing when Cyclone would not
// read it. Cyclone keeps sizes in 32 bits (fragments in 16); the caller checks the range.
// Cyclone counts kB and MB in powers of 1024, like KiB and MiB.
std::optional<std::int64_t> memsize_bytes(const std::string& text);
inline constexpr const char* kMemsizeForm =
    "expected a size such as 65500B, 512kB, 10MB or 2 MiB (units B, kB, KiB, MB, MiB, GB, GiB)";

}  // namespace mitori::deploy::detail
