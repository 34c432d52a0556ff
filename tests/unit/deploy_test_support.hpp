// What the deployment tests share: a folder to write deployment files and the files they name,
// and parsing that must fail with the problems it returns.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "mitori/deploy/deployment.hpp"
#include "support/scratch_dir.hpp"

namespace mitori::deploy::test {

class DeployFiles {
 public:
  const std::filesystem::path& dir() const { return scratch_.path(); }

  std::filesystem::path write(const std::string& relative, const std::string& text) const {
    const auto path = dir() / relative;
    std::filesystem::create_directories(path.parent_path());
    std::ofstream(path) << text;
    return path;
  }

  // Parses as if the text were the file dir()/name (which need not exist).
  Deployment parse(const std::string& yaml, const std::string& name = "lab.yaml") const {
    return deploy::parse(yaml, dir() / name);
  }

  // Parsing must fail; the problems it reports.
  std::vector<Problem> problems(const std::string& yaml) const {
    try {
      deploy::parse(yaml, dir() / "lab.yaml");
    } catch (const DeploymentError& e) {
      return e.problems();
    }
    ADD_FAILURE() << "expected a DeploymentError for:\n" << yaml;
    return {};
  }

 private:
  testing::ScratchDir scratch_{"deploy"};
};

inline std::string listing(const std::vector<Problem>& problems) {
  std::string text;
  for (const auto& p : problems) text += "  " + p.to_string() + "\n";
  return text;
}

// The one problem at `path`: its line and that its message holds every one of `parts`.
inline void expect_problem(const std::vector<Problem>& problems, const std::string& path, int line,
                           std::initializer_list<std::string> parts) {
  int found = 0;
  for (const auto& p : problems) {
    if (p.path != path) continue;
    ++found;
    EXPECT_EQ(p.line, line) << p.to_string();
    for (const auto& part : parts)
      EXPECT_NE(p.message.find(part), std::string::npos) << "'" << part << "' not in: " << p.to_string();
  }
  EXPECT_EQ(found, 1) << "problems at " << path << " in:\n" << listing(problems);
}

}  // namespace mitori::deploy::test
