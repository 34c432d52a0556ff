#include "echo.hpp"

#include <nlohmann/json.hpp>

#include "mitori/dyntype/cdr.hpp"
#include "mitori/dyntype/idl.hpp"
#include "mitori/dyntype/select.hpp"
#include "mitori/mesh/status.hpp"

namespace mitori::tools {

int echo(const EchoOptions& options, std::ostream& out, std::ostream& err) {
  return run_tool(err, [&] {
    install_stop_handlers();
    Session session(options.live);
    const auto writers = session.find_writers(options.topic);
    const auto type = session.resolve_type(writers);
    if (!options.field.empty())
      if (const auto why = dyn::field_problem(*type->type(), options.field); !why.empty())
        throw ToolError("--field " + options.field + ": " + why);
    if (options.show_type) out << dyn::to_omgidl(*type->type()) << std::flush;
    const auto matching = mesh::reader_qos_matching(writers, true);
    print_downgrades(matching, err);
    mesh::RawReader reader(session.participant(), writers.front().type_name, type->blobs().keyed, options.topic,
                           matching.qos, type->type());
    DataWait wait(session.participant());
    wait.add(reader);

    dyn::DecodeOptions decode;
    decode.full = options.full;
    decode.array_summary_threshold = options.summary_threshold;
    uint64_t printed = 0, rejected = 0;
    auto on_sample = [&](std::span<const std::byte> cdr, const mesh::RawSampleInfo& info) {
      if (!info.valid_data || (options.count != 0 && printed >= options.count)) return;
      auto r = dyn::decode(*type->type(), cdr, decode);
      if (!r.ok()) {
        // Bad bytes from the network: say so and go on, never stop the stream.
        ++rejected;
        err << "mitori echo: sample " << (printed + rejected) << " rejected: " << r.error << "\n";
        return;
      }
      nlohmann::ordered_json value =
          options.field.empty() ? std::move(r.value) : dyn::select_field(r.value, options.field);
      if (options.with_info)
        value = {{"source_timestamp_ns", info.source_timestamp_ns}, {"bytes", cdr.size()}, {"data", value}};
      out << value.dump() << "\n" << std::flush;
      ++printed;
    };
    while (!stop_requested() && (options.count == 0 || printed < options.count)) {
      wait.wait(std::chrono::milliseconds(100));
      while (reader.take(on_sample) > 0 && (options.count == 0 || printed < options.count)) {}
      mesh::take_status_events(reader.handle(), mesh::Side::kReader, [&](const mesh::StatusEvent& e) {
        if (std::holds_alternative<mesh::SampleLostEvent>(e) || std::holds_alternative<mesh::SampleRejectedEvent>(e) ||
            std::holds_alternative<mesh::IncompatibleQosEvent>(e))
          err << "mitori echo: " << mesh::describe(e) << "\n";
      });
    }
    return rejected > 0 && printed == 0 ? 1 : 0;
  });
}

}  // namespace mitori::tools
