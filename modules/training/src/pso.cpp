#include "facemap/training/pso.hpp"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

#include "facemap/core/error.hpp"

namespace fm::training {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Fig. 18's initialisation ranges of the original PSO.
constexpr Interval kOriginalPosition{0.0, 1.0};
constexpr Interval kOriginalVelocity{-0.5, 0.5};
}  // namespace

std::string_view toString(PsoVariant variant) {
    return variant == PsoVariant::Original ? "original" : "constrained";
}

PsoVariant parsePsoVariant(std::string_view text) {
    if (text == "original") {
        return PsoVariant::Original;
    }
    if (text == "constrained") {
        return PsoVariant::Constrained;
    }
    throw Error("unknown PSO variant '" + std::string(text) +
                "' (expected 'original' or 'constrained')");
}

std::string_view toString(StopReason reason) {
    switch (reason) {
        case StopReason::IterationLimit:
            return "iteration limit";
        case StopReason::TargetReached:
            return "target fitness reached";
        case StopReason::Cancelled:
            return "cancelled";
    }
    return "?";
}

void TrainingOptions::validate() const {
    if (particles < 1) {
        throw Error::atField("training options", "particles", "must be at least 1");
    }
    if (swarms < 1) {
        throw Error::atField("training options", "swarms", "must be at least 1");
    }
    if (iterations < 1) {
        throw Error::atField("training options", "iterations", "must be at least 1");
    }
    if (targetFitness && std::isnan(*targetFitness)) {
        throw Error::atField("training options", "targetFitness", "must be a number");
    }
}

int TrainingState::bestSwarm() const {
    if (iteration == 0) {
        return -1;
    }
    int best = 0;
    for (int s = 1; s < static_cast<int>(swarms.size()); ++s) {
        if (swarms[s].bestFitness < swarms[best].bestFitness) {
            best = s;
        }
    }
    return best;
}

double median(std::span<const double> values) {
    if (values.empty()) {
        return std::numeric_limits<double>::quiet_NaN();
    }
    std::vector<double> sorted(values.begin(), values.end());
    std::sort(sorted.begin(), sorted.end());
    const std::size_t middle = sorted.size() / 2;
    return sorted.size() % 2 == 1 ? sorted[middle] : (sorted[middle - 1] + sorted[middle]) / 2.0;
}

TrainingState initialTrainingState(const TrainingOptions& options, std::vector<Interval> bounds) {
    options.validate();
    if (bounds.empty()) {
        throw Error("the objective has no dimensions");
    }
    for (std::size_t d = 0; d < bounds.size(); ++d) {
        if (!(bounds[d].lower <= bounds[d].upper) || !std::isfinite(bounds[d].width())) {
            throw Error("bounds of dimension " + std::to_string(d) + " are not an interval");
        }
    }
    TrainingState state;
    state.options = options;
    state.bounds = std::move(bounds);
    const std::size_t dims = state.bounds.size();
    const bool original = options.variant == PsoVariant::Original;
    state.swarms.resize(static_cast<std::size_t>(options.swarms));
    for (int s = 0; s < options.swarms; ++s) {
        Swarm& swarm = state.swarms[static_cast<std::size_t>(s)];
        swarm.bestFitness = kInfinity;
        swarm.particles.resize(static_cast<std::size_t>(options.particles));
        for (int p = 0; p < options.particles; ++p) {
            Particle& particle = swarm.particles[static_cast<std::size_t>(p)];
            particle.random = Random::forParticle(options.seed, static_cast<std::uint64_t>(s),
                                                  static_cast<std::uint64_t>(p));
            particle.position.resize(dims);
            particle.velocity.resize(dims);
            for (std::size_t d = 0; d < dims; ++d) {
                const Interval range = original ? kOriginalPosition : state.bounds[d];
                particle.position[d] = particle.random.uniform(range.lower, range.upper);
            }
            for (std::size_t d = 0; d < dims; ++d) {
                const double half = state.bounds[d].width() / 2.0;
                const Interval range = original ? kOriginalVelocity : Interval{-half, half};
                particle.velocity[d] = particle.random.uniform(range.lower, range.upper);
            }
            particle.bestPosition = particle.position;
            particle.fitness = kInfinity;
            particle.bestFitness = kInfinity;
        }
        swarm.bestPosition = swarm.particles.front().position;
    }
    return state;
}

