#include "parts_cli.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <ostream>
#include <sstream>

#include "mitori/contact/solid.hpp"
#include "mitori/parts/pair_geometry.hpp"

namespace mitori::parts_cli {

namespace fs = std::filesystem;

namespace {

constexpr double kMm = 0.001;

// Numbers separated by `sep`, each a finite decimal; `count` of them.
std::vector<double> numbers(const std::string& text, char sep, size_t count, const std::string& what) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, sep)) {
    size_t used = 0;
    double v = std::numeric_limits<double>::quiet_NaN();
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size() || !std::isfinite(v))
      throw UsageError(what + " '" + text + "': '" + item + "' is not a number");
    out.push_back(v);
  }
  if (!text.empty() && text.back() == sep) out.push_back(std::numeric_limits<double>::quiet_NaN());
  if (out.size() != count)
    throw UsageError(what + " '" + text + "': expected " + std::to_string(count) + " numbers separated by '" + sep +
                     "'");
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string mm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", m / kMm);
  return buf;
}

double face_area(const contact::Polyhedron& m, const contact::Face& f) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < f.vertices.size(); ++i)
    n += m.vertices[static_cast<size_t>(f.vertices[i])].cross(
        m.vertices[static_cast<size_t>(f.vertices[(i + 1) % f.vertices.size()])]);
  return n.norm() / 2;
}

}  // namespace

parts::Section parse_section(const std::string& text) {
  const auto colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : text.substr(colon + 1);
  const std::string what = "--section " + kind + ":";
  try {
    if (kind == "rect") {
      const auto v = numbers(rest, 'x', 2, what);
      return parts::rectangle(v[0] * kMm, v[1] * kMm);
    }
    if (kind == "square") {
      const auto v = numbers(rest, 'x', 1, what);
      return parts::rectangle(v[0] * kMm, v[0] * kMm);
    }
    if (kind == "hex") return parts::regular_polygon(6, numbers(rest, 'x', 1, what)[0] * kMm);
    if (kind == "tri") return parts::regular_polygon(3, numbers(rest, 'x', 1, what)[0] * kMm / std::sqrt(3.0));
    if (kind == "ngon") {
      const auto v = numbers(rest, ':', 2, what);
      if (v[0] != std::floor(v[0]) || v[0] < 3 || v[0] > 1000)
        throw UsageError("--section '" + text + "': the number of sides must be a whole number from 3");
      return parts::regular_polygon(static_cast<int>(v[0]), v[1] * kMm);
    }
    if (kind == "l") {
      const auto v = numbers(rest, 'x', 3, what);
      return parts::l_section(v[0] * kMm, v[1] * kMm, v[2] * kMm);
    }
  } catch (const std::invalid_argument& e) {
    throw UsageError("--section '" + text + "': " + e.what());
  }
  throw UsageError("--section '" + text +
                   "': expected rect:WxH, square:S, hex:AF, tri:SIDE, ngon:N:AF or l:WXxWYxT (millimetres)");
}

Eigen::Vector3d parse_size_mm(const std::string& text) {
  const auto v = numbers(text, 'x', 3, "--block");
  return Eigen::Vector3d(v[0], v[1], v[2]) * kMm;
}

Eigen::Vector2d parse_point_mm(const std::string& text) {
  const auto v = numbers(text, ',', 2, "--hole-centre");
  return Eigen::Vector2d(v[0], v[1]) * kMm;
}

std::vector<PlannedFile> catalogue_files(const fs::path& dir, const std::vector<std::string>& pairs) {
  std::vector<PlannedFile> out;
  for (const auto& p : parts::catalogue()) {
    if (!pairs.empty() && std::find(pairs.begin(), pairs.end(), p.name) == pairs.end()) continue;
    auto files = parts::pair_files(p);
    out.push_back({dir / p.name / "peg.off", std::move(files.peg_off)});
    out.push_back({dir / p.name / "block.off", std::move(files.block_off)});
  }
  for (const auto& name : pairs) try {
      parts::catalogue_pair(name);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--pair: ") + e.what());
    }
  return out;
}

