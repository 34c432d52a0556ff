#include "mitori/parts/off.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace mitori::parts {

namespace {

std::string coordinate(double v, bool exact) {
  char buf[40];
  if (exact) {
    // The shortest text that reads back as exactly this double.
    const auto end = std::to_chars(buf, buf + sizeof buf, v == 0 ? 0.0 : v).ptr;
    return std::string(buf, end);
  }
  if (std::abs(v) < 5e-10) v = 0;  // no "-0.000"
  std::snprintf(buf, sizeof buf, "%.9f", v);
  std::string s = buf;
  const size_t dot = s.find('.');
  while (s.size() > dot + 4 && s.back() == '0') s.pop_back();
  return s;
}

std::string text(const contact::Polyhedron& model, const std::vector<std::string>& comment_lines,
                 const std::vector<std::string>& face_notes, bool exact) {
  std::ostringstream os;
  os << "OFF\n";
  for (const auto& c : comment_lines) {
    // A comment is one line: a newline inside would start a line the loader reads as data.
    std::istringstream lines(c);
    std::string line;
    bool any = false;
    while (std::getline(lines, line)) {
      os << (line.empty() ? "#" : "# " + line) << '\n';
      any = true;
    }
    if (!any) os << "#\n";
  }
  os << model.vertices.size() << ' ' << model.faces.size() << ' ' << model.edges.size() << '\n';
  for (const auto& v : model.vertices) {
    // A space before non-negative numbers keeps the columns aligned.
    for (int i = 0; i < 3; ++i) {
      const std::string c = coordinate(v[i], exact);
      os << (i ? " " : "") << (c[0] == '-' ? "" : " ") << c;
    }
    os << '\n';
  }
  for (size_t k = 0; k < model.faces.size(); ++k) {
    std::string line = std::to_string(model.faces[k].vertices.size());
    for (int i : model.faces[k].vertices) line += ' ' + std::to_string(i);
    if (k < face_notes.size() && !face_notes[k].empty()) {
      line.resize(std::max<size_t>(line.size() + 3, 17), ' ');
      line += "# " + face_notes[k].substr(0, face_notes[k].find('\n'));
    }
    os << line << '\n';
  }
  return os.str();
}

bool reloads_alike(const std::string& off, const contact::Polyhedron& model) {
  try {
    const auto back = contact::Polyhedron::parse_off(off, model.name);
    if (back.vertices.size() != model.vertices.size() || back.faces.size() != model.faces.size()) return false;
    for (size_t i = 0; i < model.vertices.size(); ++i)
      if ((back.vertices[i] - model.vertices[i]).norm() > 1e-9) return false;
    for (size_t i = 0; i < model.faces.size(); ++i)
      if (back.faces[i].vertices != model.faces[i].vertices) return false;
    for (size_t i = 0; i < model.edges.size(); ++i)
      if (back.edges[i].kind != model.edges[i].kind) return false;
    return back.edges.size() == model.edges.size();
  } catch (const contact::ModelError&) {
    return false;
  }
}

}  // namespace

std::string to_off(const contact::Polyhedron& model, const std::vector<std::string>& comment_lines,
                   const std::vector<std::string>& face_notes) {
  std::string off = text(model, comment_lines, face_notes, false);
  if (!reloads_alike(off, model)) off = text(model, comment_lines, face_notes, true);
  return off;
}

}  // namespace mitori::parts
