// mitori-run-pictures: pictures of a live run, for people to look at afterwards. It listens to
// the mesh until stopped (Ctrl-C, SIGTERM or --duration) and writes to --out:
//   depth_NNN_<t>s.png       a depth frame every --every seconds (near is bright, no depth black)
//   <world>_peg_path.svg     for every world on world_truth (the demonstration's "sim", the
//                            robot cell's "cell"): the peg's path in the block's frame, seen
//                            from above and from the side, over the block's outline and its hole
// Nothing here is judged: the world's log and the tests do that.
#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mitori/bridge/geometry.hpp"
#include "mitori/mesh/mesh.hpp"
#include "mitori/runtime/data_files.hpp"
#include "mitori/world/geometry.hpp"
#include "mitori/version.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace mesh = mitori::mesh;
namespace world = mitori::world;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

struct Path {
  Eigen::Isometry3d world_T_block = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Isometry3d> block_T_peg;  // at most one every 20 ms
  int64_t last_ns = 0;
};

bool write_depth_png(const mitori_sensing_DepthFrame& f, const std::filesystem::path& file) {
  if (f.depth._length != static_cast<size_t>(f.width) * f.height || f.width == 0) return false;
  cv::Mat out(static_cast<int>(f.height), static_cast<int>(f.width), CV_8UC1);
  const double near_m = f.min_valid_m, far_m = f.max_valid_m;
  for (uint32_t v = 0; v < f.height; ++v)
    for (uint32_t u = 0; u < f.width; ++u) {
      const double d = f.depth._buffer[v * f.width + u] * static_cast<double>(f.depth_unit_m);
      const double shade = d <= 0 ? 0.0 : 255.0 * std::clamp((far_m - d) / (far_m - near_m), 0.05, 1.0);
      out.at<uint8_t>(static_cast<int>(v), static_cast<int>(u)) = static_cast<uint8_t>(shade);
    }
  return cv::imwrite(file.string(), out);
}

// One view of the block's frame: axis a horizontal, axis b vertical (0 x, 1 y, 2 z).
class Panel {
 public:
  Panel(double x0, double y0, double size, Eigen::Vector2d lo, Eigen::Vector2d hi)
      : x0_(x0), y0_(y0), size_(size), lo_(lo), scale_(size / std::max(hi.x() - lo.x(), hi.y() - lo.y())) {}
  std::string point(const Eigen::Vector2d& p) const {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.1f,%.1f", x0_ + (p.x() - lo_.x()) * scale_,
                  y0_ + size_ - (p.y() - lo_.y()) * scale_);
    return buf;
  }
  std::string polygon(const std::vector<Eigen::Vector2d>& ps, const char* style) const {
    std::string s = "<polygon points=\"";
    for (const auto& p : ps) s += point(p) + " ";
    return s + "\" style=\"" + style + "\"/>\n";
  }
  std::string box(Eigen::Vector2d a, Eigen::Vector2d b, const char* style) const {
    return polygon({a, {b.x(), a.y()}, b, {a.x(), b.y()}}, style);
  }

 private:
  double x0_, y0_, size_;
  Eigen::Vector2d lo_;
  double scale_;
};

