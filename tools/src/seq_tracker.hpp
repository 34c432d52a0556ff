// Loss and duplicates from a writer's own sequence numbers (header.seq), which the recorder
// reads without decoding the rest. Exact within a sliding window: a late sample fills the gap
// it was counted in, and a sample seen before is a duplicate (Cyclone 0.10.2 can hand a reader
// that matched during a burst some samples twice).
#pragma once

#include <cstdint>
#include <vector>

namespace mitori::tools {

class SeqTracker {
 public:
  static constexpr std::uint64_t kWindow = 1 << 16;
  enum class Verdict { kNew, kDuplicate, kTooOld, kUnsequenced };

  Verdict add(std::uint64_t seq);
  std::uint64_t missing() const { return missing_; }      // gaps not (yet) filled
  std::uint64_t duplicates() const { return duplicates_; }
  // A writer that sends the same number twice in a row does not number its samples (a constant 0,
  // a tool): from then on nothing is judged by the number.
  bool unsequenced() const { return unsequenced_; }

 private:
  Verdict judge(std::uint64_t seq);
  bool seen(std::uint64_t seq) const { return (bits_[(seq % kWindow) / 64] >> (seq % 64)) & 1u; }
  void mark(std::uint64_t seq, bool on);

  bool started_ = false;
  bool unsequenced_ = false;
  std::uint64_t max_ = 0;
  std::uint64_t last_ = 0;
  std::uint64_t missing_ = 0;
  std::uint64_t duplicates_ = 0;
  std::vector<std::uint64_t> bits_ = std::vector<std::uint64_t>(kWindow / 64, 0);
};

}  // namespace mitori::tools
