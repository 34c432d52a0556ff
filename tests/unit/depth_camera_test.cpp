// The depth camera's pinhole model and its ground-truth renderer: exact depth of planes,
// silhouettes that match the pinhole projection, occlusion and object ids, back-projection
// onto the CAD faces, culling, clipping at the near plane, no cracks.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "depth_camera_test_support.hpp"

namespace mitori::depth_camera {
namespace {

using test::at;
using ::testing::HasSubstr;
using V = Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;

// Where the centre ray of pixel (u, v) meets the world plane z = plane_z: depth along the
// optical axis, or NaN if it does not (parallel or behind the camera).
double ray_plane_depth(const camera::Intrinsics& k, const Eigen::Isometry3d& world_T_camera, double u, double v,
                       double plane_z) {
  const V ray_c = k.back_project(u, v, 1.0);  // z = 1
  const V dir_w = world_T_camera.linear() * ray_c;
  const double s = (plane_z - world_T_camera.translation().z()) / dir_w.z();
  return s > 0 ? s : std::numeric_limits<double>::quiet_NaN();
}

// Whether the centre ray of pixel (u, v) meets the axis-aligned box [lo, hi] (object frame).
bool ray_hits_box(const camera::Intrinsics& k, const Eigen::Isometry3d& object_T_camera, double u, double v,
                  const V& lo, const V& hi) {
  const V origin = object_T_camera.translation();
  const V dir = object_T_camera.linear() * k.back_project(u, v, 1.0);
  double t0 = 0;
  double t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(dir[a]) < 1e-15) {
      if (origin[a] < lo[a] || origin[a] > hi[a]) return false;
      continue;
    }
    double ta = (lo[a] - origin[a]) / dir[a];
    double tb = (hi[a] - origin[a]) / dir[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

// ---------------------------------------------------------------------------------------------
// camera::Intrinsics, camera::look_at, make_box

TEST(Intrinsics, FromFovCentresThePrincipalPointAndSpansTheFov) {
  const camera::Intrinsics k = camera::Intrinsics::from_fov(280, 200, 0.8);
  EXPECT_EQ(k.problem(), "");
  EXPECT_NEAR(k.fx, 140.0 / std::tan(0.4), 1e-12);
  EXPECT_EQ(k.fx, k.fy);
  EXPECT_EQ(k.cx, 139.5);
  EXPECT_EQ(k.cy, 99.5);
  EXPECT_EQ(k.pixel_count(), 56000u);
  // The left and right borders of the image (u = -0.5 and 279.5) are +-0.4 rad off axis.
  EXPECT_NEAR(std::atan(k.back_project(-0.5, k.cy, 1).x()), -0.4, 1e-12);
  EXPECT_NEAR(std::atan(k.back_project(279.5, k.cy, 1).x()), 0.4, 1e-12);
  const V p(0.03, -0.02, 0.7);
  EXPECT_TRUE(k.back_project(k.project(p).x(), k.project(p).y(), 0.7).isApprox(p, 1e-12));
}

TEST(Intrinsics, ProblemRejectsZeroNanNegativeAndOffImagePrincipalPoint) {
  const camera::Intrinsics good = test::thesis_intrinsics();
  auto with = [&](auto change) {
    camera::Intrinsics k = good;
    change(k);
    return k.problem();
  };
  EXPECT_THAT(with([](camera::Intrinsics& k) { k.width = 0; }), HasSubstr("no pixels"));
  EXPECT_THAT(with([](camera::Intrinsics& k) { k.height = 0; }), HasSubstr("no pixels"));
  EXPECT_THAT(with([](camera::Intrinsics& k) { k.fx = 0; }), HasSubstr("fx"));
  EXPECT_THAT(with([](camera::Intrinsics& k) { k.fx = std::nan(""); }), HasSubstr("fx"));
  EXPECT_THAT(with([](camera::Intrinsics& k) { k.fx = std::numeric_limits<double>::infinity(); }), HasSubstr("fx"));
  EXPECT_THAT(with([](camera::Intrinsics& k) { k.fy = -300; }), HasSubstr("fy"));
  EXPECT_THAT(with([](camera::Intrinsics& k) { k.fy = std::nan(""); }), HasSubstr("fy"));
  EXPECT_THAT(with([](camera::Intrinsics& k) { k.cx = std::nan(""); }), HasSubstr("cx"));
  EXPECT_THAT(with([](camera::Intrinsics& k) { k.cx = -1; }), HasSubstr("outside the image"));
  EXPECT_THAT(with([](camera::Intrinsics& k) { k.cx = 280; }), HasSubstr("outside the image"));
  EXPECT_THAT(with([](camera::Intrinsics& k) { k.cy = 200; }), HasSubstr("cy"));
  EXPECT_EQ(with([](camera::Intrinsics& k) {
              k.cx = -0.5;
              k.cy = 199.5;
            }),
            "");  // the image's corner
  EXPECT_NE(camera::Intrinsics::from_fov(280, 200, 0).problem(), "");
  EXPECT_NE(camera::Intrinsics::from_fov(280, 200, kPi).problem(), "");
  EXPECT_NE(camera::Intrinsics::from_fov(0, 200, 0.8).problem(), "");
  EXPECT_NE(camera::Intrinsics::from_fov(280, 200, std::nan("")).problem(), "");
}

TEST(LookAt, BuildsTheOpticalFrame) {
  const Eigen::Isometry3d world_T_camera = camera::look_at(V(0, 0, 0.8), V(0, 0, 0), V::UnitY());
  EXPECT_TRUE(world_T_camera.linear().col(2).isApprox(V(0, 0, -1)));  // looking down
  EXPECT_TRUE(world_T_camera.linear().col(1).isApprox(V(0, -1, 0)));  // image down = -up
  EXPECT_NEAR(world_T_camera.linear().determinant(), 1.0, 1e-12);
  const camera::Intrinsics k = test::thesis_intrinsics();
  const V right_c = world_T_camera.inverse() * V(0.1, 0, 0);
  EXPECT_GT(k.project(right_c).x(), k.cx);  // with up = +y, world +x is to the right
  // Looking along world +x with z up: image right is world -y, image down is -z.
  const Eigen::Isometry3d side = camera::look_at(V(0, 0, 0), V(1, 0, 0), V::UnitZ());
  EXPECT_TRUE(side.linear().col(0).isApprox(V(0, -1, 0)));
  EXPECT_TRUE(side.linear().col(1).isApprox(V(0, 0, -1)));
  EXPECT_THROW(camera::look_at(V(0, 0, 1), V(0, 0, 1), V::UnitZ()), std::invalid_argument);
  EXPECT_THROW(camera::look_at(V(0, 0, 1), V(0, 0, 0), V::UnitZ()), std::invalid_argument);
}

TEST(MakeBox, HasItsSizeWithTheOriginAtTheBottomFace) {
  const contact::Polyhedron box = make_box(0.2, 0.1, 0.05, "table");
  EXPECT_EQ(box.name, "table");
  EXPECT_NEAR(box.volume(), 0.2 * 0.1 * 0.05, 1e-15);
  EXPECT_EQ(box.faces.size(), 6u);
  double z_lo = 1, z_hi = -1;
  for (const V& v : box.vertices) {
    z_lo = std::min(z_lo, v.z());
    z_hi = std::max(z_hi, v.z());
    EXPECT_DOUBLE_EQ(std::abs(v.x()), 0.1);
    EXPECT_DOUBLE_EQ(std::abs(v.y()), 0.05);
  }
  EXPECT_EQ(z_lo, 0.0);
  EXPECT_EQ(z_hi, 0.05);
  EXPECT_THROW(make_box(0, 1, 1), contact::ModelError);
  EXPECT_THROW(make_box(1, -1, 1), contact::ModelError);
  EXPECT_THROW(make_box(1, 1, std::nan("")), contact::ModelError);
}

// ---------------------------------------------------------------------------------------------
// Rendering

TEST(DepthRenderer, PlaneAtKnownDistanceRendersExactDepthEverywhere) {
  for (const camera::Intrinsics& k : {test::thesis_intrinsics(), test::vga_intrinsics()}) {
    DepthRenderer renderer(k);
    const int table = renderer.add_object(make_box(3, 3, 0.05, "table"), at(0, 0, -0.05));
    const Eigen::Isometry3d world_T_camera = camera::look_at(V(0.1, -0.2, 0.8), V(0.1, -0.2, 0), V::UnitY());
    std::vector<float> depth_m(renderer.pixel_count());
    std::vector<uint16_t> depth_mm(renderer.pixel_count());
    std::vector<int32_t> ids(renderer.pixel_count());
    renderer.render(world_T_camera, depth_m, ids);
    for (size_t i = 0; i < depth_m.size(); ++i) {
      ASSERT_NEAR(depth_m[i], 0.8, 1e-6) << "pixel " << i << " of " << k.width << " x " << k.height;
      ASSERT_EQ(ids[i], table);
    }
    std::fill(ids.begin(), ids.end(), 7);
    renderer.render_mm(world_T_camera, depth_mm, ids);
    EXPECT_EQ(std::count(depth_mm.begin(), depth_mm.end(), uint16_t{800}),
              static_cast<std::ptrdiff_t>(depth_mm.size()));
    EXPECT_EQ(std::count(ids.begin(), ids.end(), table), static_cast<std::ptrdiff_t>(ids.size()));
  }
}

TEST(DepthRenderer, TiltedPlaneMatchesTheRayIntersectionAtEveryPixel) {
  const camera::Intrinsics k = test::thesis_intrinsics();
  DepthRenderer renderer(k);
  renderer.add_object(make_box(4, 4, 0.05, "table"), at(0, 0, -0.05));
  // Looking down at about 50 degrees, rolled: depth is z along the optical axis, not range.
  Eigen::Isometry3d world_T_camera = camera::look_at(V(0.2, -0.55, 0.65), V(0, 0, 0), V(0.3, 0, 1));
  std::vector<float> depth_m(renderer.pixel_count());
  renderer.render(world_T_camera, depth_m);
  double worst = 0;
  for (uint32_t v = 0; v < k.height; ++v) {
    for (uint32_t u = 0; u < k.width; ++u) {
      const double expected = ray_plane_depth(k, world_T_camera, u, v, 0.0);
      const double got = depth_m[v * k.width + u];
      worst = std::max(worst, std::abs(got - expected));
    }
  }
  EXPECT_LT(worst, 1e-6);  // float precision at about 1 m
  // Not a fronto-parallel plane in disguise: the depth spans tens of centimetres.
  const auto [lo, hi] = std::minmax_element(depth_m.begin(), depth_m.end());
  EXPECT_GT(*hi - *lo, 0.2f);
}

TEST(DepthRenderer, BoxSilhouetteMatchesThePinholeProjection) {
  const camera::Intrinsics k = test::thesis_intrinsics();
  DepthRenderer renderer(k);
  // Camera frame = world frame. The box's top face (z_box = 0.04) faces the camera at z = 0.7;
  // it spans x in +-0.05, y in +-0.03. Its centre is off axis so the silhouette is asymmetric.
  const double half_x = 0.05, half_y = 0.03, z = 0.7, off_x = 0.031, off_y = -0.017;
  const int box =
      renderer.add_object(make_box(2 * half_x, 2 * half_y, 0.04), at(off_x, off_y, z + 0.04, V::UnitX(), kPi));
  std::vector<float> depth_m(renderer.pixel_count());
  std::vector<int32_t> ids(renderer.pixel_count());
  renderer.render(Eigen::Isometry3d::Identity(), depth_m, ids);
  const double u_lo = k.cx + k.fx * (off_x - half_x) / z, u_hi = k.cx + k.fx * (off_x + half_x) / z;
  const double v_lo = k.cy + k.fy * (off_y - half_y) / z, v_hi = k.cy + k.fy * (off_y + half_y) / z;
  int inside = 0, mismatched = 0;
  for (uint32_t v = 0; v < k.height; ++v) {
    for (uint32_t u = 0; u < k.width; ++u) {
      const double margin = std::min({std::abs(u - u_lo), std::abs(u - u_hi), std::abs(v - v_lo), std::abs(v - v_hi)});
      const bool expected = u > u_lo && u < u_hi && v > v_lo && v < v_hi;
      const size_t i = v * k.width + u;
      const bool got = ids[i] == box;
      inside += expected;
      if (expected != got && margin > 1.0 / 128) ++mismatched;
      if (got) {
        EXPECT_NEAR(depth_m[i], z, 1e-6);
      } else {
        EXPECT_EQ(depth_m[i], 0.0f);
      }
    }
  }
  EXPECT_EQ(mismatched, 0);
  // The silhouette's size: (fx * 0.1 / 0.7) x (fy * 0.06 / 0.7) = 47.3 x 28.4 pixels.
  EXPECT_NEAR(inside, (u_hi - u_lo) * (v_hi - v_lo), (u_hi - u_lo) + (v_hi - v_lo) + 4);
  EXPECT_EQ(std::count(ids.begin(), ids.end(), box), inside);
}

TEST(DepthRenderer, NearerObjectOccludesTheFartherWhateverTheOrder) {
  const camera::Intrinsics k = test::thesis_intrinsics();
  for (bool near_first : {true, false}) {
    DepthRenderer renderer(k);
    // Two boxes facing the camera (the world frame): the near one at 0.6 m covers the left
    // part of the far one at 0.9 m.
    const Eigen::Isometry3d near_pose = at(-0.05, 0, 0.6 + 0.02, V::UnitX(), kPi);
    const Eigen::Isometry3d far_pose = at(0.02, 0, 0.9 + 0.02, V::UnitX(), kPi);
    int near_id = -1, far_id = -1;
    if (near_first) {
      near_id = renderer.add_object(make_box(0.1, 0.1, 0.02, "near"), near_pose);
      far_id = renderer.add_object(make_box(0.2, 0.2, 0.02, "far"), far_pose);
    } else {
      far_id = renderer.add_object(make_box(0.2, 0.2, 0.02, "far"), far_pose);
      near_id = renderer.add_object(make_box(0.1, 0.1, 0.02, "near"), near_pose);
    }
    std::vector<float> depth_m(renderer.pixel_count());
    std::vector<int32_t> ids(renderer.pixel_count());
    renderer.render(Eigen::Isometry3d::Identity(), depth_m, ids);
    auto pixel = [&](const V& p) {
      const Eigen::Vector2d uv = k.project(p);
      return static_cast<size_t>(std::lround(uv.y())) * k.width + static_cast<size_t>(std::lround(uv.x()));
    };
    // Where both are behind each other: the near one.
    const size_t both = pixel(V(-0.03, 0, 0.6));
    EXPECT_EQ(ids[both], near_id);
    EXPECT_NEAR(depth_m[both], 0.6, 1e-6);
    // The far one where the near one is not.
    const size_t far_only = pixel(V(0.1, 0.05, 0.9));
    EXPECT_EQ(ids[far_only], far_id);
    EXPECT_NEAR(depth_m[far_only], 0.9, 1e-6);
    EXPECT_EQ(ids[0], DepthRenderer::kBackground);
    EXPECT_EQ(depth_m[0], 0.0f);
    // Every pixel's depth is its object's.
    for (size_t i = 0; i < ids.size(); ++i) {
      if (ids[i] == near_id) {
        ASSERT_NEAR(depth_m[i], 0.6, 1e-6);
      } else if (ids[i] == far_id) {
        ASSERT_NEAR(depth_m[i], 0.9, 1e-6);
      }
    }
    // The near box (55 x 55 px at 0.6 m) is in front of everything: all of it shows.
    const double side_px = k.fx * 0.1 / 0.6;
    EXPECT_NEAR(static_cast<double>(std::count(ids.begin(), ids.end(), near_id)), side_px * side_px, 4 * side_px);
  }
}

TEST(DepthRenderer, PegPixelsBackProjectOntoThePegsFaces) {
  const camera::Intrinsics k = test::thesis_intrinsics();
  DepthRenderer renderer(k);
  const test::ExperimentScene scene = test::add_experiment(renderer);
  const Eigen::Isometry3d world_T_camera = test::experiment_camera();
  std::vector<float> depth_m(renderer.pixel_count());
  std::vector<uint16_t> depth_mm(renderer.pixel_count());
  std::vector<int32_t> ids(renderer.pixel_count());
  renderer.render(world_T_camera, depth_m, ids);
  renderer.render_mm(world_T_camera, depth_mm);

  // Signed distance to the (convex) peg: max over faces of n . x - offset; 0 on its surface.
  auto peg_distance = [](const V& p) {
    double d = -std::numeric_limits<double>::infinity();
    for (const auto& f : test::peg().faces) d = std::max(d, f.normal.dot(p) - f.offset);
    return d;
  };
  // Distance to the nearest face plane of the (non-convex) block, for points in its bounds.
  auto block_distance = [](const V& p) {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& f : test::block().faces) d = std::min(d, std::abs(f.normal.dot(p) - f.offset));
    const bool in_bounds = (p.cwiseAbs() - V(0.05, 0.05, 1)).maxCoeff() < 1e-4 && p.z() > -1e-4 && p.z() < 0.06 + 1e-4;
    return in_bounds ? d : std::numeric_limits<double>::infinity();
  };
  const Eigen::Isometry3d peg_T_camera = renderer.pose(scene.peg).inverse() * world_T_camera;
  const Eigen::Isometry3d block_T_camera = renderer.pose(scene.block).inverse() * world_T_camera;
  int peg_pixels = 0, block_pixels = 0, table_pixels = 0;
  double worst_peg = 0, worst_peg_mm = 0, worst_block = 0, worst_table = 0;
  for (uint32_t v = 0; v < k.height; ++v) {
    for (uint32_t u = 0; u < k.width; ++u) {
      const size_t i = v * k.width + u;
      const V p_c = k.back_project(u, v, depth_m[i]);
      const V p_c_mm = k.back_project(u, v, depth_mm[i] / 1000.0);
      if (ids[i] == scene.peg) {
        ++peg_pixels;
        worst_peg = std::max(worst_peg, std::abs(peg_distance(peg_T_camera * p_c)));
        worst_peg_mm = std::max(worst_peg_mm, std::abs(peg_distance(peg_T_camera * p_c_mm)));
      } else if (ids[i] == scene.block) {
        ++block_pixels;
        worst_block = std::max(worst_block, block_distance(block_T_camera * p_c));
      } else if (ids[i] == scene.table) {
        ++table_pixels;
        worst_table = std::max(worst_table, std::abs((world_T_camera * p_c).z()));
      }
    }
  }
  EXPECT_GT(peg_pixels, 300);
  EXPECT_GT(block_pixels, 1000);
  EXPECT_GT(table_pixels, 10000);
  EXPECT_EQ(peg_pixels + block_pixels + table_pixels, static_cast<int>(k.pixel_count()));
  EXPECT_LT(worst_peg, 1e-5);     // float depth: micrometres
  EXPECT_LT(worst_peg_mm, 1e-3);  // millimetre depth: within 1 mm
  EXPECT_LT(worst_block, 1e-5);
  EXPECT_LT(worst_table, 1e-5);
}

TEST(DepthRenderer, NoCracksBetweenFacesOrFanTrianglesOfTheHoledBlock) {
  // Every ray that meets the block's bounding box (its convex hull) hits the block: the hole is
  // blind. Seen close, from above and rolled, so its split top face, hole walls and bottom fill
  // much of the image along slanted edges.
  for (const camera::Intrinsics& k : {test::thesis_intrinsics(), test::vga_intrinsics()}) {
    DepthRenderer renderer(k);
    const int block = renderer.add_object(test::block(), at(0.01, -0.02, 0, V::UnitZ(), 0.4));
    const Eigen::Isometry3d world_T_camera = camera::look_at(V(0.05, -0.1, 0.25), V(0, 0, 0.03), V(1, 1, 0.3));
    std::vector<float> depth_m(renderer.pixel_count());
    std::vector<int32_t> ids(renderer.pixel_count());
    renderer.render(world_T_camera, depth_m, ids);
    const Eigen::Isometry3d block_T_camera = renderer.pose(block).inverse() * world_T_camera;
    const V lo(-0.05, -0.05, 0), hi(0.05, 0.05, 0.06);
    int covered = 0, cracks = 0, hole_pixels = 0;
    for (uint32_t v = 1; v + 1 < k.height; ++v) {
      for (uint32_t u = 1; u + 1 < k.width; ++u) {
        bool all = true;  // the pixel and its neighbours' rays all meet the hull
        for (int dv = -1; dv <= 1; ++dv)
          for (int du = -1; du <= 1; ++du)
            all = all && ray_hits_box(k, block_T_camera, u + du * 1.0, v + dv * 1.0, lo, hi);
        if (!all) continue;
        ++covered;
        const size_t i = v * k.width + u;
        if (ids[i] != block || !(depth_m[i] > 0)) ++cracks;
        const V p = block_T_camera * k.back_project(u, v, depth_m[i]);
        if (p.z() < 0.06 - 1e-4) ++hole_pixels;  // a wall or the bottom of the hole
      }
    }
    EXPECT_GT(covered, static_cast<int>(k.pixel_count() / 5));
    EXPECT_GT(hole_pixels, static_cast<int>(k.pixel_count() / 100));
    EXPECT_EQ(cracks, 0) << k.width << " x " << k.height;
  }
}

TEST(DepthRenderer, BackFacesAreCulled) {
  // From inside a box every face turns its back on the camera: nothing is drawn.
  const camera::Intrinsics k = test::thesis_intrinsics();
  DepthRenderer renderer(k);
  renderer.add_object(make_box(1, 1, 1), at(0, 0, -0.5));
  std::vector<float> depth_m(renderer.pixel_count());
  std::vector<int32_t> ids(renderer.pixel_count());
  renderer.render(camera::look_at(V(0, 0, 0), V(0.3, 0.1, -1), V::UnitZ()), depth_m, ids);
  EXPECT_EQ(std::count(depth_m.begin(), depth_m.end(), 0.0f), static_cast<std::ptrdiff_t>(depth_m.size()));
  EXPECT_EQ(std::count(ids.begin(), ids.end(), DepthRenderer::kBackground), static_cast<std::ptrdiff_t>(ids.size()));
  // From 0.3 m above its top, the same box fills the image with its top face (depth 0.3 m),
  // not its bottom face (1.3 m) or its sides.
  renderer.render(camera::look_at(V(0, 0, 0.8), V(0, 0, 0), V::UnitY()), depth_m, ids);
  const auto [lo, hi] = std::minmax_element(depth_m.begin(), depth_m.end());
  EXPECT_NEAR(*lo, 0.3, 1e-6);
  EXPECT_NEAR(*hi, 0.3, 1e-6);
}

TEST(DepthRenderer, GeometryInFrontOfTheNearPlaneIsCutAway) {
  // A camera 2 cm above a large table, looking down at 30 degrees: the table runs from behind
  // the camera to far away, so its top face is clipped at the near plane and the image borders.
  const camera::Intrinsics k = test::thesis_intrinsics();
  RendererConfig config;
  config.near_m = 0.05;
  DepthRenderer renderer(k, config);
  renderer.add_object(make_box(4, 4, 0.05, "table"), at(0, 0, -0.05));
  const Eigen::Isometry3d world_T_camera =
      camera::look_at(V(0, 0, 0.02), V(0, std::cos(kPi / 6), 0.02 - std::sin(kPi / 6)), V::UnitZ());
  std::vector<float> depth_m(renderer.pixel_count());
  renderer.render(world_T_camera, depth_m);
  int cut = 0, drawn = 0, wrong = 0;
  for (uint32_t v = 0; v < k.height; ++v) {
    for (uint32_t u = 0; u < k.width; ++u) {
      const double expected = ray_plane_depth(k, world_T_camera, u, v, 0.0);
      const double got = depth_m[v * k.width + u];
      if (std::abs(expected - config.near_m) < 1e-3) continue;  // on the cut
      if (expected < config.near_m) {
        ++cut;
        wrong += got != 0.0;
      } else {
        ++drawn;
        wrong += std::abs(got - expected) > 1e-6;
      }
    }
  }
  EXPECT_GT(cut, 5000);
  EXPECT_GT(drawn, 5000);
  EXPECT_EQ(wrong, 0);
}

TEST(DepthRenderer, HiddenObjectsAreNotDrawnAndPosesMove) {
  const camera::Intrinsics k = test::thesis_intrinsics();
  DepthRenderer renderer(k);
  const test::ExperimentScene scene = test::add_experiment(renderer);
  std::vector<float> depth_m(renderer.pixel_count());
  std::vector<int32_t> ids(renderer.pixel_count());
  renderer.render(test::experiment_camera(), depth_m, ids);
  const auto peg_pixels = std::count(ids.begin(), ids.end(), scene.peg);
  EXPECT_GT(peg_pixels, 300);
  renderer.set_visible(scene.peg, false);
  EXPECT_FALSE(renderer.visible(scene.peg));
  renderer.render(test::experiment_camera(), depth_m, ids);
  EXPECT_EQ(std::count(ids.begin(), ids.end(), scene.peg), 0);
  renderer.set_visible(scene.peg, true);
  renderer.set_pose(scene.peg, at(0.3, 0.3, 0.5));  // out of view
  renderer.render(test::experiment_camera(), depth_m, ids);
  EXPECT_EQ(std::count(ids.begin(), ids.end(), scene.peg), 0);
  EXPECT_EQ(renderer.object_count(), 3);
  EXPECT_EQ(renderer.model(scene.peg).name, test::peg().name);
}

TEST(DepthRenderer, RejectsBadInput) {
  camera::Intrinsics bad = test::thesis_intrinsics();
  bad.fx = std::nan("");
  EXPECT_THROW(DepthRenderer{bad}, std::invalid_argument);
  RendererConfig config;
  config.near_m = 0;
  EXPECT_THAT(config.problem(), HasSubstr("near_m"));
  EXPECT_THROW(DepthRenderer(test::thesis_intrinsics(), config), std::invalid_argument);

  DepthRenderer renderer(test::thesis_intrinsics());
  const int box = renderer.add_object(make_box(1, 1, 1));
  std::vector<float> small(100);
  std::vector<float> depth_m(renderer.pixel_count());
  std::vector<int32_t> ids(10);
  const Eigen::Isometry3d camera = camera::look_at(V(0, 0, 2), V(0, 0, 0), V::UnitY());
  EXPECT_THROW(renderer.render(camera, small), std::invalid_argument);
  EXPECT_THROW(renderer.render(camera, depth_m, ids), std::invalid_argument);
  Eigen::Isometry3d nan_pose = Eigen::Isometry3d::Identity();
  nan_pose.translation().x() = std::nan("");
  EXPECT_THROW(renderer.render(nan_pose, depth_m), std::invalid_argument);
  EXPECT_THROW(renderer.set_pose(box, nan_pose), std::invalid_argument);
  EXPECT_THROW(renderer.add_object(make_box(1, 1, 1), nan_pose), std::invalid_argument);
  EXPECT_THROW(renderer.set_pose(5, camera), std::out_of_range);
  EXPECT_THROW(renderer.set_visible(-1, false), std::out_of_range);
  EXPECT_NO_THROW(renderer.render(camera, depth_m));
}

// Render times, printed for information only (never asserted: the machine is shared).
TEST(DepthRenderer, RenderTimesOfTheExperimentScene) {
  for (const camera::Intrinsics& k : {test::thesis_intrinsics(), test::vga_intrinsics()}) {
    DepthRenderer renderer(k);
    const test::ExperimentScene scene = test::add_experiment(renderer);
    std::vector<uint16_t> depth_mm(renderer.pixel_count());
    std::vector<uint16_t> first(renderer.pixel_count());
    std::vector<int32_t> ids(renderer.pixel_count());
    const Eigen::Isometry3d camera = test::experiment_camera();
    renderer.render_mm(camera, first, ids);
    constexpr int kFrames = 100;
    double best_ms = 1e9, total_ms = 0;
    for (int f = 0; f < kFrames; ++f) {
      const auto t0 = std::chrono::steady_clock::now();
      renderer.render_mm(camera, depth_mm, ids);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      best_ms = std::min(best_ms, ms);
      total_ms += ms;
    }
    std::printf("[ info     ] render %ux%u table+block+peg (depth mm + ids): mean %.3f ms, best %.3f ms\n", k.width,
                k.height, total_ms / kFrames, best_ms);
    EXPECT_EQ(depth_mm, first);  // rendering is a pure function of the scene
    EXPECT_GT(std::count(ids.begin(), ids.end(), scene.peg), 0);
  }
}

}  // namespace
}  // namespace mitori::depth_camera
