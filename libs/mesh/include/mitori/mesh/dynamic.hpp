// Topics whose types this process was not built with: the type is resolved from what remote
// endpoints advertise (XTypes TypeInformation, TypeObjects through type lookup), samples are
// taken and written as serialized CDR and never decoded here. What tools (echo, record, play)
// build on; services use the typed Reader/Writer.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mitori/dyntype/type.hpp"
#include "mitori/mesh/entity.hpp"
#include "mitori/mesh/error.hpp"
#include "mitori/mesh/participant.hpp"
#include "mitori/mesh/status.hpp"

namespace mitori::mesh {

// A type as XTypes serializes it: the TypeInformation and TypeMapping blobs (XCDR2) are what a
// recording keeps so the topic can be created again, with its type, where no peer knows it.
struct TypeBlobs {
  std::string type_name;
  std::vector<std::byte> type_information;
  std::vector<std::byte> type_mapping;
  bool keyed = false;
};

// A resolved topic type: its blobs and its structure (member names and all, from the COMPLETE
// TypeObjects). Cyclone 0.10.2 cannot build a serializer for every type (its type builder
// refuses bounded-string keys, for one), so samples are carried as raw CDR and only this
// structure is used to decode them.
class DynamicType {
 public:
  const TypeBlobs& blobs() const { return blobs_; }
  const dyn::TypeRef& type() const { return type_; }
  const std::string& name() const { return blobs_.type_name; }

  // Resolves the type that `type_info` (from a discovered endpoint, see Discovery) names,
  // sending type-lookup requests as needed and retrying until `timeout`. Throws SetupError
  // saying why when the type cannot be resolved (no type information, unsupported kinds such
  // as unions, timeout).
  static std::shared_ptr<const DynamicType> resolve(const Participant& participant, const dds_typeinfo_t* type_info,
                                                    std::chrono::nanoseconds timeout);
  // The same for a type this participant already knows from its blobs (registered by a
  // RawWriter).
  static std::shared_ptr<const DynamicType> from_blobs(const Participant& participant, const TypeBlobs& blobs,
                                                       std::chrono::nanoseconds timeout);
  // The blobs a generated descriptor carries (idlc emits them unless run with -t).
  static TypeBlobs blobs_of(const dds_topic_descriptor_t& descriptor);
  // The type of a generated descriptor, resolved locally (no peer needed). Throws SetupError.
  static std::shared_ptr<const DynamicType> of_descriptor(const Participant& participant,
                                                          const dds_topic_descriptor_t& descriptor);

 private:
  TypeBlobs blobs_;
  dyn::TypeRef type_;
};

struct RawSampleInfo {
  int64_t source_timestamp_ns;
  dds_instance_handle_t publication_handle;
  dds_instance_handle_t instance_handle;
  bool valid_data;
  // The order this process's raw readers were handed samples in: a take returns a keyed
  // reader's samples instance by instance, so a recorder sorts by it to keep the mesh's order.
  uint64_t arrival = 0;
  // When this process had the whole sample (dds_time, stamped as the receive path completes it),
  // not when it was taken: a reader that takes in batches still knows each sample's time.
  int64_t reception_timestamp_ns = 0;
};
// The reception time, or now for a sample that came without one (a local write).
inline int64_t reception_time_ns(const RawSampleInfo& info) {
  return info.reception_timestamp_ns > 0 ? info.reception_timestamp_ns : dds_time();
}

// The bytes of a taken sample, in order. A small sample is one piece; a large one (see
// kKeptInPiecesMinBytes) is the fragments it arrived in, still in Cyclone's receive buffers.
using Pieces = std::span<const std::span<const std::byte>>;

// From this size a received sample is not copied out of the receive buffers: a recorder writes
// the fragments to its file as they are (a 600 KiB depth frame would otherwise cost one more
// 600 KiB copy on the receive path). Below it one copy costs less than the bookkeeping.
inline constexpr std::size_t kKeptInPiecesMinBytes = 64 * 1024;

// `read` applied to the shortest head of the bytes it succeeds on: the first piece (or the first
// kHeadBytes, gathered into `scratch`), then all of them. A key or a header field near the start
// of a large sample is read without gathering it; one anywhere else still is.
inline constexpr std::size_t kHeadBytes = 4096;
template <class Read>
auto read_from_head(Pieces pieces, std::vector<std::byte>& scratch, Read&& read) -> decltype(read(pieces[0])) {
  if (pieces.empty()) return read(std::span<const std::byte>{});
  if (pieces.size() == 1) return read(pieces[0]);
  std::size_t total = 0;
  for (const auto& p : pieces) total += p.size();
  auto gather = [&](std::size_t n) {
    scratch.clear();
    for (const auto& p : pieces) {
      if (scratch.size() >= n) break;
      const std::size_t take = std::min(p.size(), n - scratch.size());
      scratch.insert(scratch.end(), p.begin(), p.begin() + static_cast<std::ptrdiff_t>(take));
    }
    return std::span<const std::byte>(scratch);
  };
  const auto head = pieces[0].size() >= kHeadBytes ? pieces[0] : gather(std::min(kHeadBytes, total));
  if (auto r = read(head); r || head.size() == total) return r;
  return read(gather(total));
}

// A taken serialized sample kept without copying: it holds Cyclone's reference to the received
// bytes until destroyed (a recorder hands it to its writer thread as is).
class RawSample {
 public:
  RawSample() = default;
  RawSample(RawSample&& o) noexcept;
  RawSample& operator=(RawSample&& o) noexcept;
  RawSample(const RawSample&) = delete;
  RawSample& operator=(const RawSample&) = delete;
  ~RawSample();
  // The CDR with its 4-byte encapsulation header, in one piece or several.
  Pieces pieces() const { return pieces_ != nullptr ? *pieces_ : Pieces(&whole_, whole_.empty() ? 0 : 1); }
  std::size_t size() const { return size_; }