void updateParticleWith(Particle& particle, std::span<const double> swarmBest, PsoVariant variant,
                        std::span<const Interval> bounds, std::span<const double> swarmTermRandom,
                        std::span<const double> personalTermRandom, double adjust) {
    std::vector<double>& x = particle.position;
    std::vector<double>& v = particle.velocity;
    const std::vector<double>& personalBest = particle.bestPosition;
    for (std::size_t d = 0; d < x.size(); ++d) {
        v[d] = v[d] + swarmTermRandom[d] * (swarmBest[d] - x[d]) +
               personalTermRandom[d] * (personalBest[d] - x[d]);
        if (variant == PsoVariant::Constrained) {
            const double next = x[d] + v[d];
            double overshoot = 0.0;
            if (next > bounds[d].upper) {
                overshoot = next - bounds[d].upper;
            } else if (next < bounds[d].lower) {
                overshoot = next - bounds[d].lower;
            }
            v[d] = v[d] - adjust * overshoot;
        }
        x[d] = x[d] + v[d];
        if (variant == PsoVariant::Constrained) {
            // s > 2 can throw a particle past the opposite bound; it must stay inside.
            x[d] = std::clamp(x[d], bounds[d].lower, bounds[d].upper);
        }
    }
}

void updateParticle(Particle& particle, std::span<const double> swarmBest, PsoVariant variant,
                    std::span<const Interval> bounds) {
    const std::size_t dims = particle.position.size();
    // Small fixed-size buffers would do; the update is negligible next to one evaluation.
    thread_local std::vector<double> swarmTerm;
    thread_local std::vector<double> personalTerm;
    swarmTerm.resize(dims);
    personalTerm.resize(dims);
    const double adjust =
        variant == PsoVariant::Constrained ? 2.0 * particle.random.uniform01() + 1.0 : 1.0;
    for (double& r : swarmTerm) {
        r = particle.random.uniform01();
    }
    for (double& r : personalTerm) {
        r = particle.random.uniform01();
    }
    updateParticleWith(particle, swarmBest, variant, bounds, swarmTerm, personalTerm, adjust);
}

struct SwarmTrainer::Parallel {
    explicit Parallel(const Objective& objective, int threads)
        : arena(threads > 0 ? threads : tbb::task_arena::automatic),
          workspaces([&objective] { return objective.makeWorkspace(); }) {}
    tbb::task_arena arena;
    tbb::enumerable_thread_specific<std::unique_ptr<ObjectiveWorkspace>> workspaces;
};

SwarmTrainer::SwarmTrainer(const Objective& objective, const TrainingOptions& options)
    : objective_(objective), state_(initialTrainingState(options, objective.bounds())) {
    if (static_cast<int>(state_.bounds.size()) != objective.dimensions()) {
        throw Error("objective reports " + std::to_string(objective.dimensions()) +
                    " dimensions but " + std::to_string(state_.bounds.size()) + " bounds");
    }
}

SwarmTrainer::SwarmTrainer(const Objective& objective, TrainingState state)
    : objective_(objective), state_(std::move(state)) {
    state_.options.validate();
    if (state_.bounds != objective.bounds()) {
        throw Error("the saved run was made with other bounds or another number of dimensions (" +
                    std::to_string(state_.bounds.size()) + ") than this objective has (" +
                    std::to_string(objective.dimensions()) + ")");
    }
    const std::size_t dims = state_.bounds.size();
    if (state_.swarms.size() != static_cast<std::size_t>(state_.options.swarms)) {
        throw Error("the saved run has " + std::to_string(state_.swarms.size()) +
                    " swarms, its options say " + std::to_string(state_.options.swarms));
    }
    for (const Swarm& swarm : state_.swarms) {
        if (swarm.particles.size() != static_cast<std::size_t>(state_.options.particles) ||
            swarm.bestPosition.size() != dims) {
            throw Error("a swarm of the saved run does not match its options");
        }
        for (const Particle& particle : swarm.particles) {
            if (particle.position.size() != dims || particle.velocity.size() != dims ||
                particle.bestPosition.size() != dims) {
                throw Error("a particle of the saved run does not have " + std::to_string(dims) +
                            " dimensions");
            }
        }
    }
    if (state_.history.size() != static_cast<std::size_t>(state_.iteration)) {
        throw Error("the saved run's history does not cover its iterations");
    }
}

SwarmTrainer::~SwarmTrainer() = default;

void SwarmTrainer::setThreads(int threads) {
    threads_ = std::max(0, threads);
    parallel_.reset();
}

void SwarmTrainer::setIterationLimit(int iterations) {
    if (iterations < 1) {
        throw Error::atField("training options", "iterations", "must be at least 1");
    }
    state_.options.iterations = iterations;
}

