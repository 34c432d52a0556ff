#include "mitori/depth_camera/depth_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace mitori::depth_camera {

namespace {

// Vertices are snapped to 1/256 pixel; edge functions are then exact in 64-bit integers
// (clipping keeps every coordinate within the image plus kClipMarginPx).
constexpr int kSubpixelBits = 8;
constexpr int64_t kSubpixel = int64_t{1} << kSubpixelBits;
constexpr double kClipMarginPx = 2.0;
constexpr size_t kClipPlanes = 5;

struct Fixed {
  int64_t x = 0;
  int64_t y = 0;
};

int64_t floor_div(int64_t a, int64_t b) {  // b > 0
  const int64_t q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}

int64_t ceil_div(int64_t a, int64_t b) { return -floor_div(-a, b); }

double plane_value(const Eigen::Vector4d& plane, const Eigen::Vector3d& p) { return plane.head<3>().dot(p) + plane[3]; }

// Where segment a-b meets the plane; computed from the lexicographically smaller end so the
// two faces sharing an edge (which run it in opposite directions) get the identical point.
Eigen::Vector3d intersect(const Eigen::Vector3d& a, double la, const Eigen::Vector3d& b, double lb) {
  const bool a_first = std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
  const Eigen::Vector3d& p = a_first ? a : b;
  const Eigen::Vector3d& q = a_first ? b : a;
  const double lp = a_first ? la : lb;
  const double lq = a_first ? lb : la;
  const double t = lp / (lp - lq);
  return p + t * (q - p);
}

// Sutherland-Hodgman: the part of the convex polygon `in` with plane . (p, 1) >= 0.
void clip(const std::vector<Eigen::Vector3d>& in, const Eigen::Vector4d& plane, std::vector<Eigen::Vector3d>& out) {
  out.clear();
  const size_t n = in.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& a = in[i];
    const Eigen::Vector3d& b = in[(i + 1) % n];
    const double la = plane_value(plane, a);
    const double lb = plane_value(plane, b);
    if (la >= 0) out.push_back(a);
    if ((la >= 0) != (lb >= 0)) out.push_back(intersect(a, la, b, lb));
  }
}

// A pixel centre exactly on an edge belongs to the triangle only if the edge runs "up" (or
// to the right when horizontal); the triangle on the other side runs the same edge the other
// way, so every centre on a shared edge is drawn exactly once.
int64_t edge_bias(const Fixed& from, const Fixed& to) {
  const int64_t dx = to.x - from.x;
  const int64_t dy = to.y - from.y;
  const bool owns = dy < 0 || (dy == 0 && dx > 0);
  return owns ? 0 : -1;
}

// Twice the signed area of (a, b, p): > 0 when p lies to the left of a -> b in image
// coordinates (x right, y down), i.e. inside a triangle with positive area.
int64_t edge_value(const Fixed& a, const Fixed& b, const Fixed& p) {
  return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
}

}  // namespace

std::string RendererConfig::problem() const {
  if (!std::isfinite(near_m) || !(near_m > 0))
    return "near_m = " + std::to_string(near_m) + " must be finite and positive";
  return {};
}

DepthRenderer::DepthRenderer(const camera::Intrinsics& intrinsics, const RendererConfig& config)
    : intrinsics_(intrinsics), config_(config) {
  if (const auto why = intrinsics.problem(); !why.empty())
    throw std::invalid_argument("depth renderer: intrinsics: " + why);
  if (const auto why = config.problem(); !why.empty()) throw std::invalid_argument("depth renderer: " + why);
  const auto& k = intrinsics_;
  const double u_min = -kClipMarginPx;
  const double u_max = static_cast<double>(k.width) - 1.0 + kClipMarginPx;
  const double v_min = -kClipMarginPx;
  const double v_max = static_cast<double>(k.height) - 1.0 + kClipMarginPx;
  // For z > 0, u >= u_min  <=>  fx x + (cx - u_min) z >= 0, and so on.
  clip_planes_[0] = {0, 0, 1, -config_.near_m};
  clip_planes_[1] = {k.fx, 0, k.cx - u_min, 0};
  clip_planes_[2] = {-k.fx, 0, u_max - k.cx, 0};
  clip_planes_[3] = {0, k.fy, k.cy - v_min, 0};
  clip_planes_[4] = {0, -k.fy, v_max - k.cy, 0};
}

int DepthRenderer::add_object(contact::Polyhedron model, const Eigen::Isometry3d& world_T_object) {
  if (!world_T_object.matrix().allFinite())
    throw std::invalid_argument("depth renderer: the pose of '" + model.name + "' is not finite");
  objects_.push_back({std::move(model), world_T_object, true});
  return static_cast<int>(objects_.size()) - 1;
}

