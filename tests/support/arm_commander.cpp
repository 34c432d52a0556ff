// A stand-in commander for the arm's system tests, as a process of its own (so a test can kill
// it): joint-position setpoints at the arm's rate, joint `--joint` at `--offset-rad` from the
// PA10's preferred posture plus a sine of `--amplitude-rad`; or, with --bad, a stream of
// setpoints the arm must refuse (stale, nan, limit). Its ownership strength comes from a
// --qos-overrides file, as a deployment gives one. Runs until killed.
#include <signal.h>
#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "mitori/mesh/mesh.hpp"
#include "mitori/robot/arm_model.hpp"

namespace {

struct Options {
  dds_domainid_t domain = 0;
  std::string overrides;
  int joint = 0;
  double offset_rad = 0.0;
  double amplitude_rad = 0.0;
  double frequency_hz = 0.5;
  double rate_hz = 500.0;
  std::string bad;  // "", "stale", "nan", "limit"
};

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--domain")
      o.domain = static_cast<dds_domainid_t>(std::stoul(v));
    else if (k == "--qos-overrides")
      o.overrides = v;
    else if (k == "--joint")
      o.joint = std::stoi(v);
    else if (k == "--offset-rad")
      o.offset_rad = std::stod(v);
    else if (k == "--amplitude-rad")
      o.amplitude_rad = std::stod(v);
    else if (k == "--frequency-hz")
      o.frequency_hz = std::stod(v);
    else if (k == "--rate-hz")
      o.rate_hz = std::stod(v);
    else if (k == "--bad")
      o.bad = v;
    else
      return false;
  }
  return (argc % 2) == 1 && o.joint >= 0 && o.joint < mitori::robot::kJoints;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mitori;
  Options o;
  if (!parse(argc, argv, o)) {
    std::fprintf(stderr,
                 "usage: %s [--domain N] [--qos-overrides F] [--joint J] [--offset-rad X] "
                 "[--amplitude-rad A] [--frequency-hz F] [--rate-hz R] [--bad stale|nan|limit]\n",
                 argv[0]);
    return 2;
  }
  const qos::QosConfig qos = qos::QosConfig::load_default(o.overrides);
  mesh::Participant participant(o.domain, qos);
  mesh::Writer<mitori_control_ArmSetpoint> writer(participant, "arm_setpoint");
  const robot::ArmModel model = robot::ArmModel::pa10();

  mitori_control_ArmSetpoint s{};
  s.mode = mitori_control_ARM_JOINT_POSITION;
  const auto period_ns = static_cast<int64_t>(1e9 / o.rate_hz);
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  const double start_s = static_cast<double>(next.tv_sec) + static_cast<double>(next.tv_nsec) * 1e-9;
  std::printf("commanding joint %d at %+.3f rad (+- %.3f) from the preferred posture, %.0f Hz%s%s\n", o.joint + 1,
              o.offset_rad, o.amplitude_rad, o.rate_hz, o.bad.empty() ? "" : ", bad: ", o.bad.c_str());
  std::fflush(stdout);
  for (;;) {
    const double t = static_cast<double>(next.tv_sec) + static_cast<double>(next.tv_nsec) * 1e-9 - start_s;
    for (int i = 0; i < robot::kJoints; ++i) s.joint_position_rad[i] = model.preferred_rad[i];
    s.joint_position_rad[o.joint] += o.offset_rad + o.amplitude_rad * std::sin(2 * M_PI * o.frequency_hz * t);
    ++s.stamp.seq;
    s.stamp.stamp_ns = dds_time();
    s.valid_until_ns = s.stamp.stamp_ns + 2 * period_ns;
    if (o.bad == "stale") s.stamp.stamp_ns -= 10 * period_ns;
    if (o.bad == "nan") s.joint_position_rad[o.joint] = std::nan("");
    if (o.bad == "limit") s.joint_position_rad[o.joint] = model.limits.upper_rad[o.joint] + 0.1;
    if (auto st = writer.write(s); !st) std::fprintf(stderr, "write failed: %s\n", st.message().c_str());
    next.tv_nsec += period_ns;
    while (next.tv_nsec >= 1'000'000'000) {
      next.tv_nsec -= 1'000'000'000;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
  }
}
