// mitori: the command-line tool. Each verb lives in the mitori_cli library; this file only
// declares the command line.
#include <CLI/CLI.hpp>

#include <iostream>

#include "analyze.hpp"
#include "bag_cat.hpp"
#include "bag_info.hpp"
#include "bag_recover.hpp"
#include "echo.hpp"
#include "introspect.hpp"
#include "play.hpp"
#include "pub.hpp"
#include "rate.hpp"
#include "record.hpp"

namespace tools = mitori::tools;

int main(int argc, char** argv) {
  CLI::App app{"mitori: tools for the mitori DDS mesh", "mitori"};
  app.require_subcommand(1);

  std::string analyze_file;
  auto* analyze = app.add_subcommand(
      "analyze", "Motion-DOF analysis of a contact relation (thesis ch. 2), JSON in and out");
  analyze->add_option("file", analyze_file, "JSON: {\"contacts\": [{\"type\", \"point\", \"normal\", ...}]}")
      ->required();

  tools::TopicsOptions topics_o;
  auto* topics = app.add_subcommand("topics", "List live topics with types, writer/reader counts and processes");
  tools::add_live_options(*topics, topics_o.live);
  topics->add_option("--settle", topics_o.settle_s, "seconds of discovery before listing")->capture_default_str();
  topics->add_flag("--json", topics_o.json, "JSON output");
  topics->add_flag("-v,--verbose", topics_o.verbose, "also list the participants");

  tools::InfoOptions info_o;
  auto* info = app.add_subcommand("info", "Writers and readers of a topic, their QoS, and incompatible pairs");
  tools::add_live_options(*info, info_o.live);
  info->add_option("topic", info_o.topic, "topic name")->required();
  info->add_option("--settle", info_o.settle_s, "seconds of discovery first")->capture_default_str();

  tools::EchoOptions echo_o;
  bool echo_once = false;
  auto* echo = app.add_subcommand("echo", "Print a topic's samples as JSON lines (type discovered from the network)");
  tools::add_live_options(*echo, echo_o.live);
  echo->add_option("topic", echo_o.topic, "topic name")->required();
  echo->add_flag("--once", echo_once, "print one sample and exit");
  echo->add_option("-n,--count", echo_o.count, "exit after N samples");
  echo->add_option("--field", echo_o.field, "print only this member (a.b, a.3.b, a[3].b)");
  echo->add_flag("--full", echo_o.full, "print large arrays in full");
  echo->add_option("--summary-threshold", echo_o.summary_threshold, "arrays longer than this are summarised")
      ->capture_default_str();
  echo->add_flag("-i,--info", echo_o.with_info, "wrap samples with source timestamp and size");
  echo->add_flag("--show-type", echo_o.show_type, "print the discovered type as IDL first");

  tools::RateOptions hz_o, bw_o;
  auto add_rate = [&](const char* name, const char* what, tools::RateOptions& o) {
    auto* c = app.add_subcommand(name, what);
    tools::add_live_options(*c, o.live);
    c->add_option("topic", o.topic, "topic name")->required();
    c->add_option("-w,--window", o.window, "samples in the window")->capture_default_str();
    c->add_option("--report", o.report_s, "seconds between reports")->capture_default_str();
    c->add_option("--duration", o.duration_s, "stop after S seconds (0: Ctrl-C)");
    c->add_flag("--reception-time", o.reception_time, "time samples when taken, not by their source stamp");
    c->add_flag("--json", o.json, "one JSON object per report");
    return c;
  };
  auto* hz = add_rate("hz", "Rate and period spread of a topic", hz_o);
  auto* bw = add_rate("bw", "Bandwidth and sample sizes of a topic", bw_o);

  tools::PubOptions pub_o;
  auto* pub = app.add_subcommand("pub", "Publish JSON samples on one of the mesh's topics");
  tools::add_live_options(*pub, pub_o.live);
  pub->add_option("topic", pub_o.topic, "topic name (from qos/topics.yaml)")->required();
  pub->add_option("json", pub_o.json, "the sample as JSON; members left out are zero")->required();
  pub->add_option("-r,--rate", pub_o.rate_hz, "samples per second (0: as fast as possible)");
  pub->add_option("-c,--count", pub_o.count, "samples to publish (0: until Ctrl-C)")->capture_default_str();
  pub->add_option("--wait-matched", pub_o.wait_matched_s, "seconds to wait for a reader first")->capture_default_str();
  pub->add_flag("-q,--quiet", pub_o.quiet, "no progress output");

  tools::RecordOptions rec_o;
  std::string rec_compression = "zstd";
  auto* rec = app.add_subcommand("record", "Record live topics (raw CDR) into MCAP");
  tools::add_live_options(*rec, rec_o.live);
  rec->get_option("--wait")->description("seconds for each named topic's writers to appear before giving up (0: wait for ever)");
  rec->add_option("topics", rec_o.topics, "topics to record");
  rec->add_option("-o,--output", rec_o.output, "the .mcap file")->required();
  rec->add_option("-e,--regex", rec_o.regex, "record topics matching this regular expression");
  rec->add_flag("-a,--all", rec_o.all, "record every topic");
  rec->add_option("-x,--exclude", rec_o.exclude, "do not record topics matching this");
  rec->add_option("--compression", rec_compression, "none, zstd or lz4")->capture_default_str()
      ->check(CLI::IsMember({"none", "zstd", "lz4"}));
  rec->add_option("--compression-level", rec_o.compression_level, "codec level")->capture_default_str();
  rec->add_option("--chunk-size", rec_o.chunk_size, "bytes per chunk")->capture_default_str();
  rec->add_option("--split-size", rec_o.split_size, "start a new file after this many bytes");
  rec->add_option("--split-duration", rec_o.split_duration_s, "start a new file after this many seconds");
  rec->add_option("--duration", rec_o.duration_s, "stop after S seconds (0: Ctrl-C)");
  rec->add_option("--flush", rec_o.flush_s, "close a chunk at least every S seconds (what kill -9 can lose)")
      ->capture_default_str();
  rec->add_flag("--fail-on-loss", rec_o.fail_on_loss, "exit 3 if any sample was lost");
  rec->add_flag("-q,--quiet", rec_o.quiet, "no status line");

  tools::PlayOptions play_o;
  bool no_keyboard = false;
  auto* play = app.add_subcommand("play", "Replay an MCAP recording with its QoS and timing");
  tools::add_live_options(*play, play_o.live);
  play->add_option("file", play_o.file, "the .mcap file")->required()->check(CLI::ExistingFile);
  play->add_option("-r,--rate", play_o.rate, "playback speed factor")->capture_default_str();
  play->add_flag("-l,--loop", play_o.loop, "play again and again");
  play->add_option("--start-offset", play_o.start_offset_s, "skip the first S seconds");
  play->add_option("--topics", play_o.topics, "only these topics");
  play->add_option("--remap", play_o.remaps, "from:=to topic renames");
  play->add_flag("-p,--start-paused", play_o.start_paused, "wait for resume (space or play_control)");
  play->add_option("--name", play_o.name, "this player's name on the play_control topic")->capture_default_str();
  play->add_option("--lockstep", play_o.lockstep, "subscriber names that must acknowledge (play_ack) each sample");
  play->add_option("--wait-subscribers", play_o.wait_subscribers, "wait (up to --wait s) for N readers per topic");
  play->add_option("--settle", play_o.settle_s, "seconds to wait after the readers matched")->capture_default_str();
  play->add_flag("--keep-timestamps", play_o.keep_timestamps, "publish with the recorded source timestamps");
  play->add_flag("--no-keyboard", no_keyboard, "ignore the terminal");
  play->add_flag("-q,--quiet", play_o.quiet, "no progress output");

  auto* bag = app.add_subcommand("bag", "Inspect, decode and repair MCAP files (no mesh needed)");
  bag->require_subcommand(1);
  std::string bag_file;
  bool bag_json = false;
  auto* bag_info = bag->add_subcommand("info", "Topics, types, counts, duration, size, compression, loss");
  bag_info->add_option("file", bag_file, "the .mcap file")->required();
  bag_info->add_flag("--json", bag_json, "JSON output");
  tools::BagCatOptions cat_o;
  bool cat_json = true;
  auto* bag_cat = bag->add_subcommand("cat", "Decode every sample from the file's own schemas, as JSON lines");
  bag_cat->add_option("file", cat_o.file, "the .mcap file")->required();
  bag_cat->add_option("--topics", cat_o.topics, "only these topics");
  bag_cat->add_flag("--json", cat_json, "JSON lines (the only format)");
  bag_cat->add_flag("--full", cat_o.full, "large arrays in full");
  bag_cat->add_option("--field", cat_o.field, "only this member of each sample");
  bag_cat->add_option("-n,--count", cat_o.limit, "stop after N messages");
  std::string recover_out;
  auto* bag_recover = bag->add_subcommand("recover", "Rebuild a file whose summary was never written");
  bag_recover->add_option("file", bag_file, "the damaged .mcap file")->required();
  bag_recover->add_option("-o,--output", recover_out, "the repaired file (default FILE.recovered.mcap)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  auto& out = std::cout;
  auto& err = std::cerr;
  if (*analyze) return tools::analyze(analyze_file, out, err);
  if (*topics) return tools::topics(topics_o, out, err);
  if (*info) return tools::info(info_o, out, err);
  if (*echo) {
    if (echo_once) echo_o.count = 1;
    return tools::echo(echo_o, out, err);
  }
  if (*hz) return tools::rate(tools::RateMode::kHz, hz_o, out, err);
  if (*bw) return tools::rate(tools::RateMode::kBw, bw_o, out, err);
  if (*pub) return tools::pub(pub_o, out, err);
  if (*rec) {
    rec_o.compression = *mitori::mcap::parse_compression(rec_compression);
    return tools::record(rec_o, out, err);
  }
  if (*play) {
    play_o.keyboard = !no_keyboard;
    return tools::play(play_o, out, err);
  }
  if (*bag_info) return tools::bag_info(bag_file, bag_json, out, err);
  if (*bag_cat) return tools::bag_cat(cat_o, out, err);
  if (*bag_recover) {
    std::filesystem::path in = bag_file;
    const std::filesystem::path o = recover_out.empty() ? tools::default_recover_output(in) : std::filesystem::path(recover_out);
    return tools::bag_recover(in, o, out, err);
  }
  return 2;
}
