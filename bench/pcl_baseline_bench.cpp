// A baseline for perception's matcher: PCL's stock ICP (pcl::IterativeClosestPoint, point to
// point, SVD) on the same frames and the same points as mitori's weighted, occlusion-aware
// matcher (services/perception). The observation pipeline runs offline (tools/observation);
// in its frame hook each object's points, exactly as mitori's trackers got them, are matched by
// PCL too: a cloud sampled on the model's faces turned toward the camera at the pose it starts
// from (a grid of at most 1 mm on each; the faces turned away have no data, and in
// model-to-data ICP their samples would only pull toward whatever is nearest), aligned to the
// frame's points. PCL tracks as a
// tracker would: from mitori's pose on the first frame the object is seen (both start from the
// same global answer), then from its own last result, re-initialised from mitori's pose when it
// diverges (counted). Only the alignment is timed; PCL's nearest-neighbour search (FLANN) opens
// an OpenMP region per query, which costs microseconds where system calls are slow (a VM).
// PCL's headers stay in this file: they compile slowly.
//   mitori-bench-pcl-baseline [--width 280 --height 200 --fps 15 --seed 1 --no-fingers]
//                             [--all-faces --grid-mm 1 --max-iterations 50 --max-correspondence-mm 10 --trace]

// PCL's headers come first and under this pragma, which covers the Eigen headers they bring
// in: GCC 12 reports a false -Warray-bounds in Eigen::umeyama (instantiated by PCL's SVD
// estimation) even from system headers (GCC bug 106247, Eigen issue 2506).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
#include <pcl/pcl_config.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#pragma GCC diagnostic pop

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "mitori/contact/solid.hpp"
#include "mitori/observation/score.hpp"
#include "mitori/world/geometry.hpp"
#include "mitori/version.hpp"

namespace {

using namespace mitori;
using Clock = std::chrono::steady_clock;

struct IcpSettings {
  // PCL's defaults are 10 iterations, no correspondence gate and a 0.3 mm step to stop at.
  int max_iterations = 50;
  double max_correspondence_m = 0.01;    // the motion between frames is a few mm
  double transformation_epsilon = 1e-8;  // squared translation step (m^2): 0.1 mm
  // Diverged: the mean squared distance of the model's samples to their nearest frame point
  // (PCL's fitness score, over all samples) above this, or the pose moved further than this.
  // Tracking, the score is 4-7 mm rms (the frame's points lie a few mm apart, the hand hides
  // the peg's top); diverged, 14-20 mm.
  double max_fitness_m2 = 0.008 * 0.008;
  double max_jump_m = 0.05;
  double grid_m = 0.001;
  bool all_faces = false;
};

// Points on every face of `model` (model coordinates), on a grid of at most `step_m` in the
// face's plane; a face smaller than the grid gets its centroid.
std::vector<std::vector<Eigen::Vector3d>> sample_faces(const contact::Polyhedron& model, double step_m) {
  std::vector<std::vector<Eigen::Vector3d>> by_face(model.faces.size());
  for (size_t f = 0; f < model.faces.size(); ++f) {
    const auto& face = model.faces[f];
    const auto vertex = [&](size_t i) -> const Eigen::Vector3d& {
      return model.vertices[static_cast<size_t>(face.vertices[i % face.vertices.size()])];
    };
    const Eigen::Vector3d origin = vertex(0);
    const Eigen::Vector3d u = (vertex(1) - origin).normalized();
    const Eigen::Vector3d v = face.normal.cross(u);
    Eigen::Vector2d lo = Eigen::Vector2d::Zero(), hi = Eigen::Vector2d::Zero();
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < face.vertices.size(); ++i) {
      const Eigen::Vector2d p{(vertex(i) - origin).dot(u), (vertex(i) - origin).dot(v)};
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
      centroid += vertex(i);
    }
    const auto cells = [&](int axis) {
      return std::max(1, static_cast<int>(std::ceil((hi[axis] - lo[axis]) / step_m)));
    };
    const int na = cells(0), nb = cells(1);
    for (int a = 0; a < na; ++a)
      for (int b = 0; b < nb; ++b) {
        const Eigen::Vector3d p = origin + u * (lo.x() + (a + 0.5) * (hi.x() - lo.x()) / na) +
                                  v * (lo.y() + (b + 0.5) * (hi.y() - lo.y()) / nb);
        bool inside = true;  // convex, counter-clockwise seen from outside
        for (size_t i = 0; i < face.vertices.size() && inside; ++i)
          inside = face.normal.dot((vertex(i + 1) - vertex(i)).cross(p - vertex(i))) >= 0.0;
        if (inside) by_face[f].push_back(p);
      }
    if (by_face[f].empty()) by_face[f].push_back(centroid / static_cast<double>(face.vertices.size()));
  }
  return by_face;
}

