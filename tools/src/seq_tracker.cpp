#include "seq_tracker.hpp"

#include <algorithm>
#include <string_view>

namespace mitori::tools {

void SeqTracker::mark(std::uint64_t seq, bool on) {
  auto& word = bits_[(seq % kWindow) / 64];
  const std::uint64_t bit = std::uint64_t{1} << (seq % 64);
  word = on ? (word | bit) : (word & ~bit);
}

SeqTracker::Verdict SeqTracker::add(std::uint64_t seq, std::int64_t source_timestamp) {
  const auto verdict = judge(seq, source_timestamp);
  if (verdict == Verdict::kNew) stamps_[seq % kWindow] = source_timestamp;
  return verdict;
}

SeqTracker::Verdict SeqTracker::judge(std::uint64_t seq, std::int64_t stamp) {
  if (unsequenced_) return Verdict::kUnsequenced;
  if (!started_) {
    started_ = true;
    max_ = seq;
    lowest_ = seq;
    mark(seq, true);
    return Verdict::kNew;
  }
  if (seq > max_) {
    // Slots leaving the window are cleared as the window moves on.
    const std::uint64_t step = seq - max_;
    if (step >= kWindow) {
      std::fill(bits_.begin(), bits_.end(), 0);
    } else {
      for (std::uint64_t s = max_ + 1; s < seq; ++s) mark(s, false);
    }
    missing_ += step - 1;
    max_ = seq;
    mark(seq, true);
    return Verdict::kNew;
  }
  if (max_ - seq >= kWindow) return Verdict::kTooOld;
  if (seen(seq)) {
    if (stamps_[seq % kWindow] == stamp) {
      ++duplicates_;
      return Verdict::kDuplicate;
    }
    unsequenced_ = true;
    return Verdict::kUnsequenced;
  }
  mark(seq, true);
  if (seq < lowest_) {
    // Earlier than the first one received: it was not missed, the ones between it and the
    // first are gaps now.
    missing_ += lowest_ - seq - 1;
    lowest_ = seq;
  } else if (missing_ > 0) {
    --missing_;  // a late sample fills its gap
  }
  return Verdict::kNew;
}

std::optional<dyn::FieldPath> sequence_path(const dyn::Type& t) {
  for (const char* path : {"header.seq", "stamp.seq"}) {
    const auto dot = std::string_view(path).find('.');
    const auto* outer = dyn::find_member(t, std::string_view(path).substr(0, dot));
    if (outer == nullptr || outer->type->kind != dyn::Kind::Struct) continue;
    const auto* s = dyn::find_member(*outer->type, "seq");
    if (s != nullptr && (s->type->kind == dyn::Kind::UInt32 || s->type->kind == dyn::Kind::UInt64))
      return dyn::FieldPath::compile(t, path);
  }
  return std::nullopt;
}

}  // namespace mitori::tools
