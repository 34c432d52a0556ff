// mitori-bench-contact [MODELS_DIR]: time of one motion-DOF analysis (libs/contact) for
// relations of 1, 4, 12 and 24 contacts, and of contact detection between the shipped peg and
// holed block; prints median and p99. Goals: <= 20 us median at 12 contacts; detection well
// inside a 33 ms frame.
#include <CLI/CLI.hpp>
#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "mitori/contact/detection.hpp"
#include "mitori/contact/motion_dofs.hpp"
#include "mitori/version.hpp"

namespace {

using mitori::contact::ContactElement;
using mitori::contact::ContactType;
using V = Eigen::Vector3d;

ContactElement vf(const V& p, const V& n) {
  ContactElement e;  // edges stay zero (aggregate {} would leave Eigen storage uninitialised)
  e.point = p;
  e.normal = n;
  return e;
}

// The two faces of a 2 cm cube normal to `axis`, held at their four corners each.
void add_walls(std::vector<ContactElement>& c, const V& axis) {
  const V u = axis.unitOrthogonal();
  const V w = axis.cross(u);
  for (double a : {-0.01, 0.01})
    for (double b : {-0.01, 0.01}) {
      c.push_back(vf(-0.01 * axis + a * u + b * w, axis));
      c.push_back(vf(0.01 * axis + a * u + b * w, -axis));
    }
}

struct Case {
  const char* name;
  std::vector<ContactElement> contacts;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  out.push_back({"point on a plane", {vf(V(0.1, 0.2, 0.3), V::UnitZ())}});
  std::vector<ContactElement> table;
  for (double x : {-0.05, 0.05})
    for (double y : {-0.03, 0.03}) table.push_back(vf(V(x, y, 0), V::UnitZ()));
  out.push_back({"block on a table", table});
  std::vector<ContactElement> slot;
  add_walls(slot, V::UnitX());
  for (double x : {-0.01, 0.01})
    for (double y : {-0.01, 0.01}) slot.push_back(vf(V(x, y, -0.01), V::UnitZ()));
  out.push_back({"cube at the bottom of a slot", slot});
  std::vector<ContactElement> boxed;
  add_walls(boxed, V::UnitX());
  add_walls(boxed, V::UnitY());
  add_walls(boxed, V::UnitZ());
  out.push_back({"cube held on all six faces", boxed});
  return out;
}

}  // namespace

// Contact detection between the shipped peg and holed block, in the thesis's states.
void detection(const std::string& models_dir) {
  using mitori::contact::Polyhedron;
  const auto peg = Polyhedron::load(models_dir + "/peg.off");
  const auto block = Polyhedron::load(models_dir + "/block.off");
  std::printf("\n%-36s %9s %10s %10s %8s\n", "detection: peg and holed block", "contacts", "p50 (us)", "p99 (us)",
              "runs");
  const std::pair<const char*, V> states[] = {{"free", V(0.032, 0, 0.12)},
                                              {"on the top face", V(0.032, 0, 0.06)},
                                              {"slid to the rim (singular)", V(0.025, 0, 0.06)},
                                              {"entering the hole", V(0, 0, 0.04)},
                                              {"at the bottom", V(0, 0, 0.02)}};
  for (const auto& [name, position] : states) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = position;
    constexpr int kRuns = 5000;
    std::vector<double> us;
    size_t contacts = 0;
    for (int i = 0; i < kRuns; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto r = mitori::contact::detect_contacts(peg, pose, block, Eigen::Isometry3d::Identity(), 1e-4);
      const auto t1 = std::chrono::steady_clock::now();
      contacts = r.contacts.size();
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    std::sort(us.begin(), us.end());
    std::printf("%-36s %9zu %10.2f %10.2f %8d\n", name, contacts, us[us.size() / 2], us[us.size() * 99 / 100], kRuns);
  }
}

int main(int argc, char** argv) {
  CLI::App app{"The motion-DOF analysis (thesis ch. 2) of the relations the peg-in-hole passes through, timed",
               "mitori-bench-contact"};
  app.set_version_flag("--version", std::string("mitori-bench-contact ") + mitori::kVersionText);
  std::string models_dir = MITORI_MODELS_DIR;
  app.add_option("models_dir", models_dir, "the CAD models' folder (a pair: peg.off and block.off)")
      ->capture_default_str();
  app.footer("Prints, per relation, its contacts and the median and p99 time of one analysis (us) over 20000 runs.");
  CLI11_PARSE(app, argc, argv);
  std::printf("%-36s %9s %10s %10s %8s\n", "relation", "contacts", "p50 (us)", "p99 (us)", "runs");
  for (const auto& c : cases()) {
    constexpr int kRuns = 20000;
    std::vector<double> us;
    us.reserve(kRuns);
    int sink = 0;
    for (int i = 0; i < 200; ++i) sink += mitori::contact::analyze_motion(c.contacts).motion.maintaining;
    for (int i = 0; i < kRuns; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      sink += mitori::contact::analyze_motion(c.contacts).motion.maintaining;
      const auto t1 = std::chrono::steady_clock::now();
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    std::sort(us.begin(), us.end());
    std::printf("%-36s %9zu %10.2f %10.2f %8d\n", c.name, c.contacts.size(), us[us.size() / 2],
                us[us.size() * 99 / 100], kRuns);
    if (sink < 0) std::puts("");  // keeps the calls from being optimised away
  }
  detection(models_dir);
}
