#include "mitori/mcap/codec.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <cstring>
#include <stdexcept>

namespace mitori::mcap::codec {

struct Compressor::State {
  Compression compression;
  int level;
  ZSTD_CCtx* zstd = nullptr;
  ~State() { ZSTD_freeCCtx(zstd); }
};

Compressor::Compressor(Compression c, int level) : state_(std::make_unique<State>()) {
  state_->compression = c;
  state_->level = level;
  if (c == Compression::Zstd) {
    state_->zstd = ZSTD_createCCtx();
    if (state_->zstd == nullptr) throw std::runtime_error("ZSTD_createCCtx failed");
  }
}
Compressor::~Compressor() = default;
Compressor::Compressor(Compressor&&) noexcept = default;
Compressor& Compressor::operator=(Compressor&&) noexcept = default;

std::size_t Compressor::compress(std::span<const std::byte> in, std::vector<std::byte>& out) {
  switch (state_->compression) {
    case Compression::None: throw std::logic_error("Compressor::compress called for uncompressed chunks");
    case Compression::Zstd: {
      const std::size_t bound = ZSTD_compressBound(in.size());
      if (out.size() < bound) out.resize(bound);
      const std::size_t n =
          ZSTD_compressCCtx(state_->zstd, out.data(), out.size(), in.data(), in.size(), state_->level);
      if (ZSTD_isError(n) != 0u) {
        throw std::runtime_error(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
      }
      return n;
    }
    case Compression::Lz4: {
      LZ4F_preferences_t prefs;
      std::memset(&prefs, 0, sizeof prefs);
      prefs.compressionLevel = state_->level;
      prefs.frameInfo.contentSize = in.size();
      const std::size_t bound = LZ4F_compressFrameBound(in.size(), &prefs);
      if (out.size() < bound) out.resize(bound);
      const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
      if (LZ4F_isError(n) != 0u) {
        throw std::runtime_error(std::string("lz4 compression failed: ") + LZ4F_getErrorName(n));
      }
      return n;
    }
  }
  throw std::logic_error("unknown compression");
}

struct Decompressor::State {
  ZSTD_DCtx* zstd = nullptr;
  LZ4F_dctx* lz4 = nullptr;
  ~State() {
    ZSTD_freeDCtx(zstd);
    if (lz4 != nullptr) LZ4F_freeDecompressionContext(lz4);
  }
};

Decompressor::Decompressor() : state_(std::make_unique<State>()) {}
Decompressor::~Decompressor() = default;
Decompressor::Decompressor(Decompressor&&) noexcept = default;
Decompressor& Decompressor::operator=(Decompressor&&) noexcept = default;

std::string Decompressor::decompress(const std::string& compression, std::span<const std::byte> in, std::size_t size,
                                     std::vector<std::byte>& out) {
  out.resize(size);
  if (compression.empty()) {
    if (in.size() != size) {
      return "uncompressed chunk holds " + std::to_string(in.size()) + " bytes, header says " + std::to_string(size);
    }
    std::memcpy(out.data(), in.data(), size);
    return "";
  }
  if (compression == "zstd") {
    if (state_->zstd == nullptr) state_->zstd = ZSTD_createDCtx();
    const std::size_t n = ZSTD_decompressDCtx(state_->zstd, out.data(), size, in.data(), in.size());
    if (ZSTD_isError(n) != 0u) return std::string("zstd: ") + ZSTD_getErrorName(n);
    if (n != size) {
      return "zstd chunk decompressed to " + std::to_string(n) + " bytes, header says " + std::to_string(size);
    }
    return "";
  }
  if (compression == "lz4") {
    if (state_->lz4 == nullptr) {
      if (LZ4F_isError(LZ4F_createDecompressionContext(&state_->lz4, LZ4F_VERSION)) != 0u) {
        state_->lz4 = nullptr;
        return "lz4: cannot create a decompression context";
      }
    }
    LZ4F_resetDecompressionContext(state_->lz4);
    std::size_t in_pos = 0;
    std::size_t out_pos = 0;
    while (in_pos < in.size()) {
      std::size_t in_n = in.size() - in_pos;
      std::size_t out_n = size - out_pos;
      const std::size_t hint =
          LZ4F_decompress(state_->lz4, out.data() + out_pos, &out_n, in.data() + in_pos, &in_n, nullptr);
      if (LZ4F_isError(hint) != 0u) return std::string("lz4: ") + LZ4F_getErrorName(hint);
      in_pos += in_n;
      out_pos += out_n;
      if (hint == 0) break;  // end of frame
      if (in_n == 0 && out_n == 0) return "lz4: frame does not fit the declared size";
    }
    if (out_pos != size) {
      return "lz4 chunk decompressed to " + std::to_string(out_pos) + " bytes, header says " + std::to_string(size);
    }
    return "";
  }
  return "unsupported compression '" + compression + "'";
}

}  // namespace mitori::mcap::codec
