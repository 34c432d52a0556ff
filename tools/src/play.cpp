#include "play.hpp"
#include "units.hpp"

#include <sys/prctl.h>
#include <termios.h>
#include <unistd.h>

#include <cstdio>
#include <map>
#include <optional>
#include <thread>

#include "mitori/dyntype/idl.hpp"
#include "mitori/mcap/reader.hpp"
#include "mitori/mesh/qos.hpp"
#include "mitori/mesh/reader.hpp"
#include "mitori/mesh/wait.hpp"
#include "recorded_qos.hpp"

namespace mitori::tools {
namespace {

using Clock = std::chrono::steady_clock;

// Raw, non-blocking terminal input while playing; restored however play ends.
class Keyboard {
 public:
  explicit Keyboard(bool wanted) {
    if (!wanted || !isatty(STDIN_FILENO) || tcgetattr(STDIN_FILENO, &saved_) != 0) return;
    termios raw = saved_;
    raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    restore_terminal_on_exit(saved_);
    active_ = tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
  }
  ~Keyboard() {
    if (active_) tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  bool active() const { return active_; }
  std::optional<char> key() {
    if (!active_) return std::nullopt;
    char c;
    return ::read(STDIN_FILENO, &c, 1) == 1 ? std::optional<char>(c) : std::nullopt;
  }

 private:
  termios saved_{};
  bool active_ = false;
};

struct Output {
  std::string topic;
  std::unique_ptr<mesh::RawWriter> writer;
};

std::map<std::string, std::string> parse_remaps(const std::vector<std::string>& remaps) {
  std::map<std::string, std::string> out;
  for (const auto& r : remaps) {
    const auto at = r.find(":=");
    if (at == std::string::npos || at == 0 || at + 2 == r.size())
      throw ToolError("--remap '" + r + "': expected from:=to");
    out[r.substr(0, at)] = r.substr(at + 2);
  }
  return out;
}

// The recorded type's structure, from the channel's schema, so the writer keys its samples
// by instance; null (one instance) for a channel recorded without a schema.
dyn::TypeRef structure_of(const mcap::Reader& file, const mcap::Channel& ch) {
  const auto s = file.schemas().find(ch.schema_id);
  if (s == file.schemas().end() || s->second.encoding != "omgidl") return nullptr;
  try {
    return dyn::parse_omgidl(s->second.data, s->second.name);
  } catch (const std::exception&) {
    return nullptr;  // bag cat and bag info report a schema that does not parse
  }
}

class Player {
 public:
  Player(const PlayOptions& options, std::ostream& out, std::ostream& err)
      : options_(options),
        out_(out),
        err_(err),
        file_(options.file),
        session_(options.live),
        keyboard_(options.keyboard),
        paused_(options.start_paused) {
    if (options.rate <= 0) throw ToolError("--rate must be > 0");
    control_ = std::make_unique<mesh::Reader<mitori_playback_PlaybackControl>>(session_.participant(), "play_control");
    if (!options.lockstep.empty())
      acks_ = std::make_unique<mesh::Reader<mitori_playback_PlaybackAck>>(session_.participant(), "play_ack");
  }

