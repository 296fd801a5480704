#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>

#include "facemap/core/error.hpp"
#include "facemap/training/pso.hpp"
#include "facemap/training/test_functions.hpp"

namespace fm::training {
namespace {

bool sameBits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) {
        return false;
    }
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (!sameBits(a[i], b[i])) {
            return false;
        }
    }
    return true;
}

void expectSameState(const TrainingState& a, const TrainingState& b) {
    ASSERT_EQ(a.iteration, b.iteration);
    ASSERT_EQ(a.history.size(), b.history.size());
    for (std::size_t i = 0; i < a.history.size(); ++i) {
        EXPECT_TRUE(sameBits(a.history[i].swarmBest, b.history[i].swarmBest)) << "iteration " << i;
        EXPECT_TRUE(sameBits(a.history[i].median, b.history[i].median));
    }
    ASSERT_EQ(a.swarms.size(), b.swarms.size());
    for (std::size_t s = 0; s < a.swarms.size(); ++s) {
        EXPECT_TRUE(sameBits(a.swarms[s].bestPosition, b.swarms[s].bestPosition));
        ASSERT_EQ(a.swarms[s].particles.size(), b.swarms[s].particles.size());
        for (std::size_t p = 0; p < a.swarms[s].particles.size(); ++p) {
            const Particle& x = a.swarms[s].particles[p];
            const Particle& y = b.swarms[s].particles[p];
            EXPECT_TRUE(sameBits(x.position, y.position)) << s << "/" << p;
            EXPECT_TRUE(sameBits(x.velocity, y.velocity)) << s << "/" << p;
            EXPECT_TRUE(sameBits(x.bestPosition, y.bestPosition)) << s << "/" << p;
            EXPECT_TRUE(sameBits(x.bestFitness, y.bestFitness)) << s << "/" << p;
            EXPECT_EQ(x.random, y.random) << s << "/" << p;
        }
    }
}

// Fig. 18 by hand, with dyadic numbers so every step is exact:
// v = 0.25 + 0.5 (1 - 0.75) + 0.25 (0.5 - 0.75) = 0.3125, x = 0.75 + 0.3125 = 1.0625.
TEST(PsoUpdate, OriginalStepMatchesHandComputation) {
    Particle particle;
    particle.position = {0.75};
    particle.velocity = {0.25};
    particle.bestPosition = {0.5};
    const std::vector<double> swarmBest{1.0};
    const std::vector<double> swarmTerm{0.5};
    const std::vector<double> personalTerm{0.25};
    updateParticleWith(particle, swarmBest, PsoVariant::Original, {}, swarmTerm, personalTerm, 2.5);
    EXPECT_EQ(particle.velocity[0], 0.3125);
    EXPECT_EQ(particle.position[0], 1.0625);  // no bounds: it may leave [0, 1]
}

// Fig. 21 by hand: v = 0.25 + 0.5 (1 - 0.75) = 0.375 would land at 1.125, 0.125 past the
// bound; with s = 2.5 the velocity becomes 0.375 - 2.5 * 0.125 = 0.0625, x = 0.8125.
TEST(PsoUpdate, ConstrainedStepAdjustsOvershootingComponents) {
    Particle particle;
    particle.position = {0.75, 0.5};
    particle.velocity = {0.25, -0.25};
    particle.bestPosition = {0.75, 0.5};
    const std::vector<double> swarmBest{1.0, 0.5};
    const std::vector<Interval> bounds{{0.0, 1.0}, {0.0, 1.0}};
    const std::vector<double> swarmTerm{0.5, 0.5};
    const std::vector<double> personalTerm{0.25, 0.25};
    updateParticleWith(particle, swarmBest, PsoVariant::Constrained, bounds, swarmTerm,
                       personalTerm, 2.5);
    EXPECT_EQ(particle.velocity[0], 0.0625);
    EXPECT_EQ(particle.position[0], 0.8125);
    // The second component stays inside (0.5 - 0.25 = 0.25): no adjustment.
    EXPECT_EQ(particle.velocity[1], -0.25);
    EXPECT_EQ(particle.position[1], 0.25);
}

