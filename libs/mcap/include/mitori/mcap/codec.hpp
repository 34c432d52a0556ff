// Internal: chunk compression. Contexts live as long as the writer or reader so a chunk costs
// no allocation; zstd is the plain frame format, lz4 the LZ4 *frame* format (what MCAP readers
// expect, not the block format).
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mitori/mcap/types.hpp"

namespace mitori::mcap::codec {

class Compressor {
 public:
  Compressor(Compression c, int level);
  ~Compressor();
  Compressor(Compressor&&) noexcept;
  Compressor& operator=(Compressor&&) noexcept;

  // Compresses `in` into `out` (grown, never shrunk); returns the compressed size. Throws
  // std::runtime_error only on a library failure, which is a bug, not an I/O condition.
  std::size_t compress(std::span<const std::byte> in, std::vector<std::byte>& out);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

class Decompressor {
 public:
  Decompressor();
  ~Decompressor();
  Decompressor(Decompressor&&) noexcept;
  Decompressor& operator=(Decompressor&&) noexcept;

  // Decompresses a chunk's records into `out`, which is resized to exactly `size`. Returns an
  // error message ("" on success) rather than throwing, so the caller can name the chunk.
  std::string decompress(const std::string& compression, std::span<const std::byte> in, std::size_t size,
                         std::vector<std::byte>& out);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace mitori::mcap::codec
