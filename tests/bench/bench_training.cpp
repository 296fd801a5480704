// Mapping runs per second during PSO training (issue 4): the constrained PSO of Table 6
// (10 swarms x 50 particles) over CANDIDE-3 -> Waters, per region, on 1 and 2 threads.
// Each benchmark iteration is 5 PSO iterations (2,500 mapping runs) of a fresh trainer, so the
// rate includes the optimiser's own work (bests, velocity updates), not the mapping alone.

#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "facemap/plugin/plugin_manager.hpp"
#include "facemap/training/mapping_objective.hpp"
#include "facemap/training/pso.hpp"

namespace {

const char* const kRegions[] = {"mouth", "jaw", "left_eyebrow", "right_eyebrow"};

struct Faces {
    fm::ExpressionSet source;
    fm::ExpressionSet target;
    fm::RegionSet sourceRegions;
    fm::RegionSet targetRegions;
};

const Faces& faces() {
    static const Faces loaded = [] {
        fm::PluginManager plugins;
        plugins.loadDefaults();  // bench/../lib/facemap/plugins of the build folder
        const fm::LoadedFace candide = plugins.loadFace("candide3");
        const fm::LoadedFace waters = plugins.loadFace("waters");
        return Faces{fm::extractExpressions(*candide.model, {}),
                     fm::extractExpressions(*waters.model, {}), *candide.regions, *waters.regions};
    }();
    return loaded;
}

const fm::fec::RegionProblem& problem(const std::string& region) {
    static std::map<std::string, std::unique_ptr<fm::fec::RegionProblem>> problems;
    auto& slot = problems[region];
    if (!slot) {
        slot = std::make_unique<fm::fec::RegionProblem>(
            faces().source, *faces().sourceRegions.find(region), faces().target,
            *faces().targetRegions.find(region));
    }
    return *slot;
}

// Args: region index, threads.
void BM_TrainingMappingRuns(benchmark::State& state) {
    const std::string region = kRegions[state.range(0)];
    const int threads = static_cast<int>(state.range(1));
    const fm::training::RegionMappingObjective objective(problem(region));
    fm::training::TrainingOptions options;  // Table 6: constrained, 10 x 50
    options.iterations = 5;
    std::int64_t runs = 0;
    for (auto _ : state) {
        fm::training::SwarmTrainer trainer(objective, options);
        trainer.setThreads(threads);
        trainer.run();
        runs += trainer.state().history.back().mappingRunsTotal;
        benchmark::DoNotOptimize(trainer.state().history.back().median);
    }
    state.SetLabel(region + ", " + std::to_string(threads) + " thread(s)");
    state.counters["runs_per_s"] =
        benchmark::Counter(static_cast<double>(runs), benchmark::Counter::kIsRate);
    // The full Table 6 budget spends 50,000 runs on this region.
    state.counters["s_per_50k_runs"] =
        benchmark::Counter(static_cast<double>(runs) / 50000.0,
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TrainingMappingRuns)
    ->ArgsProduct({{0, 1, 2, 3}, {1, 2}})
    ->ArgNames({"region", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
