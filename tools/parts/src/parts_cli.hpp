// The verbs of mitori-parts without the argument parsing (tested directly): what `catalogue`,
// `make` and `info` do, and the spellings of sections and sizes on the command line
// (millimetres there, metres in the files).
#pragma once

#include <Eigen/Core>

#include <filesystem>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "mitori/parts/catalogue.hpp"

namespace mitori::parts_cli {

// Bad input on the command line or a file in the way: one line to print, exit 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// rect:WxH, square:S, hex:AF (across flats), tri:S (side), ngon:N:AF, l:WXxWYxT; millimetres.
parts::Section parse_section(const std::string& text);
// "AxBxC" millimetres, in metres.
Eigen::Vector3d parse_size_mm(const std::string& text);
// "X,Y" millimetres, in metres.
Eigen::Vector2d parse_point_mm(const std::string& text);

struct PlannedFile {
  std::filesystem::path path;
  std::string text;
};
// The files of pairs written under `dir` (dir/<pair>/peg.off and block.off).
std::vector<PlannedFile> catalogue_files(const std::filesystem::path& dir, const std::vector<std::string>& pairs);

// Compares each file with what is on disk. check: prints each that differs or is missing,
// returns 1 if any does, else 0 and writes nothing. Otherwise writes the new and differing ones
// (creating folders), unchanged ones are left; a differing file without `overwrite` throws
// UsageError before anything is written.
int write_files(const std::vector<PlannedFile>& files, bool overwrite, bool check, std::ostream& out);

// What `info` prints about the pair in `dir` (peg.off, block.off).
std::string pair_info(const std::filesystem::path& dir);

}  // namespace mitori::parts_cli
