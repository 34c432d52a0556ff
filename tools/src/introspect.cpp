#include "introspect.hpp"
#include "units.hpp"

#include <nlohmann/json.hpp>

#include <map>
#include <set>

namespace mitori::tools {
namespace {

std::string join(const std::set<std::string>& items) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
  return out;
}

std::string partitions_text(const std::vector<std::string>& ps) {
  if (ps.empty()) return "(default)";
  std::string out;
  for (const auto& p : ps) out += (out.empty() ? "" : ", ") + ("'" + p + "'");
  return out;
}

// Partitions match when any name of one equals any of the other; no partition means "".
bool partitions_match(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  const std::vector<std::string> da = a.empty() ? std::vector<std::string>{""} : a;
  const std::vector<std::string> db = b.empty() ? std::vector<std::string>{""} : b;
  for (const auto& x : da)
    for (const auto& y : db)
      if (x == y) return true;
  return false;
}

}  // namespace

int topics(const TopicsOptions& options, std::ostream& out, std::ostream& err) {
  return run_tool(err, [&] {
    Session session(options.live);
    session.discovery().settle(seconds(options.settle_s));
    struct Row {
      std::set<std::string> types;
      int writers = 0, readers = 0;
      std::set<std::string> writer_procs, reader_procs;
    };
    std::map<std::string, Row> rows;
    for (const auto& e : session.discovery().endpoints()) {
      if (mesh::is_builtin_topic(e.topic)) continue;
      auto& r = rows[e.topic];
      r.types.insert(e.type_name);
      if (e.side == mesh::Side::kWriter) {
        ++r.writers;
        r.writer_procs.insert(session.who(e));
      } else {
        ++r.readers;
        r.reader_procs.insert(session.who(e));
      }
    }
    if (options.json) {
      nlohmann::json j = nlohmann::json::array();
      for (const auto& [topic, r] : rows)
        j.push_back({{"topic", topic},
                     {"types", r.types},
                     {"writers", r.writers},
                     {"readers", r.readers},
                     {"writer_processes", r.writer_procs},
                     {"reader_processes", r.reader_procs}});
      out << j.dump(2) << "\n";
      return 0;
    }
    if (rows.empty()) {
      err << "no topics on domain " << options.live.domain << " (nothing discovered in " << options.settle_s << " s)\n";
      return 0;
    }
    if (!options.verbose) {  // one name a line, for scripts and completion
      for (const auto& [topic, r] : rows) out << topic << (options.types ? " [" + join(r.types) + "]" : "") << "\n";
      return 0;
    }
    for (const auto& [topic, r] : rows) {
      out << topic << "  [" << join(r.types) << "]  " << r.writers << " writer(s), " << r.readers << " reader(s)\n";
      if (r.types.size() > 1) out << "    warning: more than one type on this topic\n";
      if (!r.writer_procs.empty()) out << "    published by:  " << join(r.writer_procs) << "\n";
      if (!r.reader_procs.empty()) out << "    subscribed by: " << join(r.reader_procs) << "\n";
    }
    if (options.verbose) {
      out << "\nparticipants:\n";
      for (const auto& [key, p] : session.discovery().participants()) {
        if (key == session.discovery().own_key()) continue;
        out << "  " << key << "  " << p.host << "/" << p.process << "(" << p.pid << ")\n";
      }
    }
    return 0;
  });
}

int info(const InfoOptions& options, std::ostream& out, std::ostream& err) {
  return run_tool(err, [&] {
    Session session(options.live);
    session.discovery().settle(seconds(options.settle_s));
    const auto all = session.discovery().endpoints(options.topic);
    if (all.empty()) throw ToolError("no writer or reader on topic '" + options.topic + "'");
    std::vector<mesh::EndpointInfo> writers, readers;
    for (const auto& e : all) (e.side == mesh::Side::kWriter ? writers : readers).push_back(e);
    out << "topic " << options.topic << ": " << writers.size() << " writer(s), " << readers.size() << " reader(s)\n";
    auto print = [&](const char* what, const mesh::EndpointInfo& e) {
      out << "\n"
          << what << " " << e.key << "\n  process:    " << session.who(e) << "\n  type:       " << e.type_name
          << (e.type_info ? "  (type information: yes)" : "  (type information: none)")
          << "\n  partitions: " << partitions_text(e.partitions) << "\n";
      std::istringstream lines(qos::describe(e.policies));
      for (std::string line; std::getline(lines, line);) out << "  " << line << "\n";
    };
    for (const auto& w : writers) print("writer", w);
    for (const auto& r : readers) print("reader", r);
    int problems = 0;
    for (const auto& w : writers) {
      for (const auto& r : readers) {
        const std::string pair = "writer " + session.who(w) + " -> reader " + session.who(r);
        if (w.type_name != r.type_name) {
          out << "\nWARNING " << pair << ": type differs (writer " << w.type_name << ", reader " << r.type_name
              << ")\n";
          ++problems;
        }
        if (!partitions_match(w.partitions, r.partitions)) {
          out << "\nWARNING " << pair << ": no common partition (writer " << partitions_text(w.partitions)
              << ", reader " << partitions_text(r.partitions) << ")\n";
          ++problems;
        }
        for (const auto& inc : qos::incompatibilities(w.policies, r.policies)) {
          out << "\nWARNING " << pair << ": incompatible " << inc.policy << ": the writer offers " << inc.writer_value
              << ", the reader requests " << inc.reader_value << " -- they will not communicate\n";
          ++problems;
        }
      }
    }
    if (problems == 0 && !writers.empty() && !readers.empty()) out << "\nevery writer/reader pair is compatible\n";
    return 0;
  });
}

}  // namespace mitori::tools
