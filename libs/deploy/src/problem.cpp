#include <string>
#include <utility>
#include <vector>

#include "mitori/deploy/deployment.hpp"

namespace mitori::deploy {

std::string Problem::to_string() const {
  std::string text = file;
  if (line > 0) text += ":" + std::to_string(line);
  if (!path.empty()) text += ": " + path;
  return text + ": " + message;
}

namespace {

std::string one_per_line(const std::vector<Problem>& problems) {
  std::string text;
  for (const auto& problem : problems) text += (text.empty() ? "" : "\n") + problem.to_string();
  return text;
}

}  // namespace

DeploymentError::DeploymentError(std::vector<Problem> problems)
    : std::runtime_error(one_per_line(problems)), problems_(std::move(problems)) {}

// The spelling of the deployment file, so messages and logs quote what the user wrote.
const char* to_string(RestartPolicy policy) {
  switch (policy) {
    case RestartPolicy::never: return "never";
    case RestartPolicy::on_failure: return "on-failure";
    case RestartPolicy::always: return "always";
  }
  return "?";
}

}  // namespace mitori::deploy
