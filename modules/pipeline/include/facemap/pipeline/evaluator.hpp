#pragma once
// Runs a graph: cached outputs, dirty propagation (a change reruns only what depends on it),
// a state per node, progress, cancel, and a worker thread so no caller ever blocks on it.

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "facemap/pipeline/graph.hpp"

namespace fm::pipeline {

enum class NodeState { NeedsRunning, Running, UpToDate, Failed };
[[nodiscard]] std::string toString(NodeState state);

struct NodeStatus {
    NodeState state = NodeState::NeedsRunning;
    double progress = 0.0;  // while running
    std::string message;    // the error when failed, else the last progress message
};

struct RunOptions {
    std::string outputDirectory;
    std::function<void(const std::string&)> log;
    // Receives what nodes publish (called from the worker thread while running).
    std::function<void(NodeId, const std::string& topic, const nlohmann::json& data)> onEvent;
};

class Evaluator {
public:
    explicit Evaluator(Graph& graph);
    ~Evaluator();
    Evaluator(const Evaluator&) = delete;
    Evaluator& operator=(const Evaluator&) = delete;

    // Runs what `targets` need (every node when empty) on the calling thread.
    // Returns true when every needed node is up to date afterwards.
    bool run(const std::vector<NodeId>& targets = {}, const RunOptions& options = {});
    // The same on a worker thread; `finished(ok)` is called from that thread.
    void start(const std::vector<NodeId>& targets, const RunOptions& options,
               std::function<void(bool)> finished = {});
    void cancel();
    void wait();
    [[nodiscard]] bool isRunning() const { return running_.load(); }

    [[nodiscard]] NodeStatus status(NodeId id) const;
    [[nodiscard]] std::optional<PortValue> output(NodeId id, int port) const;
    // Called from whichever thread changes a state (the worker while running).
    void setStatusObserver(std::function<void(NodeId, const NodeStatus&)> observer);
    // How many times each node computed: lets tests prove caching.
    [[nodiscard]] int computeCount(NodeId id) const;

private:
    void invalidate(NodeId id);
    void setStatus(NodeId id, NodeStatus status);
    struct Step;
    // Reads the graph: runs on the caller's thread. execute() only reads the plan.
    std::vector<Step> plan(const std::vector<NodeId>& targets);
    bool execute(const std::vector<Step>& steps, const RunOptions& options);

    struct Cached {
        std::vector<PortValue> outputs;
        NodeStatus status;
        std::uint64_t generation = 0;  // bumped on every invalidation
        int computed = 0;
    };
    Graph& graph_;
    int observerHandle_ = 0;
    mutable std::mutex mutex_;
    std::map<NodeId, Cached> cache_;
    std::function<void(NodeId, const NodeStatus&)> statusObserver_;
    std::atomic<bool> cancel_{false};
    std::atomic<bool> running_{false};
    std::thread worker_;
};

}  // namespace fm::pipeline
