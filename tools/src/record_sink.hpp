// The file side of `mitori record`: MCAP writing (chunk CRCs, compression, the write calls) on
// threads of its own behind a bounded queue, so taking samples from DDS never waits for the
// disk, and a full disk stops the recording without losing what is already written.
#pragma once

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <ostream>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "mitori/mcap/types.hpp"
#include "mitori/mesh/dynamic.hpp"

namespace mitori::tools {

class RecordSink {
 public:
  struct Options {
    std::filesystem::path output;
    mcap::WriterOptions mcap;
    std::uint64_t split_size = 0;        // bytes; 0 = one file
    double split_duration_s = 0;         // seconds; 0 = one file
    double flush_s = 1.0;                // a chunk is closed at least this often
    std::size_t queue_bytes = 1u << 30;  // producers wait beyond this
  };
  // The regular files already there that a recording with these options would write over:
  // `output`, or with a split every numbered part of it.
  static std::vector<std::filesystem::path> existing_files(const Options& options);
  using FileClosed = std::function<void(const std::filesystem::path&, bool ok)>;
  // Loss counters for the file being closed, asked for on the writer thread.
  using LossSnapshot = std::function<std::map<std::string, std::string>()>;

  // Opens the first file now: a path that cannot be created throws here, not later.
  RecordSink(Options options, LossSnapshot loss, FileClosed closed);
  ~RecordSink();
  RecordSink(const RecordSink&) = delete;
  RecordSink& operator=(const RecordSink&) = delete;

  // A channel for every file of the recording; returns the index push() takes.
  std::size_t add_channel(std::string schema_name, std::string schema_text, std::string topic,
                          std::map<std::string, std::string> metadata);
  // Moves the sample into the queue, its bytes uncopied (waiting while the queue is full). False once the sink
  // has failed: the caller stops recording and reports error().
  bool push(std::size_t channel, std::uint64_t log_time, std::uint64_t publish_time, mesh::RawSample sample);
  // Writes everything queued, closes the file; true if every write succeeded.
  bool finish();

  bool failed() const;
  std::string error() const;
  std::filesystem::path current_file() const;
  std::uint64_t queued_bytes() const;
  // How far the file fell behind: the most bytes queued at once, and the samples the standby
  // thread wrote because the idle-priority file thread got no CPU.
  std::uint64_t peak_queued_bytes() const;
  std::uint64_t standby_written() const;
  std::uint64_t queue_limit() const { return options_.queue_bytes; }
  // A queue this full means the file is behind: the standby thread writes too, and `mitori
  // record` shows the backlog.
  std::uint64_t standby_backlog() const { return std::max<std::uint64_t>(options_.queue_bytes / 16, 1); }

 private:
  struct Item {
    bool is_channel = false;
    std::size_t channel = 0;
    std::uint64_t log_time = 0, publish_time = 0;
    mesh::RawSample sample;  // the received bytes themselves: never copied in user space
    std::uint32_t crc = 0;   // of the sample's bytes
    std::chrono::steady_clock::time_point queued_at{};
  };
  struct ChannelSpec {
    std::string schema_name, schema_text, topic;
    std::map<std::string, std::string> metadata;
    std::uint32_t sequence = 0;
  };

  // The file thread writes at idle priority; the standby thread, at nice 10, writes only while
  // the backlog is past `standby_backlog()` or its oldest sample has waited `kStandbyAfter`, so
  // a host busy with other work can neither starve the file nor hold a sample past its flush.
  enum class Role { kFile, kStandby };
  static constexpr std::chrono::milliseconds kStandbyAfter{100};
  void run(Role role);
  bool standby_wanted() const;  // under mutex_
  void write_next(Role role);
  void rotate_or_flush();
  void open_file();
  bool close_file();
  bool write_item(Item& item);
  void fail(const std::string& message);
  static bool splits(const Options& options) { return options.split_size > 0 || options.split_duration_s > 0; }
  static std::filesystem::path file_name(const Options& options, int index);

  Options options_;
  LossSnapshot loss_;
  FileClosed closed_;

  mutable std::mutex mutex_;
  std::condition_variable has_items_, has_backlog_, has_room_;
  std::deque<Item> queue_;
  std::uint64_t queued_bytes_ = 0, peak_queued_bytes_ = 0, standby_written_ = 0;
  bool finishing_ = false;
  bool failed_ = false;
  std::string error_;
  std::filesystem::path current_;

  // Whichever file thread holds writer_mutex_ (taken before mutex_, never after).
  std::mutex writer_mutex_;
  struct WriterState;
  std::unique_ptr<WriterState> writer_;
  std::deque<ChannelSpec> channels_;  // additions guarded by mutex_; a deque keeps references stable
  std::thread file_thread_, standby_thread_;
};

}  // namespace mitori::tools
