#include "bag_cat.hpp"

#include <nlohmann/json.hpp>

#include <map>

#include "mitori/dyntype/cdr.hpp"
#include "mitori/dyntype/idl.hpp"
#include "mitori/dyntype/select.hpp"
#include "mitori/mcap/reader.hpp"

namespace mitori::tools {

int bag_cat(const BagCatOptions& options, std::ostream& out, std::ostream& err) {
  try {
    mcap::Reader reader(options.file);
    if (!reader.indexed())
      err << "note: " << options.file.string() << " has no summary (" << reader.scan_problem()
          << "); reading its complete chunks\n";
    // One parsed type per channel; a schema that does not parse is reported once and its
    // messages printed undecoded, so one bad channel does not hide the others.
    std::map<uint16_t, dyn::TypeRef> types;
    std::map<uint16_t, std::string> problems;
    for (const auto& [id, ch] : reader.channels()) {
      const auto s = reader.schemas().find(ch.schema_id);
      if (s == reader.schemas().end()) {
        problems[id] = "no schema";
      } else if (s->second.encoding != "omgidl") {
        problems[id] = "schema encoding '" + s->second.encoding + "' is not omgidl";
      } else if (ch.message_encoding != "cdr") {
        problems[id] = "message encoding '" + ch.message_encoding + "' is not cdr";
      } else {
        try {
          types[id] = dyn::parse_omgidl(s->second.data, s->second.name);
        } catch (const std::exception& e) {
          problems[id] = std::string("schema does not parse: ") + e.what();
        }
      }
      if (problems.count(id) != 0) err << "warning: " << ch.topic << ": " << problems[id] << "\n";
    }
    std::set<std::string> wanted(options.topics.begin(), options.topics.end());
    for (const auto& t : wanted) {
      bool found = false;
      for (const auto& [id, ch] : reader.channels()) found = found || ch.topic == t;
      if (!found) {
        err << "mitori bag cat: topic '" << t << "' is not in " << options.file.string() << "\n";
        return 1;
      }
    }
    mcap::Reader::ReadOptions ro;
    ro.topics = wanted;
    dyn::DecodeOptions decode;
    decode.full = options.full;
    decode.array_summary_threshold = options.summary_threshold;
    uint64_t printed = 0, failed = 0;
    reader.read_messages(ro, [&](const mcap::MessageView& m) {
      nlohmann::ordered_json line = {{"topic", m.channel->topic},
                                     {"sequence", m.sequence},
                                     {"log_time", m.log_time},
                                     {"publish_time", m.publish_time}};
      auto t = types.find(m.channel->id);
      if (t == types.end()) {
        line["bytes"] = m.data.size();
      } else {
        auto r = dyn::decode(*t->second, m.data, decode);
        if (r.ok()) {
          line["data"] = options.field.empty() ? std::move(r.value) : dyn::select_field(r.value, options.field);
        } else {
          ++failed;
          line["error"] = r.error;
        }
      }
      out << line.dump() << "\n";
      ++printed;
      return options.limit == 0 || printed < options.limit;
    });
    if (failed > 0) {
      err << "mitori bag cat: " << failed << " message(s) did not decode\n";
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    err << "mitori bag cat: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace mitori::tools