TEST(PsoUpdate, ConstrainedStepClampsWhatTheAdjustmentThrowsTooFar) {
    Particle particle;
    particle.position = {0.5};
    particle.velocity = {4.0};  // lands at 4.5, 3.5 past; s = 3 sends it to -6.0
    particle.bestPosition = {0.5};
    const std::vector<double> zero{0.0};
    const std::vector<Interval> bounds{{0.0, 1.0}};
    updateParticleWith(particle, zero, PsoVariant::Constrained, bounds, zero, zero, 3.0);
    EXPECT_EQ(particle.velocity[0], 4.0 - 3.0 * 3.5);
    EXPECT_EQ(particle.position[0], 0.0);
}

// f(x) = x^2 on one dimension, so the bests are known from the drawn positions.
class Square final : public Objective {
  public:
    explicit Square(Interval bounds) : bounds_(bounds) {}
    int dimensions() const override { return 1; }
    std::vector<Interval> bounds() const override { return {bounds_}; }
    double evaluate(std::span<const double> x, ObjectiveWorkspace&) const override {
        return x[0] * x[0];
    }

  private:
    Interval bounds_;
};

// The engine draws in the documented order: per particle x then v; per update s (constrained
// only), then the swarm-term vector, then the personal-term vector.
void checkDrawOrder(PsoVariant variant) {
    const Interval bounds{-2.0, 3.0};
    const Square objective(bounds);
    TrainingOptions options;
    options.variant = variant;
    options.particles = 2;
    options.swarms = 1;
    options.iterations = 2;
    options.seed = 77;
    SwarmTrainer trainer(objective, options);
    EXPECT_EQ(trainer.run(), StopReason::IterationLimit);

    const bool constrained = variant == PsoVariant::Constrained;
    Random r0 = Random::forParticle(77, 0, 0);
    Random r1 = Random::forParticle(77, 0, 1);
    const double x0 = constrained ? r0.uniform(-2.0, 3.0) : r0.uniform01();
    const double v0 = constrained ? r0.uniform(-2.5, 2.5) : r0.uniform(-0.5, 0.5);
    const double x1 = constrained ? r1.uniform(-2.0, 3.0) : r1.uniform01();
    const double v1 = constrained ? r1.uniform(-2.5, 2.5) : r1.uniform(-0.5, 0.5);
    const double best = x1 * x1 < x0 * x0 ? x1 : x0;
    const auto step = [&](Random& r, double x, double v) {
        const double s = constrained ? 2.0 * r.uniform01() + 1.0 : 1.0;
        const double a = r.uniform01();
        const double b = r.uniform01();
        v = v + a * (best - x) + b * (x - x);
        if (constrained) {
            const double next = x + v;
            const double over = next > 3.0 ? next - 3.0 : (next < -2.0 ? next + 2.0 : 0.0);
            v = v - s * over;
        }
        x = x + v;
        return std::pair{constrained ? std::clamp(x, -2.0, 3.0) : x, v};
    };
    const auto [x0next, v0next] = step(r0, x0, v0);
    const auto [x1next, v1next] = step(r1, x1, v1);
    const Swarm& swarm = trainer.state().swarms[0];
    EXPECT_TRUE(sameBits(swarm.particles[0].position[0], x0next));
    EXPECT_TRUE(sameBits(swarm.particles[0].velocity[0], v0next));
    EXPECT_TRUE(sameBits(swarm.particles[1].position[0], x1next));
    EXPECT_TRUE(sameBits(swarm.particles[1].velocity[0], v1next));
    EXPECT_EQ(swarm.particles[0].random, r0);
    EXPECT_EQ(swarm.particles[1].random, r1);
    // No update after the last evaluation: the second round's positions were evaluated.
    EXPECT_TRUE(sameBits(swarm.particles[0].fitness, x0next * x0next));
}

TEST(PsoEngine, OriginalDrawsInTheDocumentedOrder) {
    checkDrawOrder(PsoVariant::Original);
}
TEST(PsoEngine, ConstrainedDrawsInTheDocumentedOrder) {
    checkDrawOrder(PsoVariant::Constrained);
}

