#include "mitori/mcap/crc.hpp"

#include <zlib.h>
#if MITORI_MCAP_ISAL
#include <isa-l/crc.h>
#endif

namespace mitori::mcap {

// ISA-L's reflected CRC-32 is zlib's value for value (the unit test holds it to that) and about
// three times as fast here: the recorder computes one per received byte.
std::uint32_t crc32(std::span<const std::byte> bytes, std::uint32_t crc) {
#if MITORI_MCAP_ISAL
  return crc32_gzip_refl(crc, reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
#else
  return static_cast<std::uint32_t>(crc32_z(crc, reinterpret_cast<const Bytef*>(bytes.data()), bytes.size()));
#endif
}

std::uint32_t crc32_pieces(std::span<const std::span<const std::byte>> pieces, std::uint32_t crc) {
  for (const auto& piece : pieces) crc = crc32(piece, crc);
  return crc;
}

std::uint32_t crc32_combine(std::uint32_t crc_a, std::uint32_t crc_b, std::uint64_t length_b) {
  return static_cast<std::uint32_t>(::crc32_combine(crc_a, crc_b, static_cast<z_off_t>(length_b)));
}

}  // namespace mitori::mcap
