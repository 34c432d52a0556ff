// What the arm's and the hand's drivers share (as ros2_control's hardware interfaces): the
// status every driver call returns, the lifecycle a session walks its driver through, and the
// registry that maps config's `driver:` name to a factory. A driver is its own target and
// registers itself (services/arm/README.md), so adding one touches no core.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "mitori/robot/setpoint_guard.hpp"

namespace mitori::robot {

// A driver call's outcome: ok, or a fault with what the hardware said (ros2_control's
// return_type, with the reason it lacks). An ok status holds an empty string: no allocation.
class [[nodiscard]] DriverStatus {
 public:
  DriverStatus() = default;
  static DriverStatus fault(std::string reason) { return DriverStatus(std::move(reason)); }

  bool ok() const { return reason_.empty(); }
  explicit operator bool() const { return ok(); }
  const std::string& reason() const { return reason_; }

 private:
  explicit DriverStatus(std::string reason) : reason_(reason.empty() ? "unspecified fault" : std::move(reason)) {}
  std::string reason_;
};

// unconfigured -> configure -> inactive -> activate -> active -> deactivate -> inactive. A
// fault in any call leaves `kFault` until the session recovers.
enum class DriverState : uint8_t { kUnconfigured, kInactive, kActive, kFault };

constexpr std::string_view to_string(DriverState s) {
  switch (s) {
    case DriverState::kUnconfigured: return "unconfigured";
    case DriverState::kInactive: return "inactive";
    case DriverState::kActive: return "active";
    case DriverState::kFault: return "fault";
  }
  return "?";
}

// What a session reports every step besides its cycle: the setpoint safety and the driver.
struct SessionStatus {
  uint64_t following_seq = 0;
  uint64_t setpoints_rejected = 0;
  Rejection last_rejection = Rejection::kNone;
  DriverState driver = DriverState::kUnconfigured;
  std::string_view fault;  // "<call>: <reason>" while driver is kFault
};

// The one owner of a driver's lifecycle, for ArmSession and HandSession alike, so the state
// changes are written once. `Driver` has configure(), activate(), deactivate() returning a
// DriverStatus. Deactivating is what makes the hardware safe (brakes on), so it is also what a
// fault does and what the destructor does.
template <class Driver>
class DriverLifecycle {
 public:
  explicit DriverLifecycle(std::unique_ptr<Driver> driver) : driver_(std::move(driver)) {
    if (!driver_) throw std::invalid_argument("a session needs a driver");
  }
  ~DriverLifecycle() { deactivate(); }
  DriverLifecycle(const DriverLifecycle&) = delete;
  DriverLifecycle& operator=(const DriverLifecycle&) = delete;

  // Setup: a driver that cannot be configured (no bus, wrong board) is a start-up error.
  void configure() {
    if (state_ != DriverState::kUnconfigured) return;
    if (const DriverStatus st = driver_->configure(); !st)
      throw std::runtime_error("driver " + driver_->describe() + ": configure: " + st.reason());
    state_ = DriverState::kInactive;
  }

  // From inactive, or from a fault (the recovery): the driver is deactivated first, so a fault
  // it left behind does not carry into the new activation.
  DriverStatus activate() {
    if (state_ == DriverState::kUnconfigured) return fail("activate", DriverStatus::fault("not configured"));
    if (state_ == DriverState::kActive) return {};
    if (state_ == DriverState::kFault) static_cast<void>(driver_->deactivate());
    if (DriverStatus st = driver_->activate(); !st) return fail("activate", std::move(st));
    state_ = DriverState::kActive;
    fault_.clear();
    return {};
  }

  // Back to inactive; a fault stays a fault (its reason is kept for health).
  void deactivate() {
    if (state_ != DriverState::kActive) return;
    const DriverStatus st = driver_->deactivate();
    state_ = st ? DriverState::kInactive : DriverState::kFault;
    if (!st) fault_ = "deactivate: " + st.reason();
  }

