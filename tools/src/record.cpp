#include "record.hpp"
#include "units.hpp"

#include <nlohmann/json.hpp>

#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <map>
#include <mutex>
#include <optional>
#include <regex>
#include <thread>
#include <unistd.h>

#include "mitori/dyntype/cdr.hpp"
#include "mitori/dyntype/idl.hpp"
#include "mitori/idl/traits.hpp"
#include "mitori/mesh/qos.hpp"
#include "mitori/mesh/status.hpp"
#include "recorded_qos.hpp"
#include "record_sink.hpp"
#include "seq_tracker.hpp"

namespace mitori::tools {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kTakeBatch = std::chrono::milliseconds(5);  // see Recorder::run

// One recorded topic: its reader, its channel in the sink and what it has seen. A catalogue
// topic's track exists from the recorder's start, before any writer; its channel is opened by
// its first sample, so a file holds only topics that had some.
struct Track {
  std::string topic;
  std::unique_ptr<mesh::RawReader> reader;
  std::optional<std::size_t> channel;
  std::atomic<bool> recording{false};  // the channel is open (read by the sink thread)
  bool writers_seen = false;
  bool from_catalogue = false;
  bool warned_type = false;          // a writer of another type than the catalogue's was reported
  mesh::TypeBlobs blobs;             // what the channel records
  std::string schema;                // omgidl; empty: recorded without one
  qos::Policies catalogue_policies;  // the catalogue's writer QoS, until a writer is discovered
  // Read by the sink thread when it closes a file, so atomics.
  std::atomic<uint64_t> received{0};
  std::atomic<uint64_t> bytes{0};
  std::atomic<uint64_t> lost_status{0};  // SAMPLE_LOST + SAMPLE_REJECTED (best effort)
  // A reliable reader's rejected sample is stored again once there is room (Cyclone retries the
  // delivery), so only a best-effort reader's rejections are samples gone.
  bool rejected_are_lost = true;
  std::atomic<uint64_t> seq_gaps{0};                 // samples missing between sequence numbers
  std::atomic<uint64_t> duplicates{0};               // dropped: a writer's number and source time seen before
  std::atomic<uint64_t> missed_before_match{0};      // a writer's numbers before the first one received
  std::map<dds_instance_handle_t, SeqTracker> seqs;  // per writer
  std::shared_ptr<const mesh::DynamicType> type;     // null when the writers advertise none
  std::optional<dyn::FieldPath> seq_path;            // into `type`: the writers' own sequence number
  bool gaps_are_loss = true;                         // not for a state topic (qos::TopicKind)
  std::vector<std::pair<mesh::RawSample, mesh::RawSampleInfo>> batch;  // drain()'s, kept for its capacity
  std::vector<std::byte> head;        // the start of a sample kept in pieces, where seq_path reads
  int64_t first_ns = 0, last_ns = 0;  // reception times of the first and the last sample recorded (taking thread)
  uint64_t lost() const { return lost_status + (gaps_are_loss ? seq_gaps.load() : 0); }
  void update_gaps() {
    uint64_t gaps = 0, dups = 0, before = 0;
    for (const auto& [w, t] : seqs) {
      gaps += t.missing();
      dups += t.duplicates();
      before += t.missed_before_first();
    }
    seq_gaps = gaps;
    duplicates = dups;
    // A state topic's numbers may count something else (qos::TopicKind), so they say nothing
    // of what came before either.
    missed_before_match = gaps_are_loss ? before : 0;
  }
};

RecordSink::Options sink_options(const RecordOptions& options) {
  RecordSink::Options so;
  so.output = options.output;
  so.mcap.compression = options.compression;
  so.mcap.compression_level = options.compression_level;
  so.mcap.chunk_size = options.chunk_size;
  so.mcap.library = "mitori record";
  so.split_size = options.split_size;
  so.split_duration_s = options.split_duration_s;
  so.flush_s = options.flush_s;
  so.queue_bytes = options.queue_bytes;
  return so;
}

// A recording is a lab's data: one is never replaced without being asked.
void refuse_to_overwrite(const RecordOptions& options) {
  if (options.overwrite) return;
  const auto existing = RecordSink::existing_files(sink_options(options));
  if (existing.empty()) return;
  std::error_code ec;
  const auto size = std::filesystem::file_size(existing.front(), ec);
  std::string what = existing.front().string() + (ec ? "" : " (" + std::to_string(size) + " bytes)");
  if (existing.size() > 1) what += " and " + std::to_string(existing.size() - 1) + " more part(s)";
  throw ToolError(what + " exists: --overwrite replaces it, or name another file with -o");
}

class Recorder {
 public:
  Recorder(const RecordOptions& options, std::ostream& out, std::ostream& err)
      : options_(options), out_(out), err_(err), session_(options.live), wait_(session_.participant()) {
    if (!options.regex.empty()) include_ = std::regex(options.regex);
    if (!options.exclude.empty()) exclude_ = std::regex(options.exclude);
    sink_ = std::make_unique<RecordSink>(
        sink_options(options), [this] { return loss_metadata(); },
        [this](const std::filesystem::path& path, bool ok) {
          std::lock_guard lock(print_mutex_);
          if (!options_.quiet || !ok)
            err_ << "\nwrote " << path.string() << (ok ? "" : " (incomplete: run `mitori bag recover` on it)") << "\n";
        });
    subscribe_catalogue();
  }

