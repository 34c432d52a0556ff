#include "mitori/contact/motion_dofs.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <cmath>
#include <stdexcept>

namespace mitori::contact {

namespace {

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// Columns spanning the null space of m (numerically, with the cone tolerance).
Eigen::MatrixXd null_space(const Eigen::MatrixXd& m) {
  if (m.rows() == 0) return Eigen::MatrixXd::Identity(m.cols(), m.cols());
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m, Eigen::ComputeFullV);
  const int r = numerical_rank(m);
  return svd.matrixV().rightCols(m.cols() - r);
}

Eigen::MatrixXd select_rows(const Eigen::MatrixXd& a, const std::vector<bool>& keep) {
  Eigen::MatrixXd out(a.rows(), a.cols());
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    if (keep[static_cast<size_t>(i)]) out.row(k++) = a.row(i);
  }
  return out.topRows(k);
}

DofCounts counts(const ConeDofs& c) { return {c.maintaining, c.detaching, c.constraining}; }

}  // namespace

std::optional<std::string> element_problem(const ContactElement& e) {
  if (!finite(e.point)) return "point is not finite";
  if (!finite(e.normal)) return "normal is not finite";
  const double len = e.normal.norm();
  if (len < 1e-9) return "normal is zero";
  if (std::abs(len - 1.0) > 1e-6) return "normal is not a unit vector (length " + std::to_string(len) + ")";
  if (e.type == ContactType::kEdgeEdge) {
    if (!finite(e.edge_grasped) || !finite(e.edge_environment)) return "edge is not finite";
    const Eigen::Vector3d cross = e.edge_grasped.cross(e.edge_environment);
    const double scale = e.edge_grasped.norm() * e.edge_environment.norm();
    if (scale < 1e-12) return "edge direction is zero";
    if (cross.norm() < 1e-9 * scale)
      return "edges are parallel (write a parallel edge-edge contact as vertex-face contacts)";
    if (std::abs(std::abs(cross.normalized().dot(e.normal)) - 1.0) > 1e-6)
      return "normal is not perpendicular to both edges";
  }
  return std::nullopt;
}

Eigen::Matrix<double, 1, 6> twist_row(const ContactElement& e) {
  Eigen::Matrix<double, 1, 6> row;
  row << e.point.cross(e.normal).transpose(), e.normal.transpose();
  return e.type == ContactType::kFaceVertex ? Eigen::Matrix<double, 1, 6>(-row) : row;
}

Eigen::MatrixXd normalized_rows(const std::vector<ContactElement>& contacts) {
  const auto n = static_cast<Eigen::Index>(contacts.size());
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& c : contacts) centroid += c.point;
  if (n > 0) centroid /= static_cast<double>(n);
  double spread = 0;
  for (const auto& c : contacts) spread = std::max(spread, (c.point - centroid).norm());
  const double length = spread > 1e-12 ? spread : 1.0;
  Eigen::MatrixXd rows(n, 6);
  for (Eigen::Index i = 0; i < n; ++i) {
    ContactElement local = contacts[static_cast<size_t>(i)];
    local.point = (local.point - centroid) / length;
    rows.row(i) = twist_row(local);
  }
  return rows;
}

namespace {

// The span of the H-representation of the rotation projection (see axis_types).
Eigen::MatrixXd rotation_constraints(const Eigen::MatrixXd& rows) {
  const Eigen::MatrixXd a0 = rows.leftCols(3);
  const Eigen::MatrixXd a1 = rows.rightCols(3);
  const auto s = implicit_equalities(a1);
  const Eigen::MatrixXd a1_s = select_rows(a1, s);
  if (a1_s.rows() == 0) return Eigen::MatrixXd::Zero(3, 0);
  return select_rows(a0, s).transpose() * null_space(a1_s.transpose());
}

}  // namespace

Eigen::MatrixXd both_way_axes(const std::vector<ContactElement>& contacts) {
  const Eigen::MatrixXd g = rotation_constraints(normalized_rows(contacts));
  if (g.cols() == 0) return Eigen::MatrixXd::Identity(3, 3);
  return null_space(g.transpose());
}

AxisTypes axis_types(const Eigen::MatrixXd& rows) {
  // The possible rotations are the projection P of the motion cone onto T0 (thesis 2.5.2,
  // eq. 2.13-2.14). Its H-representation comes from the combinations y >= 0 that cancel the
  // translation part (y^T A1 = 0): d = y^T A0. Those y live exactly on the implicit equalities
  // S of the translation cone (Gordan), and span the null space of A1_S^T there; so
  //   type 1 (both ways) = 3 - rank(A0_S^T N),      N = null(A1_S^T),
  //   type 3 (none)      = 3 - dim P = 3 - rank of the T0 part of null(B), B = implicit rows
  //                        of the whole motion cone,
  //   type 2             = the rest.
  AxisTypes t;
  if (rows.rows() == 0) {
    t.type1 = 3;
    return t;
  }
  const Eigen::MatrixXd g = rotation_constraints(rows);
  const int rank_h = g.cols() == 0 ? 0 : numerical_rank(g);
  const Eigen::MatrixXd b = select_rows(rows, implicit_equalities(rows));
  const Eigen::MatrixXd span_c = null_space(b);
  const int dim_p = numerical_rank(span_c.topRows(3));
  t.type1 = 3 - rank_h;
  t.type3 = 3 - dim_p;
  t.type2 = 3 - t.type1 - t.type3;
  return t;
}

MotionAnalysis analyze_motion(const std::vector<ContactElement>& contacts) {
  for (size_t i = 0; i < contacts.size(); ++i) {
    if (auto problem = element_problem(contacts[i]))
      throw std::invalid_argument("contact " + std::to_string(i) + ": " + *problem);
  }
  const Eigen::MatrixXd rows = normalized_rows(contacts);
  MotionAnalysis m;
  m.translation = counts(cone_dofs(rows.rightCols(3)));
  m.motion = counts(cone_dofs(rows));
  m.axes = axis_types(rows);
  // Eq. 2.15.
  m.rotation.maintaining = m.motion.maintaining - m.translation.maintaining;
  m.rotation.constraining = m.axes.type3;
  m.rotation.detaching = 3 - m.rotation.maintaining - m.rotation.constraining;
  return m;
}

}  // namespace mitori::contact
