#include "facemap/training/random.hpp"

#include <bit>

#include "facemap/core/error.hpp"

namespace fm::training {

std::uint64_t splitMix64(std::uint64_t& state) {
    state += 0x9e3779b97f4a7c15ULL;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

Random Random::forParticle(std::uint64_t seed, std::uint64_t swarm, std::uint64_t particle) {
    // Each coordinate goes through a full mixing step, so neighbouring seeds, swarms and
    // particles start far apart in the generator's sequence.
    std::uint64_t key = seed;
    key = splitMix64(key) ^ swarm;
    key = splitMix64(key) ^ particle;
    key = splitMix64(key);
    State state{};
    for (std::uint64_t& word : state) {
        word = splitMix64(key);
    }
    if (state == State{}) {
        state[0] = 1;  // unreachable in practice; the all-zero state would be stuck
    }
    return Random(state);
}

Random::Random(const State& state) : state_(state) {
    if (state == State{}) {
        throw Error("random generator state must not be all zero");
    }
}

std::uint64_t Random::next() {
    const std::uint64_t result = std::rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t shifted = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= shifted;
    state_[3] = std::rotl(state_[3], 45);
    return result;
}

}  // namespace fm::training
