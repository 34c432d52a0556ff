#include "mitori/world/tremor.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace mitori::world {

uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double uniform01(uint64_t& state) { return static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53; }

Tremor::Tremor(uint64_t seed, size_t channels, double min_hz, double max_hz, size_t components)
    : channels_(channels), components_(components), min_hz_(min_hz), max_hz_(max_hz) {
  if (!(min_hz > 0) || !(max_hz >= min_hz) || !std::isfinite(max_hz))
    throw std::invalid_argument("tremor band [" + std::to_string(min_hz) + ", " + std::to_string(max_hz) +
                                "] Hz: need 0 < min <= max");
  if (channels == 0 || components == 0) throw std::invalid_argument("tremor: need at least one channel and component");
  uint64_t state = seed;
  parts_.reserve(channels * components);
  for (size_t c = 0; c < channels; ++c) {
    double sum = 0;
    const size_t first = parts_.size();
    for (size_t k = 0; k < components; ++k) {
      const double where = (static_cast<double>(k) + uniform01(state)) / static_cast<double>(components);
      const double hz = min_hz + where * (max_hz - min_hz);
      const double phase = 2 * std::numbers::pi * uniform01(state);
      const double weight = 0.5 + 0.5 * uniform01(state);
      sum += weight;
      parts_.push_back({2 * std::numbers::pi * hz, phase, weight});
    }
    for (size_t k = first; k < parts_.size(); ++k) parts_[k].weight /= sum;
  }
}

double Tremor::value(size_t channel, double t_s) const {
  double v = 0;
  for (size_t k = 0; k < components_; ++k) {
    const auto& p = parts_[channel * components_ + k];
    v += p.weight * std::sin(p.omega_rad_s * t_s + p.phase_rad);
  }
  return v;
}

}  // namespace mitori::world