const DepthRenderer::Object& DepthRenderer::object(int id) const {
  if (id < 0 || id >= object_count())
    throw std::out_of_range("depth renderer: no object " + std::to_string(id) + " (" + std::to_string(object_count()) +
                            " in the scene)");
  return objects_[static_cast<size_t>(id)];
}

DepthRenderer::Object& DepthRenderer::object(int id) { return const_cast<Object&>(std::as_const(*this).object(id)); }

void DepthRenderer::set_pose(int id, const Eigen::Isometry3d& world_T_object) {
  Object& o = object(id);
  if (!world_T_object.matrix().allFinite())
    throw std::invalid_argument("depth renderer: the pose of '" + o.model.name + "' is not finite");
  o.world_T_object = world_T_object;
}

void DepthRenderer::set_visible(int id, bool visible) { object(id).visible = visible; }
const contact::Polyhedron& DepthRenderer::model(int id) const { return object(id).model; }
const Eigen::Isometry3d& DepthRenderer::pose(int id) const { return object(id).world_T_object; }
bool DepthRenderer::visible(int id) const { return object(id).visible; }

void DepthRenderer::check_buffers(const Eigen::Isometry3d& world_T_camera, size_t depth_size, size_t id_size) const {
  if (depth_size != pixel_count())
    throw std::invalid_argument("depth renderer: the depth buffer holds " + std::to_string(depth_size) +
                                " values, the image has " + std::to_string(pixel_count()));
  if (id_size != 0 && id_size != pixel_count())
    throw std::invalid_argument("depth renderer: the object-id buffer holds " + std::to_string(id_size) +
                                " values, the image has " + std::to_string(pixel_count()));
  if (!world_T_camera.matrix().allFinite())
    throw std::invalid_argument("depth renderer: the camera pose is not finite");
}

void DepthRenderer::render(const Eigen::Isometry3d& world_T_camera, std::span<float> depth_m,
                           std::span<int32_t> object_id) {
  check_buffers(world_T_camera, depth_m.size(), object_id.size());
  rasterize(world_T_camera, depth_m, object_id);  // 1/z into depth_m
  for (float& d : depth_m) d = d > 0 ? 1.0f / d : 0.0f;
}

void DepthRenderer::render_mm(const Eigen::Isometry3d& world_T_camera, std::span<uint16_t> depth_mm,
                              std::span<int32_t> object_id) {
  check_buffers(world_T_camera, depth_mm.size(), object_id.size());
  scratch_depth_.resize(pixel_count());
  rasterize(world_T_camera, scratch_depth_, object_id);
  for (size_t i = 0; i < depth_mm.size(); ++i) {
    const float inv = scratch_depth_[i];
    const double mm = inv > 0 ? std::round(1000.0 / static_cast<double>(inv)) : 0.0;
    depth_mm[i] = mm <= 65535.0 ? static_cast<uint16_t>(mm) : uint16_t{0};
  }
}

void DepthRenderer::rasterize(const Eigen::Isometry3d& world_T_camera, std::span<float> inv_depth,
                              std::span<int32_t> object_id) {
  std::fill(inv_depth.begin(), inv_depth.end(), 0.0f);
  std::fill(object_id.begin(), object_id.end(), kBackground);
  const Eigen::Isometry3d camera_T_world = world_T_camera.inverse(Eigen::Isometry);
  for (size_t id = 0; id < objects_.size(); ++id) {
    const Object& o = objects_[id];
    if (!o.visible) continue;
    const Eigen::Isometry3d camera_T_object = camera_T_world * o.world_T_object;
    const Eigen::Matrix3d rotation = camera_T_object.linear();
    const Eigen::Vector3d translation = camera_T_object.translation();
    camera_vertices_.resize(o.model.vertices.size());
    for (size_t v = 0; v < o.model.vertices.size(); ++v) {
      ClipVertex& cv = camera_vertices_[v];
      cv.p = rotation * o.model.vertices[v] + translation;
      cv.outside = 0;
      for (size_t k = 0; k < kClipPlanes; ++k)
        if (plane_value(clip_planes_[k], cv.p) < 0) cv.outside |= 1u << k;
    }
    for (const contact::Face& face : o.model.faces) {
      const Eigen::Vector3d normal_c = rotation * face.normal;
      const double offset_c = face.offset + normal_c.dot(translation);
      // Back-face culling: the camera centre (the origin) must lie strictly outside the face's
      // plane, normal_c . 0 > offset_c.
      if (!(offset_c < 0)) continue;
      uint32_t any_out = 0;
      uint32_t all_out = ~0u;
      for (int v : face.vertices) {
        const uint32_t out = camera_vertices_[static_cast<size_t>(v)].outside;
        any_out |= out;
        all_out &= out;
      }
      if (all_out != 0) continue;  // wholly outside one clip plane
      polygon_.clear();
      for (int v : face.vertices) polygon_.push_back(camera_vertices_[static_cast<size_t>(v)].p);
      if (any_out != 0) {
        for (size_t k = 0; k < kClipPlanes && polygon_.size() >= 3; ++k) {
          if ((any_out & (1u << k)) == 0) continue;
          clip(polygon_, clip_planes_[k], clipped_);
          std::swap(polygon_, clipped_);
        }
        if (polygon_.size() < 3) continue;
      }
      draw_polygon(polygon_, normal_c, offset_c, static_cast<int32_t>(id), inv_depth, object_id);
    }
  }
}

