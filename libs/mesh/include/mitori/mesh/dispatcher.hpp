// Runs data handlers and status events on one thread of its own, off Cyclone's listener and
// receive threads: a slow handler delays only other handlers, never the network.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "mitori/mesh/entity.hpp"
#include "mitori/mesh/participant.hpp"
#include "mitori/mesh/reader.hpp"
#include "mitori/mesh/status.hpp"

namespace mitori::mesh {

class Dispatcher {
 public:
  using StatusHandler = std::function<void(const StatusEvent&)>;

  explicit Dispatcher(const Participant& participant);
  Dispatcher(const Dispatcher&) = delete;
  Dispatcher& operator=(const Dispatcher&) = delete;
  // Stops the thread. Readers and writers registered here must outlive the dispatcher
  // (declare the dispatcher after them).
  ~Dispatcher();

  // Calls `handler` for every valid sample the reader receives (taken in the reader's order:
  // per instance, oldest first). A handler that throws is counted and the rest of the batch
  // still delivered. Register before start(); the reader is then the dispatcher's alone.
  template <class T>
  void on_data(Reader<T>& reader, std::function<void(const T&, const SampleInfo&)> handler) {
    on_samples<T>(reader, [this, h = std::move(handler)](Samples<T>& batch) {
      for (auto s : batch) {
        if (s.valid()) guarded([&] { h(s.data, s.info); });
      }
    });
  }

  // Calls `handler` with each batch taken, invalid samples (dispose, unregister) included.
  // One batch per wake-up: the read condition stays triggered while data remains, so a busy
  // reader cannot starve the others or keep stop() from being seen.
  template <class T>
  void on_samples(Reader<T>& reader, std::function<void(Samples<T>&)> handler) {
    Reader<T>* r = &reader;
    add_data(reader.handle(), [r, h = std::move(handler)] {
      auto batch = r->take();
      if (!batch.empty()) h(batch);
    });
  }

  // Calls `handler` with the status events of a reader or writer.
  template <class T>
  void on_status(const Reader<T>& reader, StatusHandler handler) {
    add_status(reader.handle(), Side::kReader, std::move(handler));
  }
  template <class T>
  void on_status(const Writer<T>& writer, StatusHandler handler) {
    add_status(writer.handle(), Side::kWriter, std::move(handler));
  }

  void start();
  void stop();
  bool running() const { return thread_.joinable(); }

  // Handler exceptions are caught so one bad sample cannot stop the thread; they are counted
  // and the last message kept for the health report.
  uint64_t handler_errors() const { return handler_errors_.load(); }
  std::string last_handler_error() const;

  // How long the handler running now has been running; zero while the thread waits for data.
  // A service whose work is in its handlers is stuck when one never returns: the runner then
  // holds back the systemd watchdog.
  std::chrono::steady_clock::duration busy_for(std::chrono::steady_clock::time_point now) const;

 private:
  struct Entry {
    std::function<void()> on_trigger;
  };

  void add_data(dds_entity_t reader, std::function<void()> drain);
  // Runs fn, counting and keeping the message of anything it throws.
  void guarded(const std::function<void()>& fn);
  void add_status(dds_entity_t entity, Side side, StatusHandler handler);
  void run();
  dds_attach_t attach(dds_entity_t condition, std::function<void()> on_trigger);

  Entity waitset_;
  Entity stop_guard_;
  std::map<dds_attach_t, Entry> entries_;
  dds_attach_t next_key_ = 1;
  std::thread thread_;
  std::atomic<bool> stopping_{false};
  std::atomic<uint64_t> handler_errors_{0};
  static constexpr int64_t kIdle = std::numeric_limits<int64_t>::min();
  std::atomic<int64_t> busy_since_ns_{kIdle};  // steady clock; kIdle between handlers
  mutable std::mutex error_mutex_;
  std::string last_error_;
};

}  // namespace mitori::mesh