  int run() {
    install_stop_handlers();
    const auto start = Clock::now();
    started_ = start;
    auto next_status = start + std::chrono::seconds(1);
    auto next_discovery = start;
    const auto topic_deadline = start + seconds(options_.live.wait_s);
    const auto nothing_deadline = start + seconds(options_.live.wait_s > 0 ? options_.live.wait_s : 5.0);
    bool checked_topics = false;
    int rc = 0;
    while (!stop_requested()) {
      const auto now = Clock::now();
      if (options_.duration_s > 0 && now - start >= seconds(options_.duration_s)) break;
      if (now >= next_discovery) {
        discover();
        next_discovery = now + std::chrono::milliseconds(100);
      }
      if (!checked_topics && options_.live.wait_s > 0 && now >= topic_deadline) {
        checked_topics = true;
        if (auto missing = missing_topics(); !missing.empty()) {
          err_ << "\nmitori record: no writer on " << missing << " after " << options_.live.wait_s
               << " s (--wait 0 waits for ever)\n";
          rc = 1;
          break;
        }
      }
      if (!warned_nothing_ && recorded_topics() == 0 && now >= nothing_deadline) {
        warned_nothing_ = true;
        std::lock_guard lock(print_mutex_);
        err_ << "\nmitori record: no topic to record after " << (options_.live.wait_s > 0 ? options_.live.wait_s : 5.0)
             << " s on domain " << options_.live.domain
             << " (still looking; `mitori topics` lists what this domain has)\n";
      }
      wait_.wait(std::chrono::milliseconds(20));
      if (!drain() || sink_->failed()) {
        rc = 1;
        break;
      }
      // Taken in batches: waking for each sample (and waking the file thread for it) cost this
      // recorder about as much CPU as receiving a 600 KiB frame. A sample keeps the time it was
      // received at, and the readers keep all (up to kMatchingReaderMaxSamples) meanwhile,
      // for as long as their writers' lifespan lets them (take_batch).
      if (taken_ > 0) std::this_thread::sleep_for(take_batch());
      if (Clock::now() >= next_status) {
        status_line(false);
        next_status += std::chrono::seconds(1);
      }
    }
    if (rc == 0 && !drain()) rc = 1;
    if (stop_requested() && sink_->queued_bytes() > (64u << 20)) {
      std::lock_guard lock(print_mutex_);
      err_ << "\nfinishing: " << (sink_->queued_bytes() >> 20)
           << " MiB still to write (Ctrl-C again abandons them; the file stays recoverable)\n";
    }
    const bool closed = sink_->finish();
    if (!closed) {
      std::lock_guard lock(print_mutex_);
      err_ << "\nmitori record: " << sink_->error() << "\n";
    }
    status_line(true);
    if (!closed) rc = 1;
    uint64_t total = 0;
    for (const auto& t : tracks_) total += t->received;
    out_ << "recorded " << total << " sample(s) of " << recorded_topics() << " topic(s)\n";
    for (const auto& t : tracks_)
      if (t->received > 0) out_ << "  " << topic_summary(*t) << "\n";
    const uint64_t peak = sink_->peak_queued_bytes(), by_standby = sink_->standby_written();
    const bool behind = peak >= sink_->standby_backlog();
    if (behind || by_standby > 0) {
      out_ << "  ";
      if (behind)
        out_ << "the file fell behind: its queue peaked at " << human_bytes(static_cast<double>(peak)) << " of "
             << human_bytes(static_cast<double>(sink_->queue_limit())) << (by_standby > 0 ? "; " : "");
      if (by_standby > 0)
        out_ << "the host left the idle-priority file thread no CPU for " << by_standby
             << " sample(s), written at nice 10";
      out_ << "\n";
    }
    if (recorded_topics() == 0 && rc == 0) {
      err_ << "mitori record: nothing recorded: no topic " << (options_.all ? "was found" : "matched") << " on domain "
           << options_.live.domain << "; " << options_.output.string() << " holds no samples\n";
      rc = 1;
    }
    const uint64_t lost = total_lost();
    if (lost > 0) {
      err_ << "mitori record: LOST " << lost << " sample(s):";
      for (const auto& t : tracks_)
        if (t->lost() > 0)
          err_ << " " << t->topic << " " << t->lost() << " (" << t->lost_status << " by DDS status, "
               << (t->gaps_are_loss ? t->seq_gaps.load() : 0) << " by sequence gaps)";
      err_ << "\n";
      if (options_.fail_on_loss && rc == 0) rc = 3;
    }
    // Not loss (this recorder could not have had them), but not in the file either.
    uint64_t before = 0;
    std::string where;
    for (const auto& t : tracks_) {
      if (t->missed_before_match == 0) continue;
      before += t->missed_before_match;
      where += " " + t->topic + " " + std::to_string(t->missed_before_match);
    }
    if (before > 0)
      err_ << "mitori record: " << before << " sample(s) missed before match (sent before this recorder matched their "
           << "writer):" << where << "\n";
    return rc;
  }