pcl::PointXYZ to_pcl(const Eigen::Vector3d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}

// One object followed by PCL's ICP through the frames.
class PclTracker {
 public:
  struct Step {
    Eigen::Isometry3d world_T_model;
    double align_ms = 0;
    double fitness_m2 = 0;
    size_t model_points = 0;
    bool reinitialised = false;  // diverged: the next frame starts from mitori's pose
  };

  PclTracker(const contact::Polyhedron& model, const IcpSettings& settings, int min_points)
      : model_(model), samples_(sample_faces(model, settings.grid_m)), settings_(settings), min_points_(min_points) {
    icp_.setMaximumIterations(settings.max_iterations);
    icp_.setMaxCorrespondenceDistance(settings.max_correspondence_m);
    icp_.setTransformationEpsilon(settings.transformation_epsilon);
  }

  // This frame's points (world); `mitori` is mitori's pose for the frame, if it has one.
  std::optional<Step> update(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& camera,
                             const std::optional<Eigen::Isometry3d>& mitori) {
    if (!last_ && mitori) last_ = mitori;
    if (!last_ || points.size() < static_cast<size_t>(min_points_)) return std::nullopt;
    const Eigen::Isometry3d start = *last_;

    // PCL's API takes its clouds by shared pointer.
    auto source = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    const Eigen::Vector3d camera_in_model = start.inverse() * camera;
    for (size_t f = 0; f < model_.faces.size(); ++f) {
      const auto& face = model_.faces[f];
      const auto& on_face = model_.vertices[static_cast<size_t>(face.vertices.front())];
      if (!settings_.all_faces && face.normal.dot(camera_in_model - on_face) <= 0.0) continue;
      for (const auto& p : samples_[f]) source->push_back(to_pcl(p));
    }
    auto target = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    target->reserve(points.size());
    for (const auto& p : points) target->push_back(to_pcl(p));

    Step step;
    pcl::PointCloud<pcl::PointXYZ> aligned;
    const auto t0 = Clock::now();
    icp_.setInputSource(source);
    icp_.setInputTarget(target);
    icp_.align(aligned, start.matrix().cast<float>());
    step.align_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();

    step.world_T_model.matrix() = icp_.getFinalTransformation().cast<double>();
    step.fitness_m2 = icp_.getFitnessScore();
    step.model_points = source->size();
    const bool finite = step.world_T_model.matrix().allFinite();
    const bool diverged = !finite || step.fitness_m2 > settings_.max_fitness_m2 ||
                          (step.world_T_model.translation() - start.translation()).norm() > settings_.max_jump_m;
    if (diverged) {
      step.reinitialised = true;
      last_ = mitori;  // or, when mitori has none this frame, its next one
      if (!finite) step.world_T_model = start;
    } else {
      last_ = step.world_T_model;
    }
    return step;
  }

  size_t samples() const {
    size_t n = 0;
    for (const auto& s : samples_) n += s.size();
    return n;
  }

 private:
  const contact::Polyhedron& model_;
  std::vector<std::vector<Eigen::Vector3d>> samples_;
  IcpSettings settings_;
  int min_points_;
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp_;
  std::optional<Eigen::Isometry3d> last_;
};

// A figure for the tables, "-" where there is none.
std::string cell(double value, bool present) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", value);
  return present ? text : "-";
}

// The q-quantile (nearest rank below) of `values`, "-" when empty.
std::string quantile(std::vector<double> values, double q) {
  if (values.empty()) return cell(0, false);
  const auto k = std::min(values.size() - 1, static_cast<size_t>(q * static_cast<double>(values.size())));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return cell(values[k], true);
}

// One object's figures over a set of frames: where both mitori and PCL have a pose, both errors.
struct ObjectStats {
  int mitori_seen = 0, pcl_posed = 0, both = 0, reinits = 0;
  std::vector<double> mitori_mm, mitori_deg, pcl_mm, pcl_deg, pcl_ms;
  // `same`: the model's motions onto itself, not counted as error.
  void add(const std::optional<Eigen::Isometry3d>& mitori, const std::optional<PclTracker::Step>& pcl,
           const Eigen::Isometry3d& truth, const std::vector<Eigen::Isometry3d>& same) {
    mitori_seen += mitori.has_value();
    if (pcl) {
      ++pcl_posed;
      reinits += pcl->reinitialised;
      pcl_ms.push_back(pcl->align_ms);
    }
    if (!mitori || !pcl) return;
    ++both;
    const auto m = observation::pose_error(*mitori, truth, same);
    const auto p = observation::pose_error(pcl->world_T_model, truth, same);
    mitori_mm.push_back(m.position_mm);
    mitori_deg.push_back(m.angle_deg);
    pcl_mm.push_back(p.position_mm);
    pcl_deg.push_back(p.angle_deg);
  }
};

