// mitori-parts: the part pairs mitori learns with. `catalogue` writes (or checks) the shipped
// pairs of models/, `make` a lab's own pair from a section and a few sizes, `random` pairs
// nobody tuned on (held-out figures), `info` describes a pair's folder. Millimetres and degrees on the command line, metres in the files.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <numbers>

#include "mitori/parts/catalogue.hpp"
#include "mitori/parts/random_pair.hpp"
#include "mitori/version.hpp"
#include "parts_cli.hpp"

namespace {

using namespace mitori;

int catalogue_cmd(const std::string& out, const std::vector<std::string>& pairs, bool overwrite, bool check) {
  if (out.empty()) {
    if (check) throw parts_cli::UsageError("--check needs --out DIR (the folder to compare)");
    for (const auto& f : parts_cli::catalogue_files("", pairs))
      std::printf("would write <DIR>/%s (%zu bytes)\n", f.path.string().c_str(), f.text.size());
    std::printf("pass --out DIR to write them (the shipped ones are the source tree's models/)\n");
    return 0;
  }
  return parts_cli::write_files(parts_cli::catalogue_files(out, pairs), overwrite, check, std::cout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Makes the part pairs mitori learns with (a peg and a block with its hole), as OFF models",
               "mitori-parts"};
  app.set_version_flag("--version", std::string("mitori-parts ") + mitori::kVersionText);
  app.require_subcommand(1);
  app.footer(
      "A pair is a folder with peg.off and block.off (OFF meshes in m, the frames of models/README.md),\n"
      "what every program's --parts takes. Each subcommand prints its own help.\n"
      "\n"
      "Examples:\n"
      "  mitori-parts catalogue --out models --check\n"
      "  mitori-parts make --section rect:40x25 --length 90 --block 110x100x60 --clearance 0.1 --out "
      "our_parts/bracket\n"
      "  mitori-parts info our_parts/bracket\n"
      "  mitori-parts random --seed 1001 --count 10 --out /tmp/heldout\n"
      "\n"
      "Exit status: 0 done; 1 files differ (catalogue --check) or a problem the message names; 2 a usage\n"
      "error.");

  auto* cat = app.add_subcommand("catalogue", "Write or check the catalogue's pairs (DIR/<pair>/peg.off, block.off)");
  std::string cat_out;
  std::vector<std::string> cat_pairs;
  bool cat_overwrite = false, cat_check = false;
  cat->add_option("--out", cat_out, "folder to write into (without it: list what would be written)");
  cat->add_option("--pair", cat_pairs, "only this pair (repeatable; default: every pair)");
  cat->add_flag("--overwrite", cat_overwrite, "replace files that differ from what the catalogue makes");
  cat->add_flag("--check", cat_check, "write nothing; exit 1 naming every file in --out that differs or is missing");

  auto* make = app.add_subcommand("make", "Make a lab's own pair: DIR/peg.off and DIR/block.off");
  std::string section_text, block_text = "100x100x60", centre_text = "0,0", make_out, name;
  double length_mm = 80, clearance_mm = 0, yaw_deg = 0, depth_mm = 40, chamfer_mm = 0;
  bool through = false, make_overwrite = false;
  make->add_option("--section", section_text,
                   "the peg's section in mm: rect:WxH, square:S, hex:AF (across flats), tri:SIDE, ngon:N:AF, "
                   "l:WXxWYxT (legs along +x and +y, T thick)")
      ->required();
  make->add_option("--length", length_mm, "the peg's length, mm")->capture_default_str();
  make->add_option("--block", block_text, "the block's size XxYxHEIGHT, mm")->capture_default_str();
  make->add_option("--clearance", clearance_mm, "gap between peg and hole wall, mm")->capture_default_str();
  make->add_option("--hole-centre", centre_text, "where the section's origin sits on the top face, X,Y mm")
      ->capture_default_str();
  make->add_option("--hole-yaw", yaw_deg, "the hole turned about z, degrees counter-clockwise from above")
      ->capture_default_str();
  auto* depth =
      make->add_option("--depth", depth_mm, "depth of a blind hole from the top face, mm")->capture_default_str();
  make->add_flag("--through", through, "a through hole (runs the block's height)")->excludes(depth);
  make->add_option("--chamfer", chamfer_mm, "45-degree chamfer at the hole's mouth, its depth in mm")
      ->capture_default_str();
  make->add_option("--out", make_out, "the pair's folder, DIR (created)")->required();
  make->add_option("--name", name, "the pair's name in the files (default: the folder's name)");
  make->add_flag("--overwrite", make_overwrite, "replace files that differ (refused without it)");

  auto* random = app.add_subcommand(
      "random", "Pairs drawn at random (parts nobody tuned on, for held-out figures): DIR/random-<seed>/");
  uint64_t random_seed = 1001;
  int random_count = 1;
  std::string random_out;
  random->add_option("--seed", random_seed, "seed of the first pair; the others follow")->capture_default_str();
  random->add_option("--count", random_count, "how many pairs")->capture_default_str()->check(CLI::Range(1, 10000));
  random->add_option("--out", random_out, "DIR: the folder to write the pairs' folders into (created)")->required();

  auto* info = app.add_subcommand("info", "Describe a pair: sizes, the hole's depth, volumes, symmetries");
  std::string info_dir;
  info->add_option("DIR", info_dir, "a pair's folder (peg.off and block.off)")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "mitori-parts: %s (see mitori-parts --help)\n", e.what());
    return 2;
  }

  try {
    if (*cat) return catalogue_cmd(cat_out, cat_pairs, cat_overwrite, cat_check);
    if (*random) {
      std::vector<parts_cli::PlannedFile> files;
      for (int i = 0; i < random_count; ++i) {
        const auto pair = parts::random_pair(random_seed + static_cast<uint64_t>(i));
        const auto text = parts::pair_files(
            pair, "mitori-parts random --seed " + std::to_string(random_seed + static_cast<uint64_t>(i)));
        const std::filesystem::path dir = std::filesystem::path(random_out) / pair.name;
        files.push_back({dir / "peg.off", text.peg_off});
        files.push_back({dir / "block.off", text.block_off});
        std::printf("%s: %s\n", pair.name.c_str(), pair.description.c_str());
      }
      return parts_cli::write_files(files, false, false, std::cout);
    }
    if (*info) {
      std::cout << parts_cli::pair_info(info_dir);
      return 0;
    }
    // make
    constexpr double kMm = 0.001;
    parts::PairSpec pair;
    pair.section = parts_cli::parse_section(section_text);
    pair.name = name.empty() ? std::filesystem::path(make_out).lexically_normal().filename().string() : name;
    if (pair.name.empty() || pair.name == ".") pair.name = "pair";
    pair.description = "A lab's own pair.";
    pair.peg_length_m = length_mm * kMm;
    pair.block.size_m = parts_cli::parse_size_mm(block_text);
    auto& hole = pair.block.hole;
    hole.section = pair.section;
    hole.clearance_m = clearance_mm * kMm;
    hole.centre_m = parts_cli::parse_point_mm(centre_text);
    hole.yaw_rad = yaw_deg * std::numbers::pi / 180;
    hole.depth_m = depth_mm * kMm;
    hole.through = through;
    hole.chamfer_m = chamfer_mm * kMm;
    std::string generator = "mitori-parts make";
    for (int i = 2; i < argc; ++i) generator += std::string(" ") + argv[i];
    const auto files = parts::pair_files(pair, generator);
    const std::filesystem::path dir(make_out);
    const int rc = parts_cli::write_files({{dir / "peg.off", files.peg_off}, {dir / "block.off", files.block_off}},
                                          make_overwrite, false, std::cout);
    const double strip = parts::put_down_strip_m(pair.block), need = parts::peg_width_m(pair.section) + 0.005;
    if (strip < need)
      std::printf(
          "note: the top face beside the hole (+x side) is %.1f mm wide, less than the peg's width + 5 mm "
          "(%.1f mm): a demonstrator cannot put the peg down there\n",
          strip / kMm, need / kMm);
    return rc;
  } catch (const std::exception& e) {
    // Usage errors, bad specs (std::invalid_argument naming the field), unreadable models.
    std::fprintf(stderr, "mitori-parts: %s\n", e.what());
  }
  return 2;
}
