// `mitori deploy check | config | systemd | verify`: a deployment file validated, turned into
// one host's Cyclone XML or systemd units, and checked against the live mesh.
#pragma once

#include <iosfwd>
#include <string>

namespace mitori::tools {

struct DeployOptions {
  std::string file;
  std::string host;             // empty: this machine's hostname
  std::string output;           // -o: write here instead of stdout
  std::string output_dir;       // systemd: write the units into this folder instead of stdout
  std::string prefix;           // systemd: the installed tree the units run; empty: this mitori's
  std::string user = "mitori";  // systemd: User= of the services
  std::string group;            // systemd: Group=; empty: the user's name
};

int deploy_check(const DeployOptions& options, std::ostream& out, std::ostream& err);
int deploy_config(const DeployOptions& options, std::ostream& out, std::ostream& err);
int deploy_systemd(const DeployOptions& options, std::ostream& out, std::ostream& err);

struct VerifyOptions {
  std::string file;
  std::string host;         // the host this probe runs on; empty: hostname
  std::string dds_config;   // empty: the XML generated for --host
  int domain = -1;          // >= 0: instead of the file's
  double timeout_s = 20.0;  // for every service to report on health
  double listen_s = 3.0;    // samples counted per topic after that
  bool json = false;
};
// Exit 0 when every service is alive on its host and every topic its services write reaches
// this host with the QoS of its catalogue profile; 1 otherwise, saying what is missing.
int deploy_verify(const VerifyOptions& options, std::ostream& out, std::ostream& err);

}  // namespace mitori::tools
