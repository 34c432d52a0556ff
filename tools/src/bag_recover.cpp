#include "bag_recover.hpp"

#include <ostream>
#include <stdexcept>
#include <system_error>

#include "mitori/mcap/recover.hpp"

namespace mitori::tools {

std::filesystem::path default_recover_output(const std::filesystem::path& in) {
  std::filesystem::path out = in;
  if (out.extension() == ".mcap") out.replace_extension();
  out += ".recovered.mcap";
  return out;
}

int bag_recover(const std::filesystem::path& in, const std::filesystem::path& out, std::ostream& out_stream,
                std::ostream& err) {
  std::error_code ec;
  if (std::filesystem::equivalent(in, out, ec)) {
    err << "mitori bag recover: the output " << out.string() << " is the input\n";
    return 1;
  }
  mcap::RecoverReport r;
  try {
    r = mcap::recover(in, out, mcap::WriterOptions{});
  } catch (const std::exception& e) {
    err << "mitori bag recover: " << e.what() << '\n';
    std::filesystem::remove(out, ec);
    return 1;
  }
  if (r.was_complete) {
    out_stream << in.string() << " was complete; copied all " << r.messages_recovered << " messages in "
               << r.chunks_recovered << " chunks to " << out.string() << '\n';
    return 0;
  }
  out_stream << "recovered " << r.messages_recovered << " messages in " << r.chunks_recovered
             << " complete chunks into " << out.string() << '\n'
             << "dropped the last " << r.bytes_dropped << " bytes: " << r.stopped_because << '\n';
  if (r.messages_recovered == 0 && r.chunks_recovered == 0) {
    err << "mitori bag recover: nothing to recover in " << in.string() << '\n';
    std::filesystem::remove(out, ec);
    return 1;
  }
  return 0;
}

}  // namespace mitori::tools
