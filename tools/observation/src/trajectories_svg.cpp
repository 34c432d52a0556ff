#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "mitori/observation/score.hpp"

namespace mitori::observation {

namespace {

constexpr double kWidth = 900, kPanel = 190, kLeft = 70, kRight = 20, kTop = 40, kGap = 30;

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

// One curve as polylines, broken where the value is missing.
std::string curve(const std::vector<double>& t, const std::vector<std::optional<double>>& v, double t0, double t1,
                  double lo, double hi, double top, const char* colour, double width) {
  std::string out, points;
  const auto flush = [&] {
    if (!points.empty())
      out += "<polyline fill=\"none\" stroke=\"" + std::string(colour) + "\" stroke-width=\"" + number(width) +
             "\" points=\"" + points + "\"/>\n";
    points.clear();
  };
  for (size_t i = 0; i < t.size(); ++i) {
    if (!v[i]) {
      flush();
      continue;
    }
    const double x = kLeft + (t[i] - t0) / (t1 - t0) * (kWidth - kLeft - kRight);
    const double y = top + kPanel - (std::clamp(*v[i], lo, hi) - lo) / (hi - lo) * kPanel;
    points += number(x) + "," + number(y) + " ";
  }
  flush();
  return out;
}

}  // namespace

std::string trajectories_svg(const RunResult& run, const std::string& title) {
  std::vector<const FrameRecord*> frames;
  for (const auto& f : run.frames)
    if (f.t_s >= 0) frames.push_back(&f);
  const double height = kTop + 3 * kPanel + 2 * kGap + 50;
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + number(kWidth) + "\" height=\"" +
                    number(height) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + number(kLeft) + "\" y=\"20\" font-size=\"14\">" + title + "</text>\n";
  svg += "<text x=\"" + number(kWidth - 330) +
         "\" y=\"20\"><tspan fill=\"black\">true</tspan>  <tspan fill=\"#d62728\">perceived</tspan>  "
         "<tspan fill=\"#1f77b4\">corrected</tspan>  <tspan fill=\"#999\">(grey: in contact)</tspan></text>\n";
  if (frames.empty()) return svg + "</svg>\n";
  const double t0 = frames.front()->t_s, t1 = std::max(t0 + 1e-3, frames.back()->t_s);
  std::vector<double> t;
  for (const auto* f : frames) t.push_back(f->t_s);
  const char* axis_name[3] = {"x", "y", "z"};
  for (int axis = 0; axis < 3; ++axis) {
    const double top = kTop + axis * (kPanel + kGap);
    std::vector<std::optional<double>> truth, raw, corrected;
    double lo = 1e9, hi = -1e9;
    for (const auto* f : frames) {
      const double v = f->true_peg.translation()[axis] * 1e3;
      truth.emplace_back(v);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      raw.push_back(f->peg ? std::optional(f->peg->fit.world_T_model.translation()[axis] * 1e3) : std::nullopt);
      corrected.push_back(f->corrected_by_contacts && f->corrected_peg
                              ? std::optional(f->corrected_peg->translation()[axis] * 1e3)
                              : std::nullopt);
    }
    // Perceived values far off are drawn at the panel's edge: the scale is the truth's, with
    // 5 mm to spare, so that the millimetres that matter stay visible.
    lo -= 5;
    hi += 5;
    svg += "<rect x=\"" + number(kLeft) + "\" y=\"" + number(top) + "\" width=\"" + number(kWidth - kLeft - kRight) +
           "\" height=\"" + number(kPanel) + "\" fill=\"none\" stroke=\"#888\"/>\n";
    for (size_t i = 0; i + 1 < frames.size(); ++i)
      if (frames[i]->true_contact) {
        const double x0 = kLeft + (t[i] - t0) / (t1 - t0) * (kWidth - kLeft - kRight);
        const double x1 = kLeft + (t[i + 1] - t0) / (t1 - t0) * (kWidth - kLeft - kRight);
        svg += "<rect x=\"" + number(x0) + "\" y=\"" + number(top) + "\" width=\"" + number(x1 - x0 + 0.5) +
               "\" height=\"" + number(kPanel) + "\" fill=\"#eee\"/>\n";
      }
    svg += "<text x=\"10\" y=\"" + number(top + kPanel / 2) + "\">" + axis_name[axis] + " (mm)</text>\n";
    svg += "<text x=\"" + number(kLeft - 5) + "\" y=\"" + number(top + 10) + "\" text-anchor=\"end\">" + number(hi) +
           "</text>\n";
    svg += "<text x=\"" + number(kLeft - 5) + "\" y=\"" + number(top + kPanel) + "\" text-anchor=\"end\">" +
           number(lo) + "</text>\n";
    svg += curve(t, truth, t0, t1, lo, hi, top, "black", 1.5);
    svg += curve(t, raw, t0, t1, lo, hi, top, "#d62728", 1.0);
    svg += curve(t, corrected, t0, t1, lo, hi, top, "#1f77b4", 1.0);
  }
  const double bottom = kTop + 3 * kPanel + 2 * kGap;
  for (double s = 0; s <= t1; s += 1.0) {
    const double x = kLeft + (s - t0) / (t1 - t0) * (kWidth - kLeft - kRight);
    svg += "<text x=\"" + number(x) + "\" y=\"" + number(bottom + 15) + "\" text-anchor=\"middle\">" + number(s) +
           "</text>\n";
  }
  svg +=
      "<text x=\"" + number(kWidth / 2) + "\" y=\"" + number(bottom + 35) + "\" text-anchor=\"middle\">t (s)</text>\n";
  return svg + "</svg>\n";
}

}  // namespace mitori::observation
