#include <climits>
#include <set>

#include "parse_parts.hpp"
#include "readers.hpp"

namespace mitori::deploy::detail {

namespace {

// spdlog's level names, which every service's --log-level takes.
const std::vector<std::string> kLogLevels = {"trace", "debug", "info", "warn", "error", "critical", "off"};

std::optional<std::string> program_problem(const std::string& program) {
  if (find_program(program) != nullptr) return std::nullopt;
  std::vector<std::string> names;
  for (const auto& [name, spec] : programs()) names.push_back(name);
  return "not a program mitori ships (known: " + join(names) + ")";
}

std::vector<std::string> read_args(Problems& problems, const Value& value) {
  std::vector<std::string> args;
  for (const auto& item : read_list(problems, value))
    if (auto arg = read_scalar(problems, item)) args.push_back(std::move(*arg));
  return args;
}

std::map<std::string, std::string> read_env(Problems& problems, const Value& value) {
  std::map<std::string, std::string> env;
  const Fields fields(problems, value);
  for (const auto& [key, entry] : fields.pairs()) {
    if (const auto why = env_name_problem(key.node.Scalar())) {
      bad_value(problems, key, *why);
      continue;
    }
    if (auto text = read_scalar(problems, entry)) env[key.node.Scalar()] = std::move(*text);
  }
  return env;
}

RestartPolicy policy_named(const std::string& name) {
  if (name == "never") return RestartPolicy::never;
  if (name == "always") return RestartPolicy::always;
  return RestartPolicy::on_failure;
}

Restart read_restart(Problems& problems, const Value& value) {
  Restart restart;
  const Fields fields(problems, value, {"policy", "initial_delay_s", "max_delay_s", "reset_after_s", "max_restarts"});
  if (const auto policy = fields.choice("policy", {"never", "on-failure", "always"}))
    restart.policy = policy_named(*policy);
  set_if(restart.initial_delay_s, fields.positive("initial_delay_s"));
  set_if(restart.max_delay_s, fields.positive("max_delay_s"));
  set_if(restart.reset_after_s, fields.positive("reset_after_s"));
  set_if(restart.max_restarts, fields.integer("max_restarts", 0, INT_MAX));
  if (restart.max_delay_s < restart.initial_delay_s)
    fields.report_at_first_of({"max_delay_s", "initial_delay_s"}, "max_delay_s (" + format_number(restart.max_delay_s) +
                                                                      ") is less than initial_delay_s (" +
                                                                      format_number(restart.initial_delay_s) + ")");
  return restart;
}

std::vector<int> read_cpu_affinity(Problems& problems, const Value& value) {
  constexpr int kMaxCpu = 1023;  // CPU_SETSIZE - 1
  std::vector<int> cpus;
  std::set<int> seen;
  for (const auto& item : read_list(problems, value)) {
    const auto cpu = read_int(problems, item, 0, kMaxCpu);
    if (!cpu) continue;
    if (!seen.insert(*cpu).second) {
      bad_value(problems, item, "CPU " + std::to_string(*cpu) + " is listed twice");
      continue;
    }
    cpus.push_back(*cpu);
  }
  return cpus;
}

}  // namespace

ServiceSpec parse_service(Problems& problems, const Value& value, const std::filesystem::path& folder) {
  ServiceSpec service;
  const Fields fields(problems, value,
                      {"name", "program", "config", "qos_overrides", "log_level", "args", "env", "restart",
                       "cpu_affinity", "realtime_priority", "stop_timeout_s"});
  if (const auto name = fields.require("name")) set_if(service.name, read_name(problems, *name, kServiceName));
  if (const auto program = fields.require("program"))
    set_if(service.program, read_checked(problems, *program, program_problem));
  if (const auto config = fields.get("config")) set_if(service.config, read_existing_file(problems, *config, folder));
  if (const auto qos = fields.get("qos_overrides"))
    set_if(service.qos_overrides, read_existing_file(problems, *qos, folder));
  set_if(service.log_level, fields.choice("log_level", kLogLevels));
  if (const auto args = fields.get("args")) service.args = read_args(problems, *args);
  if (const auto env = fields.get("env")) service.env = read_env(problems, *env);
  if (const auto restart = fields.get("restart")) service.restart = read_restart(problems, *restart);
  if (const auto cpus = fields.get("cpu_affinity")) service.cpu_affinity = read_cpu_affinity(problems, *cpus);
  set_if(service.realtime_priority, fields.integer("realtime_priority", 0, 99));
  set_if(service.stop_timeout_s, fields.positive("stop_timeout_s"));
  return service;
}

}  // namespace mitori::deploy::detail