  int run() {
    install_stop_handlers();
    // Timer slack would add up to 50 us to every sleep of the schedule.
    prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
    const auto remaps = parse_remaps(options_.remaps);
    std::set<std::string> wanted(options_.topics.begin(), options_.topics.end());
    for (const auto& t : wanted) {
      bool found = false;
      for (const auto& [id, ch] : file_.channels()) found = found || ch.topic == t;
      if (!found) throw ToolError("topic '" + t + "' is not in " + options_.file.string());
    }
    for (const auto& [id, ch] : file_.channels()) {
      if (!wanted.empty() && wanted.count(ch.topic) == 0) continue;
      const auto rec = read_channel_metadata(ch.topic, ch.metadata);
      auto q = mesh::make_qos(replay_writer_policies(rec.policies), qos::Role::kWriter);
      mesh::set_partitions(q, rec.partitions);
      Output o;
      o.topic = remaps.count(ch.topic) != 0 ? remaps.at(ch.topic) : ch.topic;
      o.writer =
          std::make_unique<mesh::RawWriter>(session_.participant(), rec.type, o.topic, q, structure_of(file_, ch));
      outputs_[id] = std::move(o);
    }
    if (outputs_.empty()) throw ToolError(options_.file.string() + ": nothing to play");
    wait_for_subscribers();
    const auto stats = file_.statistics();
    const uint64_t first = stats ? stats->message_start_time : 0;
    // The header counts what this run plays: the chosen topics, from the start offset on.
    if (stats) {
      for (const auto& [id, o] : outputs_)
        if (const auto it = stats->channel_message_counts.find(id); it != stats->channel_message_counts.end())
          to_play_ += it->second;
      span_s_ = static_cast<double>(stats->message_end_time - stats->message_start_time) * 1e-9;
    }
    progress_on_tty_ = isatty(STDERR_FILENO) == 1;
    if (!options_.quiet) {
      char header[160];
      std::snprintf(header, sizeof header, ": %zu topic(s), %llu message(s) over %.1f s, at %.2gx", outputs_.size(),
                    static_cast<unsigned long long>(to_play_), span_s_, options_.rate);
      err_ << "playing " << options_.file.string() << header
           << (keyboard_.active() ? "  [space: pause/resume, s: step, q: quit]" : "") << "\n";
    }
    do {
      if (!play_once(first)) break;
    } while (options_.loop && !stop_requested() && !stopped_);
    if (!options_.quiet) {
      if (progress_on_tty_) err_ << "\n";
      out_ << "published " << published_ << " sample(s)\n";
    }
    // One deadline for all writers, and Ctrl-C cuts it short.
    const auto until = Clock::now() + std::chrono::seconds(2);
    for (auto& [id, o] : outputs_) {
      while (!stop_requested() && Clock::now() < until &&
             dds_wait_for_acks(o.writer->handle(), DDS_MSECS(50)) == DDS_RETCODE_TIMEOUT) {}
    }
    return 0;
  }

 private:
  void wait_for_subscribers() {
    if (options_.wait_subscribers == 0 && options_.lockstep.empty()) return;
    const auto need = std::max<unsigned>(options_.wait_subscribers, options_.lockstep.empty() ? 0u : 1u);
    const bool ok = mesh::wait_until(
        [&] {
          if (stop_requested()) return true;
          for (const auto& [id, o] : outputs_)
            if (o.writer->matched_readers() < need) return false;
          return true;
        },
        seconds(options_.live.wait_s));
    if (!ok)
      err_ << "note: not every topic has " << need << " subscriber(s) after " << options_.live.wait_s
           << " s; playing anyway\n";
    // The writer sees a reader before that reader has seen the writer, and a volatile Cyclone
    // reader ignores what arrives in between: give discovery the other half of its handshake.
    std::this_thread::sleep_for(seconds(options_.settle_s));
  }

  // Commands from the keyboard and the control topic; returns false to stop.
  void poll_commands() {
    while (auto k = keyboard_.key()) {
      if (*k == ' ')
        toggle();
      else if (*k == 's')
        step_ = true;
      else if (*k == 'q')
        stopped_ = true;
    }
    for (auto s : control_->take()) {
      if (!s.valid()) continue;
      const std::string target = s.data.player;
      if (!target.empty() && target != options_.name) continue;
      switch (s.data.command) {
        case mitori_playback_PLAYBACK_PAUSE:
          if (!paused_) toggle();
          break;
        case mitori_playback_PLAYBACK_RESUME:
          if (paused_) toggle();
          break;
        case mitori_playback_PLAYBACK_TOGGLE: toggle(); break;
        case mitori_playback_PLAYBACK_STEP: step_ = true; break;
        case mitori_playback_PLAYBACK_STOP: stopped_ = true; break;
      }
    }
  }

  void toggle() {
    paused_ = !paused_;
    if (paused_)
      paused_at_ = Clock::now();
    else
      wall_start_ += Clock::now() - paused_at_;  // the schedule resumes where it stopped
    if (!options_.quiet) err_ << (paused_ ? "paused\n" : "resumed\n");
  }

  bool halted() const { return stop_requested() || stopped_; }