  // A read or write outcome: a fault deactivates the driver (best effort: it has already
  // failed once) and keeps "<call>: <reason>". Returns whether the driver is still active.
  bool check(const char* call, DriverStatus st) {
    if (st) return true;
    static_cast<void>(fail(call, std::move(st)));
    static_cast<void>(driver_->deactivate());
    return false;
  }

  // A cycle's read: on a fault `out` gets the last good reading back (a failed read may have
  // written into it). Real-time: copies, no allocation while the driver is healthy.
  template <class Reading>
  bool read(int64_t now_ns, int64_t period_ns, Reading& out, Reading& last_good) {
    if (check("read", driver_->read(now_ns, period_ns, out))) {
      last_good = out;
      return true;
    }
    out = last_good;
    return false;
  }

  // Activation and its first read, the reading a controller starts from.
  template <class Reading>
  DriverStatus activate_and_read(int64_t now_ns, int64_t period_ns, Reading& out, Reading& last_good) {
    if (DriverStatus st = activate(); !st) return st;
    if (!read(now_ns, period_ns, out, last_good)) return DriverStatus::fault(fault_);
    return {};
  }

  SessionStatus status(const SetpointGuard& guard, uint64_t following_seq) const {
    return {following_seq, guard.rejected(), guard.last_rejection(), state_, fault_};
  }

  bool active() const { return state_ == DriverState::kActive; }
  DriverState state() const { return state_; }
  const std::string& fault() const { return fault_; }  // empty unless state() is kFault
  Driver& driver() { return *driver_; }
  const Driver& driver() const { return *driver_; }

 private:
  DriverStatus fail(const char* call, DriverStatus st) {
    state_ = DriverState::kFault;
    fault_ = std::string(call) + ": " + st.reason();
    return st;
  }

  std::unique_ptr<Driver> driver_;
  DriverState state_ = DriverState::kUnconfigured;
  std::string fault_;
};

// The period a driver's read and write are given: the time since the previous cycle, the
// nominal period for the first cycle after (re)activation, which has no previous one.
class CyclePeriod {
 public:
  explicit CyclePeriod(int64_t nominal_ns) : nominal_ns_(nominal_ns) {}
  void restart() { last_ns_ = 0; }
  int64_t next(int64_t now_ns) {
    const int64_t period_ns = last_ns_ == 0 ? nominal_ns_ : now_ns - last_ns_;
    last_ns_ = now_ns;
    return period_ns;
  }

 private:
  int64_t nominal_ns_;
  int64_t last_ns_ = 0;
};

// The drivers a service can be configured with, by name. A driver's own target registers it
// from a static initialiser (`const bool registered = Registry::add(...)`); the registry is a
// function-local static, so registering before main is safe in any order.
template <class Driver, class Setup>
class DriverRegistry {
 public:
  using Factory = std::unique_ptr<Driver> (*)(const Setup&);

  // Returns true, for the static initialiser. Throws on a name registered twice: two targets
  // claiming one name is a build mistake that config could not resolve.
  static bool add(const std::string& name, Factory make) {
    if (!factories().emplace(name, make).second) throw std::logic_error("driver '" + name + "' is registered twice");
    return true;
  }
  // A driver constructed from the Setup alone.
  template <class Impl>
  static bool add(const std::string& name) {
    return add(name, [](const Setup& s) -> std::unique_ptr<Driver> { return std::make_unique<Impl>(s); });
  }
  static bool has(const std::string& name) { return factories().count(name) > 0; }
  // "a, b, c": for the config error that names what is built.
  static std::string names() {
    std::string s;
    for (const auto& [name, make] : factories()) s += (s.empty() ? "" : ", ") + name;
    return s;
  }
  // Throws std::invalid_argument naming the drivers that are built.
  static std::unique_ptr<Driver> make(const std::string& name, const Setup& setup) {
    const auto it = factories().find(name);
    if (it == factories().end())
      throw std::invalid_argument("driver '" + name + "' is not built (built: " + names() + ")");
    return it->second(setup);
  }

 private:
  static std::map<std::string, Factory>& factories() {
    static std::map<std::string, Factory> f;
    return f;
  }
};

}  // namespace mitori::robot
