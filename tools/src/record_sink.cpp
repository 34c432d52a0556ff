#include "record_sink.hpp"
#include "units.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "mitori/mcap/crc.hpp"
#include "mitori/mcap/writer.hpp"

namespace mitori::tools {
namespace {
using Clock = std::chrono::steady_clock;
}  // namespace

struct RecordSink::WriterState {
  std::unique_ptr<mcap::Writer> file;
  std::vector<std::uint16_t> ids;  // channel index -> id in the open file (0: not added yet)
  int index = 0;
  Clock::time_point opened, last_flush;
};

RecordSink::RecordSink(Options options, LossSnapshot loss, FileClosed closed)
    : options_(std::move(options)),
      loss_(std::move(loss)),
      closed_(std::move(closed)),
      writer_(std::make_unique<WriterState>()) {
  open_file();
  file_thread_ = std::thread([this] { run(Role::kFile); });
  standby_thread_ = std::thread([this] { run(Role::kStandby); });
}

RecordSink::~RecordSink() { finish(); }

std::filesystem::path RecordSink::file_name(const Options& options, int index) {
  if (!splits(options)) return options.output;
  auto p = options.output;
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, "_%04d", index);
  return p.replace_filename(p.stem().string() + suffix + p.extension().string());
}

std::vector<std::filesystem::path> RecordSink::existing_files(const Options& options) {
  namespace fs = std::filesystem;
  std::vector<fs::path> found;
  std::error_code ec;
  if (!splits(options)) {
    // A device or a pipe (/dev/null, a FIFO to another tool) holds no data to lose.
    if (fs::is_regular_file(options.output, ec)) found.push_back(options.output);
    return found;
  }
  // Parts of any number: an earlier, longer recording may have more than this one will write.
  const fs::path dir = options.output.parent_path().empty() ? fs::path(".") : options.output.parent_path();
  const std::string stem = options.output.stem().string() + "_", ext = options.output.extension().string();
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() != stem.size() + 4 + ext.size() || name.rfind(stem, 0) != 0 ||
        name.compare(name.size() - ext.size(), ext.size(), ext) != 0)
      continue;
    const std::string digits = name.substr(stem.size(), 4);
    if (it->is_regular_file(ec) &&
        std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
      found.push_back(it->path());
  }
  std::sort(found.begin(), found.end());
  return found;
}

void RecordSink::open_file() {
  const auto path = file_name(options_, writer_->index);
  writer_->file = std::make_unique<mcap::Writer>(path, options_.mcap);
  writer_->opened = writer_->last_flush = Clock::now();
  std::lock_guard lock(mutex_);
  writer_->ids.assign(channels_.size(), 0);
  current_ = path;
}

std::size_t RecordSink::add_channel(std::string schema_name, std::string schema_text, std::string topic,
                                    std::map<std::string, std::string> metadata) {
  std::size_t index;
  {
    std::lock_guard lock(mutex_);
    index = channels_.size();
    channels_.push_back({std::move(schema_name), std::move(schema_text), std::move(topic), std::move(metadata), 0});
    Item item;
    item.is_channel = true;
    item.channel = index;
    item.queued_at = Clock::now();
    queue_.push_back(std::move(item));
  }
  has_items_.notify_one();
  return index;
}

bool RecordSink::push(std::size_t channel, std::uint64_t log_time, std::uint64_t publish_time, mesh::RawSample sample) {
  Item item;
  item.channel = channel;
  item.log_time = log_time;
  item.publish_time = publish_time;
  item.sample = std::move(sample);
  // The CRC here, on the taking thread, so the file thread only copies bytes to the kernel.
  item.crc = mcap::crc32_pieces(item.sample.pieces());
  const auto size = item.sample.size();
  {
    std::unique_lock lock(mutex_);
    has_room_.wait(lock, [&] { return failed_ || queued_bytes_ < options_.queue_bytes; });
    if (failed_) return false;
    queued_bytes_ += size;
    peak_queued_bytes_ = std::max(peak_queued_bytes_, queued_bytes_);
    item.queued_at = Clock::now();
    queue_.push_back(std::move(item));
    if (queued_bytes_ >= standby_backlog()) has_backlog_.notify_one();
  }
  has_items_.notify_one();
  return true;
}

void RecordSink::fail(const std::string& message) {
  {
    std::lock_guard lock(mutex_);
    if (!failed_) error_ = message;
    failed_ = true;
  }
  has_room_.notify_all();
}

bool RecordSink::write_item(Item& item) {
  auto& w = *writer_;
  ChannelSpec* spec;
  {
    std::lock_guard lock(mutex_);
    if (w.ids.size() < channels_.size()) w.ids.resize(channels_.size(), 0);
    spec = &channels_[item.channel];
  }
  if (w.ids[item.channel] == 0) {
    const std::uint16_t schema =
        spec->schema_text.empty() ? 0 : w.file->add_schema(spec->schema_name, "omgidl", spec->schema_text);
    w.ids[item.channel] = w.file->add_channel(schema, spec->topic, "cdr", spec->metadata);
  }
  if (item.is_channel) return true;
  const mcap::Message m{w.ids[item.channel], spec->sequence++, item.log_time, item.publish_time, {}};
  std::shared_ptr<const mesh::RawSample> owner;
  // A large sample is lent to the writer, which keeps the received bytes alive until they are
  // on disk: no copy on the way. A small one is copied into the chunk; lending it would only
  // cost an allocation per sample.
  if (item.sample.size() >= mcap::Writer::kLendMinBytes) {
    owner = std::make_shared<const mesh::RawSample>(std::move(item.sample));
  }
  const auto pieces = owner ? owner->pieces() : item.sample.pieces();
  const auto s = w.file->write(m, pieces, std::move(owner), item.crc);
  if (!s) fail(s.error);
  return s.ok;
}

