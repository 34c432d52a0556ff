// Reads an MCAP file through a memory map. With a valid summary the reader trusts the indexes;
// without one (the recorder was killed) it scans the data section once at open, keeping every
// complete chunk up to the first truncated or corrupt record and saying why it stopped.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "mitori/mcap/types.hpp"

namespace mitori::mcap {

class Reader {
 public:
  struct ReadOptions {
    std::set<std::string> topics;         // empty = all
    std::uint64_t start_time = 0;         // inclusive
    std::uint64_t end_time = UINT64_MAX;  // inclusive
    bool validate_crcs = true;
  };

  // Throws FormatError (bad magic, truncated header, bad footer or summary, summary CRC) or
  // std::runtime_error if the file cannot be opened.
  explicit Reader(const std::filesystem::path& path);
  ~Reader();
  Reader(Reader&&) noexcept;
  Reader& operator=(Reader&&) noexcept;

  bool indexed() const;  // summary present and valid
  const std::map<std::uint16_t, Schema>& schemas() const;
  const std::map<std::uint16_t, Channel>& channels() const;
  // The Statistics record; for a file without summary, the same figures counted by the scan.
  std::optional<Statistics> statistics() const;
  std::vector<std::pair<std::string, std::map<std::string, std::string>>> metadata() const;
  std::vector<ChunkInfo> chunks() const;
  std::string header_profile() const;
  std::string header_library() const;
  std::uint64_t file_size() const;
  // Why the file is not indexed and where its scan stopped ("" for an indexed file).
  std::string scan_problem() const;

  // Messages in log-time order; equal log times stay in file order (stable). Streams chunk by
  // chunk: memory is bounded by the chunks whose time ranges overlap, not the file. Returning
  // false from the callback stops. Throws FormatError on a CRC mismatch or a corrupt chunk,
  // naming the chunk offset.
  void read_messages(const ReadOptions& options, const std::function<bool(const MessageView&)>& on_message) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mitori::mcap
