// mitori: the command-line tool. Verbs arrive with their issues; `analyze` is the first.
#include <CLI/CLI.hpp>

#include <iostream>

#include "analyze.hpp"

int main(int argc, char** argv) {
  CLI::App app{"mitori: tools for the mitori DDS mesh", "mitori"};
  app.require_subcommand(1);
  std::string file;
  auto* analyze = app.add_subcommand(
      "analyze", "Motion-DOF analysis of a contact relation (thesis ch. 2), JSON in and out");
  analyze->add_option("file", file, "JSON: {\"contacts\": [{\"type\", \"point\", \"normal\", ...}]}")
      ->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (*analyze) return mitori::tools::analyze(file, std::cout, std::cerr);
  return 2;
}
