#include "deploy_cmd.hpp"

#include <fstream>
#include <ostream>

#include "deploy_common.hpp"
#include "live.hpp"

namespace mitori::tools {

namespace {

// -o PATH, or stdout.
void emit(const std::string& text, const std::string& output, std::ostream& out, std::ostream& err) {
  if (output.empty()) {
    out << text;
    return;
  }
  std::ofstream f(output, std::ios::trunc);
  f << text;
  if (!f) throw ToolError(output + ": cannot write");
  err << "wrote " << output << "\n";
}

}  // namespace

int deploy_check(const DeployOptions& o, std::ostream& out, std::ostream& err) {
  return run_tool(err, [&] {
    const deploy::Deployment d = load_deployment(o.file);
    if (const auto problems = deploy::topic_graph_problems(d); !problems.empty()) {
      std::string text = d.file.string() + ": the topic graph is incomplete:";
      for (const auto& p : problems) text += "\n  " + p;
      throw ToolError(text);
    }
    size_t services = 0;
    for (const auto& h : d.hosts) services += h.services.size();
    out << d.file.string() << ": ok: deployment '" << d.name << "', domain " << d.domain << ", " << d.hosts.size()
        << " host(s), " << services << " service(s)\n";
    for (const auto& h : d.hosts) {
      out << "  " << h.name << " (" << (h.interface.empty() ? "any interface" : h.interface)
          << (h.address.empty() ? "" : ", " + h.address) << ", multicast " << (h.multicast ? "on" : "off") << "):";
      if (h.services.empty()) out << " no services";
      for (const auto& s : h.services) out << " " << s.name << (s.name == s.program ? "" : "[" + s.program + "]");
      out << "\n";
    }
    return 0;
  });
}

int deploy_config(const DeployOptions& o, std::ostream& out, std::ostream& err) {
  return run_tool(err, [&] {
    const deploy::Deployment d = load_deployment(o.file);
    const auto& host = select_host(d, o.host);
    emit(deploy::cyclone_xml(d, host.name), o.output, out, err);
    return 0;
  });
}

int deploy_systemd(const DeployOptions& o, std::ostream& out, std::ostream& err) {
  return run_tool(err, [&] {
    const deploy::Deployment d = load_deployment(o.file);
    const auto& host = select_host(d, o.host);
    deploy::SystemdOptions so;
    so.mitori_executable = self_executable();
    so.user = o.user;
    so.log_dir = o.log_dir;
    emit(deploy::systemd_unit(d, host.name, so), o.output, out, err);
    return 0;
  });
}

}  // namespace mitori::tools