void DepthRenderer::draw_polygon(const std::vector<Eigen::Vector3d>& polygon, const Eigen::Vector3d& normal_c,
                                 double offset_c, int32_t id, std::span<float> inv_depth,
                                 std::span<int32_t> object_id) {
  const auto& k = intrinsics_;
  const int64_t width = k.width;
  const int64_t height = k.height;
  const bool with_ids = !object_id.empty();
  // On the face's plane n . p = offset, the ray p = z ((u - cx) / fx, (v - cy) / fy, 1) has
  // 1/z = (n . ray) / offset: affine in (u, v), exact for any pixel.
  const double a = normal_c.x() / (k.fx * offset_c);
  const double b = normal_c.y() / (k.fy * offset_c);
  const double c = (normal_c.z() - normal_c.x() * k.cx / k.fx - normal_c.y() * k.cy / k.fy) / offset_c;
  // 1/z is affine over the polygon, so its extremes are at the vertices: clamping to them keeps
  // a centre that snapping let in just outside the face from extrapolating the plane.
  double inv_lo = std::numeric_limits<double>::infinity();
  double inv_hi = 0;
  for (const auto& p : polygon) {
    inv_lo = std::min(inv_lo, 1.0 / p.z());
    inv_hi = std::max(inv_hi, 1.0 / p.z());
  }
  auto snap = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d uv = k.project(p);
    return Fixed{std::llround(uv.x() * kSubpixel), std::llround(uv.y() * kSubpixel)};
  };
  const Fixed p0 = snap(polygon[0]);
  Fixed prev = snap(polygon[1]);
  for (size_t corner = 2; corner < polygon.size(); ++corner) {
    const Fixed p1 = prev;
    const Fixed p2 = snap(polygon[corner]);
    prev = p2;
    const int64_t area = edge_value(p0, p1, p2);
    if (area == 0) continue;
    const Fixed v0 = p0;
    const Fixed v1 = area > 0 ? p1 : p2;
    const Fixed v2 = area > 0 ? p2 : p1;
    const int64_t u_lo = std::max<int64_t>(0, ceil_div(std::min({v0.x, v1.x, v2.x}), kSubpixel));
    const int64_t u_hi = std::min<int64_t>(width - 1, floor_div(std::max({v0.x, v1.x, v2.x}), kSubpixel));
    const int64_t v_lo = std::max<int64_t>(0, ceil_div(std::min({v0.y, v1.y, v2.y}), kSubpixel));
    const int64_t v_hi = std::min<int64_t>(height - 1, floor_div(std::max({v0.y, v1.y, v2.y}), kSubpixel));
    if (u_lo > u_hi || v_lo > v_hi) continue;
    // Edge functions at the first pixel centre and their steps per pixel.
    const Fixed start{u_lo * kSubpixel, v_lo * kSubpixel};
    int64_t row0 = edge_value(v1, v2, start) + edge_bias(v1, v2);
    int64_t row1 = edge_value(v2, v0, start) + edge_bias(v2, v0);
    int64_t row2 = edge_value(v0, v1, start) + edge_bias(v0, v1);
    const int64_t dx0 = -(v2.y - v1.y) * kSubpixel, dy0 = (v2.x - v1.x) * kSubpixel;
    const int64_t dx1 = -(v0.y - v2.y) * kSubpixel, dy1 = (v0.x - v2.x) * kSubpixel;
    const int64_t dx2 = -(v1.y - v0.y) * kSubpixel, dy2 = (v1.x - v0.x) * kSubpixel;
    for (int64_t v = v_lo; v <= v_hi; ++v) {
      int64_t e0 = row0, e1 = row1, e2 = row2;
      double inv = a * static_cast<double>(u_lo) + b * static_cast<double>(v) + c;
      const size_t row = static_cast<size_t>(v * width);
      for (int64_t u = u_lo; u <= u_hi; ++u) {
        if ((e0 | e1 | e2) >= 0) {
          const size_t pixel = row + static_cast<size_t>(u);
          const float z_inv = static_cast<float>(std::clamp(inv, inv_lo, inv_hi));
          if (z_inv > inv_depth[pixel]) {
            inv_depth[pixel] = z_inv;
            if (with_ids) object_id[pixel] = id;
          }
        }
        e0 += dx0;
        e1 += dx1;
        e2 += dx2;
        inv += a;
      }
      row0 += dy0;
      row1 += dy1;
      row2 += dy2;
    }
  }
}

}  // namespace mitori::depth_camera