 private:
  bool selected(const std::string& topic) const {
    if (exclude_ && std::regex_search(topic, *exclude_)) return false;
    if (options_.all) return true;
    if (include_ && std::regex_search(topic, *include_)) return true;
    return std::find(options_.topics.begin(), options_.topics.end(), topic) != options_.topics.end();
  }

  Track* track_of(const std::string& topic) const {
    for (const auto& t : tracks_)
      if (t->topic == topic) return t.get();
    return nullptr;
  }

  std::size_t recorded_topics() const {
    return static_cast<std::size_t>(
        std::count_if(tracks_.begin(), tracks_.end(), [](const auto& t) { return t->channel.has_value(); }));
  }

  std::string missing_topics() const {
    std::string missing;
    for (const auto& t : options_.topics) {
      const Track* track = track_of(t);
      if ((track == nullptr || !track->writers_seen) && failed_.count(t) == 0)
        missing += (missing.empty() ? "" : ", ") + t;
    }
    return missing;
  }

  // Every selected catalogue topic whose type this mitori is built with gets its reader now:
  // it matches writers by type name the moment they appear, so nothing a writer sends from its
  // start is missed. The rest waits for discovery.
  void subscribe_catalogue() {
    for (const auto& [topic, entry] : session_.qos_config().catalogue.topics()) {
      if (!selected(topic)) continue;
      const auto* descriptor = idl::find_descriptor(entry.type_name);
      if (descriptor == nullptr) continue;
      try {
        auto t = std::make_unique<Track>();
        t->topic = topic;
        t->from_catalogue = true;
        t->gaps_are_loss = qos::sequence_gaps_are_loss(&entry);
        take_type(*t, mesh::DynamicType::of_descriptor(session_.participant(), *descriptor));
        t->catalogue_policies = session_.qos_config().profiles.resolve(entry.profile, qos::Role::kWriter);
        shortest_lifespan_ = std::min(shortest_lifespan_, t->catalogue_policies.lifespan);
        mesh::EndpointInfo writer;
        writer.policies = t->catalogue_policies;
        open_reader(*t, {writer});
        std::lock_guard lock(tracks_mutex_);
        tracks_.push_back(std::move(t));
      } catch (const std::exception& e) {
        err_ << "\nnote: " << topic << ": no reader from the catalogue (" << e.what() << "); waiting for its writers\n";
      }
    }
  }

