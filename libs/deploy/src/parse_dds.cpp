#include <cstdint>

#include "parse_parts.hpp"
#include "values.hpp"

namespace mitori::deploy::detail {

namespace {

// DDSI headers and submessages around a fragment must still fit in one message.
constexpr std::int64_t kMessageOverheadBytes = 500;

std::optional<std::string> read_size(Problems& problems, const std::optional<Value>& value, std::int64_t max_bytes) {
  if (!value) return std::nullopt;
  const auto text = read_scalar(problems, *value);
  if (!text) return std::nullopt;
  const auto bytes = memsize_bytes(*text);
  if (!bytes) {
    bad_value(problems, *value, kMemsizeForm);
  } else if (*bytes <= 0 || *bytes > max_bytes) {
    bad_value(problems, *value, "must be between 1B and " + std::to_string(max_bytes) + "B");
  } else {
    return text;  // as written: Cyclone reads exactly this form
  }
  return std::nullopt;
}

}  // namespace

DdsSettings parse_dds(Problems& problems, const Value& value) {
  constexpr std::int64_t kMaxSize = INT32_MAX;           // Cyclone's memsize
  constexpr std::int64_t kMaxDatagram = 65507;           // the largest UDP payload over IPv4
  constexpr std::int64_t kMaxFragmentSize = UINT16_MAX;  // Cyclone's FragmentSize is 16 bits
  DdsSettings dds;
  const Fields fields(problems, value,
                      {"lease_duration_s", "socket_receive_buffer", "socket_send_buffer", "max_message_size",
                       "fragment_size", "max_participants"});
  set_if(dds.lease_duration_s, fields.positive("lease_duration_s"));
  set_if(dds.socket_receive_buffer, read_size(problems, fields.get("socket_receive_buffer"), kMaxSize));
  set_if(dds.socket_send_buffer, read_size(problems, fields.get("socket_send_buffer"), kMaxSize));
  set_if(dds.max_message_size, read_size(problems, fields.get("max_message_size"), kMaxDatagram));
  set_if(dds.fragment_size, read_size(problems, fields.get("fragment_size"), kMaxFragmentSize));
  set_if(dds.max_participants, fields.integer("max_participants", 1, 120));
  // Both hold valid sizes here: a bad value was reported and left the default in place.
  const auto message_bytes = memsize_bytes(dds.max_message_size).value_or(0);
  const auto fragment_bytes = memsize_bytes(dds.fragment_size).value_or(0);
  if (fragment_bytes > message_bytes - kMessageOverheadBytes)
    fields.report_at_first_of({"fragment_size", "max_message_size"},
                              "fragment_size (" + dds.fragment_size + ") must be at most max_message_size (" +
                                  dds.max_message_size + ") minus " + std::to_string(kMessageOverheadBytes) +
                                  "B for the DDSI headers");
  return dds;
}

}  // namespace mitori::deploy::detail
