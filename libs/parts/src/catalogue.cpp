#include "mitori/parts/catalogue.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "mitori/parts/off.hpp"

namespace mitori::parts {

namespace {

constexpr double kMm = 0.001;

PairSpec spec(std::string name, std::string description, Section section, Eigen::Vector3d block_mm, HoleSpec hole) {
  hole.section = section;
  return {std::move(name), std::move(description), std::move(section), 80 * kMm, {block_mm * kMm, std::move(hole)}};
}

HoleSpec blind(double clearance_mm, Eigen::Vector2d centre_mm = {0, 0}, double yaw_deg = 0, double chamfer_mm = 0) {
  HoleSpec h;
  h.clearance_m = clearance_mm * kMm;
  h.centre_m = centre_mm * kMm;
  h.yaw_rad = yaw_deg * std::numbers::pi / 180;
  h.depth_m = 40 * kMm;
  h.chamfer_m = chamfer_mm * kMm;
  return h;
}

std::vector<PairSpec> make_catalogue() {
  // Holes sit off the block's centre towards -x where the peg is wide, so that the strip on the
  // +x side holds the peg put down beside the hole.
  std::vector<PairSpec> c;
  c.push_back(spec("square_peg",
                   "The pair of the thesis experiment (chapter 6): a square peg in a blind hole, zero clearance.",
                   rectangle(30 * kMm, 30 * kMm), {100, 100, 60}, blind(0)));
  c.push_back(spec("rect_peg", "A rectangular peg: two ways round, so the task model must tell them apart.",
                   rectangle(36 * kMm, 22 * kMm), {120, 100, 60}, blind(0.1, {-12, 0})));
  c.push_back(spec("hex_peg", "A hexagonal peg: twelve alike poses, the nearest must be chosen.",
                   regular_polygon(6, 28 * kMm), {100, 100, 60}, blind(0.05, {-8, 0})));
  c.push_back(spec("tri_peg", "A triangular peg: corners that enter before faces.",
                   regular_polygon(3, 30 * kMm / std::sqrt(3.0)), {100, 100, 60}, blind(0.2, {-5, 0})));
  c.push_back(spec("l_peg", "An L-section peg: a non-convex section with a concave edge along the peg.",
                   l_section(32 * kMm, 32 * kMm, 14 * kMm), {100, 100, 60}, blind(0.1, {-10, 0})));
  HoleSpec through = blind(0.05);
  through.through = true;
  c.push_back(spec("through_hole", "A square peg through a hole: no bottom to stop on.", rectangle(25 * kMm, 25 * kMm),
                   {100, 100, 40}, through));
  c.push_back(spec("offset_turned_hole", "A rectangular peg in a hole off the block's centre and turned by 25 degrees.",
                   rectangle(36 * kMm, 22 * kMm), {120, 100, 60}, blind(0.3, {-12, 8}, 25)));
  c.push_back(spec("chamfered_hole", "A square peg in a hole chamfered at its mouth: the chamfer guides it in.",
                   rectangle(30 * kMm, 30 * kMm), {100, 100, 60}, blind(0.5, {-5, 0}, 0, 2)));
  return c;
}

std::string mm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", m / kMm);
  return buf;
}

// What each face is, for the reader of the file (the thesis files named them by hand).
std::string side_name(const Eigen::Vector3d& n) {
  for (int axis = 0; axis < 2; ++axis)
    if (std::abs(n[axis]) > 1 - 1e-12) return std::string(n[axis] > 0 ? "+" : "-") + "xy"[axis];
  char buf[48];
  std::snprintf(buf, sizeof buf, "normal (%.3f, %.3f)", n.x() == 0 ? 0.0 : n.x(), n.y() == 0 ? 0.0 : n.y());
  return buf;
}

std::vector<std::string> peg_notes(const contact::Polyhedron& peg) {
  std::vector<std::string> out;
  for (const auto& f : peg.faces) {
    if (f.normal.z() < -1 + 1e-12)
      out.push_back("bottom (-z)");
    else if (f.normal.z() > 1 - 1e-12)
      out.push_back("top (+z)");
    else
      out.push_back("side, " + side_name(f.normal));
  }
  return out;
}

std::vector<std::string> block_notes(const contact::Polyhedron& block, const BlockSpec& spec) {
  std::vector<std::string> out;
  for (const auto& f : block.faces) {
    const double z = f.normal.z();
    if (z < -1 + 1e-12)
      out.push_back("bottom (-z)");
    else if (z > 1 - 1e-12)
      out.push_back(f.offset > spec.size_m.z() - 1e-12 ? "top (+z), around the hole" : "hole bottom (+z)");
    else if (std::abs(z) > 1e-12)
      out.push_back("chamfer");
    else if (std::abs(f.offset - spec.size_m.head<2>().cwiseAbs().dot(f.normal.head<2>().cwiseAbs()) / 2) < 1e-12)
      out.push_back(side_name(f.normal) + " side");
    else
      out.push_back("hole wall, facing the axis: " + side_name(f.normal));
  }
  return out;
}

}  // namespace

