// mitori: the command-line tool. Each verb lives in the mitori_cli library; this file only
// declares the command line.
#include <CLI/CLI.hpp>

#include <iostream>

#include "analyze.hpp"
#include "bag_cat.hpp"
#include "bag_info.hpp"
#include "bag_recover.hpp"
#include "deploy_cmd.hpp"
#include "echo.hpp"
#include "launch.hpp"
#include "introspect.hpp"
#include "outcome.hpp"
#include "play.hpp"
#include "pub.hpp"
#include "rate.hpp"
#include "record.hpp"

#include <dds/version.h>

#include "mitori/version.hpp"

namespace tools = mitori::tools;

int main(int argc, char** argv) {
  CLI::App app{"mitori: tools for the mitori DDS mesh", "mitori"};
  app.set_version_flag("--version", std::string("mitori ") + mitori::kVersionText + ", Cyclone DDS " + DDS_VERSION);
  app.require_subcommand(1);

  std::string analyze_file;
  auto* analyze =
      app.add_subcommand("analyze", "Motion-DOF analysis of a contact relation (thesis ch. 2), JSON in and out");
  analyze->add_option("file", analyze_file, "JSON: {\"contacts\": [{\"type\", \"point\", \"normal\", ...}]}")
      ->required();

  tools::TopicsOptions topics_o;
  auto* topics = app.add_subcommand("topics", "List the live topics' names, one a line");
  tools::add_live_options(*topics, topics_o.live);
  topics->add_option("--settle", topics_o.settle_s, "seconds of discovery before listing")->capture_default_str();
  topics->add_flag("--json", topics_o.json, "JSON: types, writer/reader counts and processes of each");
  topics->add_flag("-t,--show-types", topics_o.types, "each name with its type");
  topics->add_flag("-v,--verbose", topics_o.verbose,
                   "types, writer/reader counts, the processes publishing and subscribing, the participants");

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
  auto* rec = app.add_subcommand("record",
                                 "Record live topics (raw CDR) into MCAP; catalogue topics from their writers' first "
                                 "sample, others from discovery");
  tools::add_live_options(*rec, rec_o.live);
  rec->get_option("--wait")->description(
      "seconds for each named topic's writers to appear before giving up (0: wait for ever)");
  rec->add_option("topics", rec_o.topics, "topics to record");
  rec->add_option("-o,--output", rec_o.output, "the .mcap file")->required();
  rec->add_option("-e,--regex", rec_o.regex, "record topics matching this regular expression");
  rec->add_flag("-a,--all", rec_o.all, "record every topic");
  rec->add_option("-x,--exclude", rec_o.exclude, "do not record topics matching this");
  rec->add_option("--compression", rec_compression, "none, zstd or lz4")
      ->capture_default_str()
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
  rec->add_flag("--overwrite", rec_o.overwrite,
                "replace an existing output file (with --split-*: its numbered parts); refused without it");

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

  tools::LaunchOptions launch_o;
  auto* launch = app.add_subcommand("launch", "Start and supervise this host's services of a deployment file");
  launch->add_option("file", launch_o.file, "the deployment file (deploy/*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  launch->add_option("--host", launch_o.host, "which host of the file this machine is (default: its hostname)");
  launch->add_option(
      "--log-dir", launch_o.log_dir,
      "per-service logs, status and DDS config (default: the file's log_dir, else ~/.local/state/mitori/NAME/HOST)");
  launch->add_option("--bin-dir", launch_o.bin_dir,
                     "where the service programs are (default: $MITORI_BIN_DIR, next to mitori, PATH)");
  launch->add_option("--domain", launch_o.domain, "DDS domain instead of the file's")->check(CLI::Range(0, 232));
  launch->add_flag("--no-color", launch_o.no_colour, "no colours in the console output");
  launch->add_flag("--dry-run", launch_o.dry_run, "print what would start, start nothing");
  launch->add_flag("--status", launch_o.show_status,
                   "print the status table of the launcher running with this log folder");

  tools::OutcomeOptions outcome_o;
  auto* outcome = app.add_subcommand(
      "outcome",
      "Wait for a run's task model, plan or result on the mesh and print it; the exit code says how it ended");
  tools::add_live_options(*outcome, outcome_o.live);
  outcome->remove_option(outcome->get_option("--wait"));
  outcome->add_flag("--task-model", outcome_o.task_model,
                    "wait for the task model (task_model) and print its sub-skills");
  outcome->add_flag("--plan", outcome_o.plan, "wait for the plan (skill_plan) and print its steps");
  outcome->add_flag("--result", outcome_o.result,
                    "wait for the plan's end (plan_outcome) and print each sub-skill's end and where the peg is "
                    "(peg_placement); the default when nothing is asked");
  outcome->add_option("--task", outcome_o.task_id, "only this task id (default: the first that comes)");
  outcome->add_option("--timeout", outcome_o.timeout_s, "seconds for everything asked (0: no limit)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 86400.0));
  outcome->add_option("--settle", outcome_o.settle_s, "seconds after plan_outcome for the last statuses and placement")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 60.0));
  outcome->footer(
      "Exit 0: everything asked came and, with --result, the plan succeeded and the peg is at the bottom "
      "of the hole; 3: the plan ended without that; 1: the timeout or Ctrl-C came first, or the mesh "
      "could not be joined; 2: a usage error.");

  auto* dep = app.add_subcommand("deploy",
                                 "Check a deployment file; per-host DDS config and systemd units; verify a live mesh");
  dep->require_subcommand(1);
  tools::DeployOptions dep_o;
  auto add_deploy = [&](const char* name, const char* what, bool with_host) {
    auto* c = dep->add_subcommand(name, what);
    c->add_option("file", dep_o.file, "the deployment file")->required();
    if (with_host) {
      c->add_option("--host", dep_o.host, "the host (default: this machine's hostname)");
      c->add_option("-o,--output", dep_o.output, "write to this file instead of stdout");
    }
    return c;
  };
  auto* dep_check = add_deploy("check", "Validate a deployment file, reporting every problem with its place", false);
  auto* dep_config = add_deploy("config", "Print the Cyclone DDS XML of one host", true);
  auto* dep_systemd = add_deploy(
      "systemd", "Write one host's systemd units: a Type=notify unit per service and a target grouping them", false);
  dep_systemd->add_option("--host", dep_o.host, "the host (default: this machine's hostname)");
  dep_systemd->add_option("--output-dir", dep_o.output_dir,
                          "write the units into this folder (e.g. /etc/systemd/system) and print their paths; "
                          "default: print them all");
  dep_systemd->add_option("--prefix", dep_o.prefix,
                          "the installed tree the units run (default: the one this mitori runs from, else the "
                          "build's install prefix)");
  dep_systemd->add_option("--user", dep_o.user, "run the services as this user")->capture_default_str();
  dep_systemd->add_option("--group", dep_o.group, "and this group (default: the user's name)");
  dep_systemd->footer(
      "Each service runs as `mitori launch` would start it, from PREFIX/bin, its lines in the journal under its "
      "name (journalctl -t NAME). A host without services gets no units. Enable with: systemctl daemon-reload && "
      "systemctl enable --now mitori-DEPLOYMENT.target\n");
  tools::VerifyOptions verify_o;
  auto* dep_verify = dep->add_subcommand(
      "verify", "From this host: every service alive, every topic reaching here with its profiled QoS");
  dep_verify->add_option("file", verify_o.file, "the deployment file")->required();
  dep_verify->add_option("--host", verify_o.host, "the host this runs on (default: hostname); its DDS config is used");
  dep_verify->add_option("--dds-config", verify_o.dds_config, "a Cyclone XML file instead of the host's generated one");
  dep_verify->add_option("--domain", verify_o.domain, "DDS domain instead of the file's")->check(CLI::Range(0, 232));
  dep_verify->add_option("--timeout", verify_o.timeout_s, "seconds for every service to report")->capture_default_str();
  dep_verify->add_option("--listen", verify_o.listen_s, "seconds of samples counted per topic")->capture_default_str();
  dep_verify->add_flag("--json", verify_o.json, "one JSON object");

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
  if (*outcome) return tools::outcome(outcome_o, out, err);
  if (*launch) return tools::run_tool(err, [&] { return tools::run_launch(launch_o); });
  if (*dep_check) return tools::deploy_check(dep_o, out, err);
  if (*dep_config) return tools::deploy_config(dep_o, out, err);
  if (*dep_systemd) return tools::deploy_systemd(dep_o, out, err);
  if (*dep_verify) return tools::deploy_verify(verify_o, out, err);
  if (*bag_info) return tools::bag_info(bag_file, bag_json, out, err);
  if (*bag_cat) return tools::bag_cat(cat_o, out, err);
  if (*bag_recover) {
    std::filesystem::path in = bag_file;
    const std::filesystem::path o =
        recover_out.empty() ? tools::default_recover_output(in) : std::filesystem::path(recover_out);
    return tools::bag_recover(in, o, out, err);
  }
  return 2;
}