  void discover() {
    session_.discovery().update();
    for (const auto& topic : session_.discovery().topics()) {
      if (!selected(topic) || failed_.count(topic) != 0) continue;
      const auto writers = session_.discovery().writers(topic);
      if (writers.empty()) continue;
      for (const auto& w : writers) shortest_lifespan_ = std::min(shortest_lifespan_, w.policies.lifespan);
      if (Track* t = track_of(topic)) {
        warn_other_type(*t, writers);
        continue;
      }
      try {
        add_track(topic, writers);
      } catch (const std::exception& e) {
        // One topic whose type cannot be had must not stop the others being recorded.
        err_ << "\nmitori record: not recording '" << topic << "': " << e.what() << "\n";
        failed_.insert(topic);
      }
    }
  }

  // A catalogue reader matches by type name: a writer of another type is not recorded, and
  // says so once.
  void warn_other_type(Track& t, const std::vector<mesh::EndpointInfo>& writers) {
    if (!t.from_catalogue || t.warned_type) return;
    for (const auto& w : writers) {
      if (w.type_name == t.blobs.type_name) continue;
      t.warned_type = true;
      std::lock_guard lock(print_mutex_);
      err_ << "\nmitori record: " << t.topic << ": a writer offers type " << w.type_name << ", not the catalogue's "
           << t.blobs.type_name << "; its samples are not recorded\n";
      return;
    }
  }

  void add_track(const std::string& topic, const std::vector<mesh::EndpointInfo>& writers) {
    auto t = std::make_unique<Track>();
    t->topic = topic;
    t->writers_seen = true;
    t->gaps_are_loss = qos::sequence_gaps_are_loss(session_.qos_config().catalogue.find(topic));
    t->blobs.type_name = writers.front().type_name;
    t->blobs.keyed = true;
    try {
      take_type(*t, session_.resolve_type(writers));
    } catch (const ToolError& e) {
      // Still worth keeping: the bytes replay by type name; only decoding needs the schema.
      err_ << "\nnote: " << topic << ": recording without a schema: " << e.what() << "\n";
    }
    open_reader(*t, writers);
    open_channel(*t);
    std::lock_guard lock(tracks_mutex_);
    tracks_.push_back(std::move(t));
  }

  // The track's type, what its channel records, and where its writers number their samples.
  static void take_type(Track& t, std::shared_ptr<const mesh::DynamicType> type) {
    t.type = std::move(type);
    t.blobs = t.type->blobs();
    t.schema = dyn::to_omgidl(*t.type->type());
    t.seq_path = sequence_path(*t.type->type());
  }

  // Its reader, with a QoS that matches `writers` (keyed by the type's key members when the
  // type is known), waited on with the others.
  void open_reader(Track& t, const std::vector<mesh::EndpointInfo>& writers) {
    const auto matching = mesh::reader_qos_matching(writers, t.type != nullptr);
    t.rejected_are_lost = matching.policies.reliability != qos::Reliability::kReliable;
    for (const auto& d : matching.downgrades) err_ << "\nnote: " << t.topic << ": " << d << "\n";
    t.reader = std::make_unique<mesh::RawReader>(session_.participant(), t.blobs.type_name, t.blobs.keyed, t.topic,
                                                 matching.qos, t.type ? t.type->type() : nullptr);
    wait_.add(*t.reader);
  }

  // The channel keeps the QoS of the writers as discovered (what `play` recreates), or the
  // catalogue's when a first sample came before the writer's discovery did.
  void open_channel(Track& t) {
    const auto writers = session_.discovery().writers(t.topic);
    const auto meta = writers.empty() ? channel_metadata(t.catalogue_policies, {}, t.blobs)
                                      : channel_metadata(writers.front().policies, writers.front().partitions, t.blobs);
    t.channel = sink_->add_channel(t.blobs.type_name, t.schema, t.topic, meta);
    t.recording = true;
    t.writers_seen = true;
    if (!options_.quiet) {
      std::lock_guard lock(print_mutex_);
      err_ << "\nrecording " << t.topic << " [" << t.blobs.type_name << "] from " << std::max<size_t>(writers.size(), 1)
           << " writer(s)\n";
    }
  }