const std::vector<PairSpec>& catalogue() {
  static const std::vector<PairSpec> pairs = make_catalogue();
  return pairs;
}

const PairSpec& catalogue_pair(const std::string& name) {
  std::string names;
  for (const auto& p : catalogue()) {
    if (p.name == name) return p;
    names += (names.empty() ? "" : ", ") + p.name;
  }
  throw std::invalid_argument("no pair '" + name + "' in the catalogue (" + names + ")");
}

contact::Polyhedron make_peg(const PairSpec& pair) {
  return prism_peg(pair.section, pair.peg_length_m, pair.name + "/peg");
}
contact::Polyhedron make_block(const PairSpec& pair) { return holed_block(pair.block, pair.name + "/block"); }

double put_down_strip_m(const BlockSpec& block) {
  const auto mouth = placed(offset(block.hole.section, block.hole.clearance_m + block.hole.chamfer_m),
                            block.hole.yaw_rad, block.hole.centre_m);
  double max_x = -1e9;
  for (const auto& p : mouth) max_x = std::max(max_x, p.x());
  return block.size_m.x() / 2 - max_x;
}

double peg_width_m(const Section& section) { return extent(section).maxCoeff(); }

PairFiles pair_files(const PairSpec& pair, const std::string& generator) {
  const auto& b = pair.block;
  const auto& h = b.hole;
  const std::string generated = "generated by " + generator + "; do not edit by hand.";
  const std::vector<std::string> peg_lines{
      pair.name + ": the peg (the grasped part)",
      "  " + pair.description,
      "  section: " + pair.section.label + ", length " + mm(pair.peg_length_m) + " mm; in metres.",
      "  Origin at the section's area centroid on the bottom face, z along the peg's axis.",
      "  Fits block.off's hole with " + mm(h.clearance_m) + " mm clearance (every wall that far from the peg).",
      generated};
  char place[160];
  std::snprintf(place, sizeof place, "centred at (%s, %s) mm, turned %g deg", mm(h.centre_m.x()).c_str(),
                mm(h.centre_m.y()).c_str(), h.yaw_rad * 180 / std::numbers::pi);
  const std::string kind = h.through ? "a through hole" : "blind, " + mm(h.depth_m) + " mm deep";
  const std::vector<std::string> block_lines{
      pair.name + ": the block (the part with the hole)",
      "  " + pair.description,
      "  block " + mm(b.size_m.x()) + " x " + mm(b.size_m.y()) + " x " + mm(b.size_m.z()) +
          " mm; origin at the centre of its bottom face, z up; in metres.",
      "  hole: the peg's section (" + pair.section.label + ") grown by " + mm(h.clearance_m) + " mm clearance,",
      "    " + kind + ", " + place +
          (h.chamfer_m > 0 ? ", 45-degree chamfer " + mm(h.chamfer_m) + " mm at the mouth" : "") + ".",
      "  Faces with a hole or not convex (the top face around the hole, ...) are split into convex",
      "  pieces; their shared edges are flat and take no part in contacts.",
      generated};
  const auto peg = make_peg(pair);
  const auto block = make_block(pair);
  return {to_off(peg, peg_lines, peg_notes(peg)), to_off(block, block_lines, block_notes(block, b))};
}

}  // namespace mitori::parts