 private:
  friend class RawReader;
  struct ddsi_serdata* held_ = nullptr;
  const std::vector<std::span<const std::byte>>* pieces_ = nullptr;  // the serdata's, when in pieces
  std::span<const std::byte> whole_;
  std::size_t size_ = 0;
};

// Takes serialized samples (dds_takecdr): the bytes handed to the callback are the sample's
// CDR with its 4-byte encapsulation header, valid only during the call.
class RawReader {
 public:
  // Matches writers by type name: the reader advertises no type information, so it also
  // records writers built without any (idlc -t). With the type's structure, samples of a keyed
  // type are told apart by their key members (history depth, instance states and exclusive
  // ownership per instance, as for a typed reader); without it, all are one instance.
  RawReader(const Participant& participant, const std::string& type_name, bool keyed, const std::string& topic,
            const Qos& qos, const dyn::TypeRef& type = nullptr);
  RawReader(const RawReader&) = delete;
  RawReader& operator=(const RawReader&) = delete;

  dds_entity_t handle() const { return reader_.get(); }
  const std::string& topic() const { return topic_name_; }
  // Takes up to `max` samples without waiting; returns how many (invalid ones included).
  size_t take(const std::function<void(std::span<const std::byte>, const RawSampleInfo&)>& fn, size_t max = 64);
  // The same, handing over each valid sample without a copy.
  size_t take_samples(const std::function<void(RawSample&&, const RawSampleInfo&)>& fn, size_t max = 64);

 private:
  std::string topic_name_;
  Entity topic_;
  Entity reader_;
  std::vector<std::byte> gathered_;  // take()'s copy of a sample kept in pieces
};

// Writes serialized samples of a type known only by its blobs: the topic advertises the
// recorded type (so XTypes peers and `mitori echo` see it), and readers compute keys from
// the bytes themselves. With the type's `structure`, the writer's own history (keep-last
// depth, what a late joiner gets) is per instance too; without it, all are one instance.
class RawWriter {
 public:
  RawWriter(const Participant& participant, const TypeBlobs& type, const std::string& topic, const Qos& qos,
            const dyn::TypeRef& structure = nullptr);
  ~RawWriter();
  RawWriter(const RawWriter&) = delete;
  RawWriter& operator=(const RawWriter&) = delete;

  dds_entity_t handle() const { return writer_.get(); }
  // `cdr` includes the encapsulation header. With `source_timestamp_ns` >= 0 the sample keeps
  // that source time (dds_forwardcdr); otherwise it is stamped now.
  Status write(std::span<const std::byte> cdr, int64_t source_timestamp_ns = -1);
  uint32_t matched_readers() const;

 private:
  struct ddsi_sertype* sertype_ = nullptr;  // owned by the topic once created
  Entity topic_;
  Entity writer_;
};

}  // namespace mitori::mesh