  bool drain() {
    taken_ = 0;
    for (auto& t : tracks_) {
      bool ok = true;
      Track& track = *t;
      // A keyed reader's take returns its samples instance by instance: what is taken until the
      // reader is empty is put back in the order it arrived in before it is recorded.
      auto& batch = track.batch;
      batch.clear();
      while (batch.size() < static_cast<size_t>(mesh::kMatchingReaderMaxSamples) &&
             track.reader->take_samples([&](mesh::RawSample&& sample, const mesh::RawSampleInfo& info) {
               if (info.valid_data) batch.emplace_back(std::move(sample), info);
             }) > 0) {}
      std::stable_sort(batch.begin(), batch.end(),
                       [](const auto& a, const auto& b) { return a.second.arrival < b.second.arrival; });
      for (auto& [sample, info] : batch) {
        if (!ok) break;
        const auto log_time = static_cast<uint64_t>(mesh::reception_time_ns(info));
        if (track.seq_path) {
          const auto seq = mesh::read_from_head(sample.pieces(), track.head,
                                                [&](std::span<const std::byte> b) { return track.seq_path->read(b); });
          if (seq) {
            const auto verdict = track.seqs[info.publication_handle].add(*seq, info.source_timestamp_ns);
            track.update_gaps();
            // A sample the recording already has would replay twice: drop it, and count it.
            if (verdict == SeqTracker::Verdict::kDuplicate) continue;
          }
        }
        if (!track.channel) open_channel(track);
        ++track.received;
        ++taken_;
        if (track.first_ns == 0) track.first_ns = static_cast<int64_t>(log_time);
        track.last_ns = static_cast<int64_t>(log_time);
        track.bytes += sample.size();
        ok = sink_->push(*track.channel, log_time, static_cast<uint64_t>(info.source_timestamp_ns), std::move(sample));
      }
      batch.clear();
      if (!ok) return false;
      mesh::take_status_events(track.reader->handle(), mesh::Side::kReader, [&](const mesh::StatusEvent& e) {
        if (const auto* l = std::get_if<mesh::SampleLostEvent>(&e))
          track.lost_status += static_cast<uint64_t>(l->change);
        if (const auto* r = std::get_if<mesh::SampleRejectedEvent>(&e); r != nullptr && track.rejected_are_lost)
          track.lost_status += static_cast<uint64_t>(r->change);
        if (std::holds_alternative<mesh::IncompatibleQosEvent>(e)) {
          std::lock_guard lock(print_mutex_);
          err_ << "\nmitori record: " << track.topic << ": " << mesh::describe(e) << "\n";
        }
        // The reader's side of the match: from here on the writers' samples are taken (the
        // writer may have seen this reader earlier, and what it sent before is not).
        if (const auto* m = std::get_if<mesh::MatchedEvent>(&e); m != nullptr) {
          track.writers_seen = track.writers_seen || m->current > 0;
          if (!options_.quiet) {
            std::lock_guard lock(print_mutex_);
            err_ << "\n" << track.topic << ": " << m->current << " writer(s) matched\n";
          }
        }
      });
    }
    return true;
  }

  std::map<std::string, std::string> loss_metadata() {
    std::lock_guard lock(tracks_mutex_);
    std::map<std::string, std::string> loss;
    for (const auto& t : tracks_) {
      if (!t->recording && t->lost() == 0 && t->missed_before_match == 0) continue;
      loss[t->topic + ".received"] = std::to_string(t->received);
      loss[t->topic + ".lost"] = std::to_string(t->lost());
      loss[t->topic + ".lost_dds_status"] = std::to_string(t->lost_status);
      loss[t->topic + ".lost_sequence_gaps"] = std::to_string(t->gaps_are_loss ? t->seq_gaps.load() : 0);
      // A state topic's numbers may count something else (qos::TopicKind): gaps kept, not loss.
      if (!t->gaps_are_loss) loss[t->topic + ".sequence_gaps_not_loss"] = std::to_string(t->seq_gaps);
      loss[t->topic + ".duplicates_dropped"] = std::to_string(t->duplicates);
      // Not loss: sent before this recorder matched the writer (it started first).
      loss[t->topic + ".missed_before_match"] = std::to_string(t->missed_before_match);
    }
    return loss;
  }

