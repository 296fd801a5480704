#pragma once
// Small node kinds for the studio's GUI tests: a number source with one setting of every type,
// the shared toy kinds (tests/support/toy_node_kinds.hpp: add, a sink of another port type,
// fail, slow) and a PSO-like kind that publishes training progress.

#include <chrono>
#include <thread>

#include "facemap/core/progress.hpp"
#include "facemap/pipeline/graph.hpp"
#include "toy_node_kinds.hpp"

namespace toy {

using namespace fm::pipeline;

inline NodeRegistry makeRegistry() {
    NodeRegistry registry;
    NodeKind number;
    number.id = "number";
    number.title = "Number";
    number.category = "Sources";
    number.description = "A constant";
    number.outputs = {{"value", PortType::Face}};
    number.settings = {
        {"value", "Value", SettingType::Number, 1.0, {}, "the number", -100, 100},
        {"label", "Label", SettingType::String, "x", {}, "", -1e300, 1e300},
        {"mode", "Mode", SettingType::Choice, "plain", {"plain", "double"}, "", -1e300, 1e300},
        {"enabled", "Enabled", SettingType::Boolean, true, {}, "", -1e300, 1e300},
        {"count", "Count", SettingType::Integer, 3, {}, "", 0, 10},
        {"weights",
         "Weights",
         SettingType::NumberList,
         nlohmann::json::array({1.0, 2.0}),
         {},
         "",
         -1e300,
         1e300},
        {"names", "Names", SettingType::StringList, nlohmann::json::array(), {}, "", -1e300, 1e300},
        {"file", "File", SettingType::Path, "", {}, "", -1e300, 1e300}};
    number.compute = [](const NodeContext& context) {
        double value = context.settings["value"].get<double>();
        if (context.settings["mode"] == "double") {
            value *= 2;
        }
        return std::vector<PortValue>{PortValue::make(PortType::Face, value)};
    };
    registry.add(number);

    registry.add(fm::test::toy::addKind("Arithmetic"));
    registry.add(fm::test::toy::regionsKind("Sinks"));
    registry.add(fm::test::toy::failKind("Arithmetic"));
    registry.add(fm::test::toy::slowKind(4000, "Arithmetic"));

    // Publishes a PSO-like run per region: each swarm's best and their median per iteration.
    NodeKind train;
    train.id = "train";
    train.title = "Train";
    train.category = "Arithmetic";
    train.inputs = {{"in", PortType::Face}};
    train.outputs = {{"parameters", PortType::Parameters}};
    train.settings = {{"iterations", "Iterations", SettingType::Integer, 40, {}, "", 1, 10000}};
    train.compute = [](const NodeContext& context) -> std::vector<PortValue> {
        const int iterations = context.settings["iterations"].get<int>();
        for (const char* region : {"mouth", "eyes"}) {
            for (int i = 1; i <= iterations; ++i) {
                const std::vector<double> best{1.0 / i, 2.0 / i, 3.0 / i};
                context.publish("training", {{"region", region},
                                             {"iteration", i},
                                             {"swarmBest", best},
                                             {"median", 2.0 / i}});
                if (!context.progress(i / double(iterations), region)) {
                    throw fm::Cancelled{};
                }
                std::this_thread::sleep_for(std::chrono::milliseconds(1));
            }
        }
        return {PortValue::make(PortType::Parameters, 0)};
    };
    registry.add(train);
    return registry;
}

}  // namespace toy