struct PhaseStats {
  std::string phase;
  int frames = 0;
  ObjectStats peg, block;
  std::vector<double> mitori_ms, pcl_ms;  // per frame: mitori's whole perception; PCL's two alignments
};

void print_accuracy(const char* object, const std::vector<PhaseStats>& phases, ObjectStats PhaseStats::*member) {
  std::printf(
      "\n%s: frames, those with a pose from mitori, from PCL and from both; over the last, position "
      "error (mm) p50 and p90, angle error (deg) p50; PCL's re-initialisations\n",
      object);
  std::printf("%-10s %6s %6s %6s %6s | %8s %8s %8s | %8s %8s %8s | %7s\n", "phase", "frames", "mitori", "pcl", "both",
              "mit p50", "mit p90", "mit deg", "pcl p50", "pcl p90", "pcl deg", "reinit");
  for (const auto& ph : phases) {
    const ObjectStats& s = ph.*member;
    std::printf("%-10s %6d %6d %6d %6d | %8s %8s %8s | %8s %8s %8s | %7d\n", ph.phase.c_str(), ph.frames, s.mitori_seen,
                s.pcl_posed, s.both, quantile(s.mitori_mm, 0.5).c_str(), quantile(s.mitori_mm, 0.9).c_str(),
                quantile(s.mitori_deg, 0.5).c_str(), quantile(s.pcl_mm, 0.5).c_str(), quantile(s.pcl_mm, 0.9).c_str(),
                quantile(s.pcl_deg, 0.5).c_str(), s.reinits);
  }
}

}  // namespace

