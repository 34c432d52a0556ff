// The one place that gives every topic of the mesh its name, type and QoS profile
// (qos/topics.yaml). Code asks for a topic by name; the profile follows from here.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "mitori/qos/profiles.hpp"

namespace mitori::qos {

// What a topic's samples are, which decides what counts as loss on it:
//   stream: published on a clock (frames, cycles, heartbeats): a gap in a writer's header.seq is
//           a lost sample, and a healthy topic always has samples;
//   state:  published when it changes (contact state, task model, plan): the numbers may count
//           something else (the camera frame a state began in), so a gap is not loss; a late
//           reader gets the last value when the profile is latched;
//   event:  published when something happens (a command, a status, a demonstration's start):
//           a gap is loss, and a healthy topic may have had none yet.
enum class TopicKind { kStream, kState, kEvent };
const char* to_string(TopicKind kind);

struct TopicEntry {
  std::string name;       // the DDS topic name
  std::string type_name;  // the IDL type, e.g. "mitori::sensing::DepthFrame"
  std::string profile;    // a profile of the ProfileSet
  TopicKind kind = TopicKind::kStream;
  std::string description;
};

// Whether gaps in a writer's sequence numbers on `topic` are lost samples: yes but for a state
// topic of the catalogue (a topic it does not list keeps the Header's contract: gaps are loss).
bool sequence_gaps_are_loss(const TopicEntry* topic);

class Catalogue {
 public:
  // Loads the topics file and checks every profile exists in `profiles`; throws ConfigError.
  static Catalogue load(const std::filesystem::path& file, const ProfileSet& profiles);
  static Catalogue parse(const std::string& yaml_text, const std::string& source_name, const ProfileSet& profiles);

  // Throws ConfigError naming the topic when it is not in the catalogue.
  const TopicEntry& topic(const std::string& name) const;
  const TopicEntry* find(const std::string& name) const;
  const std::map<std::string, TopicEntry>& topics() const { return topics_; }

 private:
  std::map<std::string, TopicEntry> topics_;
  std::string source_;
};

// Where QoS files are found: $MITORI_QOS_DIR, else <exe>/../share/mitori/qos of an installed
// tree, else the source tree the binary was built from.
std::filesystem::path default_qos_dir();
// The prefix of the installed tree this executable runs from (<prefix>/bin/<exe> beside
// <prefix>/share/mitori, wherever the tree was copied); empty in a build tree.
std::filesystem::path installed_prefix();
// <prefix>/share/mitori/<subdir> of the installed tree this executable runs from, if it holds
// `probe_file`; empty in a build tree.
std::filesystem::path installed_data_dir(const std::string& subdir, const std::string& probe_file);

// The profiles (with an optional override file) and the catalogue of one process.
struct QosConfig {
  ProfileSet profiles;
  Catalogue catalogue;

  static QosConfig load(const std::filesystem::path& qos_dir, const std::filesystem::path& overrides = {});
  static QosConfig load_default(const std::filesystem::path& overrides = {}) {
    return load(default_qos_dir(), overrides);
  }
};

}  // namespace mitori::qos
