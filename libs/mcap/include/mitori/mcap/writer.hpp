// Writes an indexed MCAP file: chunked messages (zstd, lz4 frame, or none), MessageIndex records
// after each chunk, and a summary (schemas, channels, statistics, chunk and metadata indexes,
// summary offsets) at close. CRCs are computed for chunks, the data section and the summary.
//
// Failure model: a failed write (ENOSPC, EIO, ...) is returned as an IoStatus, the file is cut
// back to the end of the last complete record, and the writer stays failed: later writes return
// the same error. close() still tries to append the summary after the last complete chunk, so
// a full disk usually leaves an indexed file holding everything up to the failed chunk.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "mitori/mcap/types.hpp"

namespace mitori::mcap {

class Writer {  // move-only, not thread-safe (one writer thread owns it)
 public:
  // Throws std::runtime_error naming the path and strerror if the file cannot be created.
  Writer(const std::filesystem::path& path, WriterOptions options);
  ~Writer();  // closes if not closed (errors are logged to stderr only)
  Writer(Writer&&) noexcept;
  Writer& operator=(Writer&&) noexcept;

  // Ids start at 1. Throws std::invalid_argument for an unknown schema id (0 = no schema).
  std::uint16_t add_schema(std::string name, std::string encoding, std::string data);
  std::uint16_t add_channel(std::uint16_t schema_id, std::string topic, std::string message_encoding,
                            std::map<std::string, std::string> metadata);
  // Buffers into the open chunk; closes and writes the chunk when it reaches chunk_size.
  // Throws std::invalid_argument for an unknown channel id (a programming error).
  IoStatus write(const Message& m);
  // Below this a copy into the chunk costs less than the extra iovecs and the owner's lifetime.
  static constexpr std::size_t kLendMinBytes = 64 * 1024;
  // The same without holding the message in the chunk: in an uncompressed file a message of
  // kLendMinBytes or more is written from m.data itself, at once, closing its chunk (with the
  // small messages before it); `owner` keeps m.data valid until then and is let go before this
  // returns. `data_crc`, the CRC-32 of m.data when the caller computed it already (on another
  // thread), saves the writer that pass.
  IoStatus write(const Message& m, std::shared_ptr<const void> owner, std::optional<std::uint32_t> data_crc);
  // The same for data held in several pieces (the fragments a sample arrived in): the message's
  // data are `pieces` in order and m.data is not read. `owner` keeps the pieces and the span of
  // them valid.
  IoStatus write(const Message& m, std::span<const std::span<const std::byte>> pieces,
                 std::shared_ptr<const void> owner, std::optional<std::uint32_t> data_crc);
  // A Metadata record in the data section now, and a MetadataIndex in the summary.
  IoStatus add_metadata(std::string name, std::map<std::string, std::string> values);
  // Closes the open chunk now (so a kill -9 loses at most what came after).
  IoStatus flush_chunk();
  // Last chunk, DataEnd, summary, summary offsets, footer, magic. Idempotent.
  IoStatus close();

  std::uint64_t bytes_written() const;  // bytes on disk so far (for --split-size)
  std::uint64_t message_count() const;  // messages on disk or in the open chunk

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mitori::mcap
