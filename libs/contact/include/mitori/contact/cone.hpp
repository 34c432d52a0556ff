// Polyhedral convex cones C = {x : A x >= 0} (thesis 2.5.1), the tool behind every motion-DOF
// decision. Pure: Eigen only.
//
// For such a cone the thesis's face-dimension algorithm reduces to two numbers:
//   rank_all = rank A                       (the smallest face has dimension n - rank_all)
//   rank_eq  = rank of the implicit equalities, the rows with a.x = 0 on all of C
//                                           (the largest face has dimension n - rank_eq)
// so maintaining = n - rank_all, detaching = rank_all - rank_eq, constraining = rank_eq.
//
// Tolerance: rows are compared after the caller has made them dimensionless (see
// motion_dofs.hpp); a singular value counts when it exceeds kRankTolerance times the largest
// one (and the absolute floor kRankTolerance), and a row is an implicit equality when no x in
// C with |x|_inf <= 1 makes a.x exceed kPositiveTolerance. Both are far above double rounding
// (1e-16) and far below any geometric feature a vision system resolves (1e-5 relative).
#pragma once

#include <Eigen/Core>

#include <vector>

namespace mitori::contact {

inline constexpr double kRankTolerance = 1e-9;
inline constexpr double kPositiveTolerance = 1e-9;

// Numerical rank of M with the tolerance above.
int numerical_rank(const Eigen::MatrixXd& m);

// Which rows of A are implicit equalities of {x : A x >= 0}. Decided by linear programs
// (maximize the unknown rows' sum over C within the unit box) until every row is settled.
std::vector<bool> implicit_equalities(const Eigen::MatrixXd& a);

struct ConeDofs {
  int maintaining = 0;
  int detaching = 0;
  int constraining = 0;
  int rank_all = 0;
  int rank_eq = 0;
  bool operator==(const ConeDofs&) const = default;
};

// The three DOF counts of the cone {x in R^n : A x >= 0}, n = A.cols().
ConeDofs cone_dofs(const Eigen::MatrixXd& a);

// Maximises c.x subject to A x >= 0 and -1 <= x_j <= 1 (always feasible: x = 0). Returns the
// optimal value and writes the maximiser. Exposed for tests.
double maximize_in_unit_box(const Eigen::MatrixXd& a, const Eigen::VectorXd& c, Eigen::VectorXd* x);

}  // namespace mitori::contact
