#pragma once
// Node kinds over plain numbers carried on Face ports, for the pipeline tests of the graph,
// the evaluator and the studio's node editor: an adder, a sink of another port type (for
// refused connections), a kind that always fails and a slow kind that reports progress (for
// cancel, pause and resume).

#include <atomic>
#include <chrono>
#include <thread>

#include "facemap/core/error.hpp"
#include "facemap/core/progress.hpp"
#include "facemap/pipeline/graph.hpp"

namespace fm::test::toy {

using namespace fm::pipeline;

// "add": sum = a + b; b may be left unconnected.
inline NodeKind addKind(std::string category = {}) {
    NodeKind add;
    add.id = "add";
    add.title = "Add";
    add.category = std::move(category);
    add.inputs = {{"a", PortType::Face}, {"b", PortType::Face}};
    add.optionalInputs = {false, true};
    add.outputs = {{"sum", PortType::Face}};
    add.compute = [](const NodeContext& context) {
        double sum = context.inputs[0]->as<double>();
        if (context.inputs[1]) {
            sum += context.inputs[1]->as<double>();
        }
        return std::vector<PortValue>{PortValue::make(PortType::Face, sum)};
    };
    return add;
}

// "regions": takes Regions, so a Face output must not connect to it.
inline NodeKind regionsKind(std::string category = {}) {
    NodeKind regions;
    regions.id = "regions";
    regions.title = "Regions";
    regions.category = std::move(category);
    regions.inputs = {{"labels", PortType::Regions}};
    regions.compute = [](const NodeContext&) { return std::vector<PortValue>{}; };
    return regions;
}

// "fail": throws "the node broke on purpose".
inline NodeKind failKind(std::string category = {}) {
    NodeKind fail;
    fail.id = "fail";
    fail.title = "Fail";
    fail.category = std::move(category);
    fail.inputs = {{"in", PortType::Face}};
    fail.outputs = {{"out", PortType::Face}};
    fail.compute = [](const NodeContext&) -> std::vector<PortValue> {
        throw fm::Error("the node broke on purpose");
    };
    return fail;
}

// "slow": passes its input on after `milliseconds` steps of 1 ms, reporting progress at each;
// sets *started when it begins.
inline NodeKind slowKind(int milliseconds, std::string category = {},
                         std::atomic<bool>* started = nullptr) {
    NodeKind slow;
    slow.id = "slow";
    slow.title = "Slow";
    slow.category = std::move(category);
    slow.inputs = {{"in", PortType::Face}};
    slow.outputs = {{"out", PortType::Face}};
    slow.compute = [milliseconds, started](const NodeContext& context) -> std::vector<PortValue> {
        if (started) {
            *started = true;
        }
        for (int i = 0; i < milliseconds; ++i) {
            if (!context.progress(i / double(milliseconds), "working")) {
                throw fm::Cancelled{};
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        return {*context.inputs[0]};
    };
    return slow;
}

}  // namespace fm::test::toy
