#include "rate.hpp"
#include "units.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <map>
#include <memory>
#include <optional>

#include "mitori/mesh/status.hpp"
#include "rate_window.hpp"
#include "seq_tracker.hpp"

namespace mitori::tools {
namespace {

std::string line(RateMode mode, const RateStats& s, uint64_t total, uint64_t lost) {
  char buf[256];
  if (mode == RateMode::kHz) {
    std::snprintf(buf, sizeof buf,
                  "rate %.3f Hz  period min %.3f ms max %.3f ms std %.3f ms  window %zu  total %llu  lost %llu",
                  s.rate_hz, s.period_min_s * 1e3, s.period_max_s * 1e3, s.period_std_s * 1e3, s.samples,
                  static_cast<unsigned long long>(total), static_cast<unsigned long long>(lost));
  } else {
    std::snprintf(buf, sizeof buf, "%s/s  size mean %s min %s max %s  window %zu  total %llu  lost %llu",
                  human_bytes(s.bytes_per_s).c_str(), human_bytes(s.size_mean).c_str(),
                  human_bytes(static_cast<double>(s.size_min)).c_str(),
                  human_bytes(static_cast<double>(s.size_max)).c_str(), s.samples,
                  static_cast<unsigned long long>(total), static_cast<unsigned long long>(lost));
  }
  return buf;
}

}  // namespace

int rate(RateMode mode, const RateOptions& options, std::ostream& out, std::ostream& err) {
  return run_tool(err, [&] {
    install_stop_handlers();
    Session session(options.live);
    const auto writers = session.find_writers(options.topic);
    const auto matching = mesh::reader_qos_matching(writers);
    print_downgrades(matching, err);
    // Nothing is decoded, so no type is needed: writers without type information count too.
    // With one, the writers' own sequence numbers tell a sample delivered twice (a reader that
    // matches while a latched writer is sending gets some as history and again live) and, on a
    // stream, count the samples lost on the way, as `record` counts them (not on a state topic,
    // whose numbers may count something else: there a gap is not a loss).
    const bool gaps_are_loss = qos::sequence_gaps_are_loss(session.qos_config().catalogue.find(options.topic));
    std::optional<dyn::FieldPath> seq_path;
    std::shared_ptr<const mesh::DynamicType> type;
    try {
      type = session.resolve_type(writers);
      seq_path = sequence_path(*type->type());
    } catch (const ToolError& e) {
      if (gaps_are_loss) err << "note: loss counted from DDS statuses only: " << e.what() << "\n";
    }
    mesh::RawReader reader(session.participant(), writers.front().type_name, true, options.topic, matching.qos,
                           type ? type->type() : nullptr);
    DataWait wait(session.participant());
    wait.add(reader);

    RateWindow window(options.window);
    uint64_t lost_status = 0;
    std::map<dds_instance_handle_t, SeqTracker> seqs;  // per writer
    const auto lost = [&] {
      uint64_t n = lost_status;
      if (gaps_are_loss)
        for (const auto& [w, t] : seqs) n += t.missing();
      return n;
    };
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    auto next_report = start + seconds(options.report_s);
    const auto on_sample = [&](std::span<const std::byte> cdr, const mesh::RawSampleInfo& info) {
      if (!info.valid_data) return;
      if (seq_path)
        if (const auto seq = seq_path->read(cdr);
            seq && seqs[info.publication_handle].add(*seq, info.source_timestamp_ns) == SeqTracker::Verdict::kDuplicate)
          return;  // delivered twice (seq_tracker.hpp)
      const int64_t t = options.reception_time ? mesh::reception_time_ns(info) : info.source_timestamp_ns;
      window.add(t, cdr.size());
    };
    auto report = [&] {
      const auto s = window.stats();
      if (options.json) {
        out << nlohmann::json{{"rate_hz", s.rate_hz},
                              {"period_min_s", s.period_min_s},
                              {"period_max_s", s.period_max_s},
                              {"period_std_s", s.period_std_s},
                              {"bytes_per_s", s.bytes_per_s},
                              {"size_mean", s.size_mean},
                              {"window", s.samples},
                              {"total", window.total()},
                              {"lost", lost()}}
                   .dump()
            << "\n";
      } else if (s.samples < 2) {
        out << "waiting for samples (" << window.total() << " so far)\n";
      } else {
        out << line(mode, s, window.total(), lost()) << "\n";
      }
      out << std::flush;
    };
    while (!stop_requested()) {
      const auto now = Clock::now();
      if (options.duration_s > 0 && now - start >= seconds(options.duration_s)) break;
      const auto until =
          std::min(next_report - now, std::chrono::duration_cast<Clock::duration>(std::chrono::milliseconds(100)));
      wait.wait(std::max<std::chrono::nanoseconds>(until, std::chrono::nanoseconds(0)));
      while (reader.take(on_sample, 64) > 0) {}
      mesh::take_status_events(reader.handle(), mesh::Side::kReader, [&](const mesh::StatusEvent& e) {
        if (const auto* l = std::get_if<mesh::SampleLostEvent>(&e)) lost_status += static_cast<uint64_t>(l->change);
        if (const auto* r = std::get_if<mesh::SampleRejectedEvent>(&e)) lost_status += static_cast<uint64_t>(r->change);
      });
      if (Clock::now() >= next_report) {
        report();
        next_report += seconds(options.report_s);
      }
    }
    report();
    return 0;
  });
}

}  // namespace mitori::tools
