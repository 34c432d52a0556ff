#include "pub.hpp"
#include "units.hpp"

#include <nlohmann/json.hpp>

#include <thread>

#include "mitori/dyntype/cdr.hpp"
#include "mitori/dyntype/type.hpp"
#include "mitori/idl/traits.hpp"
#include "mitori/mesh/qos.hpp"
#include "mitori/mesh/wait.hpp"

namespace mitori::tools {

int pub(const PubOptions& options, std::ostream& out, std::ostream& err) {
  return run_tool(err, [&] {
    install_stop_handlers();
    Session session(options.live);
    const auto* entry = session.qos_config().catalogue.find(options.topic);
    if (entry == nullptr) {
      std::string known;
      for (const auto& [name, e] : session.qos_config().catalogue.topics()) known += " " + name;
      throw ToolError("'" + options.topic + "' is not a topic of the mesh; mitori pub knows:" + known);
    }
    const auto* desc = idl::find_descriptor(entry->type_name);
    if (desc == nullptr) throw ToolError("type " + entry->type_name + " is not built into this mitori");
    nlohmann::ordered_json value;
    try {
      value = nlohmann::ordered_json::parse(options.json);
    } catch (const nlohmann::ordered_json::parse_error& e) {
      throw ToolError(std::string("the sample is not valid JSON: ") + e.what());
    }
    const auto blobs = mesh::DynamicType::blobs_of(*desc);
    const auto policies = session.qos_config().profiles.resolve(entry->profile, qos::Role::kWriter);
    mesh::RawWriter writer(session.participant(), blobs, options.topic, mesh::make_qos(policies, qos::Role::kWriter));
    const auto type = mesh::DynamicType::from_blobs(session.participant(), blobs, std::chrono::seconds(2));
    const auto& t = *type->type();
    // Samples are numbered and stamped like a service's (header or stamp: seq from 1, source
    // time now) unless the JSON sets them, so recorders see a sequence, not one sample repeated.
    std::string stamp_member;
    for (const char* m : {"header", "stamp"}) {
      const auto* member = dyn::find_member(t, m);
      if (member != nullptr && member->type->kind == dyn::Kind::Struct &&
          dyn::find_member(*member->type, "seq") != nullptr)
        stamp_member = m;
    }
    const bool auto_seq =
        !stamp_member.empty() && !(value.contains(stamp_member) && value[stamp_member].contains("seq"));
    const bool auto_time =
        !stamp_member.empty() && !(value.contains(stamp_member) && value[stamp_member].contains("stamp_ns"));
    auto encode_sample = [&](uint64_t index) {
      if (auto_seq) value[stamp_member]["seq"] = index + 1;
      if (auto_time) value[stamp_member]["stamp_ns"] = dds_time();
      auto encoded = dyn::encode(t, value, dyn::default_encoding(t));
      if (!encoded.error.empty()) throw ToolError("the sample does not fit " + entry->type_name + ": " + encoded.error);
      return encoded.bytes;
    };
    auto bytes = encode_sample(0);

    mesh::wait_until([&] { return writer.matched_readers() > 0 || stop_requested(); }, seconds(options.wait_matched_s));
    if (!options.quiet)
      err << "publishing " << entry->type_name << " on " << options.topic << " (profile " << entry->profile << ", "
          << writer.matched_readers() << " reader(s) matched)\n";
    using Clock = std::chrono::steady_clock;
    const auto started = Clock::now();
    auto next = started;
    const auto period = options.rate_hz > 0 ? seconds(1.0 / options.rate_hz) : Clock::duration::zero();
    uint64_t sent = 0;
    while (!stop_requested() && (options.count == 0 || sent < options.count)) {
      if (sent > 0 && (auto_seq || auto_time)) bytes = encode_sample(sent);
      const auto st = writer.write(bytes);
      if (!st) throw ToolError("write failed: " + st.message());
      ++sent;
      if (period.count() > 0) {
        // Absolute schedule: the rate does not drift with the time a write takes.
        next += period;
        std::this_thread::sleep_until(next);
      }
    }
    // With a rate, every sample is followed by its period, so sent / elapsed is the true rate.
    const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
    // Reliable samples still in flight would be dropped with the writer: give them time.
    dds_wait_for_acks(writer.handle(), DDS_SECS(2));
    if (!options.quiet)
      out << "published " << sent << " sample(s) in " << elapsed << " s ("
          << (elapsed > 0 ? static_cast<double>(sent) / elapsed : 0.0) << " Hz)\n";
    return 0;
  });
}

}  // namespace mitori::tools