TEST(PsoEngine, OriginalInitialisesInTheUnitBoxWhateverTheBounds) {
    const Square objective({-100.0, -50.0});
    TrainingOptions options;
    options.variant = PsoVariant::Original;
    options.particles = 200;
    options.swarms = 2;
    const TrainingState state = initialTrainingState(options, objective.bounds());
    for (const Swarm& swarm : state.swarms) {
        for (const Particle& particle : swarm.particles) {
            EXPECT_GE(particle.position[0], 0.0);
            EXPECT_LT(particle.position[0], 1.0);
            EXPECT_GE(particle.velocity[0], -0.5);
            EXPECT_LT(particle.velocity[0], 0.5);
        }
    }
}

TEST(PsoEngine, MedianOfSwarmBests) {
    EXPECT_EQ(median(std::vector<double>{3.0, 1.0, 2.0}), 2.0);
    EXPECT_EQ(median(std::vector<double>{4.0, 1.0, 3.0, 2.0}), 2.5);
    EXPECT_EQ(median(std::vector<double>{5.0}), 5.0);
}

TEST(PsoEngine, HistoryRecordsEverySwarmMedianAndRuns) {
    const ThesisTestFunction objective;
    TrainingOptions options;
    options.particles = 7;
    options.swarms = 4;
    options.iterations = 9;
    SwarmTrainer trainer(objective, options);
    trainer.run();
    const TrainingState& state = trainer.state();
    ASSERT_EQ(state.history.size(), 9u);
    for (std::size_t i = 0; i < state.history.size(); ++i) {
        const IterationRecord& record = state.history[i];
        EXPECT_EQ(record.iteration, static_cast<int>(i) + 1);
        EXPECT_EQ(record.mappingRunsPerSwarm, 7 * (static_cast<int>(i) + 1));
        EXPECT_EQ(record.mappingRunsTotal, 28 * (static_cast<int>(i) + 1));
        ASSERT_EQ(record.swarmBest.size(), 4u);
        EXPECT_EQ(record.median, median(record.swarmBest));
        if (i > 0) {
            for (std::size_t s = 0; s < 4; ++s) {
                EXPECT_LE(record.swarmBest[s], state.history[i - 1].swarmBest[s]);
            }
        }
    }
    for (std::size_t s = 0; s < 4; ++s) {
        const Swarm& swarm = state.swarms[s];
        EXPECT_EQ(swarm.bestFitness, state.history.back().swarmBest[s]);
        EXPECT_EQ(swarm.bestFitness,
                  ThesisTestFunction::value(swarm.bestPosition[0], swarm.bestPosition[1]));
        for (const Particle& particle : swarm.particles) {
            EXPECT_GE(particle.bestFitness, swarm.bestFitness);
        }
    }
    // Swarms have their own streams: their first-iteration bests differ.
    EXPECT_NE(state.history[0].swarmBest[0], state.history[0].swarmBest[1]);
}

// ALGORITHM.md §7 test function (16) with the default swarm (10 swarms x 50 particles x
// 100 iterations).
TEST(PsoEngine, ConstrainedFindsTheGlobalMinimumOfEquation16) {
    EXPECT_EQ(ThesisTestFunction::value(0.0, 0.0), -3.0);
    const ThesisTestFunction objective;
    SwarmTrainer trainer(objective, TrainingOptions{});
    EXPECT_EQ(trainer.run(), StopReason::IterationLimit);
    const TrainingState& state = trainer.state();
    const Swarm& best = state.swarms[static_cast<std::size_t>(state.bestSwarm())];
    EXPECT_NEAR(best.bestFitness, -3.0, 1e-3);
    EXPECT_NEAR(best.bestPosition[0], 0.0, 1e-3);
    EXPECT_NEAR(best.bestPosition[1], 0.0, 1e-3);
    // The typical swarm, not only the luckiest, ends in the global basin (the nearest local
    // minima are above -2.2).
    EXPECT_NEAR(state.history.back().median, -3.0, 1e-2);
}

