#include "mitori/contact/cone.hpp"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mitori::contact {

int numerical_rank(const Eigen::MatrixXd& m) {
  if (m.rows() == 0 || m.cols() == 0) return 0;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  const auto& s = svd.singularValues();
  const double threshold = kRankTolerance * std::max(1.0, s(0));
  int r = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) r += s(i) > threshold ? 1 : 0;
  return r;
}

namespace {

// A dense simplex tableau for: maximise c.y subject to G y <= h, y >= 0, with h >= 0 so the
// origin is a feasible start. Bland's rule: the problems here are highly degenerate (h = 0 for
// every cone row) and Bland's rule cannot cycle.
double simplex(Eigen::MatrixXd g, Eigen::VectorXd h, const Eigen::VectorXd& c, Eigen::VectorXd* y) {
  const Eigen::Index m = g.rows();
  const Eigen::Index n = g.cols();
  constexpr double kPivot = 1e-10;  // rows are unit scale: smaller pivots are noise
  // Tableau columns: n structural, m slack, 1 right-hand side. Row m is the objective.
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(m + 1, n + m + 1);
  t.topLeftCorner(m, n) = g;
  t.block(0, n, m, m).setIdentity();
  t.col(n + m).head(m) = h;
  t.row(m).head(n) = -c.transpose();
  std::vector<Eigen::Index> basis(static_cast<size_t>(m));
  for (Eigen::Index i = 0; i < m; ++i) basis[static_cast<size_t>(i)] = n + i;
  for (int iteration = 0; iteration < 10000; ++iteration) {
    Eigen::Index enter = -1;
    for (Eigen::Index j = 0; j < n + m; ++j) {
      if (t(m, j) < -kPivot) {
        enter = j;
        break;
      }
    }
    if (enter < 0) break;  // optimal
    Eigen::Index leave = -1;
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < m; ++i) {
      if (t(i, enter) > kPivot) {
        const double ratio = t(i, n + m) / t(i, enter);
        if (ratio < best - kPivot || (ratio <= best + kPivot && leave >= 0 &&
                                      basis[static_cast<size_t>(i)] < basis[static_cast<size_t>(leave)])) {
          best = ratio;
          leave = i;
        }
      }
    }
    if (leave < 0) break;  // unbounded: cannot happen with the unit box
    t.row(leave) /= t(leave, enter);
    for (Eigen::Index i = 0; i <= m; ++i) {
      if (i != leave && t(i, enter) != 0.0) t.row(i) -= t(i, enter) * t.row(leave);
    }
    // Keep the degenerate right-hand sides at exactly zero: a rounding residue of -1e-15
    // would otherwise win a later ratio test.
    for (Eigen::Index i = 0; i < m; ++i)
      if (std::abs(t(i, n + m)) < 1e-13) t(i, n + m) = 0.0;
    basis[static_cast<size_t>(leave)] = enter;
    if (iteration == 9999) throw std::runtime_error("contact: simplex did not converge");
  }
  if (y != nullptr) {
    y->setZero(n);
    for (Eigen::Index i = 0; i < m; ++i) {
      if (basis[static_cast<size_t>(i)] < n) (*y)(basis[static_cast<size_t>(i)]) = t(i, n + m);
    }
  }
  return t(m, n + m);
}

}  // namespace

double maximize_in_unit_box(const Eigen::MatrixXd& a, const Eigen::VectorXd& c, Eigen::VectorXd* x) {
  // x = p - q with 0 <= p, q <= 1:  -A p + A q <= 0,  p <= 1,  q <= 1.
  const Eigen::Index m = a.rows();
  const Eigen::Index n = a.cols();
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(m + 2 * n, 2 * n);
  g.topLeftCorner(m, n) = -a;
  g.topRightCorner(m, n) = a;
  g.bottomRows(2 * n).setIdentity();
  Eigen::VectorXd h = Eigen::VectorXd::Zero(m + 2 * n);
  h.tail(2 * n).setOnes();
  Eigen::VectorXd cc(2 * n);
  cc << c, -c;
  Eigen::VectorXd y;
  const double value = simplex(std::move(g), std::move(h), cc, &y);
  if (x != nullptr) *x = y.head(n) - y.tail(n);
  return value;
}

std::vector<bool> implicit_equalities(const Eigen::MatrixXd& a) {
  const auto m = static_cast<size_t>(a.rows());
  std::vector<bool> implicit(m, false);
  std::vector<bool> settled(m, false);
  // Rows that are zero give no constraint and are trivially "equalities"; they never occur
  // for contact rows (|n| = 1) but keep the function total.
  for (size_t i = 0; i < m; ++i) {
    if (a.row(static_cast<Eigen::Index>(i)).norm() <= kPositiveTolerance) {
      implicit[i] = true;
      settled[i] = true;
    }
  }
  for (;;) {
    Eigen::VectorXd c = Eigen::VectorXd::Zero(a.cols());
    size_t unknown = 0;
    for (size_t i = 0; i < m; ++i) {
      if (!settled[i]) {
        c += a.row(static_cast<Eigen::Index>(i)).transpose();
        ++unknown;
      }
    }
    if (unknown == 0) break;
    Eigen::VectorXd x;
    const double best = maximize_in_unit_box(a, c, &x);
    if (best <= kPositiveTolerance) {
      // No x in C lifts any unknown row: they all stay at zero on C.
      for (size_t i = 0; i < m; ++i) {
        if (!settled[i]) implicit[i] = true;
      }
      break;
    }
    // x lifts at least one unknown row above zero; those are settled as inequalities.
    bool progress = false;
    const Eigen::VectorXd ax = a * x;
    for (size_t i = 0; i < m; ++i) {
      if (!settled[i] && ax(static_cast<Eigen::Index>(i)) > kPositiveTolerance) {
        settled[i] = true;
        progress = true;
      }
    }
    if (!progress) {
      // The sum is positive only by tolerance-sized contributions: treat the rest as zero.
      for (size_t i = 0; i < m; ++i) {
        if (!settled[i]) implicit[i] = true;
      }
      break;
    }
  }
  return implicit;
}

ConeDofs cone_dofs(const Eigen::MatrixXd& a) {
  const auto n = static_cast<int>(a.cols());
  ConeDofs d;
  if (a.rows() == 0) {
    d.maintaining = n;
    return d;
  }
  d.rank_all = numerical_rank(a);
  const auto implicit = implicit_equalities(a);
  Eigen::MatrixXd b(a.rows(), a.cols());
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    if (implicit[static_cast<size_t>(i)]) b.row(k++) = a.row(i);
  }
  d.rank_eq = numerical_rank(b.topRows(k));
  d.maintaining = n - d.rank_all;
  d.constraining = d.rank_eq;
  d.detaching = d.rank_all - d.rank_eq;
  return d;
}

}  // namespace mitori::contact
