// The CRC-32 every MCAP CRC field holds (the zlib/ISO-HDLC polynomial), in one place for the
// writer, the reader and callers that compute a message's CRC on a thread of their own.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace mitori::mcap {

// The CRC of `bytes` continued from `crc` (0 to start).
std::uint32_t crc32(std::span<const std::byte> bytes, std::uint32_t crc = 0);
// The same over bytes held in pieces, in order (a sample kept in the fragments it arrived in).
std::uint32_t crc32_pieces(std::span<const std::span<const std::byte>> pieces, std::uint32_t crc = 0);
// The CRC of a || b from crc32(a), crc32(b) and b's length, without reading either.
std::uint32_t crc32_combine(std::uint32_t crc_a, std::uint32_t crc_b, std::uint64_t length_b);

}  // namespace mitori::mcap
