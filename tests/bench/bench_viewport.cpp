// What one parameter-slider update in the studio costs (issue 5): the face's deformation, then
// the scene taking the new positions (normals, VTK arrays). The GL draw is not included.
// Decides whether the studio may deform on the GUI thread (an update should stay under 16 ms).
//
//   build-x/bench/bench_viewport [--benchmark_filter=...]

#include <benchmark/benchmark.h>

#include "facemap/plugin/plugin_manager.hpp"
#include "facemap/render/face_scene.hpp"

namespace {

const fm::LoadedFace& face(const std::string& name) {
    static fm::PluginManager manager;
    static const bool loaded = [] {
        manager.loadDefaults();
        return true;
    }();
    (void)loaded;
    static std::map<std::string, fm::LoadedFace> faces;
    auto found = faces.find(name);
    if (found == faces.end()) {
        found = faces.emplace(name, manager.loadFace(name)).first;
    }
    return found->second;
}

// Every parameter half-way between neutral and maximum: every deformer does work.
Eigen::VectorXd halfWay(const fm::FaceModel& model) {
    Eigen::VectorXd values = model.neutralValues();
    for (int i = 0; i < model.parameterCount(); ++i) {
        const fm::Parameter& p = model.parameters[static_cast<std::size_t>(i)];
        values[i] = 0.5 * (p.neutral + p.maximum);
    }
    return values;
}

void deform(benchmark::State& state, const char* name) {
    const fm::FaceModel& model = *face(name).model;
    const Eigen::VectorXd values = halfWay(model);
    for (auto _ : state) {
        benchmark::DoNotOptimize(model.deform(values));
    }
    state.counters["vertices"] = model.vertexCount();
    state.counters["parameters"] = model.parameterCount();
}

void sceneUpdate(benchmark::State& state, const char* name) {
    const fm::FaceModel& model = *face(name).model;
    fm::render::FaceScene scene;
    scene.setMesh(model.neutral);
    if (face(name).regions) {
        scene.setRegionColours(*face(name).regions);
    }
    const fm::Positions deformed = model.deform(halfWay(model));
    bool flip = false;
    for (auto _ : state) {
        scene.setPositions(flip ? model.neutral.vertices : deformed);
        flip = !flip;
    }
    state.counters["vertices"] = model.vertexCount();
}

void BM_DeformCandide3(benchmark::State& state) {
    deform(state, "candide3");
}
void BM_DeformWaters(benchmark::State& state) {
    deform(state, "waters");
}
void BM_DeformArkit52(benchmark::State& state) {
    deform(state, "arkit52");
}
void BM_SceneSetPositionsCandide3(benchmark::State& state) {
    sceneUpdate(state, "candide3");
}
void BM_SceneSetPositionsArkit52(benchmark::State& state) {
    sceneUpdate(state, "arkit52");
}

}  // namespace

BENCHMARK(BM_DeformCandide3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DeformWaters)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DeformArkit52)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SceneSetPositionsCandide3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SceneSetPositionsArkit52)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
