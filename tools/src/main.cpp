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
  app.footer(
      "Each subcommand prints its own help when given --help as well. The live ones (topics, info, echo,\n"
      "hz, bw, pub, record, play, outcome) join the DDS domain $MITORI_DOMAIN (else 0) with the Cyclone\n"
      "config $CYCLONEDDS_URI unless told otherwise; bag, analyze and deploy check/config/systemd need no\n"
      "mesh.\n"
      "\n"
      "Examples:\n"
      "  mitori topics\n"
      "  mitori echo object_poses\n"
      "  mitori hz depth_frames\n"
      "  mitori bag info run.mcap\n"
      "  mitori launch deploy/observation.yaml\n"
      "\n"
      "Exit status (unless a subcommand's help says more): 0 done, or stopped by Ctrl-C; 1 a problem the\n"
      "message names (no such topic, a bad file, a type that cannot be discovered); 2 a usage error.");

  std::string analyze_file;
  auto* analyze =
      app.add_subcommand("analyze", "Motion-DOF analysis of a contact relation (thesis ch. 2), JSON in and out");
  analyze
      ->add_option("file", analyze_file,
                   "the input JSON file: {\"contacts\": [{\"type\", \"point\", \"normal\", ...}]}, a sequence\n"
                   "{\"states\": [...], \"models\": ...}, or {\"models\", \"poses\"} to detect the contacts first")
      ->required();
  analyze->footer(
      "Reads one contact relation (its contacts, a sequence of states, or two OFF models and their poses,\n"
      "from which the contacts are detected within tolerance_m, default 1e-4 m) and prints its motion-DOF\n"
      "analysis as JSON on stdout. Model paths are relative to the input file; lengths are in m. No mesh is\n"
      "needed. README.md (\"mitori analyze\") describes every field.\n"
      "\n"
      "Examples:\n"
      "  mitori analyze relation.json\n"
      "  mitori analyze demonstration.json | jq '.transitions'\n"
      "\n"
      "Exit status: 0 analysed; 1 the file cannot be read or is bad (the message names the JSON path of the\n"
      "field at fault); 2 a usage error.");

  tools::TopicsOptions topics_o;
  auto* topics = app.add_subcommand("topics", "List the live topics' names, one a line");
  tools::add_live_options(*topics, topics_o.live);
  topics->get_option("--wait")->description("not used by topics: discovery lasts --settle instead, s");
  topics->add_option("--settle", topics_o.settle_s, "how long to discover the domain before listing, s")
      ->capture_default_str();
  topics->add_flag("--json", topics_o.json, "a JSON array: each topic's types, writer/reader counts and processes");
  topics->add_flag("-t,--show-types", topics_o.types, "each name with its type");
  topics->add_flag("-v,--verbose", topics_o.verbose,
                   "types, writer/reader counts, the processes publishing and subscribing, the participants");
  topics->footer(
      "Discovers the domain for --settle seconds and lists every topic that has a writer or a reader\n"
      "(DDS built-in topics left out), sorted, one name a line for scripts and completion.\n"
      "\n"
      "Examples:\n"
      "  mitori topics\n"
      "  mitori topics -t\n"
      "  mitori topics -v --domain 7\n"
      "  mitori topics --json | jq '.[].topic'\n"
      "\n"
      "Exit status: 0 listed (also when the domain has no topics: that is said on stderr); 1 the domain\n"
      "cannot be joined; 2 a usage error.");

  tools::InfoOptions info_o;
  auto* info = app.add_subcommand("info", "Writers and readers of a topic, their QoS, and incompatible pairs");
  tools::add_live_options(*info, info_o.live);
  info->get_option("--wait")->description("not used by info: discovery lasts --settle instead, s");
  info->add_option("topic", info_o.topic, "the topic's name (mitori topics lists them)")->required();
  info->add_option("--settle", info_o.settle_s, "how long to discover the domain first, s")->capture_default_str();
  info->footer(
      "Discovers the domain for --settle seconds, then prints each writer and reader of TOPIC: its process\n"
      "(host/process(pid)), type, partitions and QoS, and a WARNING for every writer/reader pair that will\n"
      "not communicate: a different type, no common partition, or an incompatible QoS policy, saying what\n"
      "each side has.\n"
      "\n"
      "Examples:\n"
      "  mitori info depth_frames\n"
      "  mitori info skill_status --settle 3\n"
      "\n"
      "Exit status: 0 printed (incompatible pairs are warnings); 1 no writer or reader on TOPIC, or the\n"
      "domain cannot be joined; 2 a usage error.");

  tools::EchoOptions echo_o;
  bool echo_once = false;
  auto* echo = app.add_subcommand("echo", "Print a topic's samples as JSON lines (type discovered from the network)");
  tools::add_live_options(*echo, echo_o.live);
  echo->get_option("--wait")->description(
      "how long to wait for the topic's first writer (and its type: at least 1 s), s");
  echo->add_option("topic", echo_o.topic, "the topic's name (mitori topics lists them)")->required();
  echo->add_flag("--once", echo_once, "print one sample and exit (as -n 1)");
  echo->add_option("-n,--count", echo_o.count, "exit after N samples (0: until Ctrl-C)")->capture_default_str();
  echo->add_option("--field", echo_o.field,
                   "print only this member (a.b, a.3.b, a[3].b); a name the type lacks exits 1 naming those it has");
  echo->add_flag("--full", echo_o.full, "print large arrays in full instead of summarised");
  echo->add_option("--summary-threshold", echo_o.summary_threshold,
                   "arrays longer than this many elements are summarised, unless --full is given")
      ->capture_default_str();
  echo->add_flag("-i,--info", echo_o.with_info, "wrap each sample with its source timestamp and size");
  echo->add_flag("--show-type", echo_o.show_type, "print the discovered type as OMG IDL first");
  echo->footer(
      "Waits for a writer of TOPIC, fetches its type from the network (XTypes type lookup: nothing is built\n"
      "in), and prints every sample as one JSON line on stdout, from any writer, with a reader whose QoS\n"
      "matches what all the writers offer (a QoS it had to give up is noted on stderr).\n"
      "\n"
      "Examples:\n"
      "  mitori echo object_poses\n"
      "  mitori echo arm_state --once\n"
      "  mitori echo object_poses --field world_T_object.position_m -n 10\n"
      "  mitori echo depth_frames -i --show-type -n 1\n"
      "\n"
      "Exit status: 0 the samples asked for were printed, or Ctrl-C; 1 no writer within --wait, a type that\n"
      "cannot be discovered, a bad --field, or samples that were all rejected; 2 a usage error.");

  tools::RateOptions hz_o, bw_o;
  auto add_rate = [&](const char* name, const char* what, tools::RateOptions& o) {
    auto* c = app.add_subcommand(name, what);
    tools::add_live_options(*c, o.live);
    c->get_option("--wait")->description("how long to wait for the topic's first writer, s");
    c->add_option("topic", o.topic, "the topic's name (mitori topics lists them)")->required();
    c->add_option("-w,--window", o.window, "the statistics are over the last N samples")->capture_default_str();
    c->add_option("--report", o.report_s, "time between reports, s")->capture_default_str();
    c->add_option("--duration", o.duration_s, "stop after this long (0: at Ctrl-C), s")->capture_default_str();
    c->add_flag("--reception-time", o.reception_time, "time samples when received, not by their source timestamp");
    c->add_flag("--json", o.json, "one JSON object per report instead of text");
    return c;
  };
  auto* hz = add_rate("hz", "Rate and period spread of a topic", hz_o);
  hz->footer(
      "Counts the raw samples of TOPIC (nothing is decoded; a keep-all reader, so bursts are counted) and\n"
      "prints every --report seconds the rate (Hz) and the period's min/max/mean/std (s) over the last\n"
      "--window samples, timed by their source timestamps, with the total seen and the samples lost (DDS\n"
      "statuses and, on a stream, gaps in the writers' sequence numbers).\n"
      "\n"
      "Examples:\n"
      "  mitori hz depth_frames\n"
      "  mitori hz arm_state -w 1000 --duration 10 --json\n"
      "\n"
      "Exit status: 0 at --duration or Ctrl-C; 1 no writer within the --wait time; 2 a usage error.");
  auto* bw = add_rate("bw", "Bandwidth and sample sizes of a topic", bw_o);
  bw->footer(
      "Counts the raw samples of TOPIC (nothing is decoded; a keep-all reader, so large frames are counted)\n"
      "and prints every --report seconds the bandwidth (bytes/s) and the sample size mean/min/max (bytes)\n"
      "over the last --window samples.\n"
      "\n"
      "Examples:\n"
      "  mitori bw depth_frames\n"
      "  mitori bw depth_frames --report 5 --json\n"
      "\n"
      "Exit status: 0 at --duration or Ctrl-C; 1 no writer within the --wait time; 2 a usage error.");

  tools::PubOptions pub_o;
  auto* pub = app.add_subcommand("pub", "Publish JSON samples on one of the mesh's topics");
  tools::add_live_options(*pub, pub_o.live);
  pub->get_option("--wait")->description("not used by pub: --wait-matched waits for a reader instead, s");
  pub->add_option("topic", pub_o.topic, "one of the mesh's topics (qos/topics.yaml)")->required();
  pub->add_option("json", pub_o.json, "the sample as JSON; members left out are zero or empty")->required();
  pub->add_option("-r,--rate", pub_o.rate_hz, "samples per second (0: as fast as the QoS allows), Hz")
      ->capture_default_str();
  pub->add_option("-c,--count", pub_o.count, "samples to publish (0: until Ctrl-C)")->capture_default_str();
  pub->add_option("--wait-matched", pub_o.wait_matched_s,
                  "how long to wait for a reader before the first sample (then publish anyway), s")
      ->capture_default_str();
  pub->add_flag("-q,--quiet", pub_o.quiet, "no progress output");
  pub->footer(
      "Publishes samples of one of the mesh's own topics with its catalogue type and QoS profile. The JSON\n"
      "names members as the IDL does, enumerators by name; a header or stamp's seq and stamp_ns are filled\n"
      "in (seq from 1, the time now) unless the JSON sets them.\n"
      "\n"
      "Examples:\n"
      "  mitori pub play_control '{\"player\": \"mitori-play\", \"command\": \"PLAYBACK_PAUSE\"}'\n"
      "  mitori pub object_poses '{\"object_id\": \"peg\", \"role\": \"ROLE_GRASPED\"}' -c 10 -r 50\n"
      "\n"
      "Exit status: 0 published; 1 not a topic of the mesh, or JSON that is not valid or does not fit the\n"
      "type; 2 a usage error.");

  tools::RecordOptions rec_o;
  std::string rec_compression = "zstd";
  auto* rec = app.add_subcommand("record",
                                 "Record live topics (raw CDR) into MCAP; catalogue topics from their writers' first "
                                 "sample, others from discovery; a message's log time is when it was received");
  tools::add_live_options(*rec, rec_o.live);
  rec->get_option("--wait")->description(
      "how long each named topic's writers may take to appear before giving up (0: wait for ever), s");
  rec->add_option("topics", rec_o.topics, "topics to record, besides those --regex or --all select");
  rec->add_option("-o,--output", rec_o.output, "the .mcap file to write")->required();
  rec->add_option("-e,--regex", rec_o.regex, "also record the topics matching this regular expression");
  rec->add_flag("-a,--all", rec_o.all, "record every topic (built-in DDS topics excepted)");
  rec->add_option("-x,--exclude", rec_o.exclude, "do not record topics matching this regular expression");
  rec->add_option("--compression", rec_compression, "chunk compression: none, zstd or lz4")
      ->capture_default_str()
      ->check(CLI::IsMember({"none", "zstd", "lz4"}));
  rec->add_option("--compression-level", rec_o.compression_level, "the codec's level")->capture_default_str();
  rec->add_option("--chunk-size", rec_o.chunk_size,
                  "chunk size, bytes (uncompressed, a sample of 64 KiB or more is written at once and ends its chunk)")
      ->capture_default_str();
  rec->add_option("--split-size", rec_o.split_size,
                  "start a new file (FILE_0000.mcap, FILE_0001.mcap, ...) after this size (0: never), bytes")
      ->capture_default_str();
  rec->add_option("--split-duration", rec_o.split_duration_s, "start a new file after this long (0: never), s")
      ->capture_default_str();
  rec->add_option("--duration", rec_o.duration_s, "stop after this long (0: at Ctrl-C), s")->capture_default_str();
  rec->add_option("--flush", rec_o.flush_s, "close a chunk at least this often (what kill -9 can lose), s")
      ->capture_default_str();
  rec->add_flag("--fail-on-loss", rec_o.fail_on_loss, "exit 3 if any sample was lost");
  rec->add_flag("-q,--quiet", rec_o.quiet, "no status line");
  rec->add_flag("--overwrite", rec_o.overwrite,
                "replace an existing output file (split with --split-size or --split-duration, its numbered parts);\n"
                "refused without it");
  rec->footer(
      "Records the raw CDR samples of the selected topics into a standard MCAP file (chunked, indexed, each\n"
      "channel with its OMG IDL schema and the writer's QoS) until --duration or Ctrl-C. Topics of the\n"
      "catalogue (qos/topics.yaml) are read from their writers' first sample; others are found by discovery.\n"
      "Loss (DDS statuses and sequence gaps) is shown every second and stored in the file (mitori bag info).\n"
      "An interrupted file is repaired by mitori bag recover.\n"
      "\n"
      "Examples:\n"
      "  mitori record -o run.mcap --all\n"
      "  mitori record -o poses.mcap object_poses contact_state --duration 60\n"
      "  mitori record -o run.mcap --all -x 'depth_frames' --fail-on-loss\n"
      "  mitori record -o run.mcap -e '^(arm|hand)_' --split-duration 300 --compression lz4\n"
      "\n"
      "Exit status: 0 recorded; 1 an error (the file so far stays readable or recoverable), an existing output\n"
      "without --overwrite, a named topic without a writer within --wait, or nothing recorded; 3 with\n"
      "--fail-on-loss, samples were lost; 2 a usage error.");

  tools::PlayOptions play_o;
  bool no_keyboard = false;
  auto* play = app.add_subcommand("play", "Replay an MCAP recording with its QoS and timing");
  tools::add_live_options(*play, play_o.live);
  play->get_option("--wait")->description(
      "how long --wait-subscribers and --lockstep wait for the readers (then play anyway), s");
  play->add_option("file", play_o.file, "the .mcap file (a recording of mitori record)")
      ->required()
      ->check(CLI::ExistingFile);
  play->add_option("-r,--rate", play_o.rate, "playback speed factor (2: twice as fast)")->capture_default_str();
  play->add_flag("-l,--loop", play_o.loop, "play again and again");
  play->add_option("--start-offset", play_o.start_offset_s, "skip the first part of the recording, s")
      ->capture_default_str();
  play->add_option("--topics", play_o.topics, "play only these topics (default: all)");
  play->add_option("--remap", play_o.remaps, "topic renames, FROM:=TO");
  play->add_flag("-p,--start-paused", play_o.start_paused, "start paused: wait for resume (space or play_control)");
  play->add_option("--name", play_o.name, "this player's name on the play_control topic")->capture_default_str();
  play->add_option("--lockstep", play_o.lockstep,
                   "subscriber names that must acknowledge (play_ack) each sample before the next is sent");
  play->add_option("--wait-subscribers", play_o.wait_subscribers,
                   "first wait for N readers on every topic, up to --wait seconds (0: do not wait)")
      ->capture_default_str();
  play->add_option("--settle", play_o.settle_s,
                   "then wait this long for the readers to match the writers too, s (with --wait-subscribers or\n"
                   "--lockstep only)")
      ->capture_default_str();
  play->add_flag("--keep-timestamps", play_o.keep_timestamps,
                 "publish with the recorded source timestamps instead of now");
  play->add_flag("--no-keyboard", no_keyboard, "ignore the terminal (no space/s/q keys)");
  play->add_flag("-q,--quiet", play_o.quiet, "no progress output");
  play->footer(
      "Publishes the recorded samples again, each topic's writer recreated with its recorded QoS,\n"
      "partitions and type, at the recorded receive-time spacing scaled by --rate (2: twice as fast).\n"
      "On a terminal, space pauses and resumes, s steps one sample, q quits; the play_control topic does\n"
      "the same from another process (PAUSE, RESUME, TOGGLE, STEP, STOP to the player named by --name,\n"
      "or with no name to every player).\n"
      "\n"
      "Examples:\n"
      "  mitori play run.mcap\n"
      "  mitori play run.mcap -r 0.5 --topics object_poses contact_state\n"
      "  mitori play run.mcap --remap object_poses:=object_poses_replayed --loop\n"
      "  mitori play run.mcap --wait-subscribers 1 --lockstep recogniser --no-keyboard\n"
      "\n"
      "Exit status: 0 played to the end, or stopped (q, STOP, Ctrl-C); 1 a file that cannot be read or\n"
      "replayed; 2 a usage error.");

  auto* bag = app.add_subcommand("bag", "Inspect, decode and repair MCAP files (no mesh needed)");
  bag->require_subcommand(1);
  bag->footer(
      "Each works on a file alone: no mesh, and no mitori types (the file's own schemas are used).\n"
      "\n"
      "Examples:\n"
      "  mitori bag info run.mcap\n"
      "  mitori bag cat run.mcap | head\n"
      "  mitori bag recover run.mcap");
  std::string bag_file;
  bool bag_json = false;
  auto* bag_info = bag->add_subcommand("info", "Topics, types, counts, duration, size, compression, loss");
  bag_info->add_option("file", bag_file, "the .mcap file")->required();
  bag_info->add_flag("--json", bag_json, "one JSON object instead of text");
  bag_info->footer(
      "Prints the file's header, whether it is indexed, its duration, size, message and chunk counts, the\n"
      "compression of each codec with its ratio, one row per channel (topic, type, messages, its rate over\n"
      "its own active span, and the loss mitori record counted) and every metadata record.\n"
      "\n"
      "Examples:\n"
      "  mitori bag info run.mcap\n"
      "  mitori bag info run.mcap --json | jq '.channels'\n"
      "\n"
      "Exit status: 0 a complete file; 1 a damaged file or one without its summary (try mitori bag\n"
      "recover); 2 a usage error.");
  tools::BagCatOptions cat_o;
  bool cat_json = true;
  auto* bag_cat = bag->add_subcommand("cat", "Decode every sample from the file's own schemas, as JSON lines");
  bag_cat->add_option("file", cat_o.file, "the .mcap file")->required();
  bag_cat->add_option("--topics", cat_o.topics, "only these topics (default: all)");
  bag_cat->add_flag("--json", cat_json, "JSON lines (the only format; accepted for clarity)");
  bag_cat->add_flag("--full", cat_o.full, "large arrays in full instead of summarised (longer than 64 elements)");
  bag_cat->add_option("--field", cat_o.field, "only this member of each sample (a.b, a.3.b, a[3].b)");
  bag_cat->add_option("-n,--count", cat_o.limit, "stop after N messages (0: every message)")->capture_default_str();
  bag_cat->footer(
      "Decodes every message with its channel's own omgidl schema and prints one JSON line each: topic,\n"
      "sequence, log_time and publish_time (ns) and data (for a channel that cannot be decoded: its size\n"
      "in bytes).\n"
      "\n"
      "Examples:\n"
      "  mitori bag cat run.mcap --topics object_poses -n 10\n"
      "  mitori bag cat run.mcap --topics arm_state --field joint_position_rad | head\n"
      "\n"
      "Exit status: 0 printed; 1 a file that cannot be read, a topic not in it, or messages that did not\n"
      "decode; 2 a usage error.");
  std::string recover_out;
  auto* bag_recover = bag->add_subcommand("recover", "Rebuild a file whose summary was never written");
  bag_recover->add_option("file", bag_file, "the damaged .mcap file (left as it is)")->required();
  bag_recover->add_option("-o,--output", recover_out, "the repaired file (default: FILE.recovered.mcap)");
  bag_recover->footer(
      "Writes a fully indexed copy of every complete chunk of a recording that was never closed (kill -9, a\n"
      "power cut, a full disk); what follows the last complete chunk is dropped and said. A complete file is\n"
      "copied as it is.\n"
      "\n"
      "Examples:\n"
      "  mitori bag recover run.mcap\n"
      "  mitori bag recover run.mcap -o run-fixed.mcap && mitori bag info run-fixed.mcap\n"
      "\n"
      "Exit status: 0 recovered or copied; 1 nothing to recover, an output that is the input, or an error;\n"
      "2 a usage error.");

  tools::LaunchOptions launch_o;
  auto* launch = app.add_subcommand("launch", "Start and supervise this host's services of a deployment file");
  launch->add_option("file", launch_o.file, "the deployment file (deploy/*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  launch->add_option("--host", launch_o.host, "which host of the file this machine is (default: its hostname)");
  launch->add_option("--log-dir", launch_o.log_dir,
                     "per-service logs, status and DDS config (default: the file's log_dir/HOST, else\n"
                     "$XDG_STATE_HOME or ~/.local/state, then mitori/DEPLOYMENT/HOST)");
  launch->add_option("--bin-dir", launch_o.bin_dir,
                     "where the service programs are (searched first; then $MITORI_BIN_DIR, next to mitori, PATH)");
  launch->add_option("--domain", launch_o.domain, "DDS domain id instead of the file's")->check(CLI::Range(0, 232));
  launch->add_flag("--no-color", launch_o.no_colour, "no colours in the console output (as NO_COLOR=1)");
  launch->add_flag("--dry-run", launch_o.dry_run,
                   "print what would start (any host, on any machine) and why it could not start here; write and "
                   "start nothing");
  launch->add_flag("--status", launch_o.show_status,
                   "print the status table of the launcher running with this log folder, and exit");
  launch->footer(
      "Starts every service the deployment file gives this host, each with the host's generated Cyclone\n"
      "config, its config file and environment, CPU affinity and real-time priority, and supervises them:\n"
      "a service that exits is restarted as its restart policy says, every line of its output is prefixed\n"
      "with its name and kept in its log, and Ctrl-C (or SIGTERM) stops them all. Enter or kill -USR1 PID\n"
      "prints the status table. One launcher per host and log folder.\n"
      "\n"
      "Examples:\n"
      "  mitori launch deploy/observation.yaml --host local\n"
      "  mitori launch deploy/lab.yaml --host arm-controller --dry-run\n"
      "  mitori launch deploy/lab.yaml\n"
      "  mitori launch deploy/lab.yaml --status\n"
      "\n"
      "Exit status: 0 every service ended cleanly or was stopped (also after --dry-run, and --status of a\n"
      "running launcher); 1 a service failed for good, the host cannot run here, another launcher runs it,\n"
      "or --status found no running launcher; 2 a usage error.");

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
  outcome->add_option("--timeout", outcome_o.timeout_s, "time for everything asked (0: no limit), s")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 86400.0));
  outcome
      ->add_option("--settle", outcome_o.settle_s,
                   "time after plan_outcome for the last statuses and placement to arrive, s")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 60.0));
  outcome->footer(
      "Its readers are made before it waits, so it sees every skill_status from then on; task_model,\n"
      "skill_plan, plan_outcome and peg_placement are latched and may be asked for after the fact.\n"
      "\n"
      "Examples:\n"
      "  mitori outcome --timeout 600\n"
      "  mitori outcome --task-model --plan --result --task peg_in_hole\n"
      "\n"
      "Exit 0: everything asked came and, with --result, the plan succeeded and the peg is at the bottom\n"
      "of the hole; 3: the plan ended without that; 1: the timeout or Ctrl-C came first, or the mesh\n"
      "could not be joined; 2: a usage error.");

  auto* dep = app.add_subcommand("deploy",
                                 "Check a deployment file; per-host DDS config and systemd units; verify a live mesh");
  dep->require_subcommand(1);
  dep->footer(
      "A deployment file (deploy/*.yaml, deploy/README.md) says which services run on which lab machine and\n"
      "how the machines reach each other over DDS.\n"
      "\n"
      "Examples:\n"
      "  mitori deploy check deploy/lab.yaml\n"
      "  mitori deploy config deploy/lab.yaml\n"
      "  mitori deploy systemd deploy/lab.yaml\n"
      "  mitori deploy verify deploy/lab.yaml\n"
      "(each on this machine's host of the file; each subcommand's help has more examples)");
  tools::DeployOptions dep_o;
  auto add_deploy = [&](const char* name, const char* what, bool with_host) {
    auto* c = dep->add_subcommand(name, what);
    c->add_option("file", dep_o.file, "the deployment file (deploy/*.yaml)")->required();
    if (with_host) {
      c->add_option("--host", dep_o.host, "the host of the file (default: this machine's hostname)");
      c->add_option("-o,--output", dep_o.output, "write to this file instead of stdout");
    }
    return c;
  };
  auto* dep_check = add_deploy("check", "Validate a deployment file, reporting every problem with its place", false);
  dep_check->footer(
      "Loads the file and checks it as launch would (every problem with its file:line and path), then the\n"
      "topic graph: every topic a service reads has a writer (or is listed in external_topics), control\n"
      "loops share a host or name the clock synchronisation, services agree on their shared files. Prints\n"
      "each host with its services.\n"
      "\n"
      "Examples:\n"
      "  mitori deploy check deploy/lab.yaml\n"
      "\n"
      "Exit status: 0 the file is valid; 1 a problem (each is named); 2 a usage error.");
  auto* dep_config = add_deploy("config", "Print the Cyclone DDS XML of one host", true);
  dep_config->footer(
      "The Cyclone DDS config that launch gives the host's services (its network interface, multicast or\n"
      "the peers to reach); for a machine that only joins the mesh to watch or record, give it to the tools\n"
      "as CYCLONEDDS_URI or with their own DDS config option.\n"
      "\n"
      "Examples:\n"
      "  mitori deploy config deploy/lab.yaml --host laptop -o laptop.xml\n"
      "  CYCLONEDDS_URI=file://$PWD/laptop.xml mitori topics\n"
      "\n"
      "Exit status: 0 written; 1 a bad file or a host it does not have; 2 a usage error.");
  auto* dep_systemd = add_deploy(
      "systemd", "Write one host's systemd units: a Type=notify unit per service and a target grouping them", false);
  dep_systemd->add_option("--host", dep_o.host, "the host of the file (default: this machine's hostname)");
  dep_systemd->add_option("--output-dir", dep_o.output_dir,
                          "write the units into this folder (e.g. /etc/systemd/system) and print their paths; "
                          "default: print them all");
  dep_systemd->add_option("--prefix", dep_o.prefix,
                          "the installed tree the units run (default: the one this mitori runs from, else the "
                          "build's install prefix)");
  dep_systemd->add_option("--user", dep_o.user, "run the services as this user")->capture_default_str();
  dep_systemd->add_option("--group", dep_o.group, "and this group (default: the user's name)");
  dep_systemd->footer(
      "Each service runs as `mitori launch` would start it, from PREFIX/bin, its lines in the journal under\n"
      "its name (SyslogIdentifier=NAME); the target mitori-DEPLOYMENT.target starts them all. A host\n"
      "without services gets no units. Written into a folder, the units are followed by the systemctl\n"
      "command that enables them.\n"
      "\n"
      "Examples:\n"
      "  mitori deploy systemd deploy/lab.yaml --host arm-controller\n"
      "  sudo mitori deploy systemd deploy/lab.yaml --host arm-controller --output-dir /etc/systemd/system\n"
      "\n"
      "Exit status: 0 written (or no units for a host without services); 1 a bad file, a host it does not\n"
      "have, or a unit that cannot be written; 2 a usage error.");
  tools::VerifyOptions verify_o;
  auto* dep_verify = dep->add_subcommand(
      "verify", "From this host: every service alive, every topic reaching here with its profiled QoS");
  dep_verify->add_option("file", verify_o.file, "the deployment file (deploy/*.yaml)")->required();
  dep_verify->add_option(
      "--host", verify_o.host,
      "the host of the file this runs on (default: this machine's hostname); its DDS config is used");
  dep_verify->add_option("--dds-config", verify_o.dds_config,
                         "a Cyclone DDS XML file instead of the host's generated one");
  dep_verify->add_option("--domain", verify_o.domain, "DDS domain id instead of the file's")->check(CLI::Range(0, 232));
  dep_verify->add_option("--timeout", verify_o.timeout_s, "time for every service to report on health, s")
      ->capture_default_str();
  dep_verify->add_option("--listen", verify_o.listen_s, "then, time the samples of each topic are counted, s")
      ->capture_default_str();
  dep_verify->add_flag("--json", verify_o.json, "one JSON object instead of text");
  dep_verify->footer(
      "Joins the mesh as HOST would and checks that every service of the file reports alive (running or\n"
      "degraded) on the health topic from its own participant, and that each topic the services write is\n"
      "written with the QoS of its catalogue profile and, for a stream topic, has samples reaching here\n"
      "within --listen seconds. Prints each service and topic, and a PROBLEM line for each failure.\n"
      "\n"
      "Examples:\n"
      "  mitori deploy verify deploy/lab.yaml --host laptop\n"
      "  mitori deploy verify deploy/observation.yaml --host local --timeout 60 --json\n"
      "\n"
      "Exit status: 0 everything checked out; 1 a problem (a service missing or not alive, a topic missing\n"
      "or with other QoS), a bad file, or the mesh cannot be joined; 2 a usage error.");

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
