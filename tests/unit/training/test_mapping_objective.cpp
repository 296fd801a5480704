// The PSO over the real mapping problem: CANDIDE-3 -> Waters, loaded through the plugins.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "facemap/fec/mapping_options.hpp"
#include "facemap/plugin/plugin_manager.hpp"
#include "facemap/training/mapping_objective.hpp"
#include "facemap/training/pso.hpp"

namespace fm::training {
namespace {

struct Faces {
    ExpressionSet source;
    ExpressionSet target;
    RegionSet sourceRegions;
    RegionSet targetRegions;
};

const Faces& faces() {
    static const Faces loaded = [] {
        PluginManager plugins;
        plugins.loadDirectory(std::filesystem::path(FACEMAP_BINARY_DIR) / "lib" / "facemap" /
                              "plugins");
        LoadedFace candide = plugins.loadFace("candide3");
        LoadedFace waters = plugins.loadFace("waters");
        return Faces{extractExpressions(*candide.model, {}), extractExpressions(*waters.model, {}),
                     *candide.regions, *waters.regions};
    }();
    return loaded;
}

fec::RegionProblem problem(const std::string& region) {
    return fec::RegionProblem(faces().source, *faces().sourceRegions.find(region), faces().target,
                              *faces().targetRegions.find(region));
}

TEST(MappingObjective, BoundsAreThoseOfSection7) {
    const std::vector<Interval> bounds = mappingBounds();
    ASSERT_EQ(bounds.size(), 32u);
    for (int half = 0; half < 2; ++half) {
        for (int d = 0; d < 14; ++d) {
            EXPECT_EQ(bounds[half * 16 + d], (Interval{-1.0, 1.0}));
        }
        EXPECT_DOUBLE_EQ(bounds[half * 16 + 14].upper * bounds[half * 16 + 14].upper, 68.0);
        EXPECT_DOUBLE_EQ(bounds[half * 16 + 15].upper * bounds[half * 16 + 15].upper, 73.0);
        EXPECT_EQ(bounds[half * 16 + 14].lower, 0.0);
        EXPECT_EQ(bounds[half * 16 + 15].lower, 0.0);
    }
}

TEST(MappingObjective, EvaluatesTheRegionFitness) {
    const fec::RegionProblem mouth = problem("mouth");
    const RegionMappingObjective objective(mouth);
    EXPECT_EQ(objective.dimensions(), 32);
    const auto position = fec::MappingParameters::manualDefaults().position();
    auto workspace = objective.makeWorkspace();
    const double fitness = objective.evaluate(position, *workspace);
    EXPECT_EQ(fitness, mouth.evaluate(position).parts.fitness);
    EXPECT_TRUE(std::isfinite(fitness));
    // A diverged original-PSO particle is worst, not an error.
    auto diverged = position;
    diverged[3] = std::numeric_limits<double>::infinity();
    EXPECT_EQ(objective.evaluate(diverged, *workspace), std::numeric_limits<double>::infinity());
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void expectThreadsDoNotMatter(PsoVariant variant, const std::string& region) {
    const fec::RegionProblem mapping = problem(region);
    const RegionMappingObjective objective(mapping);
    TrainingOptions options;
    options.variant = variant;
    options.particles = 12;
    options.swarms = 3;
    options.iterations = 6;
    options.seed = 5;
    SwarmTrainer one(objective, options);
    one.setThreads(1);
    one.run();
    SwarmTrainer two(objective, options);
    two.setThreads(2);
    two.run();
    EXPECT_EQ(historyCsv(one.state()), historyCsv(two.state()));
    for (std::size_t s = 0; s < 3; ++s) {
        const Swarm& a = one.state().swarms[s];
        const Swarm& b = two.state().swarms[s];
        EXPECT_TRUE(sameBits(a.bestPosition, b.bestPosition));
        for (std::size_t p = 0; p < a.particles.size(); ++p) {
            EXPECT_TRUE(sameBits(a.particles[p].position, b.particles[p].position));
            EXPECT_TRUE(sameBits(a.particles[p].velocity, b.particles[p].velocity));
            EXPECT_EQ(std::memcmp(&a.particles[p].fitness, &b.particles[p].fitness, sizeof(double)),
                      0);
        }
    }
    // Training improves on the first iteration's best or keeps it (bests never get worse).
    EXPECT_LE(one.state().history.back().median, one.state().history.front().median);
}

TEST(MappingObjective, OneAndTwoThreadsGiveTheSameBitsConstrainedMouth) {
    expectThreadsDoNotMatter(PsoVariant::Constrained, "mouth");
}
TEST(MappingObjective, OneAndTwoThreadsGiveTheSameBitsOriginalLeftEyebrow) {
    expectThreadsDoNotMatter(PsoVariant::Original, "left_eyebrow");
}

}  // namespace
}  // namespace fm::training
