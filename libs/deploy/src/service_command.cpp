// A service's command line and environment: `mitori launch` and the systemd units start each
// service from this one description, so a service runs the same under both.
#include "mitori/deploy/deployment.hpp"

namespace mitori::deploy {

ServiceCommand service_command(const Deployment& d, const HostSpec& host, const ServiceSpec& s,
                               const std::filesystem::path& dds_config) {
  ServiceCommand out;
  const Program& program = programs().at(s.program);
  out.executable = program.executable;
  out.args = {"--name",      s.name,     "--domain", std::to_string(d.domain), "--dds-config", dds_config.string(),
              "--log-level", s.log_level};
  if (!s.config.empty()) out.args.insert(out.args.end(), {"--config", s.config.string()});
  if (!d.parts.empty() && program.files.parts) out.args.insert(out.args.end(), {"--parts", d.parts});
  const std::filesystem::path qos = s.qos_overrides.empty() ? d.qos_overrides : s.qos_overrides;
  if (!qos.empty()) out.args.insert(out.args.end(), {"--qos-overrides", qos.string()});
  out.args.insert(out.args.end(), s.args.begin(), s.args.end());
  out.env = {{"CYCLONEDDS_URI", "file://" + dds_config.string()},
             {"MITORI_HOST", host.name}};  // what the service reports as its host on health
  for (const auto& [key, value] : s.env) out.env.emplace_back(key, value);
  return out;
}

}  // namespace mitori::deploy
