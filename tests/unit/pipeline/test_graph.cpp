#include <gtest/gtest.h>

#include <unistd.h>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "facemap/core/error.hpp"
#include "facemap/pipeline/evaluator.hpp"
#include "facemap/pipeline/graph.hpp"
#include "facemap/pipeline/project.hpp"
#include "toy_node_kinds.hpp"

namespace fm::pipeline {
namespace {

// The toy kinds (tests/support/toy_node_kinds.hpp) after a number source: source -> add ->
// sink, a kind of another port type to test mismatches, and a slow kind to test cancel.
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
    registry.add(test::toy::addKind());
    registry.add(test::toy::failKind());
    registry.add(test::toy::regionsKind());
    registry.add(test::toy::slowKind(10000, {}, slowStarted));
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

TEST(Graph, MovesAndRenamesTellObserversWithoutMakingOutputsStale) {
    const NodeRegistry registry = makeRegistry();
    Graph graph(registry);
    const NodeId x = graph.addNode("number", 0, 0);
    std::vector<NodeId> moved;
    std::vector<NodeId> renamed;
    int changed = 0;
    GraphObserver observer;
    observer.nodeMoved = [&](NodeId id) { moved.push_back(id); };
    observer.nodeRenamed = [&](NodeId id) { renamed.push_back(id); };
    observer.nodeChanged = [&](NodeId) { ++changed; };
    const int handle = graph.addObserver(observer);
    Evaluator evaluator(graph);
    ASSERT_TRUE(evaluator.run());

    graph.moveNode(x, 40, 50);
    graph.moveNode(x, 40, 50);  // no change: no notice
    graph.setTitle(x, "Seven");
    graph.setTitle(x, "Seven");
    EXPECT_EQ(moved, std::vector<NodeId>{x});
    EXPECT_EQ(renamed, std::vector<NodeId>{x});
    EXPECT_EQ(changed, 0);
    EXPECT_EQ(graph.node(x)->x, 40);
    EXPECT_EQ(graph.node(x)->title, "Seven");
    // How a node is shown is not what it computes: the cached output stays.
    EXPECT_EQ(evaluator.status(x).state, NodeState::UpToDate);
    ASSERT_TRUE(evaluator.run());
    EXPECT_EQ(evaluator.computeCount(x), 1);

    graph.removeObserver(handle);
    graph.moveNode(x, 1, 2);
    EXPECT_EQ(moved.size(), 1U);
}

class ProjectFile : public ::testing::Test {
  protected:
    void SetUp() override {
        folder_ = std::filesystem::temp_directory_path() /
                  ("facemap-project-test-" + std::to_string(::getpid()));
        std::filesystem::create_directories(folder_);
    }
    void TearDown() override { std::filesystem::remove_all(folder_); }
    std::filesystem::path folder_;
};

TEST_F(ProjectFile, SavesAndLoadsThePipelineAndItsAnnotations) {
    const NodeRegistry registry = makeRegistry();
    Graph graph(registry);
    const NodeId x = graph.addNode("number", 10, 20);
    const NodeId sum = graph.addNode("add", 200, 20);
    graph.setSetting(x, "value", -3.25);
    graph.connect({x, 0, sum, 0});
    const auto path = folder_ / "p.fmproj";
    saveProject(path, graph, {{"recoveryOf", "/home/a/b.fmproj"}});

    Graph loaded(registry);
    const nlohmann::json annotations = loadProject(path, loaded);
    EXPECT_EQ(loaded.toJson(), graph.toJson());
    EXPECT_EQ(annotations, (nlohmann::json{{"recoveryOf", "/home/a/b.fmproj"}}));
    // Without annotations there are none to read back.
    saveProject(path, graph);
    EXPECT_EQ(loadProject(path, loaded), nlohmann::json::object());
    EXPECT_EQ(loaded.node(x)->settings["value"], -3.25);
}

TEST_F(ProjectFile, ABadFileNamesTheFieldAndLeavesTheGraphAsItWas) {
    const NodeRegistry registry = makeRegistry();
    Graph graph(registry);
    const NodeId x = graph.addNode("number", 1, 2);
    graph.setSetting(x, "value", 4.0);
    const nlohmann::json before = graph.toJson();
    const auto path = folder_ / "bad.fmproj";
    {
        std::ofstream out(path);
        out << R"({"format": "facemap.project", "version": 1,
                   "nodes": [{"id": 1, "kind": "number"}, {"id": 2, "kind": "warp-drive"}]})";
    }
    try {
        loadProject(path, graph);
        FAIL() << "a node of an unknown kind loaded";
    } catch (const Error& error) {
        EXPECT_EQ(error.where().file, path.string());
        EXPECT_EQ(error.where().field, "/nodes/1/kind") << error.what();
    }
    EXPECT_EQ(graph.toJson(), before);
    EXPECT_THROW(saveProject(path, graph, nlohmann::json::array()), Error);
}

}  // namespace
}  // namespace fm::pipeline
