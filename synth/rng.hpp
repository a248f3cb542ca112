// A small, fully specified random number generator (xoshiro256** seeded by splitmix64) with
// its own uniform/normal/categorical draws, so a seed gives byte-identical synthetic trees on
// every standard library (std:: distributions are implementation-defined).
//   Rng rng(derive_seed(seed, "video", 17));  double u = rng.uniform();  int k = rng.categorical(p);
// Thread safety: one Rng per thread; not shareable.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace curbside::data::synth {

inline uint64_t splitmix64(uint64_t& x) {
  uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// Mixes a base seed with a purpose string and an index (FNV-1a over the string).
inline uint64_t derive_seed(uint64_t seed, const std::string& purpose, uint64_t index) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : purpose) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  uint64_t x = seed ^ (h + 0x632BE59BD9B4E019ULL * (index + 1));
  return splitmix64(x);
}

class Rng {
 public:
  explicit Rng(uint64_t seed) {
    for (auto& s : s_) s = splitmix64(seed);
  }
  uint64_t next() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [lo, hi] (inclusive); modulo bias is < 2^-40 for the small ranges used.
  int uniform_int(int lo, int hi) {
    const uint64_t span = static_cast<uint64_t>(hi - lo) + 1;
    return lo + static_cast<int>(next() % span);
  }
  bool bernoulli(double p) { return uniform() < p; }
  // Standard normal by Box–Muller (one value per call; the pair's second value is discarded
  // so the stream position does not depend on call history).
  double normal() {
    double u1 = uniform();
    if (u1 < 1e-300) u1 = 1e-300;
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  double normal(double mean, double sd) { return mean + sd * normal(); }
  // Index drawn with probabilities p (need not be normalised).
  template <typename Container>
  int categorical(const Container& p) {
    double total = 0;
    for (double v : p) total += v;
    double u = uniform() * total;
    int i = 0;
    for (double v : p) {
      if (u < v) return i;
      u -= v;
      ++i;
    }
    return i - 1;
  }
  template <typename T>
  const T& pick(const std::vector<T>& v) {
    return v[static_cast<size_t>(uniform_int(0, static_cast<int>(v.size()) - 1))];
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

}  // namespace curbside::data::synth