std::string path_svg(const std::string& world_id, const Path& path, const world::PairGeometry& g) {
  const double margin = 0.03;
  const Eigen::Vector3d lo = g.block_min_m - Eigen::Vector3d::Constant(margin);
  Eigen::Vector3d hi = g.block_max_m + Eigen::Vector3d::Constant(margin);
  for (const auto& p : path.block_T_peg) hi = hi.cwiseMax(p.translation() + Eigen::Vector3d::Constant(0.01));
  Eigen::Vector3d low = lo;
  for (const auto& p : path.block_T_peg) low = low.cwiseMin(p.translation() - Eigen::Vector3d::Constant(0.01));
  const Panel top(20, 40, 360, {low.x(), low.y()}, {hi.x(), hi.y()});
  const Panel side(420, 40, 360, {low.x(), low.z()}, {hi.x(), hi.z()});
  std::string s =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"800\" height=\"440\" font-family=\"sans-serif\" "
      "font-size=\"13\">\n"
      "<rect width=\"800\" height=\"440\" fill=\"white\"/>\n";
  s += "<text x=\"20\" y=\"22\">" + world_id +
       ": the peg's bottom centre in the block's frame, from above (x, y) and from the side (x, z); " +
       std::to_string(path.block_T_peg.size()) + " poses, red: the end</text>\n";
  const char* block_style = "fill:#ddd;stroke:#555";
  const char* hole_style = "fill:#fff;stroke:#555";
  const Eigen::Vector2d hole_lo = g.hole_centre_m - Eigen::Vector2d(g.hole_half_x_m, g.hole_half_y_m);
  const Eigen::Vector2d hole_hi = g.hole_centre_m + Eigen::Vector2d(g.hole_half_x_m, g.hole_half_y_m);
  s += top.box(g.block_min_m.head<2>(), g.block_max_m.head<2>(), block_style);
  s += top.box(hole_lo, hole_hi, hole_style);
  s += side.box({g.block_min_m.x(), g.block_min_m.z()}, {g.block_max_m.x(), g.block_max_m.z()}, block_style);
  s += side.box({hole_lo.x(), g.hole_bottom_z_m}, {hole_hi.x(), g.top_z_m()}, hole_style);
  std::string top_line, side_line;
  for (const auto& p : path.block_T_peg) {
    top_line += top.point(p.translation().head<2>()) + " ";
    side_line += side.point({p.translation().x(), p.translation().z()}) + " ";
  }
  s += "<polyline points=\"" + top_line + "\" style=\"fill:none;stroke:#06c;stroke-width:1.5\"/>\n";
  s += "<polyline points=\"" + side_line + "\" style=\"fill:none;stroke:#06c;stroke-width:1.5\"/>\n";
  if (!path.block_T_peg.empty()) {
    // The peg where it ended, as its outline seen from the side.
    const Eigen::Isometry3d& end = path.block_T_peg.back();
    std::vector<Eigen::Vector2d> outline;
    for (const auto& c :
         {Eigen::Vector3d(-g.peg_half_x_m, 0, 0), Eigen::Vector3d(g.peg_half_x_m, 0, 0),
          Eigen::Vector3d(g.peg_half_x_m, 0, g.peg_length_m), Eigen::Vector3d(-g.peg_half_x_m, 0, g.peg_length_m)}) {
      const Eigen::Vector3d w = end * c;
      outline.emplace_back(w.x(), w.z());
    }
    s += side.polygon(outline, "fill:none;stroke:#c00;stroke-width:1.5");
    const Eigen::Vector2d e = end.translation().head<2>();
    s += top.box(e - Eigen::Vector2d(g.peg_half_x_m, g.peg_half_y_m),
                 e + Eigen::Vector2d(g.peg_half_x_m, g.peg_half_y_m), "fill:none;stroke:#c00;stroke-width:1.5");
  }
  return s + "</svg>\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Pictures of a live run: depth frames as PNG, each world's peg path as SVG", "mitori-run-pictures"};
  app.set_version_flag("--version", std::string("mitori-run-pictures ") + mitori::kVersionText);
  std::string out;
  int domain = -1;
  double every_s = 2.0, duration_s = 0;
  size_t max_frames = 60;
  app.add_option("-o,--out", out, "the folder to write into (made if missing)")->required();
  app.add_option("--domain", domain, "DDS domain id (default: $MITORI_DOMAIN, else 0)")->check(CLI::Range(0, 232));
  app.add_option("--every", every_s, "time between saved depth frames, s")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-frames", max_frames, "depth frames saved at most")->capture_default_str();
  app.add_option("--duration", duration_s, "stop after this long (0: at Ctrl-C or SIGTERM), s")->capture_default_str();
  std::string parts = mitori::runtime::kDefaultParts;
  app.add_option("--parts", parts, "the part pair the run used: a pair of the models/ catalogue or a folder")
      ->capture_default_str();
  app.footer(
      "Joins the domain beside a running mesh, saves a depth frame from depth_frames every --every seconds\n"
      "as PNG into --out, and when stopped writes each world's peg path (world_truth), in the block's\n"
      "frame from above and from the side, as SVG.\n"
      "\n"
      "Examples:\n"
      "  mitori-run-pictures -o pictures/ --duration 120\n"
      "  mitori-run-pictures -o pictures/ --every 0.5 --max-frames 200 --parts hex_peg");
  CLI11_PARSE(app, argc, argv);
  try {
    std::filesystem::create_directories(out);
    const auto models = world::PegInHoleModels::load(mitori::runtime::parts_dir(parts));
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    const auto qos = mitori::qos::QosConfig::load_default();
    const mesh::Participant participant(static_cast<dds_domainid_t>(domain >= 0 ? domain : mesh::default_domain()),
                                        qos);
    mesh::Reader<mitori_sensing_DepthFrame> frames(participant, "depth_frames");
    mesh::Reader<mitori_sim_WorldTruth> truths(participant, "world_truth");
    std::map<std::string, Path> paths;
    size_t saved = 0;
    const auto start = Clock::now();
    auto next_frame = start;
    std::printf("run pictures into %s: a depth frame every %.1f s, the peg's path of every world at the end\n",
                out.c_str(), every_s);
    std::fflush(stdout);
    while (!g_stop && (duration_s <= 0 || Clock::now() - start < std::chrono::duration<double>(duration_s))) {
      for (const auto& s : truths.take(50ms)) {
        if (!s.valid()) continue;
        Path& path = paths[s.data.world_id];
        if (s.data.header.stamp_ns - path.last_ns < 20'000'000) continue;
        std::optional<Eigen::Isometry3d> peg;
        for (uint32_t i = 0; i < s.data.objects._length; ++i) {
          const auto& o = s.data.objects._buffer[i];
          if (!o.in_view || mitori::bridge::pose_problem(o.world_T_object)) continue;
          const std::string id = o.object_id;
          if (id == "holed_block") path.world_T_block = mitori::bridge::from_idl(o.world_T_object);
          if (id == "peg") peg = mitori::bridge::from_idl(o.world_T_object);
        }
        if (peg) {
          path.block_T_peg.push_back(path.world_T_block.inverse() * *peg);
          path.last_ns = s.data.header.stamp_ns;
        }
      }
      if (saved < max_frames && Clock::now() >= next_frame)
        for (const auto& f : frames.take(0ms)) {
          if (!f.valid()) continue;
          char name[64];
          std::snprintf(name, sizeof name, "depth_%03zu_%05.1fs.png", saved + 1,
                        std::chrono::duration<double>(Clock::now() - start).count());
          if (write_depth_png(f.data, std::filesystem::path(out) / name)) ++saved;
          next_frame =
              Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(every_s));
          break;
        }
    }
    for (const auto& [id, path] : paths) {
      const auto file = std::filesystem::path(out) / (id + "_peg_path.svg");
      std::ofstream(file) << path_svg(id, path, models.geometry);
      std::printf("wrote %s (%zu poses)\n", file.c_str(), path.block_T_peg.size());
    }
    std::printf("wrote %zu depth frames\n", saved);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mitori-run-pictures: %s\n", e.what());
    return 1;
  }
}