  uint64_t total_lost() const {
    uint64_t n = 0;
    for (const auto& t : tracks_) n += t->lost();
    return n;
  }

  // A sample leaves a reader's history once its writer's lifespan is over (the control
  // streams': 4 ms), taken or not: the batch is a quarter of the shortest lifespan seen.
  std::chrono::nanoseconds take_batch() const {
    return std::min<std::chrono::nanoseconds>(kTakeBatch, shortest_lifespan_ / 4);
  }

  // Its rate over its own span, first to last sample, as `bag info` gives a channel's.
  static std::string topic_summary(const Track& t) {
    const double span_s = static_cast<double>(t.last_ns - t.first_ns) / 1e9;
    const auto n = static_cast<double>(t.received);
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s: %llu sample(s), %s, %.1f Hz over %.1f s, lost %llu", t.topic.c_str(),
                  static_cast<unsigned long long>(t.received), human_bytes(static_cast<double>(t.bytes)).c_str(),
                  span_s > 0 ? n / span_s : 0.0, span_s, static_cast<unsigned long long>(t.lost()));
    return buf;
  }

  void status_line(bool final_line) {
    if (options_.quiet && !final_line) return;
    uint64_t msgs = 0, bytes = 0;
    for (const auto& t : tracks_) {
      msgs += t->received;
      bytes += t->bytes;
    }
    const double elapsed = std::chrono::duration<double>(Clock::now() - started_).count();
    // The backlog only when it is worth a look: a disk or a host that does not keep up.
    const uint64_t queued = sink_->queued_bytes();
    const std::string backlog =
        queued >= sink_->standby_backlog() ? "  queued " + human_bytes(static_cast<double>(queued)) : std::string();
    char buf[320];
    std::snprintf(buf, sizeof buf, "[record] %.1f s  %zu topic(s)  %llu msgs  %s  (%s/s)  lost %llu  file %s%s",
                  elapsed, recorded_topics(), static_cast<unsigned long long>(msgs),
                  human_bytes(static_cast<double>(bytes)).c_str(),
                  human_bytes(elapsed > 0 ? static_cast<double>(bytes) / elapsed : 0).c_str(),
                  static_cast<unsigned long long>(total_lost()), sink_->current_file().filename().string().c_str(),
                  backlog.c_str());
    std::lock_guard lock(print_mutex_);
    // On a terminal the line rewrites itself; in a log each status is a line of its own.
    if (isatty(STDERR_FILENO) && !final_line)
      err_ << "\r" << buf << "\033[K" << std::flush;
    else
      err_ << buf << "\n" << std::flush;
  }

  const RecordOptions& options_;
  std::ostream& out_;
  std::ostream& err_;
  Session session_;
  DataWait wait_;
  std::optional<std::regex> include_, exclude_;
  Clock::time_point started_;
  std::mutex tracks_mutex_;  // the sink thread reads the counters when it closes a file
  std::vector<std::unique_ptr<Track>> tracks_;
  std::set<std::string> failed_;
  std::mutex print_mutex_;
  bool warned_nothing_ = false;                       // that no topic was found yet
  std::size_t taken_ = 0;                             // by the last drain()
  qos::Duration shortest_lifespan_ = qos::kInfinite;  // of the writers of the recorded topics
  std::unique_ptr<RecordSink> sink_;                  // last: its thread stops before the tracks go
};

}  // namespace

int record(const RecordOptions& options, std::ostream& out, std::ostream& err) {
  // Samples of hundreds of KB would each be a fresh mmap (and its page faults) under glibc's
  // default threshold; keeping them in the heap lets their memory be reused warm. glibc
  // refuses a threshold above 32 MiB (and then keeps mapping every large sample).
  if (mallopt(M_MMAP_THRESHOLD, 16 * 1024 * 1024) != 1 || mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024) != 1)
    err << "mitori record: note: glibc refused the malloc thresholds; large samples will be slower\n";
  return run_tool(err, [&] {
    if (options.topics.empty() && options.regex.empty() && !options.all)
      throw ToolError("say what to record: topic names, --regex RE or --all");
    refuse_to_overwrite(options);
    Recorder recorder(options, out, err);
    return recorder.run();
  });
}

}  // namespace mitori::tools