void SwarmTrainer::setTargetFitness(std::optional<double> target) {
    state_.options.targetFitness = target;
    state_.options.validate();
}

void SwarmTrainer::evaluateRound() {
    if (!parallel_) {
        parallel_ = std::make_unique<Parallel>(objective_, threads_);
    }
    const std::size_t perSwarm = static_cast<std::size_t>(state_.options.particles);
    const std::size_t total = perSwarm * state_.swarms.size();
    parallel_->arena.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, total),
            [&](const tbb::blocked_range<std::size_t>& range) {
                ObjectiveWorkspace& workspace = *parallel_->workspaces.local();
                for (std::size_t i = range.begin(); i != range.end(); ++i) {
                    Particle& particle = state_.swarms[i / perSwarm].particles[i % perSwarm];
                    const double fitness = objective_.evaluate(particle.position, workspace);
                    particle.fitness = std::isnan(fitness) ? kInfinity : fitness;
                }
            });
    });
    // Bests in particle order, improving only on strictly lower fitness (Fig. 18).
    IterationRecord record;
    record.iteration = state_.iteration + 1;
    for (Swarm& swarm : state_.swarms) {
        for (Particle& particle : swarm.particles) {
            if (particle.fitness < particle.bestFitness) {
                particle.bestFitness = particle.fitness;
                particle.bestPosition = particle.position;
            }
            if (particle.fitness < swarm.bestFitness) {
                swarm.bestFitness = particle.fitness;
                swarm.bestPosition = particle.position;
            }
        }
        record.swarmBest.push_back(swarm.bestFitness);
    }
    record.median = median(record.swarmBest);
    record.mappingRunsPerSwarm =
        static_cast<std::int64_t>(record.iteration) * static_cast<std::int64_t>(perSwarm);
    record.mappingRunsTotal =
        record.mappingRunsPerSwarm * static_cast<std::int64_t>(state_.swarms.size());
    state_.iteration = record.iteration;
    state_.history.push_back(std::move(record));
}

void SwarmTrainer::updateRound() {
    for (Swarm& swarm : state_.swarms) {
        for (Particle& particle : swarm.particles) {
            updateParticle(particle, swarm.bestPosition, state_.options.variant, state_.bounds);
        }
    }
}

std::optional<StopReason> SwarmTrainer::limitReached() const {
    if (state_.iteration >= state_.options.iterations) {
        return StopReason::IterationLimit;
    }
    const auto& target = state_.options.targetFitness;
    if (target && state_.iteration > 0 && state_.history.back().median <= *target) {
        return StopReason::TargetReached;
    }
    return std::nullopt;
}

StopReason SwarmTrainer::run(const IterationObserver& observer, const ProgressCallback& progress) {
    bool cancelled = false;
    const auto finishRound = [&] {
        if (observer) {
            observer(state_);
        }
        const IterationRecord& last = state_.history.back();
        const double fraction =
            std::min(1.0, static_cast<double>(state_.iteration) / state_.options.iterations);
        cancelled = !reportProgress(progress, fraction,
                                    "iteration " + std::to_string(state_.iteration) + " of " +
                                        std::to_string(state_.options.iterations) +
                                        ", median best " + formatExact(last.median));
    };
    if (state_.iteration == 0) {
        evaluateRound();
        finishRound();
    }
    while (true) {
        if (const auto reason = limitReached()) {
            return *reason;
        }
        if (cancelled) {
            return StopReason::Cancelled;
        }
        // The update belongs to the next round: a saved state never has it half done.
        updateRound();
        evaluateRound();
        finishRound();
    }
}

std::string formatExact(double value) {
    if (std::isnan(value)) {
        return "nan";
    }
    if (std::isinf(value)) {
        return value > 0 ? "inf" : "-inf";
    }
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, result.ptr);
}

std::string historyCsv(const TrainingState& state) {
    std::string csv = "iteration,mapping_runs_per_swarm,mapping_runs_total,median";
    for (std::size_t s = 0; s < state.swarms.size(); ++s) {
        csv += ",swarm_" + std::to_string(s + 1);
    }
    csv += '\n';
    for (const IterationRecord& record : state.history) {
        csv += std::to_string(record.iteration) + ',' + std::to_string(record.mappingRunsPerSwarm) +
               ',' + std::to_string(record.mappingRunsTotal) + ',' + formatExact(record.median);
        for (double best : record.swarmBest) {
            csv += ',' + formatExact(best);
        }
        csv += '\n';
    }
    return csv;
}

}  // namespace fm::training
