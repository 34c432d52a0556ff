// mitori-bench-transport: round-trip latency and throughput through libs/mesh, one role per
// process, shaped like Cyclone's ddsperf (ping/pong, pub/sub) so the two can be run the same
// way side by side (bench/transport_vs_ddsperf.sh does that and prints the ratios).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <vector>

#include "mitori/mesh/mesh.hpp"
#include "mitori/version.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace mesh = mitori::mesh;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

struct Options {
  int domain = 0;
  size_t size = 1024;  // bytes on the wire, as ddsperf's "size"
  double duration_s = 10;
  double warmup_s = 1;
  size_t batch = 64;  // samples per take (sub)
};

// The payload bytes after key, seq, stamp and the sequence length, so `size` compares with
// ddsperf's KS topic (seq, key, octet sequence).
size_t data_bytes(size_t size) { return size > 24 ? size - 24 : 0; }

double percentile(std::vector<double>& v, double p) {
  if (v.empty()) return 0;
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
  return v[i];
}

int run_ping(const mesh::Participant& pp, const Options& o) {
  mesh::Writer<mitori_bench_Payload> w(pp, "bench_ping");
  mesh::Reader<mitori_bench_Payload> r(pp, "bench_pong");
  if (!w.wait_for_readers(1, 20s) || !r.wait_for_writers(1, 20s)) {
    std::fprintf(stderr, "ping: no pong within 20 s\n");
    return 1;
  }
  std::vector<uint8_t> data(data_bytes(o.size));
  mitori_bench_Payload sample{};
  mitori::idl::borrow_sequence(sample.data, std::span<uint8_t>(data));
  // Per-second windows, printed as ddsperf prints them, so both are summarised the same way.
  std::vector<double> window_us;
  window_us.reserve(1 << 18);
  size_t total = 0;
  uint64_t timeouts = 0;
  const auto start = Clock::now();
  const auto warm = start + std::chrono::duration<double>(o.warmup_s);
  const auto end = warm + std::chrono::duration<double>(o.duration_s);
  auto window_end = warm + 1s;
  auto flush = [&] {
    if (window_us.empty()) return;
    const size_t n = window_us.size();
    const double max = *std::max_element(window_us.begin(), window_us.end());
    const double p50 = percentile(window_us, 0.50);
    const double p90 = percentile(window_us, 0.90);
    const double p99 = percentile(window_us, 0.99);
    // One-way latency (RTT/2, as ddsperf reports it), microseconds.
    std::printf("mesh-ping size %zu 50%% %.3fus 90%% %.3fus 99%% %.3fus max %.3fus cnt %zu\n", o.size, p50, p90, p99,
                max, n);
    total += n;
    window_us.clear();
  };
  while (!g_stop && Clock::now() < end) {
    ++sample.seq;
    const auto t0 = Clock::now();
    if (!w.write(sample)) continue;
    bool answered = false;
    while (!answered) {
      auto got = r.take(1s);
      if (got.empty()) {
        ++timeouts;
        break;
      }
      for (auto s : got) answered |= s.valid() && s.data.seq == sample.seq;
    }
    const auto t1 = Clock::now();
    if (t1 >= window_end && t0 >= warm) {
      flush();
      window_end += 1s;
    }
    if (answered && t0 >= warm) window_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / 2);
  }
  flush();
  std::printf("mesh-ping size %zu total %zu timeouts %llu\n", o.size, total, static_cast<unsigned long long>(timeouts));
  return total > 0 ? 0 : 1;
}

int run_pong(const mesh::Participant& pp, const Options& o) {
  mesh::Reader<mitori_bench_Payload> r(pp, "bench_ping");
  mesh::Writer<mitori_bench_Payload> w(pp, "bench_pong");
  const auto end = Clock::now() + std::chrono::duration<double>(o.duration_s + o.warmup_s + 30);
  while (!g_stop && Clock::now() < end) {
    for (auto s : r.take(100ms)) {
      if (s.valid()) static_cast<void>(w.write(s.data));
    }
  }
  return 0;
}

