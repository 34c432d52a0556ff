#include "convex_pieces.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "geometry2d.hpp"

namespace mitori::parts {

namespace {

using Loop = std::vector<int>;
using Points = std::vector<Eigen::Vector2d>;

bool convex_loop(const Points& pts, const Loop& loop) {
  Points p;
  for (int i : loop) p.push_back(pts[static_cast<size_t>(i)]);
  return strictly_convex(p);
}

// The fan of the region between a convex-ish hole and the outline: every hole point joined to
// the outline point nearest in direction (seen from the hole's centre), each piece bounded by
// two such joins. It gives the natural split (four trapezoids for a square hole in a square
// face, as the hand-written thesis block has) and is taken only when every piece is convex and
// counter-clockwise: the pieces' boundaries add up to the outline once and the hole once, so
// convex counter-clockwise pieces cover the region exactly once.
std::optional<std::vector<Loop>> fan(const Points& outer, const Points& hole) {
  const int no = static_cast<int>(outer.size()), nh = static_cast<int>(hole.size());
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& h : hole) centre += h;
  centre /= nh;
  auto angle = [&](const Eigen::Vector2d& p) { return std::atan2(p.y() - centre.y(), p.x() - centre.x()); };
  std::vector<int> join(static_cast<size_t>(nh));
  for (int j = 0; j < nh; ++j) {
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < no; ++k) {
      double d = std::abs(angle(outer[static_cast<size_t>(k)]) - angle(hole[static_cast<size_t>(j)]));
      d = std::min(d, 2 * std::numbers::pi - d);
      if (d < best - 1e-9) {
        best = d;
        join[static_cast<size_t>(j)] = k;
      }
    }
  }
  int turns = 0;
  for (int j = 0; j < nh; ++j)
    turns += (join[static_cast<size_t>((j + 1) % nh)] - join[static_cast<size_t>(j)] + no) % no;
  if (turns != no) return std::nullopt;
  Points pts = outer;
  pts.insert(pts.end(), hole.begin(), hole.end());
  std::vector<Loop> pieces;
  for (int j = 0; j < nh; ++j) {
    const int from = join[static_cast<size_t>(j)], to = join[static_cast<size_t>((j + 1) % nh)];
    Loop piece;
    for (int k = from;; k = (k + 1) % no) {
      piece.push_back(k);
      if (k == to) break;
    }
    piece.push_back(no + (j + 1) % nh);
    piece.push_back(no + j);
    if (!convex_loop(pts, piece)) return std::nullopt;
    pieces.push_back(std::move(piece));
  }
  return pieces;
}

bool inside_triangle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                     const Eigen::Vector2d& x) {
  // Closed: a point on the border also blocks the ear.
  return cross(b - a, x - a) >= 0 && cross(c - b, x - b) >= 0 && cross(a - c, x - c) >= 0;
}

// Ear clipping of a weakly simple counter-clockwise loop (a loop with a bridge to its hole
// passes some points twice).
std::vector<Loop> triangles(const Points& pts, Loop loop) {
  std::vector<Loop> out;
  while (loop.size() > 3) {
    const size_t n = loop.size();
    bool clipped = false;
    for (size_t i = 0; i < n && !clipped; ++i) {
      const int ia = loop[(i + n - 1) % n], ib = loop[i], ic = loop[(i + 1) % n];
      const auto &a = pts[static_cast<size_t>(ia)], &b = pts[static_cast<size_t>(ib)],
                 &c = pts[static_cast<size_t>(ic)];
      if (!turns_left(a, b, c)) continue;
      bool ear = true;
      for (size_t k = 0; k < n && ear; ++k) {
        const int v = loop[k];
        if (v == ia || v == ib || v == ic) continue;
        const auto& x = pts[static_cast<size_t>(v)];
        if ((x - a).norm() < kMinEdge_m || (x - b).norm() < kMinEdge_m || (x - c).norm() < kMinEdge_m) continue;
        if (inside_triangle(a, b, c, x)) ear = false;
      }
      if (!ear) continue;
      out.push_back({ia, ib, ic});
      loop.erase(loop.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) throw std::logic_error("convex_pieces: no ear to clip (the region is not simple)");
  }
  out.push_back(loop);
  return out;
}

// Hertel-Mehlhorn: join neighbouring pieces across their shared edge while the union stays
// convex. At most four times the fewest convex pieces, and few for the shapes here.
std::vector<Loop> merged(const Points& pts, std::vector<Loop> pieces) {
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t p = 0; p < pieces.size() && !changed; ++p)
      for (size_t q = p + 1; q < pieces.size() && !changed; ++q) {
        const Loop &lp = pieces[p], &lq = pieces[q];
        for (size_t i = 0; i < lp.size() && !changed; ++i) {
          const int u = lp[i], v = lp[(i + 1) % lp.size()];
          const auto j = std::find(lq.begin(), lq.end(), v);
          if (j == lq.end() || lq[static_cast<size_t>(j - lq.begin() + 1) % lq.size()] != u) continue;
          // lp from v round to u, then lq from u round to v without its ends.
          Loop joined;
          for (size_t k = 1; k <= lp.size(); ++k) joined.push_back(lp[(i + k) % lp.size()]);
          const size_t ju = static_cast<size_t>(j - lq.begin() + 1) % lq.size();
          for (size_t k = 1; k + 1 < lq.size(); ++k) joined.push_back(lq[(ju + k) % lq.size()]);
          if (!convex_loop(pts, joined)) continue;
          pieces[p] = std::move(joined);
          pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(q));
          changed = true;
        }
      }
  }
  return pieces;
}

// A loop through the region that visits the hole over a bridge: the shortest segment from a
// hole point to an outline point that meets no edge but at its own ends.
Loop bridged(const Points& outer, const Points& hole) {
  const size_t no = outer.size(), nh = hole.size();
  double best = std::numeric_limits<double>::infinity();
  size_t bo = 0, bh = 0;
  for (size_t h = 0; h < nh; ++h)
    for (size_t o = 0; o < no; ++o) {
      const double len = (outer[o] - hole[h]).norm();
      if (len >= best) continue;
      bool clear = true;
      for (size_t i = 0; i < no && clear; ++i)
        if (i != o && (i + 1) % no != o) clear = !segments_meet(hole[h], outer[o], outer[i], outer[(i + 1) % no]);
      for (size_t i = 0; i < nh && clear; ++i)
        if (i != h && (i + 1) % nh != h) clear = !segments_meet(hole[h], outer[o], hole[i], hole[(i + 1) % nh]);
      if (clear) {
        best = len;
        bo = o;
        bh = h;
      }
    }
  if (!std::isfinite(best)) throw std::logic_error("convex_pieces: no bridge from the hole to the outline");
  Loop loop;
  for (size_t k = 0; k <= no; ++k) loop.push_back(static_cast<int>((bo + k) % no));
  for (size_t k = 0; k <= nh; ++k) loop.push_back(static_cast<int>(no + (bh + nh - k) % nh));
  return loop;
}

}  // namespace

std::vector<Loop> convex_pieces(const Points& outer, const Points& hole) {
  Points pts = outer;
  pts.insert(pts.end(), hole.begin(), hole.end());
  if (hole.empty()) {
    Loop all;
    for (size_t i = 0; i < outer.size(); ++i) all.push_back(static_cast<int>(i));
    if (strictly_convex(outer)) return {all};
    return merged(pts, triangles(pts, all));
  }
  if (auto f = fan(outer, hole)) return *f;
  return merged(pts, triangles(pts, bridged(outer, hole)));
}

}  // namespace mitori::parts
