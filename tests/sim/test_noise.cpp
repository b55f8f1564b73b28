#include <gtest/gtest.h>

#include <cmath>

#include "noise.hpp"

using rtigen::sim::GaussianNoise;
using rtigen::sim::NoiseStream;

namespace {
std::vector<double> draw(GaussianNoise& g, int n) {
  std::vector<double> out;
  std::vector<double> v(g.size());
  for (int k = 0; k < n; ++k) {
    g.sample(v.data());
    out.insert(out.end(), v.begin(), v.end());
  }
  return out;
}
}  // namespace

TEST(Noise, SameSeedSameSequence) {
  GaussianNoise a(42, NoiseStream::sensor, {1.0, 0.5}), b(42, NoiseStream::sensor, {1.0, 0.5});
  EXPECT_EQ(draw(a, 100), draw(b, 100));
}

TEST(Noise, DifferentSeedOrStreamDiffers) {
  GaussianNoise a(42, NoiseStream::sensor, {1.0}), b(43, NoiseStream::sensor, {1.0}),
      c(42, NoiseStream::actuator, {1.0});
  auto va = draw(a, 10);
  EXPECT_NE(va, draw(b, 10));
  EXPECT_NE(va, draw(c, 10));
}

TEST(Noise, SigmaScalesAndZeroSigmaAddsNothing) {
  GaussianNoise a(7, NoiseStream::sensor, {2.0, 0.0}), b(7, NoiseStream::sensor, {1.0, 0.0});
  auto va = draw(a, 50), vb = draw(b, 50);
  for (std::size_t i = 0; i < va.size(); i += 2) {
    EXPECT_DOUBLE_EQ(va[i], 2.0 * vb[i]);
    EXPECT_EQ(va[i + 1], 0.0);
  }
}

TEST(Noise, SampleMomentsAreStandardNormal) {
  GaussianNoise g(1, NoiseStream::actuator, {3.0});
  auto v = draw(g, 20000);
  double mean = 0, var = 0;
  for (double x : v) mean += x;
  mean /= v.size();
  for (double x : v) var += (x - mean) * (x - mean);
  var /= v.size() - 1;
  EXPECT_NEAR(mean, 0.0, 4 * 3.0 / std::sqrt(20000.0));
  EXPECT_NEAR(std::sqrt(var), 3.0, 0.05);
}

TEST(Noise, AddToAddsTheSameDraws) {
  GaussianNoise a(9, NoiseStream::sensor, {1.0, 1.0}), b(9, NoiseStream::sensor, {1.0, 1.0});
  double base[2] = {10.0, -5.0}, n[2];
  a.add_to(base);
  b.sample(n);
  EXPECT_DOUBLE_EQ(base[0], 10.0 + n[0]);
  EXPECT_DOUBLE_EQ(base[1], -5.0 + n[1]);
}
