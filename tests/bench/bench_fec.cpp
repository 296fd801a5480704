// Speed of the mapping engine (issue 3): one reflexive mapping run (forward, backward,
// fitness) of candide3 -> waters for the mouth with the manual parameters, and subtractive
// clustering of 100, 1000 and 5000 points.
//
//   build-bench/bench/bench_fec [--benchmark_filter=...]

#include <benchmark/benchmark.h>

#include <random>

#include "facemap/fec/region_problem.hpp"
#include "facemap/fec/subclust.hpp"
#include "facemap/plugin/plugin_manager.hpp"

namespace {

struct Faces {
    fm::LoadedFace source;
    fm::LoadedFace target;
    fm::ExpressionSet sourceSet;
    fm::ExpressionSet targetSet;
};

const Faces& faces() {
    static const Faces f = [] {
        static fm::PluginManager manager;
        manager.loadDefaults();
        Faces out{manager.loadFace("candide3"), manager.loadFace("waters"), {}, {}};
        out.sourceSet = fm::extractExpressions(*out.source.model, {});
        out.targetSet = fm::extractExpressions(*out.target.model, {});
        return out;
    }();
    return f;
}

void mappingRun(benchmark::State& state, const char* region) {
    const Faces& f = faces();
    const fm::fec::RegionProblem problem(f.sourceSet, *f.source.regions->find(region), f.targetSet,
                                         *f.target.regions->find(region));
    const auto position = fm::fec::MappingParameters::manualDefaults().position();
    fm::fec::Workspace scratch;
    for (auto _ : state) {
        benchmark::DoNotOptimize(problem.fitness(position, scratch));
    }
    state.counters["M1"] = problem.source().expressions.size();
    state.counters["N_eb"] = problem.target().expressions.size();
}

void BM_ReflexiveMappingMouth(benchmark::State& state) {
    mappingRun(state, "mouth");
}
void BM_ReflexiveMappingJaw(benchmark::State& state) {
    mappingRun(state, "jaw");
}
void BM_ReflexiveMappingLeftEyebrow(benchmark::State& state) {
    mappingRun(state, "left_eyebrow");
}

// The full evaluation (both tables complete, per-vertex errors), for comparison.
void BM_EvaluateMouth(benchmark::State& state) {
    const Faces& f = faces();
    const fm::fec::RegionProblem problem(f.sourceSet, *f.source.regions->find("mouth"), f.targetSet,
                                         *f.target.regions->find("mouth"));
    const auto position = fm::fec::MappingParameters::manualDefaults().position();
    fm::fec::Workspace scratch;
    for (auto _ : state) {
        benchmark::DoNotOptimize(problem.evaluate(position, scratch));
    }
}

// The precomputation a mapping run reuses (memberships, unions, reconstruction errors).
void BM_PrepareMouth(benchmark::State& state) {
    const Faces& f = faces();
    for (auto _ : state) {
        const fm::fec::RegionProblem problem(f.sourceSet, *f.source.regions->find("mouth"),
                                             f.targetSet, *f.target.regions->find("mouth"));
        benchmark::DoNotOptimize(&problem);
    }
}

// Clustering of n points in 2-D (the shape of the dynamic stage), in a few blobs.
void BM_Subclust(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    std::mt19937 rng(12345);
    std::normal_distribution<double> noise(0.0, 0.05);
    std::uniform_int_distribution<int> blob(0, 7);
    fm::fec::RowMatrix data(n, 2);
    for (int i = 0; i < n; ++i) {
        const int b = blob(rng);
        data(i, 0) = 0.1 * b + noise(rng);
        data(i, 1) = 0.05 * (b % 3) + noise(rng);
    }
    fm::fec::SubclustOptions options;
    options.radius = Eigen::VectorXd::Constant(1, 0.5);
    std::size_t centres = 0;
    for (auto _ : state) {
        const auto result = fm::fec::subtractiveClustering(data, options);
        centres = result.centreRows.size();
        benchmark::DoNotOptimize(result.finalPotentials.data());
    }
    state.counters["centres"] = static_cast<double>(centres);
    state.SetComplexityN(n);
}

}  // namespace

BENCHMARK(BM_ReflexiveMappingMouth)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ReflexiveMappingJaw)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ReflexiveMappingLeftEyebrow)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EvaluateMouth)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PrepareMouth)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Subclust)->Arg(100)->Arg(1000)->Arg(5000)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
