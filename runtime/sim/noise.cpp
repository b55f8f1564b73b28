#include "noise.hpp"

namespace rtigen::sim {

namespace {
std::mt19937_64 seeded(std::uint64_t seed, NoiseStream stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed & 0xffffffffu),
                    static_cast<std::uint32_t>(seed >> 32), static_cast<std::uint32_t>(stream)};
  return std::mt19937_64(seq);
}
}  // namespace

GaussianNoise::GaussianNoise(std::uint64_t seed, NoiseStream stream, std::vector<double> sigma)
    : sigma_(std::move(sigma)), gen_(seeded(seed, stream)) {}

void GaussianNoise::sample(double* out) {
  for (std::size_t i = 0; i < sigma_.size(); ++i) out[i] = sigma_[i] * normal_(gen_);
}

void GaussianNoise::add_to(double* v) {
  for (std::size_t i = 0; i < sigma_.size(); ++i) v[i] += sigma_[i] * normal_(gen_);
}

Dropout::Dropout(std::uint64_t seed, double p) : p_(p), gen_(seeded(seed, NoiseStream::dropout)) {}

bool Dropout::next() { return uniform_(gen_) < p_; }

}  // namespace rtigen::sim
