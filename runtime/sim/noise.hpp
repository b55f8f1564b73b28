#pragma once
// Seeded Gaussian noise: std::mt19937_64 and std::normal_distribution.
//
// Each noise source (actuator, sensor) has its own stream, seeded from (seed, stream) by
// std::seed_seq, so turning one source on or off does not change the other's sequence, and
// every component is drawn every sample (also with sigma 0), so a change to one sigma does
// not shift the others. The same seed gives the same sequence with the same standard
// library (std::normal_distribution's algorithm is implementation-defined, so libstdc++
// and libc++ sequences differ).
#include <cstdint>
#include <random>
#include <vector>

namespace rtigen::sim {

enum class NoiseStream : std::uint32_t { actuator = 1, sensor = 2, dropout = 3 };

class GaussianNoise {
 public:
  GaussianNoise(std::uint64_t seed, NoiseStream stream, std::vector<double> sigma);
  std::size_t size() const { return sigma_.size(); }
  // v[i] += sigma[i] * N(0, 1) for i < size(); nothing if size() == 0.
  void add_to(double* v);
  // The next draw, without adding.
  void sample(double* out);

 private:
  std::vector<double> sigma_;
  std::mt19937_64 gen_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

// Sensor dropout: whether a sample's measurement is lost, with probability p, from a
// stream of its own (one draw per call, also when p is 0 or 1).
class Dropout {
 public:
  Dropout(std::uint64_t seed, double p);
  bool next();

 private:
  double p_;
  std::mt19937_64 gen_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

}  // namespace rtigen::sim
