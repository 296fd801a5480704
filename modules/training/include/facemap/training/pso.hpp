#pragma once
// Particle swarm optimisation, ALGORITHM.md §7: the original PSO (thesis Fig. 18) and the
// PSO constrained by random inversion of velocity components (Fig. 21), run as several
// independent swarms in lock step. Particles are evaluated in parallel; every particle draws
// from its own random stream and every reduction runs in a fixed order, so a seed gives
// bit-identical results on any number of threads.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "facemap/core/progress.hpp"
#include "facemap/training/objective.hpp"
#include "facemap/training/random.hpp"

namespace fm::training {

enum class PsoVariant { Original, Constrained };

[[nodiscard]] std::string_view toString(PsoVariant variant);  // "original", "constrained"
// Throws fm::Error naming the accepted values.
[[nodiscard]] PsoVariant parsePsoVariant(std::string_view text);

struct TrainingOptions {
    PsoVariant variant = PsoVariant::Constrained;
    int particles = 50;    // per swarm
    int swarms = 10;       // independent swarms, one seed stream each
    int iterations = 100;  // limit on evaluation rounds
    std::uint64_t seed = 1;
    // Stop once the median of the swarm bests is <= this (thesis 4.1's stopping rule).
    std::optional<double> targetFitness;

    // Throws fm::Error naming the bad field.
    void validate() const;
};

struct Particle {
    std::vector<double> position;
    std::vector<double> velocity;
    std::vector<double> bestPosition;
    double fitness = 0.0;      // of `position`, from the latest evaluation
    double bestFitness = 0.0;  // +inf before the first evaluation
    Random random{Random::forParticle(0, 0, 0)};
};

struct Swarm {
    std::vector<Particle> particles;
    std::vector<double> bestPosition;
    double bestFitness = 0.0;
};

struct IterationRecord {
    int iteration = 0;                     // 1-based evaluation round
    std::vector<double> swarmBest;         // best fitness of each swarm so far
    double median = 0.0;                   // of swarmBest (mean of the middle two when even)
    std::int64_t mappingRunsPerSwarm = 0;  // iteration x particles, as the thesis counts
    std::int64_t mappingRunsTotal = 0;     // over all swarms
};

// Everything a run needs to continue exactly: saved as a checkpoint after every iteration.
// It is always the state right after an evaluation round and before the velocity update that
// would follow it, so a finished run and an interrupted one resume the same way.
struct TrainingState {
    TrainingOptions options;
    std::vector<Interval> bounds;
    int iteration = 0;  // evaluation rounds done
    std::vector<Swarm> swarms;
    std::vector<IterationRecord> history;

    [[nodiscard]] int dimensions() const { return static_cast<int>(bounds.size()); }
    // The swarm with the lowest best fitness (the first of equals); -1 before evaluation.
    [[nodiscard]] int bestSwarm() const;
};

enum class StopReason { IterationLimit, TargetReached, Cancelled };
[[nodiscard]] std::string_view toString(StopReason reason);

[[nodiscard]] double median(std::span<const double> values);

// The initial state: per particle, position then velocity drawn from its own stream.
// Original: x ~ U(0, 1), v ~ U(-0.5, 0.5). Constrained: x uniform in the bounds,
// v ~ U(-w/2, w/2) with w the width of the bounds.
[[nodiscard]] TrainingState initialTrainingState(const TrainingOptions& options,
                                                 std::vector<Interval> bounds);

// One velocity and position update of one particle towards `swarmBest` (Fig. 18, Fig. 21).
// Draws (constrained) s, then the swarm-term vector, then the personal-term vector.
void updateParticle(Particle& particle, std::span<const double> swarmBest, PsoVariant variant,
                    std::span<const Interval> bounds);
// The same with the random numbers given, for tests and for documentation: `adjust` is
// s = 2 rand(1) + 1 (ignored by the original PSO).
void updateParticleWith(Particle& particle, std::span<const double> swarmBest, PsoVariant variant,
                        std::span<const Interval> bounds, std::span<const double> swarmTermRandom,
                        std::span<const double> personalTermRandom, double adjust);

// Called after every iteration with the state; the place to write a checkpoint.
using IterationObserver = std::function<void(const TrainingState&)>;

class SwarmTrainer {
  public:
    // A new run: draws the initial swarms. Throws fm::Error on bad options.
    SwarmTrainer(const Objective& objective, const TrainingOptions& options);
    // Continues a saved run; throws fm::Error if the state does not fit the objective.
    SwarmTrainer(const Objective& objective, TrainingState state);
    ~SwarmTrainer();
    SwarmTrainer(const SwarmTrainer&) = delete;
    SwarmTrainer& operator=(const SwarmTrainer&) = delete;

    // Threads that evaluate particles; 0 = every core. Does not change any result.
    void setThreads(int threads);
    // Raise (continue a finished run) or lower the iteration limit; adjust the target.
    void setIterationLimit(int iterations);
    void setTargetFitness(std::optional<double> target);

    // Evaluates and updates until a stop condition holds. `observer` runs after every
    // iteration; `progress` after every iteration, returning false stops the run there
    // (StopReason::Cancelled) with the state complete and resumable.
    StopReason run(const IterationObserver& observer = {}, const ProgressCallback& progress = {});

    [[nodiscard]] const TrainingState& state() const { return state_; }

  private:
    void evaluateRound();
    void updateRound();
    [[nodiscard]] std::optional<StopReason> limitReached() const;

    const Objective& objective_;
    TrainingState state_;
    int threads_ = 0;
    struct Parallel;
    std::unique_ptr<Parallel> parallel_;
};

// The per-iteration CSV: iteration, mapping runs, median, then one column per swarm.
// Numbers in their shortest exact form, so equal runs give equal bytes.
[[nodiscard]] std::string historyCsv(const TrainingState& state);
// Shortest decimal text that reads back to exactly `value` ("inf", "-inf", "nan" otherwise).
[[nodiscard]] std::string formatExact(double value);

}  // namespace fm::training
