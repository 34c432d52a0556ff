// A typed reader for one catalogue topic: take or read with a timeout, samples on loan.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <utility>
#include <string>
#include <type_traits>

#include "mitori/idl/traits.hpp"
#include "mitori/mesh/participant.hpp"
#include "mitori/mesh/qos.hpp"
#include "mitori/mesh/status.hpp"
#include "mitori/mesh/wait.hpp"
#include "mitori/mesh/writer.hpp"

namespace mitori::mesh {

using SampleInfo = dds_sample_info_t;

// Samples taken from a reader, held in the reader's own sample buffers. Cyclone deserializes
// into those buffers and reuses their sequence and string memory from take to take, so a
// steady stream of 600 KB frames costs no allocation (a loan would free and reallocate every
// frame's buffer). The samples are valid while this object lives; a reader hands out one
// Samples at a time, and taking again while one is alive is a bug that aborts.
// Invalid samples (an instance disposed or unregistered, info.valid_data false) are included:
// they carry only the key, so callers check valid() before reading the data.
template <class T>
class Samples {
 public:
  static constexpr size_t kMaxBatch = 64;

  struct Sample {
    const T& data;
    const SampleInfo& info;
    bool valid() const { return info.valid_data; }
  };

  // The reader's buffers: kMaxBatch samples, their pointers and infos.
  struct Buffers {
    std::array<T, kMaxBatch> samples{};
    std::array<void*, kMaxBatch> ptrs{};
    std::array<SampleInfo, kMaxBatch> infos{};
    std::atomic<bool> out{false};  // a Samples is alive: the buffers are lent out

    Buffers() {
      for (size_t i = 0; i < kMaxBatch; ++i) ptrs[i] = &samples[i];
    }
    Buffers(const Buffers&) = delete;
    Buffers& operator=(const Buffers&) = delete;
    ~Buffers() {
      for (auto& s : samples) dds_sample_free(&s, &idl::TopicType<T>::descriptor(), DDS_FREE_CONTENTS);
    }
  };

  class Iterator {
   public:
    Iterator(const Samples* s, size_t i) : s_(s), i_(i) {}
    Sample operator*() const { return {s_->buffers_->samples[i_], s_->buffers_->infos[i_]}; }
    Iterator& operator++() {
      ++i_;
      return *this;
    }
    bool operator==(const Iterator& o) const { return i_ == o.i_; }

   private:
    const Samples* s_;
    size_t i_;
  };

  Samples(const Samples&) = delete;
  Samples& operator=(const Samples&) = delete;
  Samples(Samples&& o) noexcept : buffers_(std::exchange(o.buffers_, nullptr)), count_(std::exchange(o.count_, 0)) {}
  Samples& operator=(Samples&&) = delete;
  // Must not outlive the Reader it came from.
  ~Samples() {
    if (buffers_ != nullptr) buffers_->out.store(false, std::memory_order_release);
  }

  size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  Iterator begin() const { return {this, 0}; }
  Iterator end() const { return {this, count_}; }
  Sample operator[](size_t i) const { return *Iterator(this, i); }

 private:
  template <idl::TopicData U>
  friend class Reader;
  // The caller has already marked the buffers as lent out.
  Samples(Buffers* b, size_t n) : buffers_(b), count_(n) {}