int run_pub(const mesh::Participant& pp, const Options& o) {
  mesh::Writer<mitori_bench_Payload> w(pp, "bench_stream");
  if (!w.wait_for_readers(1, 20s)) {
    std::fprintf(stderr, "pub: no subscriber within 20 s\n");
    return 1;
  }
  std::vector<uint8_t> data(data_bytes(o.size));
  mitori_bench_Payload sample{};
  mitori::idl::borrow_sequence(sample.data, std::span<uint8_t>(data));
  const auto end = Clock::now() + std::chrono::duration<double>(o.duration_s + o.warmup_s);
  uint64_t failed = 0;
  while (!g_stop && Clock::now() < end) {
    ++sample.seq;
    if (!w.write(sample)) ++failed;
  }
  std::printf("mesh-pub size %zu written %llu failed %llu\n", o.size, static_cast<unsigned long long>(sample.seq),
              static_cast<unsigned long long>(failed));
  return 0;
}

int run_sub(const mesh::Participant& pp, const Options& o) {
  mesh::Reader<mitori_bench_Payload> r(pp, "bench_stream");
  uint64_t received = 0;
  uint64_t lost = 0;
  uint64_t last_seq = 0;
  std::vector<double> per_second;
  auto window_start = Clock::now();
  uint64_t window_count = 0;
  bool started = false;
  const auto deadline = Clock::now() + std::chrono::duration<double>(o.duration_s + o.warmup_s + 30);
  bool wait = true;  // as ddsperf: take until nothing is left, wait only then
  while (!g_stop && Clock::now() < deadline) {
    auto got = r.take(wait ? std::chrono::nanoseconds(200ms) : std::chrono::nanoseconds(0), o.batch);
    const auto now = Clock::now();
    const bool was_waiting = wait;
    wait = got.empty();
    if (got.empty() && was_waiting && started && now - window_start > 1s) break;  // the publisher stopped
    for (auto s : got) {
      if (!s.valid()) continue;
      if (!started) {
        started = true;
        window_start = now;
      }
      if (last_seq != 0 && s.data.seq > last_seq + 1) lost += s.data.seq - last_seq - 1;
      last_seq = s.data.seq;
      ++received;
      ++window_count;
    }
    if (started && now - window_start >= 1s) {
      per_second.push_back(static_cast<double>(window_count) /
                           std::chrono::duration<double>(now - window_start).count());
      window_count = 0;
      window_start = now;
    }
  }
  // Full windows only, and not the first (warm-up): the median is the steady rate.
  if (per_second.size() > 1) per_second.erase(per_second.begin());
  const double rate = percentile(per_second, 0.5);
  std::printf("mesh-sub size %zu received %llu lost %llu rate %.1f samples/s %.1f Mb/s\n", o.size,
              static_cast<unsigned long long>(received), static_cast<unsigned long long>(lost), rate,
              rate * static_cast<double>(o.size) * 8 / 1e6);
  return received > 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::string role;
  CLI::App app{"Round-trip latency and throughput through libs/mesh (one role per process)", "mitori-bench-transport"};
  app.set_version_flag("--version", std::string("mitori-bench-transport ") + mitori::kVersionText);
  app.add_option("role", role, "ping and pong: round-trip latency; pub and sub: throughput (one role per process)")
      ->required()
      ->check(CLI::IsMember({"ping", "pong", "pub", "sub"}));
  app.add_option("--domain", o.domain, "DDS domain id ($MITORI_DOMAIN is not read)")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--size", o.size, "sample size on the wire, as ddsperf's size, bytes")->capture_default_str();
  app.add_option("--duration", o.duration_s, "measured time, s")->capture_default_str();
  app.add_option("--warmup", o.warmup_s, "time before measuring, s")->capture_default_str();
  app.add_option("--batch", o.batch, "samples per take (sub)")->check(CLI::Range(1, 64))->capture_default_str();
  app.footer(
      "Examples (bench/transport_vs_ddsperf.sh runs them next to ddsperf):\n"
      "  mitori-bench-transport pong & mitori-bench-transport ping --size 1024 --duration 10\n"
      "  mitori-bench-transport sub & mitori-bench-transport pub --size 65536");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    const auto qos = mitori::qos::QosConfig::load_default();
    const mesh::Participant pp(static_cast<dds_domainid_t>(o.domain), qos);
    if (role == "ping") return run_ping(pp, o);
    if (role == "pong") return run_pong(pp, o);
    if (role == "pub") return run_pub(pp, o);
    return run_sub(pp, o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", role.c_str(), e.what());
    return 2;
  }
}