  // Blocks until sample k is due (or stepped while paused); false when playback must end.
  bool wait_turn(Clock::time_point due) {
    for (;;) {
      poll_commands();
      if (halted()) return false;
      if (paused_) {
        if (step_) {
          step_ = false;
          // A stepped sample moves the schedule with it, so resuming does not burst.
          wall_start_ += Clock::now() - due;
          paused_at_ = Clock::now();  // the pause so far is accounted for
          return true;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        continue;
      }
      if (!options_.lockstep.empty()) return true;
      const auto now = Clock::now();
      if (now >= due) return true;
      // Short sleeps keep commands responsive; the last stretch is spun, because a sleeping
      // thread on a busy machine wakes up to a millisecond late.
      constexpr auto kSpin = std::chrono::microseconds(300);
      if (due - now > kSpin)
        std::this_thread::sleep_until(std::min(due - kSpin, now + std::chrono::milliseconds(20)));
      else
        std::this_thread::yield();
    }
  }

  // True once every named subscriber has acknowledged sample k; otherwise waits up to `wait`
  // for acknowledgements to arrive (a short wait keeps commands responsive).
  bool acknowledged(uint64_t k, std::chrono::nanoseconds wait) {
    auto all_acked = [&] {
      for (const auto& name : options_.lockstep) {
        auto it = acked_.find(name);
        if (it == acked_.end() || it->second < k) return false;
      }
      return true;
    };
    if (all_acked()) return true;
    for (auto s : acks_->take(wait)) {
      if (s.valid()) acked_[s.data.subscriber] = s.data.processed;
    }
    return all_acked();
  }

  bool play_once(uint64_t first) {
    mcap::Reader::ReadOptions ro;
    for (const auto& [id, o] : outputs_) ro.topics.insert(file_.channels().at(id).topic);
    ro.start_time = first + static_cast<uint64_t>(options_.start_offset_s * 1e9);
    wall_start_ = Clock::now();
    paused_at_ = wall_start_;
    bool have_origin = false;
    bool first_sample = true;
    uint64_t origin = 0;
    bool ok = true;
    file_.read_messages(ro, [&](const mcap::MessageView& m) {
      if (!have_origin) {
        origin = m.log_time;
        have_origin = true;
      }
      const auto offset =
          std::chrono::nanoseconds(static_cast<int64_t>(static_cast<double>(m.log_time - origin) / options_.rate));
      if (!wait_turn(wall_start_ + std::chrono::duration_cast<Clock::duration>(offset))) {
        ok = false;
        return false;
      }
      auto& o = outputs_.at(m.channel->id);
      const auto st = o.writer->write(m.data, options_.keep_timestamps ? static_cast<int64_t>(m.publish_time) : -1);
      if (!st) {
        err_ << "mitori play: write on " << o.topic << " failed: " << st.message() << "\n";
        ok = false;
        return false;
      }
      ++published_;
      progress(m.log_time - first);
      // The schedule starts once the first sample is out: a first write costs more (the
      // writer's first packet), and the samples after it must not be bunched to catch up.
      if (first_sample) {
        first_sample = false;
        wall_start_ = Clock::now();
      }
      if (!options_.lockstep.empty()) {
        while (!acknowledged(published_, std::chrono::milliseconds(5))) {
          poll_commands();
          if (halted()) {
            ok = false;
            return false;
          }
        }
      }
      return true;
    });
    return ok;
  }

  // Where playback is in the file, how much it has published and at what rate: on a terminal
  // a line rewritten 4 times a second, in a log a line every 5 s.
  void progress(uint64_t file_offset_ns) {
    if (options_.quiet) return;
    const auto now = Clock::now();
    if (now < next_progress_) return;
    next_progress_ = now + (progress_on_tty_ ? std::chrono::milliseconds(250) : std::chrono::milliseconds(5000));
    char line[160];
    std::snprintf(line, sizeof line, "[play] %s%.1f / %.1f s  %llu / %llu msgs  %.2gx", paused_ ? "PAUSED " : "",
                  static_cast<double>(file_offset_ns) * 1e-9, span_s_, static_cast<unsigned long long>(published_),
                  static_cast<unsigned long long>(to_play_), options_.rate);
    err_ << (progress_on_tty_ ? "\r" : "") << line << (progress_on_tty_ ? "\033[K" : "\n") << std::flush;
  }

  const PlayOptions& options_;
  std::ostream& out_;
  std::ostream& err_;
  mcap::Reader file_;
  Session session_;
  Keyboard keyboard_;
  std::unique_ptr<mesh::Reader<mitori_playback_PlaybackControl>> control_;
  std::unique_ptr<mesh::Reader<mitori_playback_PlaybackAck>> acks_;
  std::map<std::string, uint64_t> acked_;
  std::map<uint16_t, Output> outputs_;
  bool paused_ = false;
  bool step_ = false;
  bool stopped_ = false;
  Clock::time_point wall_start_, paused_at_;
  uint64_t published_ = 0;
  uint64_t to_play_ = 0;  // messages of the played topics in the file
  double span_s_ = 0;     // the file's first to last message
  bool progress_on_tty_ = false;
  Clock::time_point next_progress_{};
};

}  // namespace

int play(const PlayOptions& options, std::ostream& out, std::ostream& err) {
  return run_tool(err, [&] {
    Player player(options, out, err);
    return player.run();
  });
}

}  // namespace mitori::tools
