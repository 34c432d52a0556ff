#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "parse_parts.hpp"
#include "readers.hpp"

namespace mitori::deploy {

namespace fs = std::filesystem;

namespace detail {
namespace {

constexpr int kSchemaVersion = 1;
constexpr int kMaxDomain = 232;  // the highest id the DDSI port mapping leaves room for

// Names that must be unique, remembering where each was first given so the message can point
// at both places.
class FirstUse {
 public:
  FirstUse(Problems& problems, std::string what) : problems_(problems), what_(std::move(what)) {}
  void check(const std::string& name, const Value& value, const std::string& owner_path) {
    const auto [earlier, inserted] = seen_.emplace(name, Place{owner_path, value.line()});
    if (inserted) return;
    bad_value(
        problems_, value,
        what_ + " already used by " + earlier->second.path + " (line " + std::to_string(earlier->second.line) + ")");
  }

 private:
  struct Place {
    std::string path;
    int line;
  };
  Problems& problems_;
  std::string what_;
  std::map<std::string, Place> seen_;
};

// What the whole-deployment checks need to know about a host besides its spec.
struct HostPlace {
  Value value;
  bool address_given = false;  // even a bad one: that problem is reported already
};

class DocumentReader {
 public:
  DocumentReader(Problems& problems, fs::path folder)
      : problems_(problems),
        folder_(std::move(folder)),
        host_names_(problems, "host name"),
        service_names_(problems, "service name") {}

  void read(const Value& root, Deployment& deployment) {
    const Fields fields(problems_, root,
                        {"mitori_deployment", "name", "domain", "qos_overrides", "log_dir", "dds", "hosts",
                         "external_topics", "parts", "clock_sync"});
    if (const auto version = fields.require("mitori_deployment")) check_version(*version);
    if (const auto name = fields.require("name")) set_if(deployment.name, read_name(problems_, *name, kDeploymentName));
    set_if(deployment.domain, fields.integer("domain", 0, kMaxDomain));
    if (const auto qos = fields.get("qos_overrides"))
      set_if(deployment.qos_overrides, read_existing_file(problems_, *qos, folder_));
    if (const auto log_dir = fields.get("log_dir")) set_if(deployment.log_dir, read_path(problems_, *log_dir, folder_));
    if (const auto dds = fields.get("dds")) deployment.dds = parse_dds(problems_, *dds);
    if (const auto hosts = fields.require("hosts")) read_hosts(*hosts, deployment);
    if (const auto parts = fields.get("parts")) read_parts(*parts, deployment);
    set_if(deployment.clock_sync, fields.choice("clock_sync", {"ptp", "chrony"}));
    if (const auto external = fields.get("external_topics"))
      for (const auto& item : read_list(problems_, *external))
        if (const auto topic = read_scalar(problems_, item)) deployment.external_topics.push_back(*topic);
  }

 private:
  // A name of the catalogue (checked by the service that loads it, against its install's
  // models/), or a folder of the lab's own: that one must hold the two models now.
  void read_parts(const Value& value, Deployment& deployment) {
    const auto text = read_scalar(problems_, value);
    if (!text) return;
    if (text->find('/') == std::string::npos) {
      const bool plain = !text->empty() && std::all_of(text->begin(), text->end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
      });
      if (!plain || *text == "." || *text == "..")
        bad_value(problems_, value, "a pair of the models/ catalogue (letters, digits, _ - .) or a folder (with a /)");
      else
        deployment.parts = *text;
      return;
    }
    const fs::path folder = resolve_path(folder_, *text);
    for (const char* model : {"peg.off", "block.off"})
      if (!fs::is_regular_file(folder / model)) {
        bad_value(problems_, value,
                  "the pair's folder has no " + std::string(model) + " (" + (folder / model).string() + ")");
        return;
      }
    deployment.parts = folder.string();
  }

  void check_version(const Value& value) {
    const auto version = read_scalar(problems_, value);
    if (version && *version != std::to_string(kSchemaVersion))
      bad_value(problems_, value,
                "unsupported schema version (this mitori reads version " + std::to_string(kSchemaVersion) + ")");
  }

