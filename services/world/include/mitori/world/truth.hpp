// The contact-state sequence of a demonstration's truth: the demonstration sampled at a frame
// rate, mitori::contact's detection run on the true poses of the peg and the block, and runs of
// frames with the same contact relation collapsed into one state. Later stages (perception,
// task recognition) are scored against it. Pure: Eigen and libs/contact.
#pragma once

#include <string>
#include <tuple>
#include <vector>

#include "mitori/contact/detection.hpp"
#include "mitori/contact/transitions.hpp"
#include "mitori/world/demonstration.hpp"
#include "mitori/world/geometry.hpp"

namespace mitori::world {

// The contact tolerance of libs/contact's tests and analysis, 0.1 mm.
inline constexpr double kContactToleranceM = 1e-4;

// The truth's contact tolerance for a pair: kContactToleranceM beyond the fit's play
// (PairGeometry::play_m). A hole with clearance holds the peg wherever in it the peg floats,
// against one wall and the play away from the one opposite or centred between them: the task's
// contact state (what the thesis's zero-clearance analysis calls "in the hole, the walls on
// every side") is the same in each. A tighter tolerance would make it depend on where within the
// play the demonstrator's tremor put the peg, which no camera sees to a tenth of a millimetre.
double truth_tolerance_m(const PairGeometry& geometry);

// How long the demonstration must hold a relation for it to be one of the task's states:
// shorter ones are passages between two states, not states the demonstrator meant (with a
// clearance, the peg's corners cross the tolerance zone one after another as it drops into the
// hole or lifts off the rim, each for a frame or two). 0.2 s is three frames at 15 fps, the
// fewest in which any recognizer can tell a state from a frame's noise; no state of the
// thesis's task is that short (the shortest, the peg over the rim, lasts about 0.8 s).
inline constexpr double kMinDwellS = 0.2;

// A relation's identity: its elements' (type, grasped feature, environment feature, singular),
// sorted. Two frames are in the same state when their keys are equal (the contact points move
// while sliding; the features touching do not).
using ContactKey = std::vector<std::tuple<int, int, int, bool>>;
ContactKey contact_key(const contact::ContactRelation& relation);

struct ContactRun {
  ContactKey key;
  contact::ContactRelation relation;   // at the run's first frame
  contact::RelationAnalysis analysis;  // of that relation
  contact::StateDofs dofs;             // its DOFs in the six kinds of transitions.hpp
  double first_s = 0;                  // time of the first and the last frame of the run
  double last_s = 0;
  size_t frames = 0;
  Phase phase = Phase::kApproach;  // the demonstration's phase at the first frame
};

// The DOF signature of a state, e.g. "T m2 d1 | R m1 d2" or, for a singular one,
// "T m1 tsm1 sd1 | R ... singular": the nonzero kinds of state_dofs() in order
// (m maintaining, d detaching, c constraining, tsm true singular maintaining, sd singular
// detaching, sc singular constraining).
std::string dof_signature(const ContactRun& run);
std::string dof_signature(const contact::StateDofs& dofs, bool singular);

// Samples frames at t = k / frame_rate_hz for k = 0 .. floor(duration * rate) and returns the
// collapsed runs in time order.
//
// Detection runs on Sample::block_T_peg against the block at the identity, and the elements are
// then expressed in world coordinates; the analysis is that of the block-frame relation. The
// relation depends only on the relative pose, and computing it there makes the truth exactly
// the same wherever the block stands: libs/contact's detection is not frame-independent at a
// zero-clearance fit (faces that coincide exactly in the block frame coincide only to rounding
// in a turned world frame, and its adjacency test then drops the rim's corners under the peg
// for the last 0.8 mm of the slide and the first 0.8 mm of the insertion, two extra states). A relation that holds for less than a frame period (the peg
// passing a vertex on its way) can fall between frames, so at camera rates the sequence is the
// one at 1 kHz with some such brief states left out. Runs held for less than min_dwell_s are
// passages (see kMinDwellS) and are left out too; the runs on either side of one join when
// they are the same state. Throws std::invalid_argument on a frame rate or tolerance that is
// not finite and positive, or a dwell that is negative. Tolerance 0: the pair's,
// truth_tolerance_m(models.geometry).
std::vector<ContactRun> truth_contact_sequence(const Demonstration& demonstration, const PegInHoleModels& models,
                                               double frame_rate_hz, double tolerance_m = 0,
                                               double min_dwell_s = kMinDwellS);

}  // namespace mitori::world
