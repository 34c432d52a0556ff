#include "mitori/perception/surface_matcher.hpp"

#include "mitori/contact/solid.hpp"
#include "mitori/perception/free_space.hpp"

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mitori::perception {

namespace {

using V = Eigen::Vector3d;

struct Correspondence {
  V point;   // measured, world
  V normal;  // the face's normal at the closest point, world
  V target;  // the closest point on the model, world
  double residual;
};

double tukey_weight(double r, double c) {
  const double u = r / c;
  if (std::abs(u) >= 1.0) return 0.0;
  const double t = 1.0 - u * u;
  return t * t;
}

double median(std::vector<double>& v) {  // reorders v
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Applies q = [T; r] as a rotation r about the model's origin c (in world coordinates) and a
// translation T: x -> R (x - c) + c + T. About the object, not the world origin a metre
// away, so that rotation and translation stay apart in the normal equations.
Eigen::Isometry3d moved(const Eigen::Isometry3d& pose, const Eigen::Matrix<double, 6, 1>& q) {
  const V r = q.tail<3>();
  const Eigen::Matrix3d rotation =
      r.norm() > 0.0 ? Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix() : Eigen::Matrix3d::Identity();
  Eigen::Isometry3d out = pose;
  out.linear() = rotation * pose.linear();
  out.translation() = pose.translation() + q.head<3>();
  return out;
}

// Fills `out` with each point's closest point on a visible face of the model.
void correspond(const ModelFaces& model, const std::vector<V>& points, const Eigen::Isometry3d& world_T_model,
                const V& camera, double max_distance, double occluder_margin, std::vector<size_t>& visible,
                std::vector<Correspondence>& out) {
  const Eigen::Isometry3d model_T_world = world_T_model.inverse();
  const RayCaster rays(model, world_T_model, camera);
  const V camera_in_model = model_T_world * camera;
  visible.clear();
  for (size_t f = 0; f < model.size(); ++f) {
    const auto& face = model.face(f);
    if (face.normal.dot(camera_in_model - face.origin) > 0.0) visible.push_back(f);
  }
  out.clear();
  out.reserve(points.size());
  if (visible.empty()) return;
  // The face nearest the previous point first: neighbouring points mostly lie on one face, and
  // once it has given the best distance the other faces' planes rule them out.
  size_t hint = visible.front();
  for (const V& p_world : points) {
    if (occluder_margin > 0.0) {
      const auto t = rays.entry(p_world);
      if (t && (*t - 1.0) * (p_world - camera).norm() > occluder_margin) continue;
    }
    const V p = model_T_world * p_world;
    double best = std::numeric_limits<double>::infinity();
    V best_point = V::Zero();
    size_t best_face = std::numeric_limits<size_t>::max();
    // Of the nearest faces, the lowest numbered wins, whatever the order they are looked at in.
    const auto consider = [&](size_t f) {
      // No point of a face is nearer than its plane: a face whose plane is farther than the
      // best so far cannot win, and its polygon need not be looked at.
      const auto& face = model.face(f);
      const double height = face.normal.dot(p - face.origin);
      const double height2 = height * height;
      if (height2 > best || (height2 == best && f > best_face)) return;
      const V c = model.closest_point_from_plane(f, p - face.normal * height);
      const double d = (c - p).squaredNorm();
      if (d < best || (d == best && f < best_face)) {
        best = d;
        best_point = c;
        best_face = f;
      }
    };
    consider(hint);
    for (const size_t f : visible)
      if (f != hint) consider(f);
    if (std::sqrt(best) > max_distance) continue;
    hint = best_face;
    const V n = world_T_model.linear() * model.face(best_face).normal;
    const V target = world_T_model * best_point;
    out.push_back({p_world, n, target, n.dot(p_world - target)});
  }
}

}  // namespace

MatchResult match_surface(const contact::Polyhedron& model, const std::vector<V>& points,
                          const Eigen::Isometry3d& initial, const V& camera, const MatchOptions& options,
                          const Obstacle* obstacle) {
  return match_surface(ModelFaces(model), points, initial, camera, options, obstacle);
}

MatchResult match_surface(const ModelFaces& model, const std::vector<V>& points, const Eigen::Isometry3d& initial,
                          const V& camera, const MatchOptions& options, const Obstacle* obstacle) {
  std::vector<size_t> visible;
  std::vector<Correspondence> pairs;
  std::vector<double> magnitudes;
  MatchResult result;
  result.world_T_model = initial;
  for (result.iterations = 1; result.iterations <= options.max_iterations; ++result.iterations) {
    correspond(model, points, result.world_T_model, camera, options.max_distance_m, options.occluder_margin_m, visible,
               pairs);
    if (pairs.size() < 6) break;  // too few to fix six DOFs
    magnitudes.clear();
    for (const auto& c : pairs) magnitudes.push_back(std::abs(c.residual));
    // 1.4826 MAD: the standard deviation of Gaussian residuals.
    const double scale = std::clamp(1.4826 * median(magnitudes), options.min_scale_m, options.max_scale_m);
    const V centre = result.world_T_model.translation();
    Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
    for (const auto& c : pairs) {
      const double w = tukey_weight(c.residual, options.tukey_c * scale);
      if (w == 0.0) continue;
      // Moving the model by q moves the target point t to R (t - c) + c + T: the residual
      // n.(p - t) changes by -[n, (t - c) x n] q (to first order; the normal turns too, which
      // is second order here because p - t lies along n).
      Eigen::Matrix<double, 6, 1> row;
      row << -c.normal, -(c.target - centre).cross(c.normal);
      normal += w * row * row.transpose();
      rhs -= w * row * c.residual;
    }
    if (obstacle)
      for (const auto& o :
           obstacle->separation->overlaps(result.world_T_model, obstacle->world_T_fixed, options.allowed_overlap_m)) {
        // The overlap's point moves by T + r x (x - c); along its direction that must be its depth.
        Eigen::Matrix<double, 6, 1> row;
        row << o.direction, (o.point - centre).cross(o.direction);
        normal += options.overlap_weight * row * row.transpose();
        rhs += options.overlap_weight * row * o.depth;
      }
    const Eigen::Matrix<double, 6, 1> q = normal.jacobiSvd(Eigen::ComputeFullU | Eigen::ComputeFullV).solve(rhs);
    result.world_T_model = moved(result.world_T_model, q);
    if (q.norm() < options.step_tolerance) {
      result.converged = true;
      break;
    }
  }
  result.iterations = std::min(result.iterations, options.max_iterations);
  // The figures of the final pose.
  correspond(model, points, result.world_T_model, camera, options.max_distance_m, options.occluder_margin_m, visible,
             pairs);
  magnitudes.clear();
  for (const auto& c : pairs) magnitudes.push_back(std::abs(c.residual));
  const double scale = std::clamp(1.4826 * median(magnitudes), options.min_scale_m, options.max_scale_m);
  double sum = 0.0;
  for (const auto& c : pairs)
    if (tukey_weight(c.residual, options.tukey_c * scale) > 0.0) {
      ++result.inliers;
      sum += c.residual * c.residual;
    }
  result.fit_error_m = result.inliers > 0 ? std::sqrt(sum / result.inliers) : 0.0;
  return result;
}

}  // namespace mitori::perception
