#include "facemap/pipeline/evaluator.hpp"

#include <algorithm>
#include <set>

#include "facemap/core/error.hpp"

namespace fm::pipeline {

std::string toString(NodeState state) {
    switch (state) {
        case NodeState::NeedsRunning:
            return "needs running";
        case NodeState::Running:
            return "running";
        case NodeState::UpToDate:
            return "up to date";
        case NodeState::Failed:
            return "failed";
    }
    return "unknown";
}

Evaluator::Evaluator(Graph& graph) : graph_(graph) {
    GraphObserver observer;
    observer.nodeChanged = [this](NodeId id) { invalidate(id); };
    observer.nodeAdded = [this](NodeId id) { invalidate(id); };
    observer.nodeRemoved = [this](NodeId id) {
        std::lock_guard lock(mutex_);
        cache_.erase(id);
    };
    observer.connected = [this](const Connection& c) { invalidate(c.toNode); };
    observer.disconnected = [this](const Connection& c) { invalidate(c.toNode); };
    observerHandle_ = graph_.addObserver(std::move(observer));
}

Evaluator::~Evaluator() {
    cancel();
    wait();
    graph_.removeObserver(observerHandle_);
}

void Evaluator::invalidate(NodeId id) {
    std::vector<std::pair<NodeId, NodeStatus>> changed;
    {
        std::lock_guard lock(mutex_);
        for (NodeId affected : graph_.downstreamOf(id)) {
            Cached& entry = cache_[affected];
            ++entry.generation;
            entry.outputs.clear();
            if (entry.status.state != NodeState::Running) {
                entry.status = NodeStatus{};
                changed.emplace_back(affected, entry.status);
            }
        }
    }
    if (statusObserver_) {
        for (const auto& [node, status] : changed) {
            statusObserver_(node, status);
        }
    }
}

void Evaluator::setStatus(NodeId id, NodeStatus status) {
    {
        std::lock_guard lock(mutex_);
        cache_[id].status = status;
    }
    if (statusObserver_) {
        statusObserver_(id, status);
    }
}

NodeStatus Evaluator::status(NodeId id) const {
    std::lock_guard lock(mutex_);
    const auto found = cache_.find(id);
    return found == cache_.end() ? NodeStatus{} : found->second.status;
}

int Evaluator::computeCount(NodeId id) const {
    std::lock_guard lock(mutex_);
    const auto found = cache_.find(id);
    return found == cache_.end() ? 0 : found->second.computed;
}

std::optional<PortValue> Evaluator::output(NodeId id, int port) const {
    std::lock_guard lock(mutex_);
    const auto found = cache_.find(id);
    if (found == cache_.end() || found->second.status.state != NodeState::UpToDate ||
        port < 0 || port >= std::ssize(found->second.outputs)) {
        return std::nullopt;
    }
    return found->second.outputs[static_cast<std::size_t>(port)];
}

void Evaluator::setStatusObserver(std::function<void(NodeId, const NodeStatus&)> observer) {
    statusObserver_ = std::move(observer);
}

// What the worker needs of a node, copied on the caller's thread so that edits made while
// the pipeline runs never race with it.
struct Evaluator::Step {
    NodeId id;
    const NodeKind* kind;
    std::string title;
    nlohmann::json settings;
    std::vector<std::optional<Connection>> inputs;
    std::uint64_t generation;
};

std::vector<Evaluator::Step> Evaluator::plan(const std::vector<NodeId>& targets) {
    std::set<NodeId> needed;
    const std::vector<NodeId> roots = targets.empty() ? graph_.nodeIds() : targets;
    for (NodeId target : roots) {
        for (NodeId upstream : graph_.upstreamOf(target)) {
            needed.insert(upstream);
        }
    }
    std::vector<Step> steps;
    for (NodeId id : graph_.topologicalOrder()) {
        if (needed.count(id) == 0) {
            continue;
        }
        const Node& node = *graph_.node(id);
        const NodeKind& kind = graph_.kindOf(id);
        Step step{id, &kind, node.title, node.settings, {}, 0};
        for (int port = 0; port < std::ssize(kind.inputs); ++port) {
            step.inputs.push_back(graph_.inputConnection(id, port));
        }
        {
            std::lock_guard lock(mutex_);
            step.generation = cache_[id].generation;
        }
        steps.push_back(std::move(step));
    }
    return steps;
}

namespace {

// What a computing node may read of its upstream: the plan's copies of kinds and connections
// (never the graph, which the caller may be editing) and the cache's outputs.
class PlanView final : public PipelineView {
public:
    PlanView(const Evaluator& evaluator, std::map<NodeId, const NodeKind*> kinds,
             std::map<NodeId, std::vector<std::optional<Connection>>> inputs)
        : evaluator_(evaluator), kinds_(std::move(kinds)), inputs_(std::move(inputs)) {}
    std::string kindOf(NodeId node) const override {
        const auto found = kinds_.find(node);
        return found == kinds_.end() ? std::string() : found->second->id;
    }
    std::optional<Connection> inputConnection(NodeId node, int port) const override {
        const auto found = inputs_.find(node);
        if (found == inputs_.end() || port < 0 || port >= std::ssize(found->second)) {
            return std::nullopt;
        }
        return found->second[static_cast<std::size_t>(port)];
    }
    std::optional<PortValue> output(NodeId node, int port) const override {
        return kinds_.count(node) != 0 ? evaluator_.output(node, port) : std::nullopt;
    }

private:
    const Evaluator& evaluator_;
    std::map<NodeId, const NodeKind*> kinds_;
    std::map<NodeId, std::vector<std::optional<Connection>>> inputs_;
};

}  // namespace

bool Evaluator::execute(const std::vector<Step>& steps, const RunOptions& options) {
    std::map<NodeId, const NodeKind*> kinds;
    std::map<NodeId, std::vector<std::optional<Connection>>> connections;
    for (const Step& step : steps) {
        kinds[step.id] = step.kind;
        connections[step.id] = step.inputs;
    }
    const PlanView view(*this, std::move(kinds), std::move(connections));
    bool allOk = true;
    std::set<NodeId> blocked;  // failed or downstream of a failure
    for (const Step& step : steps) {
        if (cancel_.load()) {
            return false;
        }
        {
            std::lock_guard lock(mutex_);
            const Cached& entry = cache_[step.id];
            if (entry.status.state == NodeState::UpToDate && entry.generation == step.generation) {
                continue;  // cached
            }
        }
        std::vector<std::optional<PortValue>> inputs;
        std::string missing;
        for (std::size_t port = 0; port < step.inputs.size(); ++port) {
            const auto& connection = step.inputs[port];
            if (!connection) {
                inputs.emplace_back(std::nullopt);
                if (!step.kind->inputIsOptional(port)) {
                    missing = "input '" + step.kind->inputs[port].name + "' is not connected";
                }
                continue;
            }
            if (blocked.count(connection->fromNode) != 0) {
                missing = "an upstream node failed";
            }
            inputs.push_back(output(connection->fromNode, connection->fromPort));
            if (!inputs.back() && missing.empty()) {
                missing = "input '" + step.kind->inputs[port].name + "' has no value";
            }
        }
        if (!missing.empty()) {
            setStatus(step.id, NodeStatus{NodeState::Failed, 0.0, missing});
            blocked.insert(step.id);
            allOk = false;
            continue;
        }
        setStatus(step.id, NodeStatus{NodeState::Running, 0.0, {}});
        const ProgressCallback progress = [this, id = step.id](double fraction,
                                                                std::string_view message) {
            setStatus(id, NodeStatus{NodeState::Running, fraction, std::string(message)});
            return !cancel_.load();
        };
        const auto publish = [&options, id = step.id](const std::string& topic,
                                                      const nlohmann::json& data) {
            if (options.onEvent) {
                options.onEvent(id, topic, data);
            }
        };
        NodeContext context{step.settings,
                            inputs,
                            progress,
                            options.outputDirectory,
                            options.log ? options.log : [](const std::string&) {},
                            publish,
                            step.id,
                            &view};
        try {
            std::vector<PortValue> outputs = step.kind->compute(context);
            if (outputs.size() != step.kind->outputs.size()) {
                throw Error("node kind '" + step.kind->id + "' produced " +
                            std::to_string(outputs.size()) + " outputs, declares " +
                            std::to_string(step.kind->outputs.size()));
            }
            bool stale = false;
            {
                std::lock_guard lock(mutex_);
                Cached& entry = cache_[step.id];
                ++entry.computed;
                stale = entry.generation != step.generation;
                if (!stale) {
                    entry.outputs = std::move(outputs);
                }
            }
            // A node edited while it ran keeps "needs running": its result is of old settings.
            setStatus(step.id, stale ? NodeStatus{} : NodeStatus{NodeState::UpToDate, 1.0, {}});
            if (stale) {
                blocked.insert(step.id);
                allOk = false;
            }
        } catch (const Cancelled&) {
            setStatus(step.id, NodeStatus{NodeState::NeedsRunning, 0.0, "cancelled"});
            return false;
        } catch (const std::exception& error) {
            setStatus(step.id, NodeStatus{NodeState::Failed, 0.0, error.what()});
            blocked.insert(step.id);
            allOk = false;
        }
    }
    return allOk && !cancel_.load();
}

bool Evaluator::run(const std::vector<NodeId>& targets, const RunOptions& options) {
    if (running_.exchange(true)) {
        throw Error("the pipeline is already running");
    }
    cancel_ = false;
    bool ok = false;
    try {
        ok = execute(plan(targets), options);
    } catch (...) {
        running_ = false;
        throw;
    }
    running_ = false;
    return ok;
}

void Evaluator::start(const std::vector<NodeId>& targets, const RunOptions& options,
                      std::function<void(bool)> finished) {
    wait();
    if (running_.exchange(true)) {
        throw Error("the pipeline is already running");
    }
    cancel_ = false;
    std::vector<Step> steps;
    try {
        steps = plan(targets);
    } catch (...) {
        running_ = false;
        throw;
    }
    worker_ = std::thread([this, steps = std::move(steps), options,
                           finished = std::move(finished)] {
        bool ok = false;
        try {
            ok = execute(steps, options);
        } catch (...) {
            ok = false;
        }
        running_ = false;
        if (finished) {
            finished(ok);
        }
    });
}

void Evaluator::cancel() { cancel_ = true; }

void Evaluator::wait() {
    if (worker_.joinable()) {
        worker_.join();
    }
}

}  // namespace fm::pipeline