  Buffers* buffers_;
  size_t count_;
};

// One consumer at a time: a reader handed to a Dispatcher belongs to its thread. The Reader
// must stay where it is while registered (it is neither copyable nor movable).
template <idl::TopicData T>
class Reader {
 public:
  Reader(const Participant& participant, const std::string& topic, const EndpointOptions& options = {})
      : topic_name_(topic) {
    auto b = participant.bind_topic(topic, idl::TopicType<T>::descriptor(), qos::Role::kReader, options.profile);
    profile_ = std::move(b.profile);
    topic_ = std::move(b.topic);
    reader_ = Entity(MITORI_DDS(dds_create_reader(participant.handle(), topic_.get(), b.qos.get(), nullptr)));
    MITORI_DDS(dds_set_status_mask(reader_.get(), kReaderStatusMask));
    // The read condition and waitset are for take/read with a timeout; they are children of
    // the reader and the participant and go with them.
    // take() waits for any sample; read() for samples not read yet (read leaves samples in
    // the reader, so "any" would stay triggered for ever).
    const dds_entity_t any = MITORI_DDS(dds_create_readcondition(reader_.get(), DDS_ANY_STATE));
    const dds_entity_t unread = MITORI_DDS(dds_create_readcondition(
        reader_.get(), DDS_NOT_READ_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ANY_INSTANCE_STATE));
    take_waitset_ = Entity(MITORI_DDS(dds_create_waitset(participant.handle())));
    read_waitset_ = Entity(MITORI_DDS(dds_create_waitset(participant.handle())));
    MITORI_DDS(dds_waitset_attach(take_waitset_.get(), any, 0));
    MITORI_DDS(dds_waitset_attach(read_waitset_.get(), unread, 0));
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  Reader(Reader&&) = delete;
  Reader& operator=(Reader&&) = delete;

  // Takes up to `max` samples, waiting up to `timeout` for the first. Empty on timeout.
  Samples<T> take(std::chrono::nanoseconds timeout = std::chrono::nanoseconds(0), size_t max = Samples<T>::kMaxBatch) {
    return fetch(true, timeout, max);
  }
  // As take, but only samples not read before, and leaves them in the reader (marked read).
  Samples<T> read(std::chrono::nanoseconds timeout = std::chrono::nanoseconds(0), size_t max = Samples<T>::kMaxBatch) {
    return fetch(false, timeout, max);
  }

  // Takes everything waiting and copies the newest valid sample (by source timestamp) into
  // caller memory without allocating: for fixed-size types in real-time loops (the control
  // types are fixed-size for this). With `key`, only that instance is taken (the others stay,
  // e.g. the other hand's state). Returns false when there was none.
  bool take_latest_into(T& out, SampleInfo& info, const T* key = nullptr) requires std::is_trivially_copyable_v<T> {
    if ((idl::TopicType<T>::descriptor().m_flagset & DDS_TOPIC_FIXED_SIZE) == 0)
      throw SetupError("take_latest_into needs a fixed-size type; " + std::string(idl::TopicType<T>::type_name()) +
                       " has sequences or strings");
    std::array<T, 8> buf;
    std::array<void*, 8> ptrs;
    std::array<SampleInfo, 8> infos;
    for (size_t i = 0; i < buf.size(); ++i) ptrs[i] = &buf[i];
    dds_instance_handle_t instance = DDS_HANDLE_NIL;
    if (key != nullptr) {
      instance = dds_lookup_instance(reader_.get(), key);
      if (instance == DDS_HANDLE_NIL) return false;  // nothing ever received for that key
    }
    bool got = false;
    for (;;) {
      const auto cap = static_cast<uint32_t>(buf.size());
      const dds_return_t n =
          key != nullptr ? dds_take_instance(reader_.get(), ptrs.data(), infos.data(), buf.size(), cap, instance)
                         : dds_take(reader_.get(), ptrs.data(), infos.data(), buf.size(), cap);
      // An instance handle Cyclone knows in the process but not (or no longer) in this reader,
      // e.g. the key only ever seen by another entity: nothing to take.
      if (n == DDS_RETCODE_PRECONDITION_NOT_MET && key != nullptr) break;
      if (n < 0) throw DdsError(key != nullptr ? "dds_take_instance" : "dds_take", n);
      if (n == 0) break;
      for (int32_t i = 0; i < n; ++i) {
        const auto& in = infos[static_cast<size_t>(i)];
        if (in.valid_data && (!got || in.source_timestamp >= info.source_timestamp)) {
          out = buf[static_cast<size_t>(i)];
          info = in;
          got = true;
        }
      }
      if (static_cast<size_t>(n) < buf.size()) break;
    }
    return got;
  }

  // Counted without touching the matched status, so a Dispatcher still sees every change.
  uint32_t matched_writers() const {
    return static_cast<uint32_t>(MITORI_DDS(dds_get_matched_publications(reader_.get(), nullptr, 0)));
  }
  bool wait_for_writers(uint32_t count, std::chrono::nanoseconds timeout) const {
    return wait_until([&] { return matched_writers() >= count; }, timeout);
  }

  dds_entity_t handle() const { return reader_.get(); }
  const std::string& topic_name() const { return topic_name_; }
  const std::string& profile() const { return profile_; }

 private:
  Samples<T> fetch(bool take, std::chrono::nanoseconds timeout, size_t max) {
    auto& b = *buffers_;
    if (b.out.exchange(true, std::memory_order_acquire)) {
      // Cyclone would overwrite samples the caller still holds.
      std::fprintf(stderr, "mitori::mesh::Reader(%s): take/read while an earlier Samples is alive\n",
                   topic_name_.c_str());
      std::abort();
    }
    Samples<T> lent(&b, 0);  // gives the buffers back if anything below throws
    if (timeout.count() > 0) {
      const auto& ws = take ? take_waitset_ : read_waitset_;
      const dds_return_t ready = dds_waitset_wait(ws.get(), nullptr, 0, timeout.count());
      if (ready < 0) throw DdsError("dds_waitset_wait", ready);
      if (ready == 0) return lent;
    }
    const size_t n_max = std::min(max, Samples<T>::kMaxBatch);
    const auto n_max32 = static_cast<uint32_t>(n_max);
    const dds_return_t n = take
                               ? dds_take(reader_.get(), b.ptrs.data(), b.infos.data(), n_max, n_max32)
                               : dds_read_mask(reader_.get(), b.ptrs.data(), b.infos.data(), n_max, n_max32,
                                               DDS_NOT_READ_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ANY_INSTANCE_STATE);
    if (n < 0) throw DdsError(take ? "dds_take" : "dds_read_mask", n);
    lent.count_ = static_cast<size_t>(n);
    return lent;
  }

  std::string topic_name_;
  std::string profile_;
  Entity topic_;  // destroyed after the reader
  Entity reader_;
  Entity take_waitset_;
  Entity read_waitset_;
  // unique_ptr: the buffers are large and must not move when the Reader does.
  std::unique_ptr<typename Samples<T>::Buffers> buffers_ = std::make_unique<typename Samples<T>::Buffers>();
};

}  // namespace mitori::mesh
