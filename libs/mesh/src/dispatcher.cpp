#include "mitori/mesh/dispatcher.hpp"

#include <array>
#include <vector>

namespace mitori::mesh {

Dispatcher::Dispatcher(const Participant& participant)
    : waitset_(MITORI_DDS(dds_create_waitset(participant.handle()))),
      stop_guard_(MITORI_DDS(dds_create_guardcondition(participant.handle()))) {
  MITORI_DDS(dds_waitset_attach(waitset_.get(), stop_guard_.get(), 0));
}

Dispatcher::~Dispatcher() { stop(); }

dds_attach_t Dispatcher::attach(dds_entity_t condition, std::function<void()> on_trigger) {
  if (running()) throw SetupError("Dispatcher: register handlers before start()");
  const dds_attach_t key = next_key_++;
  entries_.emplace(key, Entry{std::move(on_trigger)});
  MITORI_DDS(dds_waitset_attach(waitset_.get(), condition, key));
  return key;
}

void Dispatcher::add_data(dds_entity_t reader, std::function<void()> drain) {
  // A read condition of its own, so data and statuses of the reader trigger separately. It is
  // a child of the reader and goes with it.
  const dds_entity_t cond = MITORI_DDS(dds_create_readcondition(reader, DDS_ANY_STATE));
  attach(cond, std::move(drain));
}

void Dispatcher::add_status(dds_entity_t entity, Side side, StatusHandler handler) {
  // An entity attached to a waitset triggers when a status in its mask changes; the mask was
  // set when the reader or writer was created. Every event is delivered even if the handler
  // throws on an earlier one (taking the status resets all its bits at once).
  attach(entity, [this, entity, side, h = std::move(handler)] {
    std::vector<StatusEvent> events;
    take_status_events(entity, side, [&](const StatusEvent& e) { events.push_back(e); });
    for (const auto& e : events) guarded([&] { h(e); });
  });
}

void Dispatcher::guarded(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const std::exception& e) {
    ++handler_errors_;
    std::lock_guard lock(error_mutex_);
    last_error_ = e.what();
  }
}

void Dispatcher::start() {
  if (running()) return;
  stopping_ = false;
  MITORI_DDS(dds_set_guardcondition(stop_guard_.get(), false));
  thread_ = std::thread([this] { run(); });
}

void Dispatcher::stop() {
  if (!running()) return;
  stopping_ = true;
  static_cast<void>(dds_set_guardcondition(stop_guard_.get(), true));
  thread_.join();
}

std::chrono::steady_clock::duration Dispatcher::busy_for(std::chrono::steady_clock::time_point now) const {
  const int64_t since = busy_since_ns_.load();
  if (since == kIdle) return std::chrono::steady_clock::duration::zero();
  return now - std::chrono::steady_clock::time_point(std::chrono::steady_clock::duration(since));
}

std::string Dispatcher::last_handler_error() const {
  std::lock_guard lock(error_mutex_);
  return last_error_;
}

void Dispatcher::run() {
  std::array<dds_attach_t, 32> triggered{};
  while (!stopping_) {
    const dds_return_t n = dds_waitset_wait(waitset_.get(), triggered.data(), triggered.size(), DDS_INFINITY);
    if (n < 0) return;  // the waitset is gone: the participant was deleted under us
    for (int32_t i = 0; i < n && static_cast<size_t>(i) < triggered.size() && !stopping_; ++i) {
      const dds_attach_t key = triggered[static_cast<size_t>(i)];
      if (key == 0) return;  // the stop guard
      auto it = entries_.find(key);
      if (it == entries_.end()) continue;
      busy_since_ns_ = std::chrono::steady_clock::now().time_since_epoch().count();
      guarded(it->second.on_trigger);
      busy_since_ns_ = kIdle;
    }
  }
}

}  // namespace mitori::mesh