int main(int argc, char** argv) {
  observation::RunOptions options;
  IcpSettings icp;
  bool no_fingers = false, trace = false;
  double grid_mm = icp.grid_m * 1e3, max_correspondence_mm = icp.max_correspondence_m * 1e3;
  CLI::App app{"PCL's stock ICP next to mitori's weighted matcher, on the same frames and points (no DDS)",
               "mitori-bench-pcl-baseline"};
  app.set_version_flag("--version", std::string("mitori-bench-pcl-baseline ") + mitori::kVersionText);
  app.add_option("--width", options.width, "depth image width, pixels")->capture_default_str();
  app.add_option("--height", options.height, "depth image height, pixels")->capture_default_str();
  app.add_option("--fps", options.fps, "depth frames per second of the demonstration, Hz")->capture_default_str();
  app.add_option("--seed", options.seed, "the demonstration's seed")->capture_default_str();
  app.add_flag("--no-fingers", no_fingers, "without the demonstrator's fingers");
  app.add_flag("--all-faces", icp.all_faces, "sample every face, not only those turned toward the camera");
  app.add_option("--grid-mm", grid_mm, "the model samples' grid on each face, mm")->capture_default_str();
  app.add_option("--max-iterations", icp.max_iterations, "PCL ICP iterations at most")->capture_default_str();
  app.add_option("--max-correspondence-mm", max_correspondence_mm, "PCL ICP's largest point pair distance, mm")
      ->capture_default_str();
  app.add_flag("--trace", trace, "the peg's figures frame by frame, on stderr");
  CLI11_PARSE(app, argc, argv);
  options.fingers = !no_fingers;
  icp.grid_m = grid_mm * 1e-3;
  icp.max_correspondence_m = max_correspondence_mm * 1e-3;

  const auto models = world::PegInHoleModels::load(MITORI_MODELS_DIR);
  PclTracker peg(models.peg, icp, options.perception.grasped.min_points);
  PclTracker block(models.block, icp, options.perception.environment.min_points);
  const auto peg_same = contact::symmetries(models.peg), block_same = contact::symmetries(models.block);

  std::vector<PhaseStats> phases(1);  // the first: all frames; then each phase in the order met
  phases[0].phase = "all";
  const auto frame = [&](const observation::FrameRecord& r, const perception::FramePerception& p) {
    if (r.phase == "empty") return;  // the background frames: nothing to match
    const Eigen::Vector3d camera = p.world_T_camera().translation();
    const auto pose = [](const std::optional<perception::Sighting>& s) {
      return s ? std::optional<Eigen::Isometry3d>(s->fit.world_T_model) : std::nullopt;
    };
    const auto peg_step = peg.update(p.grasped_points(), camera, pose(r.peg));
    const auto block_step = block.update(p.environment_points(), camera, pose(r.block));
    if (trace && peg_step) {
      const auto e = observation::pose_error(peg_step->world_T_model, r.true_peg, peg_same);
      const std::string mitori_mm =
          r.peg
              ? cell(observation::pose_error(r.peg->fit.world_T_model, r.true_peg, peg_same).position_mm, true) + " mm"
              : "-";
      std::fprintf(stderr,
                   "%-9s t %6.2f s  points %4zu, model %5zu  pcl: fitness %5.2f mm rms, error %6.2f mm %5.1f deg, "
                   "%7.1f ms%s  mitori: %s\n",
                   r.phase.c_str(), r.t_s, p.grasped_points().size(), peg_step->model_points,
                   std::sqrt(peg_step->fitness_m2) * 1e3, e.position_mm, e.angle_deg, peg_step->align_ms,
                   peg_step->reinitialised ? " (diverged)" : "", mitori_mm.c_str());
    }
    auto it = std::find_if(phases.begin(), phases.end(), [&](const PhaseStats& s) { return s.phase == r.phase; });
    if (it == phases.end()) {
      phases.push_back({});
      phases.back().phase = r.phase;
      it = phases.end() - 1;
    }
    for (PhaseStats* s : {&phases[0], &*it}) {
      ++s->frames;
      if (r.t_s >= 0) s->peg.add(pose(r.peg), peg_step, r.true_peg, peg_same);
      s->block.add(pose(r.block), block_step, r.true_block, block_same);
      s->mitori_ms.push_back(r.perception_ms);
      if (peg_step || block_step)
        s->pcl_ms.push_back((peg_step ? peg_step->align_ms : 0.0) + (block_step ? block_step->align_ms : 0.0));
    }
  };
  observation::run_observation(models, options, {}, frame);

  std::printf(
      "PCL %s IterativeClosestPoint<PointXYZ> (point to point, SVD; %d iterations at most, correspondences "
      "within %.1f mm, step epsilon %.0e m^2) vs mitori's weighted matcher, on the same frames and points, "
      "at %ux%u, %.0f fps, seed %llu, fingers %s\n",
      PCL_VERSION_PRETTY, icp.max_iterations, icp.max_correspondence_m * 1e3, icp.transformation_epsilon, options.width,
      options.height, options.fps, static_cast<unsigned long long>(options.seed), options.fingers ? "on" : "off");
  std::printf(
      "PCL's model cloud: %s on a %.1f mm grid (peg %zu points, block %zu on all faces); PCL starts from "
      "mitori's pose on the first frame each object is seen (the same global answer), then tracks from its "
      "own last result; re-initialised from mitori's pose when it diverges: its fitness score (all model "
      "samples to their nearest frame point) above %.0f mm rms, or a move of more than %.0f mm in a frame\n",
      icp.all_faces ? "every face" : "the faces turned toward the camera", icp.grid_m * 1e3, peg.samples(),
      block.samples(), std::sqrt(icp.max_fitness_m2) * 1e3, icp.max_jump_m * 1e3);
  print_accuracy("peg (grasped; errors up to its 8 motions onto itself: quarter turns, end for end)", phases,
                 &PhaseStats::peg);
  print_accuracy("block (environment; errors up to its 4 quarter turns)", phases, &PhaseStats::block);

  std::printf(
      "\ntime per frame (ms): mitori's perception (segmentation + both objects' trackers) vs PCL's "
      "alignments only (peg, block, and both)\n");
  std::printf("%-10s %6s | %8s %8s | %8s %8s | %8s %8s | %8s %8s\n", "phase", "frames", "mit p50", "mit p99", "peg p50",
              "peg p99", "blk p50", "blk p99", "pcl p50", "pcl p99");
  for (const auto& ph : phases) {
    const auto mitori = observation::percentiles(ph.mitori_ms);
    const auto peg_ms = observation::percentiles(ph.peg.pcl_ms);
    const auto block_ms = observation::percentiles(ph.block.pcl_ms);
    const auto pcl_ms = observation::percentiles(ph.pcl_ms);
    std::printf("%-10s %6d", ph.phase.c_str(), ph.frames);
    for (const auto& t : {mitori, peg_ms, block_ms, pcl_ms})
      std::printf(" | %8s %8s", cell(t.p50, t.count > 0).c_str(), cell(t.p99, t.count > 0).c_str());
    std::printf("\n");
  }
  return 0;
}
