#include "mitori/mcap/types.hpp"

namespace mitori::mcap {

std::optional<Compression> parse_compression(std::string_view name) {
  if (name == "none" || name.empty()) return Compression::None;
  if (name == "zstd") return Compression::Zstd;
  if (name == "lz4") return Compression::Lz4;
  return std::nullopt;
}

std::string_view compression_name(Compression c) {
  switch (c) {
    case Compression::None: return "";
    case Compression::Zstd: return "zstd";
    case Compression::Lz4: return "lz4";
  }
  return "";
}

}  // namespace mitori::mcap
