#include "values.hpp"

#include "mitori/deploy/deployment.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

namespace mitori::deploy::detail {

namespace {

bool is_ascii_alnum(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; }

std::string spelled_out(std::string_view punctuation) {
  std::string text = "letters, digits";
  for (const char c : punctuation) text += std::string(" ") + c;
  return text;
}

}  // namespace

std::optional<std::string> name_problem(const std::string& name, const NameRule& rule) {
  const bool fits = !name.empty() && name.size() <= rule.max_length;
  bool allowed = true;
  for (const char c : name)
    allowed = allowed && (is_ascii_alnum(c) || rule.punctuation.find(c) != std::string_view::npos);
  if (fits && allowed) return std::nullopt;
  return "must be 1 to " + std::to_string(rule.max_length) + " of " + spelled_out(rule.punctuation);
}

std::optional<std::string> env_name_problem(const std::string& name) {
  bool valid = !name.empty() && std::isdigit(static_cast<unsigned char>(name.front())) == 0;
  for (const char c : name) valid = valid && (is_ascii_alnum(c) || c == '_');
  if (!valid) return "not an environment variable name ([A-Za-z_][A-Za-z0-9_]*)";
  // mitori launch sets these from the file; a second value would silently lose.
  for (const char* reserved : kReservedEnvironment)
    if (name == reserved) return "set by mitori launch from the deployment (dds, hosts, domain); not settable here";
  return std::nullopt;
}

bool is_ip_address(const std::string& text) {
  unsigned char buffer[sizeof(struct in6_addr)];
  return inet_pton(AF_INET, text.c_str(), buffer) == 1 || inet_pton(AF_INET6, text.c_str(), buffer) == 1;
}

std::optional<std::string> address_problem(const std::string& text) {
  unsigned char buffer[sizeof(struct in_addr)];
  if (inet_pton(AF_INET, text.c_str(), buffer) == 1) return std::nullopt;
  // The generated config speaks UDP over IPv4; IPv6 would need udp6 on every host at once.
  if (is_ip_address(text)) return "an IPv6 address: deployments use IPv4 addresses";
  return "not an IPv4 address";
}

std::optional<std::string> interface_problem(const std::string& name) {
  // Checked first: "192.168.10.11" is otherwise a perfectly shaped interface name.
  if (is_ip_address(name)) return "looks like an address: use address: for it";
  constexpr std::size_t kMaxLength = 15;  // IFNAMSIZ - 1
  if (name.empty() || name.size() > kMaxLength)
    return "an interface name has 1 to " + std::to_string(kMaxLength) + " characters";
  if (name == "." || name == "..") return "not an interface name";
  constexpr std::string_view kPunctuation = "_.-@";
  for (const char c : name)
    if (!is_ascii_alnum(c) && kPunctuation.find(c) == std::string_view::npos)
      return "an interface name has only " + spelled_out(kPunctuation);
  return std::nullopt;
}

std::optional<std::int64_t> memsize_bytes(const std::string& text) {
  // Cyclone reads a number, optional spaces and a unit; it also takes a bare number, with a
  // warning that this is deprecated, so we insist on the unit.
  struct Unit {
    std::string_view name;
    double bytes;
  };
  constexpr double kKiB = 1024.0;
  static constexpr Unit kUnits[] = {{"B", 1.0},
                                    {"kB", kKiB},
                                    {"KiB", kKiB},
                                    {"MB", kKiB * kKiB},
                                    {"MiB", kKiB * kKiB},
                                    {"GB", kKiB * kKiB * kKiB},
                                    {"GiB", kKiB * kKiB * kKiB}};
  const auto number_end = text.find_first_not_of("0123456789.");
  const std::string_view number(text.data(), std::min(number_end, text.size()));
  if (number.empty()) return std::nullopt;
  double value = 0;
  // from_chars, not stod: a decimal comma locale must not change what a file means.
  const auto [end, error] = std::from_chars(number.data(), number.data() + number.size(), value);
  if (error != std::errc() || end != number.data() + number.size()) return std::nullopt;
  std::string_view unit(text);
  unit.remove_prefix(number.size());
  while (!unit.empty() && unit.front() == ' ') unit.remove_prefix(1);
  for (const auto& known : kUnits) {
    // Saturated, so an absurd size still reaches the caller's range check as a number.
    if (unit == known.name) return static_cast<std::int64_t>(std::min(std::round(value * known.bytes), 9.0e18));
  }
  return std::nullopt;
}

std::string format_number(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

}  // namespace mitori::deploy::detail
