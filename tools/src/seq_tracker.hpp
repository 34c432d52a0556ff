// Loss and duplicates from a writer's own sequence numbers (header.seq), which the recorder
// reads without decoding the rest. Exact within a sliding window: a late sample fills the gap
// it was counted in, and a sample seen before with the same source timestamp is a duplicate
// (Cyclone 0.10.2 can hand a reader that matched during a burst some samples twice). The same
// number with another timestamp is another sample (numbers kept per key, a restarted count):
// kept, and the writer is no longer judged by its numbers. Writers number from kFirstSeq, so a
// writer first heard at a later number had sent the ones before while the reader was not yet
// matched to it: those are missed before the match, counted apart from the gaps.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "mitori/dyntype/cdr.hpp"

namespace mitori::tools {

class SeqTracker {
 public:
  static constexpr std::uint64_t kWindow = 1 << 16;
  static constexpr std::uint64_t kFirstSeq = 1;  // mitori's Header and Stamp: seq counts from 1
  enum class Verdict { kNew, kDuplicate, kTooOld, kUnsequenced };

  Verdict add(std::uint64_t seq, std::int64_t source_timestamp);
  std::uint64_t missing() const { return missing_; }  // gaps not (yet) filled
  std::uint64_t duplicates() const { return duplicates_; }
  // Numbers below the lowest one received (0 for an unsequenced writer: its numbers say nothing).
  std::uint64_t missed_before_first() const {
    return unsequenced_ || !started_ || lowest_ <= kFirstSeq ? 0 : lowest_ - kFirstSeq;
  }
  // A writer whose numbers repeat for different samples (a constant 0, numbers per key) is not
  // judged by them from then on; gaps counted before stay counted.
  bool unsequenced() const { return unsequenced_; }

 private:
  Verdict judge(std::uint64_t seq, std::int64_t stamp);
  bool seen(std::uint64_t seq) const { return (bits_[(seq % kWindow) / 64] >> (seq % 64)) & 1u; }
  void mark(std::uint64_t seq, bool on);

  bool started_ = false;
  bool unsequenced_ = false;
  std::uint64_t max_ = 0;
  std::uint64_t lowest_ = 0;
  std::vector<std::int64_t> stamps_ = std::vector<std::int64_t>(kWindow, 0);
  std::uint64_t missing_ = 0;
  std::uint64_t duplicates_ = 0;
  std::vector<std::uint64_t> bits_ = std::vector<std::uint64_t>(kWindow / 64, 0);
};

// The writer's own sequence number in samples of `type`, if it carries one (mitori's Header
// and Stamp do: header.seq, stamp.seq).
std::optional<dyn::FieldPath> sequence_path(const dyn::Type& type);

}  // namespace mitori::tools
