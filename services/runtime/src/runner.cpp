#include "mitori/runtime/runner.hpp"

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "health.hpp"
#include "systemd_notify.hpp"
#include "mitori/mesh/error.hpp"
#include "mitori/qos/catalogue.hpp"
#include "mitori/runtime/logging.hpp"
#include "mitori/version.hpp"

#include <dds/version.h>

namespace mitori::runtime {

namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kHealthPeriod = std::chrono::milliseconds(250);

struct CommonOptions {
  std::string config;
  int domain = 0;
  std::string log_level = "info";
  std::string log_file;
  std::string name;
  std::string qos_overrides;
  std::string dds_config;
  std::string parts;
};

// The host a service reports on health: the deployment's name for it when `mitori launch`
// started it (MITORI_HOST), so the mesh speaks of "arm-controller", not of "pc-0317".
std::string hostname() {
  if (const char* host = std::getenv("MITORI_HOST"); host != nullptr && *host != '\0') return host;
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

sigset_t stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

timespec to_timespec(Clock::duration d) {
  if (d < Clock::duration::zero()) d = Clock::duration::zero();
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(d).count();
  return {static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
}

ServiceHealth current_health(const Service& service, const mesh::Dispatcher& dispatcher) {
  ServiceHealth h = service.health();
  if (const uint64_t errors = dispatcher.handler_errors(); errors > 0) {
    h.degraded = true;
    h.detail += (h.detail.empty() ? "" : "; ") + std::to_string(errors) +
                " handler errors, last: " + dispatcher.last_handler_error();
  }
  return h;
}

// After the first stop signal: a second one ends the process at once, and if the clean stop
// hangs anyway (a handler that does not return), SIGALRM ends it after a grace period.
void arm_forced_exit() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  const sigset_t signals = stop_signals();
  pthread_sigmask(SIG_UNBLOCK, &signals, nullptr);
  alarm(3);
}

// A Cyclone config whose <Domain id="..."> names another domain is silently ignored by
// Cyclone (defaults are used instead); refuse it at start-up.
void check_domain_of(const std::string& file, int domain) {
  std::ifstream in(file);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  static const std::regex domain_re(R"re(<Domain\s+[Ii]d\s*=\s*"([^"]*)")re");
  for (std::sregex_iterator it(text.begin(), text.end(), domain_re), end; it != end; ++it) {
    const std::string id = (*it)[1].str();
    if (id == "any" || id == std::to_string(domain)) return;
  }
  if (std::regex_search(text, domain_re))
    throw ConfigError(file + ": no <Domain id=\"any\"> or id=\"" + std::to_string(domain) +
                      "\": Cyclone would ignore this file for domain " + std::to_string(domain));
}

// Runs the service's lifecycle with the participant up and destroys the service before the
// participant, so its readers and writers go first. Returns the exit code.
int run_lifecycle(const CommonOptions& opt, spdlog::logger& log, std::unique_ptr<Service> owned) {
  Service& service = *owned;
  const auto qos_config = qos::QosConfig::load_default(opt.qos_overrides);
  mesh::ParticipantOptions popt;
  if (!opt.dds_config.empty()) {
    check_domain_of(opt.dds_config, opt.domain);
    popt.cyclone_config = "file://" + std::filesystem::absolute(opt.dds_config).string();
  }
  const mesh::Participant participant(static_cast<dds_domainid_t>(opt.domain), qos_config, popt);
  const std::string host = hostname();
  HealthReporter health(participant, opt.name, host);
  mesh::Dispatcher dispatcher(participant);
  Context ctx{participant, dispatcher, log, opt.name, host};

  auto report = [&](mitori_system_ServiceState state, const std::string& detail) {
    if (auto st = health.publish(state, detail); !st) log.warn("health write failed: {}", st.message());
  };

  SystemdNotifier systemd;
  log.info("starting on domain {} (host {}, pid {})", opt.domain, host, getpid());
  report(mitori_system_SERVICE_STARTING, "configuring");
  try {
    service.configure(ctx);
    dispatcher.start();
    service.activate();
  } catch (const std::exception& e) {
    dispatcher.stop();
    owned.reset();
    log.error("start-up failed: {}", e.what());
    report(mitori_system_SERVICE_FAILED, std::string("start-up failed: ") + e.what());
    systemd.status(std::string("start-up failed: ") + e.what());
    return 2;
  }
  report(mitori_system_SERVICE_RUNNING, service.health().detail);
  systemd.ready("running on domain " + std::to_string(opt.domain));
  log.info("running");

  const sigset_t signals = stop_signals();
  const auto period = service.tick_period();
  auto next_tick = Clock::now();
  auto next_health = next_tick + kHealthPeriod;
  bool degraded = false;
  int exit_code = 0;
  try {
    for (;;) {
      auto now = Clock::now();
      if (now >= next_tick) {
        service.tick(now);
        next_tick += period;
        if (next_tick < now) next_tick = now + period;  // fell behind: skip, do not burst
      }
      if (now >= next_health) {
        const ServiceHealth h = current_health(service, dispatcher);
        report(h.degraded ? mitori_system_SERVICE_DEGRADED : mitori_system_SERVICE_RUNNING, h.detail);
        // On a change only: the health topic carries every report, `systemctl status` the state.
        if (h.degraded != degraded) systemd.status(h.degraded ? "degraded: " + h.detail : "running");
        degraded = h.degraded;
        next_health += kHealthPeriod;
        if (next_health < now) next_health = now + kHealthPeriod;
      }
      // The ping comes from this loop, which ticks the service, and only while no data handler
      // has hung: a service stuck in either stops feeding the watchdog and systemd restarts it.
      if (now >= systemd.next_ping()) systemd.ping(now, dispatcher.busy_for(now) < systemd.timeout() / 2);
      const timespec wait = to_timespec(std::min({next_tick, next_health, systemd.next_ping()}) - Clock::now());
      const int sig = sigtimedwait(&signals, nullptr, &wait);
      if (sig == SIGINT || sig == SIGTERM) {
        log.info("{} received, stopping", sig == SIGINT ? "SIGINT" : "SIGTERM");
        arm_forced_exit();
        break;
      }
    }
  } catch (const std::exception& e) {
    log.error("failed: {}", e.what());
    report(mitori_system_SERVICE_FAILED, e.what());
    exit_code = 1;
  }
  if (exit_code == 0) report(mitori_system_SERVICE_STOPPING, "stopping");
  systemd.stopping(exit_code == 0 ? "stopping" : "failed, stopping");
  try {
    service.deactivate();
  } catch (const std::exception& e) {
    log.error("stopping failed: {}", e.what());
    exit_code = 1;
  }
  dispatcher.stop();  // before the service's readers go away
  owned.reset();      // and they go before the participant
  log.info("stopped");
  return exit_code;
}

}  // namespace

int run(int argc, char** argv, const ServiceInfo& info, const ServiceFactory& make_service) {
  // Block the stop signals before any thread starts (the dispatcher's, spdlog's, the
  // service's; Cyclone blocks signals in its own threads), so they are only ever taken by the
  // runner's sigtimedwait. Child processes a service starts inherit the mask: unblock
  // SIGINT/SIGTERM in them before exec.
  const sigset_t signals = stop_signals();
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  CommonOptions opt;
  opt.domain = mesh::default_domain();
  opt.name = info.default_name;
  // The program's own name in the usage line (mitori-arm, not arm): it is what is typed.
  const std::string program = std::filesystem::path(argv[0]).filename().string();
  CLI::App app{info.description, program};
  app.set_version_flag("--version", program + " " + kVersionText + ", Cyclone DDS " + DDS_VERSION);
  app.add_option("--config", opt.config,
                 "Service config file (YAML; deploy/config/" + info.default_name +
                     ".yaml lists every field with its default; without it: the defaults)")
      ->check(CLI::ExistingFile);
  app.add_option("--domain", opt.domain, "DDS domain id (default: $MITORI_DOMAIN, else 0)")->check(CLI::Range(0, 232));
  app.add_option("--log-level", opt.log_level, "Log level: trace, debug, info, warn, error, critical or off")
      ->capture_default_str();
  app.add_option("--log-file", opt.log_file, "Also write the log to this file (it always goes to stderr)");
  app.add_option("--name", opt.name,
                 "Service name on the health topic and in the log (1 to 48 characters, unique in a mesh)")
      ->capture_default_str();
  app.add_option("--qos-overrides", opt.qos_overrides,
                 "A QoS profile file layered over the shipped profiles (qos/profiles.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--dds-config", opt.dds_config, "Cyclone DDS XML config file (default: $CYCLONEDDS_URI)")
      ->check(CLI::ExistingFile);
  if (info.uses_parts)
    app.add_option("--parts", opt.parts,
                   "The part pair: a pair of the models/ catalogue or a folder with peg.off and block.off (wins over "
                   "the config's parts)");
  const std::string examples = "  " + program + " --config deploy/config/" + info.default_name + ".yaml\n  " + program +
                               " --domain 7 --log-level debug --name " + info.default_name + "_2\n";
  app.footer(
      "A mitori service: it joins the domain, reports its state on the health topic (starting, running,\n"
      "degraded, stopping, failed) and, under systemd, to the service manager, and runs until SIGINT or\n"
      "SIGTERM. mitori launch, and the units of mitori deploy systemd, start it with the options a\n"
      "deployment file gives.\n"
      "\n"
      "Examples:\n" +
      examples +
      "\n"
      "Exit status: 0 stopped by SIGINT/SIGTERM; 1 a failure while running; 2 a usage or setup error\n"
      "(options, the config or QoS files, the Cyclone config, the service's start-up).");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (opt.name.empty() || opt.name.size() > 48) {
    std::fprintf(stderr, "--name: must be 1 to 48 characters\n");
    return 2;
  }

  std::shared_ptr<spdlog::logger> log;
  try {
    log = make_logger(opt.name, opt.log_level, opt.log_file);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }

  try {
    ConfigMap config = ConfigMap::load(opt.config);
    if (!opt.parts.empty()) config.set("parts", opt.parts, "--parts");
    std::unique_ptr<Service> service = make_service(config);
    config.finish();
    return run_lifecycle(opt, *log, std::move(service));
  } catch (const std::exception& e) {
    // Everything that escapes the lifecycle happened while setting up (a config or QoS file,
    // the Cyclone config, the participant): the running loop reports its own failures.
    log->error("{}", e.what());
    return 2;
  }
}

}  // namespace mitori::runtime