TEST(PsoEngine, StopsWhenTheMedianReachesTheTarget) {
    const ThesisTestFunction objective;
    TrainingOptions options;
    options.particles = 10;
    options.swarms = 5;
    options.iterations = 500;
    options.targetFitness = -2.9;
    SwarmTrainer trainer(objective, options);
    EXPECT_EQ(trainer.run(), StopReason::TargetReached);
    const auto& history = trainer.state().history;
    ASSERT_LT(history.size(), 500u);
    EXPECT_LE(history.back().median, -2.9);
    for (std::size_t i = 0; i + 1 < history.size(); ++i) {
        EXPECT_GT(history[i].median, -2.9);
    }
}

TEST(PsoEngine, CancelStopsAfterTheCurrentIteration) {
    const ThesisTestFunction objective;
    TrainingOptions options;
    options.particles = 5;
    options.swarms = 2;
    options.iterations = 50;
    SwarmTrainer trainer(objective, options);
    int calls = 0;
    const StopReason reason = trainer.run({}, [&](double fraction, std::string_view) {
        ++calls;
        EXPECT_DOUBLE_EQ(fraction, calls / 50.0);
        return calls < 3;
    });
    EXPECT_EQ(reason, StopReason::Cancelled);
    EXPECT_EQ(trainer.state().iteration, 3);
}

// An objective whose minimum is far outside its box, so swarms press on the bounds.
class OutsidePull final : public Objective {
  public:
    int dimensions() const override { return 3; }
    std::vector<Interval> bounds() const override {
        return {{-1.0, 1.0}, {0.0, 8.246211251235321}, {2.0, 2.5}};
    }
    double evaluate(std::span<const double> x, ObjectiveWorkspace&) const override {
        const auto box = bounds();
        for (std::size_t d = 0; d < x.size(); ++d) {
            if (!(x[d] >= box[d].lower && x[d] <= box[d].upper)) {
                violations.fetch_add(1);
            }
        }
        return -40.0 * x[0] + 25.0 * x[1] - 1000.0 * x[2] + std::sin(30.0 * x[0] * x[1]);
    }
    mutable std::atomic<int> violations{0};
};

TEST(PsoProperty, ConstrainedPositionsNeverLeaveTheirBounds) {
    const OutsidePull objective;
    const auto box = objective.bounds();
    for (std::uint64_t seed = 1; seed <= 300; ++seed) {
        TrainingOptions options;
        options.particles = 6;
        options.swarms = 2;
        options.iterations = 25;
        options.seed = seed;
        SwarmTrainer trainer(objective, options);
        trainer.setThreads(1);
        trainer.run([&](const TrainingState& state) {
            for (const Swarm& swarm : state.swarms) {
                for (const Particle& particle : swarm.particles) {
                    for (std::size_t d = 0; d < box.size(); ++d) {
                        ASSERT_GE(particle.position[d], box[d].lower) << "seed " << seed;
                        ASSERT_LE(particle.position[d], box[d].upper) << "seed " << seed;
                    }
                }
            }
        });
    }
    EXPECT_EQ(objective.violations.load(), 0);
}

TEST(PsoProperty, OriginalPsoIsUnbounded) {
    // The contrast that makes the property test above mean something.
    const OutsidePull objective;
    TrainingOptions options;
    options.variant = PsoVariant::Original;
    options.particles = 6;
    options.swarms = 2;
    options.iterations = 25;
    SwarmTrainer trainer(objective, options);
    trainer.run();
    EXPECT_GT(objective.violations.load(), 0);
}

void expectThreadCountDoesNotMatter(PsoVariant variant) {
    const ThesisTestFunction objective(2.0);
    TrainingOptions options;
    options.variant = variant;
    options.particles = 23;
    options.swarms = 5;
    options.iterations = 30;
    options.seed = 9;
    SwarmTrainer one(objective, options);
    one.setThreads(1);
    one.run();
    SwarmTrainer two(objective, options);
    two.setThreads(2);
    two.run();
    expectSameState(one.state(), two.state());
    EXPECT_EQ(historyCsv(one.state()), historyCsv(two.state()));
}

