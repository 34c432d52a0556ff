#include "deploy_cmd.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <ostream>

#include "deploy_common.hpp"
#include "live.hpp"
#include "mitori/qos/catalogue.hpp"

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

// The tree the units run: --prefix, else the installed tree this mitori runs from, else where
// the build would install (never the build tree: the units outlive it).
std::filesystem::path units_prefix(const std::string& given, std::ostream& err) {
  std::filesystem::path prefix = given.empty() ? qos::installed_prefix() : std::filesystem::absolute(given);
  if (prefix.empty()) {
    prefix = MITORI_INSTALL_PREFIX;
    err << "note: this mitori runs from a build tree; the units run the programs installed in " << prefix.string()
        << " (cmake --install, or choose another tree with --prefix)\n";
  }
  if (access((prefix / "bin" / "mitori").c_str(), X_OK) != 0)
    err << "note: " << (prefix / "bin" / "mitori").string()
        << " is not on this machine; the units expect it on the host that runs them\n";
  return prefix;
}

// A service taken out of the file leaves its unit behind in the folder, where systemd would
// still start it with the target's other units gone.
void report_stale_units(const std::vector<deploy::UnitFile>& units, const std::filesystem::path& dir,
                        const std::string& host, std::ostream& err) {
  const std::string& target = units.back().name;  // mitori-<deployment>.target
  const std::string stem = target.substr(0, target.size() - std::string(".target").size()) + "-";
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    const bool ours = name.rfind(stem, 0) == 0 && name.size() > 8 && name.ends_with(".service");
    const bool current =
        std::any_of(units.begin(), units.end(), [&](const deploy::UnitFile& u) { return u.name == name; });
    if (ours && !current)
      err << "note: " << entry.path().string() << " is not a service of host " << host
          << " in the file any more: systemctl disable --now " << name << " and delete it\n";
  }
}

}  // namespace

int deploy_check(const DeployOptions& o, std::ostream& out, std::ostream& err) {
  return run_tool(err, [&] {
    const deploy::Deployment d = load_deployment(o.file);
    auto problems = deploy::topic_graph_problems(d);
    for (auto& p : deploy::shared_file_problems(d)) problems.push_back(std::move(p));
    if (!problems.empty()) {
      std::string text = d.file.string() + ": the services do not fit together:";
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
    if (host.services.empty()) {
      err << "host " << host.name << " runs no services in " << d.file.string()
          << ": no units (a machine that only joins needs only its DDS config: mitori deploy config " << o.file
          << " --host " << host.name << " -o FILE)\n";
      return 0;
    }
    deploy::SystemdOptions so;
    so.prefix = units_prefix(o.prefix, err);
    so.user = o.user;
    so.group = o.group;
    const auto units = deploy::systemd_units(d, host.name, so);
    if (o.output_dir.empty()) {
      for (const auto& unit : units) out << "### " << unit.name << "\n" << unit.text << "\n";
      return 0;
    }
    std::filesystem::create_directories(o.output_dir);
    for (const auto& unit : units) {
      const auto path = std::filesystem::path(o.output_dir) / unit.name;
      std::ofstream f(path, std::ios::trunc);
      f << unit.text;
      if (!f) throw ToolError(path.string() + ": cannot write");
      out << path.string() << "\n";
    }
    report_stale_units(units, o.output_dir, host.name, err);
    err << "enable with: systemctl daemon-reload && systemctl enable --now " << units.back().name << "\n";
    return 0;
  });
}

}  // namespace mitori::tools
