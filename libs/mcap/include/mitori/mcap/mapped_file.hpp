// Internal: a read-only memory map of a whole file, so a 2 GB recording costs address space,
// not memory: pages come in as the reader touches chunks.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>

namespace mitori::mcap {

class MappedFile {
 public:
  // Throws std::runtime_error naming the path and strerror.
  explicit MappedFile(const std::filesystem::path& path);
  ~MappedFile();
  MappedFile(MappedFile&& other) noexcept;
  MappedFile& operator=(MappedFile&&) = delete;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  std::span<const std::byte> bytes() const { return {data_, size_}; }

 private:
  const std::byte* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace mitori::mcap