bool RecordSink::close_file() {
  auto& w = *writer_;
  if (!w.file) return true;
  bool ok = true;
  if (!failed()) {
    const auto s = w.file->add_metadata("mitori.loss", loss_ ? loss_() : std::map<std::string, std::string>{});
    if (!s) fail(s.error);
    ok = s.ok;
  }
  const auto c = w.file->close();
  if (!c) fail(c.error);
  ok = ok && c.ok;
  w.file.reset();
  if (closed_) closed_(current_file(), ok);
  return ok;
}

void RecordSink::run(Role role) {
  const pid_t tid = gettid();
  if (role == Role::kFile) {
    pthread_setname_np(pthread_self(), "record-file");
    // Idle priority: any other thread that wakes takes the core at once. Cyclone's receive
    // thread must answer each heartbeat of a reliable writer promptly (a 600 KiB sample is
    // past the writer's high watermark, so it waits for the acknowledgement), and at nice 10
    // it still waited out part of the file thread's time slice: ddsperf's 600 KiB stream was
    // recorded into tmpfs at 1450-1580 samples/s then, 1790 at idle priority.
    const sched_param idle{};
    if (pthread_setschedparam(pthread_self(), SCHED_IDLE, &idle) != 0)
      static_cast<void>(setpriority(PRIO_PROCESS, static_cast<id_t>(tid), 19));
  } else {
    pthread_setname_np(pthread_self(), "record-standby");
    // Raising one's own nice value needs no privilege; an idle thread could not come back from
    // idle priority without it, hence a second thread for a host with no idle time.
    static_cast<void>(setpriority(PRIO_PROCESS, static_cast<id_t>(tid), 10));
  }
  for (;;) {
    bool write = true;
    {
      std::unique_lock lock(mutex_);
      if (role == Role::kFile) {
        // Woken at least every 100 ms for a flush or split that is due with nothing queued.
        has_items_.wait_for(lock, std::chrono::milliseconds(100), [&] { return !queue_.empty() || finishing_; });
      } else {
        // A look every kStandbyAfter, for a sample that has waited that long or a flush due.
        has_backlog_.wait_for(lock, kStandbyAfter, [&] { return standby_wanted() || finishing_; });
        write = standby_wanted() || finishing_;
      }
      if (finishing_ && queue_.empty()) break;
    }
    // One sample per turn: the idle thread, preempted while it writes, keeps the standby thread
    // out for one sample at most.
    std::lock_guard writer(writer_mutex_);
    if (write) write_next(role);
    try {
      if (!failed()) rotate_or_flush();
    } catch (const std::exception& e) {
      fail(e.what());
    }
  }
}

bool RecordSink::standby_wanted() const {
  return queued_bytes_ >= standby_backlog() ||
         (!queue_.empty() && Clock::now() - queue_.front().queued_at >= kStandbyAfter);
}

void RecordSink::write_next(Role role) {
  Item item;
  {
    std::lock_guard lock(mutex_);
    if (queue_.empty()) return;
    item = std::move(queue_.front());
    queue_.pop_front();
    if (role == Role::kStandby && !item.is_channel) ++standby_written_;
  }
  const auto bytes = item.sample.size();
  // A codec or allocation failure must end the recording cleanly, not the process; after one,
  // the queue is still drained so producers never wait on a dead sink.
  if (!failed()) {
    try {
      write_item(item);
    } catch (const std::exception& e) {
      fail(e.what());
    }
  }
  item = Item{};  // the received bytes go back to Cyclone before the producers hear of the room
  {
    std::lock_guard lock(mutex_);
    queued_bytes_ -= bytes;
  }
  has_room_.notify_all();
}

void RecordSink::rotate_or_flush() {
  {
    auto& w = *writer_;
    const auto now = Clock::now();
    if (options_.flush_s > 0 && now - w.last_flush >= seconds(options_.flush_s)) {
      const auto s = w.file->flush_chunk();
      if (!s) fail(s.error);
      w.last_flush = now;
    }
    const bool by_size = options_.split_size > 0 && w.file->bytes_written() >= options_.split_size;
    const bool by_time = options_.split_duration_s > 0 && now - w.opened >= seconds(options_.split_duration_s);
    if ((by_size || by_time) && !failed()) {
      if (close_file()) {
        ++w.index;
        try {
          open_file();
        } catch (const std::exception& e) {
          fail(e.what());
        }
      }
    }
  }
}

bool RecordSink::finish() {
  {
    std::lock_guard lock(mutex_);
    finishing_ = true;
  }
  has_items_.notify_all();
  has_backlog_.notify_all();
  if (file_thread_.joinable()) file_thread_.join();
  if (standby_thread_.joinable()) standby_thread_.join();
  std::lock_guard writer(writer_mutex_);
  try {
    close_file();
  } catch (const std::exception& e) {
    fail(e.what());
  }
  return !failed();
}

bool RecordSink::failed() const {
  std::lock_guard lock(mutex_);
  return failed_;
}
std::string RecordSink::error() const {
  std::lock_guard lock(mutex_);
  return error_;
}
std::filesystem::path RecordSink::current_file() const {
  std::lock_guard lock(mutex_);
  return current_;
}
std::uint64_t RecordSink::queued_bytes() const {
  std::lock_guard lock(mutex_);
  return queued_bytes_;
}
std::uint64_t RecordSink::peak_queued_bytes() const {
  std::lock_guard lock(mutex_);
  return peak_queued_bytes_;
}
std::uint64_t RecordSink::standby_written() const {
  std::lock_guard lock(mutex_);
  return standby_written_;
}

}  // namespace mitori::tools
