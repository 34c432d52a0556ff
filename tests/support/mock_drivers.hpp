// Drivers for the sessions' unit tests (ros2_control's mock components): ideal servos that log
// every call in order into a script the test owns (so it outlives the session that owns the
// driver), count writes made while not active, and fail a named call with a reason on demand.
#pragma once

#include <string>
#include <vector>

#include "mitori/arm/arm_driver.hpp"
#include "mitori/hand/hand_driver.hpp"

namespace mitori::testing {

struct DriverScript {
  std::vector<std::string> calls;  // "configure", "activate", "write", "read", "deactivate"
  std::string fail_call;           // every call of this name fails from now on ...
  std::string fail_reason;         // ... with this reason
  bool active = false;
  int writes_while_inactive = 0;

  void fail(std::string call, std::string reason) {
    fail_call = std::move(call);
    fail_reason = std::move(reason);
  }
  void heal() { fail_call.clear(); }
  int count(const std::string& call) const {
    int n = 0;
    for (const auto& c : calls) n += c == call;
    return n;
  }
};

// The lifecycle and the logging, for any driver interface.
template <class Interface>
class MockDriver : public Interface {
 public:
  explicit MockDriver(DriverScript& script) : script_(script) {}
  robot::DriverStatus configure() override { return call("configure"); }
  robot::DriverStatus activate() override {
    robot::DriverStatus st = call("activate");
    script_.active = st.ok();
    return st;
  }
  robot::DriverStatus deactivate() override {
    script_.active = false;
    return call("deactivate");
  }
  std::string describe() const override { return "mock"; }

 protected:
  robot::DriverStatus call(const char* name) {
    script_.calls.emplace_back(name);
    if (std::string(name) == "write" && !script_.active) ++script_.writes_while_inactive;
    if (script_.fail_call == name) return robot::DriverStatus::fault(script_.fail_reason);
    return {};
  }

 private:
  DriverScript& script_;
};

class MockArmDriver final : public MockDriver<arm::ArmDriver> {
 public:
  MockArmDriver(DriverScript& script, const robot::JointMotion& initial) : MockDriver(script), joints_(initial) {}
  robot::DriverStatus write(int64_t, int64_t period_ns, const robot::JointMotion& command) override {
    last_period_ns = period_ns;
    robot::DriverStatus st = call("write");
    if (st) joints_ = command;
    return st;
  }
  robot::DriverStatus read(int64_t, int64_t, robot::JointMotion& measured) override {
    robot::DriverStatus st = call("read");
    // A failing bus may leave garbage behind: the session must not publish it.
    measured = st ? joints_ : robot::JointMotion{robot::Joints::Constant(99.0), robot::Joints::Zero()};
    return st;
  }
  int64_t last_period_ns = 0;

 private:
  robot::JointMotion joints_;
};

class MockHandDriver final : public MockDriver<hand::HandDriver> {
 public:
  MockHandDriver(DriverScript& script, const hand::FingerArray& initial) : MockDriver(script) {
    reading_.q_rad = initial;
  }
  robot::DriverStatus write(int64_t, int64_t, const hand::HandCommand& command) override {
    robot::DriverStatus st = call("write");
    if (st) {
      reading_.q_rad = command.q_rad;
      last_force_n = command.grasp_force_n;
    }
    return st;
  }
  robot::DriverStatus read(int64_t, int64_t, hand::HandReading& reading) override {
    robot::DriverStatus st = call("read");
    if (st) reading = reading_;
    return st;
  }
  void touch(size_t finger) { reading_.in_contact[finger] = true; }
  double last_force_n = 0;

 private:
  hand::HandReading reading_;
};

}  // namespace mitori::testing
