#pragma once
// The random stream of one particle: xoshiro256** seeded through SplitMix64.
// Chosen over std::mt19937_64 because its whole state is four words (a checkpoint of 500
// particles stays small) and both algorithms are fixed here, not by a standard library, so a
// seed means the same draws on every platform.

#include <array>
#include <cstdint>

namespace fm::training {

class Random {
  public:
    using State = std::array<std::uint64_t, 4>;

    // The stream of particle `particle` of swarm `swarm` in a run seeded with `seed`.
    [[nodiscard]] static Random forParticle(std::uint64_t seed, std::uint64_t swarm,
                                            std::uint64_t particle);
    // Throws fm::Error for the all-zero state, from which xoshiro never leaves.
    explicit Random(const State& state);

    std::uint64_t next();
    // The top 53 bits as a double in [0, 1).
    double uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
    // lower + (upper - lower) * uniform01().
    double uniform(double lower, double upper) { return lower + (upper - lower) * uniform01(); }

    [[nodiscard]] const State& state() const { return state_; }
    friend bool operator==(const Random&, const Random&) = default;

  private:
    State state_;
};

// One SplitMix64 step: advances `state` and returns the next output.
std::uint64_t splitMix64(std::uint64_t& state);

}  // namespace fm::training
