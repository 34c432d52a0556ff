// `mitori launch FILE [--host NAME]`: starts and supervises one host's services of a
// deployment, with the Cyclone config generated for that host.
#pragma once

#include <string>

namespace mitori::tools {

struct LaunchOptions {
  std::string file;
  std::string host;     // empty: this machine's hostname
  std::string log_dir;  // empty: the file's log_dir, else under $XDG_STATE_HOME
  std::string bin_dir;  // where the service programs are; empty: next to mitori, then PATH
  int domain = -1;      // >= 0: instead of the file's (a second copy of a mesh, a test)
  bool no_colour = false;
  bool dry_run = false;      // print what would start, start nothing
  bool show_status = false;  // print a running launcher's status table and exit
};

int run_launch(const LaunchOptions& options);

}  // namespace mitori::tools
