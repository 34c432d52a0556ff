#include "mitori/world/contact_physics.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "peg_contacts.hpp"

namespace mitori::world {

namespace {

using V = Eigen::Vector3d;

constexpr double kGravityM_S2 = 9.81;
constexpr double kLongestStepS = 1.0;  // the hand moves in a straight line over a step: longer is a caller's bug

void require(bool ok, const std::string& field, double value, const char* what) {
  if (ok) return;
  std::ostringstream s;
  s << "PhysicsOptions." << field << " must be " << what << ", not " << value;
  throw std::invalid_argument(s.str());
}
void require_positive(double value, const std::string& field) {
  require(std::isfinite(value) && value > 0, field, value, "finite and > 0");
}
void require_non_negative(double value, const std::string& field) {
  require(std::isfinite(value) && value >= 0, field, value, "finite and >= 0");
}

void check(const PhysicsOptions& o) {
  require_positive(o.grasp.translation_n_m, "grasp.translation_n_m");
  require_positive(o.grasp.rotation_nm_rad, "grasp.rotation_nm_rad");
  require_non_negative(o.grasp.damping_ratio, "grasp.damping_ratio");
  require_positive(o.material.stiffness_n_m, "material.stiffness_n_m");
  require_non_negative(o.material.damping_s, "material.damping_s");
  require_non_negative(o.material.friction, "material.friction");
  require_positive(o.material.slip_speed_m_s, "material.slip_speed_m_s");
  require_non_negative(o.material.clearance_m, "material.clearance_m");
  require_positive(o.peg_mass_kg, "peg_mass_kg");
  require_positive(o.substep_s, "substep_s");
  require_positive(o.sample_spacing_m, "sample_spacing_m");
}

// The rotation vector of `q`, the short way round.
V rotation_vector(Eigen::Quaterniond q) {
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::AngleAxisd turn(q.normalized());
  return turn.angle() * turn.axis();
}

}  // namespace

ContactPhysics::ContactPhysics(const PegInHoleModels& models, const Eigen::Isometry3d& world_T_block,
                               const PhysicsOptions& options)
    : options_(options) {
  check(options);
  contacts_ = std::make_unique<PegContacts>(models, world_T_block, options.material, options.sample_spacing_m);
  const auto& g = models.geometry;
  centre_peg_m_ = V(0, 0, g.peg_length_m / 2);
  const double m = options.peg_mass_kg;
  const auto& section = g.peg_section_m;
  const bool box =
      section.size() == 4 && std::abs(parts::polygon_area(section) - 4 * g.peg_half_x_m * g.peg_half_y_m) <=
                                 1e-12 * parts::polygon_area(section);
  inertia_kg_m2_.setZero();
  if (box) {
    const V size(2 * g.peg_half_x_m, 2 * g.peg_half_y_m, g.peg_length_m);
    const V squared = size.cwiseAbs2();
    inertia_kg_m2_.diagonal() =
        m / 12 * V(squared.y() + squared.z(), squared.x() + squared.z(), squared.x() + squared.y());
  } else {
    // A prism: the section's second moments about its centroid (the origin), per unit area.
    double area2 = 0, xx = 0, yy = 0, xy = 0;
    for (size_t i = 0; i < section.size(); ++i) {
      const Eigen::Vector2d& a = section[i];
      const Eigen::Vector2d& b = section[(i + 1) % section.size()];
      const double c = a.x() * b.y() - b.x() * a.y();
      area2 += c;
      xx += c * (a.x() * a.x() + a.x() * b.x() + b.x() * b.x());
      yy += c * (a.y() * a.y() + a.y() * b.y() + b.y() * b.y());
      xy += c * (a.x() * b.y() + 2 * a.x() * a.y() + 2 * b.x() * b.y() + b.x() * a.y());
    }
    const double area = area2 / 2;
    const double x2 = xx / 12 / area, y2 = yy / 12 / area, xy2 = xy / 24 / area;
    const double z2 = g.peg_length_m * g.peg_length_m / 12;
    inertia_kg_m2_ << m * (y2 + z2), -m * xy2, 0, -m * xy2, m * (x2 + z2), 0, 0, 0, m * (x2 + y2);
  }
  const double zeta = options.grasp.damping_ratio;
  translation_damping_n_s_m_ = 2 * zeta * std::sqrt(options.grasp.translation_n_m * m);
  const double transverse_kg_m2 = inertia_kg_m2_.diagonal().head<2>().maxCoeff();
  rotation_damping_nm_s_rad_ = 2 * zeta * std::sqrt(options.grasp.rotation_nm_rad * transverse_kg_m2);
  put_at_rest(Eigen::Isometry3d::Identity());
}

ContactPhysics::~ContactPhysics() = default;
ContactPhysics::ContactPhysics(ContactPhysics&&) noexcept = default;
ContactPhysics& ContactPhysics::operator=(ContactPhysics&&) noexcept = default;

void ContactPhysics::grasp(const Eigen::Isometry3d& world_T_hand, const Eigen::Isometry3d& hand_T_peg) {
  hand_T_peg_ = hand_T_peg;
  world_T_hand_ = world_T_hand;
  grasped_ = true;
  put_at_rest(world_T_hand * hand_T_peg);
}

void ContactPhysics::release() { grasped_ = false; }

void ContactPhysics::place(const Eigen::Isometry3d& world_T_peg) {
  grasped_ = false;
  put_at_rest(world_T_peg);
}

Eigen::Isometry3d ContactPhysics::world_T_peg() const {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = world_q_peg_.toRotationMatrix();
  pose.translation() = centre_world_m_ - pose.linear() * centre_peg_m_;
  return pose;
}

void ContactPhysics::put_at_rest(const Eigen::Isometry3d& world_T_peg) {
  centre_world_m_ = world_T_peg * centre_peg_m_;
  world_q_peg_ = Eigen::Quaterniond(world_T_peg.linear()).normalized();
  velocity_.setZero();
  contacts_->update(this->world_T_peg(), centre_world_m_, velocity_);
}

const PhysicsStep& ContactPhysics::step(const Eigen::Isometry3d& world_T_hand, double dt_s) {
  if (!(dt_s > 0 && dt_s <= kLongestStepS))
    throw std::invalid_argument("ContactPhysics::step: dt " + std::to_string(dt_s) + " s must be in (0, 1] s");
  // Rounding must not add a substep when dt_s is a multiple of substep_s.
  const int substeps = std::max(1, static_cast<int>(std::ceil(dt_s / options_.substep_s * (1 - 1e-12))));
  const double h_s = dt_s / substeps;
  const Eigen::Quaterniond from(world_T_hand_.linear());
  const Eigen::Quaterniond to(world_T_hand.linear());
  const V from_m = world_T_hand_.translation();
  const V to_m = world_T_hand.translation();
  Vector6d hand_velocity;
  hand_velocity << (to_m - from_m) / dt_s, rotation_vector(to * from.inverse()) / dt_s;

  step_.peak_contact_force_n = 0;
  step_.max_depth_m = 0;
  for (int i = 1; i <= substeps; ++i) {
    Eigen::Isometry3d hand = world_T_hand;
    if (i < substeps) {
      const double s = static_cast<double>(i) / substeps;
      hand.linear() = from.slerp(s, to).toRotationMatrix();
      hand.translation() = from_m + s * (to_m - from_m);
    }
    substep(h_s, hand, hand_velocity);
    step_.peak_contact_force_n = std::max(step_.peak_contact_force_n, contacts_->wrench().head<3>().norm());
    step_.max_depth_m = std::max(step_.max_depth_m, contacts_->max_depth_m());
  }
  world_T_hand_ = world_T_hand;
  report(world_T_hand, hand_velocity);
  return step_;
}

ContactPhysics::GraspLoad ContactPhysics::grasp_load(const Eigen::Isometry3d& world_T_hand,
                                                     const Vector6d& hand_velocity) const {
  const Eigen::Isometry3d relaxed = world_T_peg() * hand_T_peg_.inverse();  // the hand, if the grasp were relaxed
  const V point = relaxed.translation();
  const V point_velocity = velocity_.head<3>() + velocity_.tail<3>().cross(point - centre_world_m_);
  const Eigen::Quaterniond turn(world_T_hand.linear() * relaxed.linear().transpose());
  const auto& grasp = options_.grasp;
  return {point,
          grasp.translation_n_m * (world_T_hand.translation() - point) +
              translation_damping_n_s_m_ * (hand_velocity.head<3>() - point_velocity),
          grasp.rotation_nm_rad * rotation_vector(turn) +
              rotation_damping_nm_s_rad_ * (hand_velocity.tail<3>() - velocity_.tail<3>())};
}

void ContactPhysics::substep(double h_s, const Eigen::Isometry3d& world_T_hand, const Vector6d& hand_velocity) {
  const double m = options_.peg_mass_kg;
  const Eigen::Matrix3d world_R_peg = world_q_peg_.toRotationMatrix();
  const Eigen::Matrix3d inertia = world_R_peg * inertia_kg_m2_ * world_R_peg.transpose();
  Matrix6d mass = Matrix6d::Zero();
  mass.topLeftCorner<3, 3>().diagonal().setConstant(m);
  mass.bottomRightCorner<3, 3>() = inertia;

  Vector6d wrench = contacts_->wrench();
  Matrix6d stiffness = contacts_->stiffness();
  Matrix6d damping = contacts_->damping();
  if (options_.gravity) wrench.z() -= m * kGravityM_S2;
  const V w = velocity_.tail<3>();
  wrench.tail<3>() -= w.cross(inertia * w);  // gyroscopic; explicit, it is tiny at these speeds
  if (grasped_) {
    const GraspLoad grasp = grasp_load(world_T_hand, hand_velocity);
    const V r = grasp.point - centre_world_m_;
    wrench.head<3>() += grasp.force;
    wrench.tail<3>() += r.cross(grasp.force) + grasp.couple;
    const Matrix6d spring = point_spring(r);
    stiffness -= options_.grasp.translation_n_m * spring;
    damping -= translation_damping_n_s_m_ * spring;
    stiffness.bottomRightCorner<3, 3>().diagonal().array() -= options_.grasp.rotation_nm_rad;
    damping.bottomRightCorner<3, 3>().diagonal().array() -= rotation_damping_nm_s_rad_;
  }

  // Linearly implicit Euler: M (u' - u) = h F(q + h u', u') with F linearised about (q, u).
  // The contacts are too stiff, and regularised friction too strongly damped, for an explicit
  // step of any useful length on the peg's 1e-4 kg m^2; this one is stable for any of them
  // (the matrix is positive definite), so no mass or inertia needs to be added.
  const Matrix6d system = mass - h_s * damping - h_s * h_s * stiffness;
  velocity_ += system.ldlt().solve(h_s * (wrench + h_s * stiffness * velocity_));
  centre_world_m_ += h_s * velocity_.head<3>();
  const V turn = h_s * velocity_.tail<3>();
  const double angle = turn.norm();
  if (angle > 0)
    world_q_peg_ = (Eigen::Quaterniond(Eigen::AngleAxisd(angle, turn / angle)) * world_q_peg_).normalized();
  contacts_->update(world_T_peg(), centre_world_m_, velocity_);
}

void ContactPhysics::report(const Eigen::Isometry3d& world_T_hand, const Vector6d& hand_velocity) {
  step_.world_T_peg = world_T_peg();
  step_.contacts = contacts_->contacts();  // reuses the vector's storage
  const Vector6d& contact = contacts_->wrench();
  step_.contact_wrench_world = spatial::Wrench::of(contact.head<3>(), contact.tail<3>())
                                   .about(step_.world_T_peg.translation() - centre_world_m_);
  step_.grasp_wrench_hand = spatial::Wrench::zero();
  if (!grasped_) return;
  const GraspLoad grasp = grasp_load(world_T_hand, hand_velocity);
  const Eigen::Matrix3d hand_R_world = world_T_hand.linear().transpose();
  step_.grasp_wrench_hand = spatial::Wrench::of(grasp.force, grasp.couple)
                                .about(world_T_hand.translation() - grasp.point)
                                .rotated(hand_R_world);
}

}  // namespace mitori::world
