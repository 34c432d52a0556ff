// Physiological hand tremor as a deterministic, band-limited signal. Pure, no global state.
//
// Each channel is a sum of `components` sinusoids whose frequencies are spread over
// [min_hz, max_hz] (one per equal sub-band, at a random place in it), with random phases and
// random weights in [0.5, 1] normalised to sum to 1: so |value(c, t)| <= 1 at every t, the
// spectrum has no energy outside the band, and over a few seconds the peak comes close to 1.
// The same seed gives the same signal on every platform (splitmix64, no <random> distributions,
// whose results differ between standard libraries).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mitori::world {

class Tremor {
 public:
  // Throws std::invalid_argument unless 0 < min_hz <= max_hz and channels, components > 0.
  Tremor(uint64_t seed, size_t channels, double min_hz, double max_hz, size_t components = 6);

  size_t channels() const { return channels_; }
  double min_hz() const { return min_hz_; }
  double max_hz() const { return max_hz_; }

  // The channel's value at t, in [-1, 1]; its time derivative is at most 2 pi max_hz.
  double value(size_t channel, double t_s) const;

 private:
  struct Component {
    double omega_rad_s;
    double phase_rad;
    double weight;
  };
  size_t channels_;
  size_t components_;
  double min_hz_;
  double max_hz_;
  std::vector<Component> parts_;  // channels_ x components_
};

// splitmix64: the seed-derivation and random-number step used throughout the world.
uint64_t splitmix64(uint64_t& state);
// A uniform double in [0, 1) from the next splitmix64 step (53 bits).
double uniform01(uint64_t& state);

}  // namespace mitori::world