int write_files(const std::vector<PlannedFile>& files, bool overwrite, bool check, std::ostream& out) {
  enum class State { kNew, kSame, kDiffers };
  std::vector<State> states;
  for (const auto& f : files) {
    if (!fs::exists(f.path))
      states.push_back(State::kNew);
    else
      states.push_back(slurp(f.path) == f.text ? State::kSame : State::kDiffers);
  }
  if (check) {
    int bad = 0;
    for (size_t i = 0; i < files.size(); ++i) {
      if (states[i] == State::kSame) continue;
      out << (states[i] == State::kNew ? "missing: " : "differs: ") << files[i].path.string() << '\n';
      ++bad;
    }
    if (bad) {
      out << bad << " of " << files.size() << " files are not what the generator writes\n";
      return 1;
    }
    out << files.size() << " files are what the generator writes\n";
    return 0;
  }
  if (!overwrite)
    for (size_t i = 0; i < files.size(); ++i)
      if (states[i] == State::kDiffers)
        throw UsageError(files[i].path.string() + " exists and differs; pass --overwrite to replace it");
  for (size_t i = 0; i < files.size(); ++i) {
    if (states[i] == State::kSame) {
      out << "unchanged " << files[i].path.string() << '\n';
      continue;
    }
    fs::create_directories(files[i].path.parent_path());
    std::ofstream os(files[i].path, std::ios::binary | std::ios::trunc);
    os << files[i].text;
    os.close();
    if (!os) throw UsageError(files[i].path.string() + ": cannot write");
    out << (states[i] == State::kNew ? "wrote " : "replaced ") << files[i].path.string() << '\n';
  }
  return 0;
}

std::string pair_info(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw UsageError(dir.string() + ": no such folder");
  std::ostringstream os;
  std::vector<contact::Polyhedron> models;  // peg, block: read once, described, then read as a pair
  for (const char* which : {"peg", "block"}) {
    const fs::path file = dir / (std::string(which) + ".off");
    if (!fs::exists(file))
      throw UsageError(file.string() + " is missing (a pair's folder holds peg.off and block.off)");
    try {
      models.push_back(contact::Polyhedron::load(file));
    } catch (const contact::ModelError& e) {
      throw UsageError(e.what());
    }
    const contact::Polyhedron& m = models.back();
    const auto box = contact::bounding_box(m);
    const Eigen::Vector3d size = box.high - box.low;
    const size_t symmetries = contact::symmetries(m).size();
    char buf[400];
    if (std::string(which) == "peg") {
      std::snprintf(buf, sizeof buf, "peg    %s: section %s x %s mm, length %s mm", file.string().c_str(),
                    mm(size.x()).c_str(), mm(size.y()).c_str(), mm(size.z()).c_str());
      os << buf;
    } else {
      // The hole's bottom: the lowest face looking up below the top face; none and a bottom
      // face smaller than the block's footprint: a through hole.
      double top = box.high.z(), floor = top, bottom_area = 0;
      for (const auto& f : m.faces) {
        if (f.normal.z() > 1 - 1e-9 && f.offset < top - 1e-9) floor = std::min(floor, f.offset);
        if (f.normal.z() < -1 + 1e-9 && std::abs(f.offset + box.low.z()) < 1e-9) bottom_area += face_area(m, f);
      }
      std::string hole = "no hole";
      if (floor < top)
        hole = "blind hole " + mm(top - floor) + " mm deep";
      else if (bottom_area < size.x() * size.y() * (1 - 1e-9))
        hole = "through hole (" + mm(size.z()) + " mm)";
      std::snprintf(buf, sizeof buf, "block  %s: %s x %s x %s mm, %s", file.string().c_str(), mm(size.x()).c_str(),
                    mm(size.y()).c_str(), mm(size.z()).c_str(), hole.c_str());
      os << buf;
    }
    std::snprintf(buf, sizeof buf, "; volume %.6g mm^3; symmetries %zu (proper motions onto itself)\n",
                  m.volume() / (kMm * kMm * kMm), symmetries);
    os << buf;
  }
  // How the services read the two together: the fit's clearance and the play within which
  // contacts are detected (parts::PairGeometry), or why they are taken as two plain models.
  try {
    const auto g = parts::PairGeometry::from_models(models[0], models[1]);
    char buf[300];
    std::snprintf(buf, sizeof buf,
                  "fit    clearance %s mm, play %s mm (contacts are detected within the play beyond each "
                  "tolerance); hole at (%.2f, %.2f) mm, turned %.2f deg\n",
                  mm(g.clearance_m).c_str(), mm(g.play_m).c_str(), g.hole_centre_m.x() / kMm + 0.0,
                  g.hole_centre_m.y() / kMm + 0.0, g.hole_yaw_rad * 180 / M_PI);
    os << buf;
  } catch (const contact::ModelError& e) {
    os << "fit    not read as a peg and its hole (" << e.what() << "): contacts at the models' own tolerance\n";
  }
  return os.str();
}

}  // namespace mitori::parts_cli
