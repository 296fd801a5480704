#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "facemap/core/error.hpp"
#include "facemap/pipeline/evaluator.hpp"
#include "facemap/pipeline/graph.hpp"

namespace fm::pipeline {
namespace {

// Toy kinds over numbers carried as "Face" values: source -> add -> sink, plus a kind of
// another port type to test mismatches, and a slow kind to test cancel.
NodeRegistry makeRegistry(std::atomic<bool>* slowStarted = nullptr) {
    NodeRegistry registry;
    NodeKind source;
    source.id = "number";
    source.title = "Number";
    source.outputs = {{"value", PortType::Face}};
    source.settings = {{"value", "Value", SettingType::Number, 1.0, {}, "", -100, 100}};
    source.compute = [](const NodeContext& context) {
        return std::vector<PortValue>{
            PortValue::make(PortType::Face, context.settings["value"].get<double>())};
    };
    registry.add(source);

    NodeKind add;
    add.id = "add";
    add.title = "Add";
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
    registry.add(add);

    NodeKind fail;
    fail.id = "fail";
    fail.title = "Fail";
    fail.inputs = {{"in", PortType::Face}};
    fail.outputs = {{"out", PortType::Face}};
    fail.compute = [](const NodeContext&) -> std::vector<PortValue> {
        throw Error("the node broke on purpose");
    };
    registry.add(fail);

    NodeKind regions;
    regions.id = "regions";
    regions.title = "Regions";
    regions.inputs = {{"labels", PortType::Regions}};
    regions.outputs = {};
    regions.compute = [](const NodeContext&) { return std::vector<PortValue>{}; };
    registry.add(regions);

    NodeKind slow;
    slow.id = "slow";
    slow.title = "Slow";
    slow.inputs = {{"in", PortType::Face}};
    slow.outputs = {{"out", PortType::Face}};
    slow.compute = [slowStarted](const NodeContext& context) -> std::vector<PortValue> {
        if (slowStarted) {
            *slowStarted = true;
        }
        for (int i = 0; i < 10000; ++i) {
            if (!context.progress(i / 10000.0, "working")) {
                throw Cancelled{};
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        return {*context.inputs[0]};
    };
    registry.add(slow);
    return registry;
}

TEST(Graph, ConnectsMatchingTypesAndRefusesMismatchesCyclesAndDoubleInputs) {
    const NodeRegistry registry = makeRegistry();
    Graph graph(registry);
    const NodeId a = graph.addNode("number");
    const NodeId b = graph.addNode("add");
    const NodeId c = graph.addNode("add");
    const NodeId r = graph.addNode("regions");
    graph.connect({a, 0, b, 0});
    graph.connect({b, 0, c, 0});
    EXPECT_NE(graph.checkConnection({c, 0, b, 1}).find("cycle"), std::string::npos);
    EXPECT_NE(graph.checkConnection({b, 0, b, 1}).find("cycle"), std::string::npos);
    EXPECT_NE(graph.checkConnection({a, 0, r, 0}).find("cannot connect face output"),
              std::string::npos);
    EXPECT_NE(graph.checkConnection({a, 0, b, 0}).find("already connected"), std::string::npos);
    EXPECT_NE(graph.checkConnection({a, 3, b, 1}).find("no output"), std::string::npos);
    EXPECT_THROW(graph.connect({c, 0, b, 1}), Error);
    EXPECT_EQ(graph.connections().size(), 2u);
}

TEST(Graph, SettingsAreCheckedAgainstTheirSpec) {
    const NodeRegistry registry = makeRegistry();
    Graph graph(registry);
    const NodeId a = graph.addNode("number");
    EXPECT_EQ(graph.node(a)->settings["value"], 1.0);
    graph.setSetting(a, "value", 5.0);
    EXPECT_EQ(graph.node(a)->settings["value"], 5.0);
    EXPECT_THROW(graph.setSetting(a, "value", "five"), Error);
    EXPECT_THROW(graph.setSetting(a, "value", 1000.0), Error);
    EXPECT_THROW(graph.setSetting(a, "colour", 1.0), Error);
    EXPECT_THROW(graph.addNode("no-such-kind"), Error);
}

TEST(Evaluator, ComputesInOrderAndCachesUntilSomethingUpstreamChanges) {
    const NodeRegistry registry = makeRegistry();
    Graph graph(registry);
    const NodeId x = graph.addNode("number");
    const NodeId y = graph.addNode("number");
    const NodeId sum = graph.addNode("add");
    const NodeId total = graph.addNode("add");
    graph.setSetting(x, "value", 2.0);
    graph.setSetting(y, "value", 3.0);
    graph.connect({x, 0, sum, 0});
    graph.connect({y, 0, sum, 1});
    graph.connect({sum, 0, total, 0});
    Evaluator evaluator(graph);
    ASSERT_TRUE(evaluator.run());
    EXPECT_EQ(evaluator.output(total, 0)->as<double>(), 5.0);
    EXPECT_EQ(evaluator.status(total).state, NodeState::UpToDate);

    ASSERT_TRUE(evaluator.run());  // nothing changed: nothing recomputes
    EXPECT_EQ(evaluator.computeCount(sum), 1);

    graph.setSetting(y, "value", 10.0);  // y, sum, total rerun; x stays cached
    EXPECT_EQ(evaluator.status(sum).state, NodeState::NeedsRunning);
    EXPECT_EQ(evaluator.status(x).state, NodeState::UpToDate);
    ASSERT_TRUE(evaluator.run());
    EXPECT_EQ(evaluator.output(total, 0)->as<double>(), 12.0);
    EXPECT_EQ(evaluator.computeCount(x), 1);
    EXPECT_EQ(evaluator.computeCount(y), 2);
    EXPECT_EQ(evaluator.computeCount(total), 2);

    graph.setSetting(y, "value", 10.0);  // the same value is no change
    EXPECT_EQ(evaluator.status(total).state, NodeState::UpToDate);
}

TEST(Evaluator, AFailureIsRecordedWithItsMessageAndBlocksOnlyDownstream) {
    const NodeRegistry registry = makeRegistry();
    Graph graph(registry);
    const NodeId x = graph.addNode("number");
    const NodeId broken = graph.addNode("fail");
    const NodeId after = graph.addNode("add");
    const NodeId unconnected = graph.addNode("add");
    graph.connect({x, 0, broken, 0});
    graph.connect({broken, 0, after, 0});
    Evaluator evaluator(graph);
    EXPECT_FALSE(evaluator.run());
    EXPECT_EQ(evaluator.status(x).state, NodeState::UpToDate);
    EXPECT_EQ(evaluator.status(broken).state, NodeState::Failed);
    EXPECT_NE(evaluator.status(broken).message.find("broke on purpose"), std::string::npos);
    EXPECT_EQ(evaluator.status(after).message, "an upstream node failed");
    EXPECT_NE(evaluator.status(unconnected).message.find("input 'a' is not connected"),
              std::string::npos);
}

TEST(Evaluator, RunsOnAWorkerThreadAndCancels) {
    std::atomic<bool> started{false};
    const NodeRegistry registry = makeRegistry(&started);
    Graph graph(registry);
    const NodeId x = graph.addNode("number");
    const NodeId slow = graph.addNode("slow");
    graph.connect({x, 0, slow, 0});
    Evaluator evaluator(graph);
    std::atomic<int> finishedWith{-1};
    evaluator.start({}, {}, [&](bool ok) { finishedWith = ok ? 1 : 0; });
    while (!started) {
        std::this_thread::yield();
    }
    EXPECT_TRUE(evaluator.isRunning());
    evaluator.cancel();
    evaluator.wait();
    EXPECT_EQ(finishedWith.load(), 0);
    EXPECT_EQ(evaluator.status(slow).state, NodeState::NeedsRunning);
    EXPECT_EQ(evaluator.status(slow).message, "cancelled");
    EXPECT_EQ(evaluator.status(x).state, NodeState::UpToDate);
}

TEST(Evaluator, RunsOnlyWhatATargetNeeds) {
    const NodeRegistry registry = makeRegistry();
    Graph graph(registry);
    const NodeId x = graph.addNode("number");
    const NodeId other = graph.addNode("number");
    const NodeId sum = graph.addNode("add");
    graph.connect({x, 0, sum, 0});
    Evaluator evaluator(graph);
    ASSERT_TRUE(evaluator.run({sum}));
    EXPECT_EQ(evaluator.computeCount(other), 0);
    EXPECT_EQ(evaluator.status(other).state, NodeState::NeedsRunning);
}

TEST(ProjectJson, RoundTripsNodesSettingsPositionsAndConnections) {
    const NodeRegistry registry = makeRegistry();
    Graph graph(registry);
    const NodeId x = graph.addNode("number", 10, 20);
    const NodeId sum = graph.addNode("add", 200, 20);
    graph.setSetting(x, "value", 7.5);
    graph.setTitle(sum, "My sum");
    graph.connect({x, 0, sum, 0});
    const nlohmann::json saved = graph.toJson();

    Graph loaded(registry);
    loaded.fromJson(saved, "p.fmproj");
    EXPECT_EQ(loaded.toJson(), saved);
    EXPECT_EQ(loaded.node(sum)->title, "My sum");
    EXPECT_EQ(loaded.node(x)->x, 10);
    EXPECT_EQ(loaded.addNode("number"), 3);  // ids continue after the loaded ones
}

TEST(ProjectJson, ErrorsNameTheFieldOfTheBadEntry) {
    const NodeRegistry registry = makeRegistry();
    Graph graph(registry);
    const auto expectField = [&](const nlohmann::json& document, const std::string& field) {
        try {
            graph.fromJson(document, "p.fmproj");
            FAIL() << "expected an error for " << field;
        } catch (const Error& error) {
            EXPECT_EQ(error.where().file, "p.fmproj");
            EXPECT_EQ(error.where().field, field) << error.what();
        }
    };
    expectField(nlohmann::json::parse(R"({"nodes": [{"id": 1, "kind": "warp-drive"}]})"),
                "/nodes/0/kind");
    expectField(nlohmann::json::parse(
                    R"({"nodes": [{"id": 1, "kind": "number"}, {"id": 2, "kind": "regions"}],
                        "connections": [{"from": [1, 0], "to": [2, 0]}]})"),
                "/connections/0");
    expectField(nlohmann::json::parse(R"({"nodes": [{"id": 1, "kind": "number",
                                          "settings": {"value": "x"}}]})"),
                "/nodes/0");
}

}  // namespace
}  // namespace fm::pipeline