  void read_hosts(const Value& value, Deployment& deployment) {
    const auto items = read_list(problems_, value);
    if (value.node.IsSequence() && items.empty()) bad_value(problems_, value, "a deployment needs at least one host");
    std::vector<HostPlace> places;
    for (const auto& item : items) {
      places.push_back({item, false});
      deployment.hosts.push_back(read_host(item, places.back()));
    }
    check_unicast_addresses(deployment.hosts, places);
  }

  HostSpec read_host(const Value& value, HostPlace& place) {
    HostSpec host;
    const Fields fields(problems_, value, {"name", "interface", "address", "multicast", "services"});
    if (const auto name = fields.require("name")) {
      set_if(host.name, read_name(problems_, *name, kHostName));
      if (!host.name.empty()) host_names_.check(host.name, *name, value.path);
    }
    if (const auto interface = fields.get("interface"))
      set_if(host.interface, read_checked(problems_, *interface, interface_problem));
    if (const auto address = fields.get("address")) {
      place.address_given = true;
      set_if(host.address, read_checked(problems_, *address, address_problem));
    }
    set_if(host.multicast, fields.boolean("multicast"));
    if (const auto services = fields.get("services"))
      for (const auto& item : read_list(problems_, *services)) read_service(item, host);
    return host;
  }

  void read_service(const Value& value, HostSpec& host) {
    host.services.push_back(parse_service(problems_, value, folder_));
    const auto& name = host.services.back().name;
    if (name.empty()) return;
    // The name parsed, so the service is a map with a name.
    const YAML::Node& service = value.node;
    service_names_.check(name, Value{service["name"], child_path(value.path, "name")}, value.path);
  }

  // Unicast discovery reaches a process only at an address it was told, so one host without
  // multicast needs every host's address, and every host needs to know it.
  void check_unicast_addresses(const std::vector<HostSpec>& hosts, const std::vector<HostPlace>& places) {
    std::vector<std::string> unicast_hosts;
    for (const auto& host : hosts)
      if (!host.multicast) unicast_hosts.push_back("'" + host.name + "'");
    if (unicast_hosts.empty()) return;
    const bool one = unicast_hosts.size() == 1;
    const std::string because = std::string(one ? "host " : "hosts ") + join(unicast_hosts) + (one ? " has" : " have") +
                                " multicast off, and unicast discovery needs every host's address";
    for (const auto& place : places)
      if (!place.address_given)
        problems_.add(place.value.line(), child_path(place.value.path, "address"), "required: " + because);
  }

  Problems& problems_;
  fs::path folder_;
  FirstUse host_names_;
  FirstUse service_names_;
};

}  // namespace
}  // namespace detail

Deployment parse(const std::string& yaml_text, const fs::path& file) {
  detail::Problems problems(file.string());
  Deployment deployment;
  deployment.file = fs::absolute(file).lexically_normal();
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    problems.add(e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "not valid YAML: " + e.msg);
    throw DeploymentError(problems.take());
  }
  const detail::Value document{root, ""};
  if (!root.IsMap()) {
    const std::string what = root.IsNull() ? "the file is empty" : "the top level is not a map";
    problems.add(document.line(), "", what + ": a deployment is a map with mitori_deployment, name and hosts");
    throw DeploymentError(problems.take());
  }
  detail::DocumentReader(problems, deployment.file.parent_path()).read(document, deployment);
  if (!problems.empty()) throw DeploymentError(problems.take());
  return deployment;
}

Deployment load(const fs::path& file) {
  const auto cannot = [&](const std::string& why) { return DeploymentError({Problem{file.string(), 0, "", why}}); };
  std::error_code error;
  if (fs::is_directory(file, error)) throw cannot("a folder, not a deployment file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw cannot(std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw cannot(std::string("cannot read: ") + std::strerror(errno));
  return parse(text.str(), file);
}

}  // namespace mitori::deploy
