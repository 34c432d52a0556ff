// Part models made from a cross-section: a prismatic peg, and a box with one prismatic hole
// for it. The results are contact::Polyhedron models (validated: closed, outward, convex faces)
// in metres, ready for to_off. Pure: Eigen and mitori::contact only.
//
// Non-convex faces (a top face with its hole, an L's caps, the bottom of an L hole) are split
// into convex pieces; the pieces of a face join along flat edges, which take no part in
// contacts, so to the contact analysis each is still one face.
#pragma once

#include <Eigen/Core>

#include <string>

#include "mitori/contact/polyhedron.hpp"
#include "mitori/parts/section.hpp"

namespace mitori::parts {

// Setup checks leave at least this much material beside and under a hole: thinner walls are
// not what a lab machines, and a model with them would hide mistakes in a spec.
inline constexpr double kMinWall_m = 0.002;

// `section` extruded from z = 0 to z = length_m: the origin is at the centre (the section's
// origin, its area centroid for the section makers) of the bottom face, z along the axis.
// Vertices: the bottom ring, then the top ring, in the section's order. Faces: bottom, top,
// then the sides (side i between section points i and i+1); for a non-convex section the sides
// come first, then the pieces of the bottom and of the top (see the note in maker.cpp).
// Throws std::invalid_argument naming the field at fault.
contact::Polyhedron prism_peg(const Section& section, double length_m, std::string name);

struct HoleSpec {
  Section section;  // the peg's section; the hole's wall is it grown by the clearance
  double clearance_m = 0;
  Eigen::Vector2d centre_m{0, 0};  // of the section's origin on the top face, block coordinates
  double yaw_rad = 0;              // the section turned about z, counter-clockwise seen from above
  double depth_m = 0.04;           // from the top face, chamfer included; blind holes only
  bool through = false;            // runs the block's height, depth_m ignored
  double chamfer_m = 0;            // 45-degree chamfer at the mouth, this deep and this wide
};

struct BlockSpec {
  Eigen::Vector3d size_m{0.1, 0.1, 0.06};  // x, y, height
  HoleSpec hole;
};

// A box, origin at the centre of its bottom face, z up, with one hole through its top face:
// the wall's section is offset(hole.section, clearance) turned by yaw and moved to centre; with
// a chamfer the mouth at the top face is offset(section, clearance + chamfer) and the sloped
// faces meet the walls chamfer_m below the top face. Vertices: the box's bottom corners, its top
// corners, the mouth ring, the ring where chamfer meets wall (with a chamfer), the ring at the
// hole's bottom (z = 0 for a through hole). Faces: the box's bottom, its four sides (-y, +x,
// +y, -x), the top face's pieces, the chamfer faces, the walls, the hole bottom's pieces; a
// through hole puts the sides first (its bottom face is split). Throws std::invalid_argument
// naming the field and value at fault: a hole (chamfer included) not inside the top face with
// a wall of kMinWall_m, a blind hole leaving less floor than that, a chamfer not shallower than
// the hole, a negative clearance, a bad section, ...
contact::Polyhedron holed_block(const BlockSpec& spec, std::string name);

}  // namespace mitori::parts