TEST(PsoDeterminism, OneAndTwoThreadsGiveTheSameBitsConstrained) {
    expectThreadCountDoesNotMatter(PsoVariant::Constrained);
}
TEST(PsoDeterminism, OneAndTwoThreadsGiveTheSameBitsOriginal) {
    expectThreadCountDoesNotMatter(PsoVariant::Original);
}

TEST(PsoDeterminism, DifferentSeedsGiveDifferentRuns) {
    const ThesisTestFunction objective;
    TrainingOptions options;
    options.particles = 5;
    options.swarms = 2;
    options.iterations = 3;
    SwarmTrainer a(objective, options);
    a.run();
    options.seed = 2;
    SwarmTrainer b(objective, options);
    b.run();
    EXPECT_NE(a.state().swarms[0].particles[0].position, b.state().swarms[0].particles[0].position);
}

TEST(PsoEngine, ContinuingAFinishedRunEqualsALongerRun) {
    const ThesisTestFunction objective;
    TrainingOptions options;
    options.particles = 8;
    options.swarms = 3;
    options.iterations = 20;
    SwarmTrainer longer(objective, options);
    longer.run();
    options.iterations = 7;
    SwarmTrainer shorter(objective, options);
    EXPECT_EQ(shorter.run(), StopReason::IterationLimit);
    shorter.setIterationLimit(20);
    EXPECT_EQ(shorter.run(), StopReason::IterationLimit);
    expectSameState(longer.state(), shorter.state());
}

TEST(PsoEngine, RejectsBadOptionsNamingTheField) {
    const ThesisTestFunction objective;
    TrainingOptions options;
    options.particles = 0;
    try {
        SwarmTrainer trainer(objective, options);
        FAIL();
    } catch (const Error& error) {
        EXPECT_EQ(error.where().field, "particles");
    }
    EXPECT_THROW((void)parsePsoVariant("fancy"), Error);
    EXPECT_EQ(parsePsoVariant("original"), PsoVariant::Original);
}

TEST(PsoEngine, NanFitnessNeverBecomesABest) {
    class Nan final : public Objective {
      public:
        int dimensions() const override { return 1; }
        std::vector<Interval> bounds() const override { return {{0.0, 1.0}}; }
        double evaluate(std::span<const double> x, ObjectiveWorkspace&) const override {
            return x[0] < 0.5 ? std::numeric_limits<double>::quiet_NaN() : x[0];
        }
    } objective;
    TrainingOptions options;
    options.particles = 20;
    options.swarms = 1;
    options.iterations = 5;
    SwarmTrainer trainer(objective, options);
    trainer.run();
    EXPECT_GE(trainer.state().swarms[0].bestPosition[0], 0.5);
    EXPECT_FALSE(std::isnan(trainer.state().swarms[0].bestFitness));
}

TEST(Random, StreamsAreDistinctAndUniformLooking) {
    Random a = Random::forParticle(1, 0, 0);
    Random b = Random::forParticle(1, 0, 1);
    Random c = Random::forParticle(1, 1, 0);
    EXPECT_NE(a, b);
    EXPECT_NE(a, c);
    EXPECT_NE(b, c);
    double sum = 0.0;
    double low = 1.0;
    double high = 0.0;
    for (int i = 0; i < 100000; ++i) {
        const double u = a.uniform01();
        sum += u;
        low = std::min(low, u);
        high = std::max(high, u);
    }
    EXPECT_NEAR(sum / 100000.0, 0.5, 0.005);
    EXPECT_GE(low, 0.0);
    EXPECT_LT(high, 1.0);
    EXPECT_THROW(Random(Random::State{}), Error);
}

TEST(HistoryCsv, HeaderAndExactNumbers) {
    TrainingState state;
    state.swarms.resize(2);
    state.history.push_back({1, {0.1, 3.0}, 1.55, 4, 8});
    EXPECT_EQ(historyCsv(state),
              "iteration,mapping_runs_per_swarm,mapping_runs_total,median,swarm_1,swarm_2\n"
              "1,4,8,1.55,0.1,3\n");
    EXPECT_EQ(formatExact(0.1 + 0.2), "0.30000000000000004");
    EXPECT_EQ(formatExact(std::numeric_limits<double>::infinity()), "inf");
}

}  // namespace
}  // namespace fm::training
