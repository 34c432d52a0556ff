// Part pairs drawn at random from a seed: parts nobody tuned on. The catalogue (catalogue.hpp)
// is what mitori is developed and tuned with; figures meant to say how mitori does on a lab's
// parts are measured on pairs from here, whose seeds the tuning never used.
#pragma once

#include <cstdint>

#include "mitori/parts/catalogue.hpp"

namespace mitori::parts {

// A pair named "random-<seed>": a peg of a rectangular, regular 3- to 8-sided or L section,
// 18-40 mm wide and 60-100 mm long, in a block of at most 120 mm with one hole, blind (25 mm
// deep or more) or through, with a clearance of 0.05-0.5 mm, sometimes turned and chamfered,
// placed so the top face beside it (+x side) holds the peg put down (put_down_strip_m >= the
// peg's width + 5 mm). The same seed gives the same pair.
PairSpec random_pair(uint64_t seed);

}  // namespace mitori::parts
