#pragma once
// The pipeline as a graph of nodes with typed ports (the model; the node editor in
// modules/ui only draws and edits it, as QtNodes separates model and scene). No Qt.

#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "facemap/core/progress.hpp"

namespace fm::pipeline {

// What flows along a connection. Ports connect only when the types are equal.
enum class PortType {
    Face,         // a loaded face model (fm::FaceModel) and its default labels
    Regions,      // region labels (fm::RegionSet)
    Expressions,  // an expression set (fm::ExpressionSet)
    Analysis,     // the per-region problems of a source/target pair, ready to map
    Parameters,   // mapping parameters (32 per region) and how they were found
    Mapping,      // lookup tables per region and combined, with fitness parts
    Review,       // a reviewed mapping ready to export
};
[[nodiscard]] std::string toString(PortType type);

struct PortSpec {
    std::string name;
    PortType type;
};

// A value on a port. Node kinds know the concrete type behind each PortType.
struct PortValue {
    PortType type{};
    std::shared_ptr<const void> data;
    template <typename T>
    [[nodiscard]] const T& as() const {
        return *static_cast<const T*>(data.get());
    }
    template <typename T>
    static PortValue make(PortType type, T value) {
        return PortValue{type, std::make_shared<const T>(std::move(value))};
    }
};

enum class SettingType { String, Path, Number, Integer, Boolean, Choice, StringList, NumberList };

struct SettingSpec {
    std::string key;
    std::string label;
    SettingType type = SettingType::String;
    nlohmann::json defaultValue;
    std::vector<std::string> choices;  // for Choice
    std::string help;
    double minimum = -1e300;  // for Number / Integer
    double maximum = 1e300;
    // String settings whose valid values only the app knows (e.g. "robot-drivers": the loaded
    // plugins). The graph accepts any text, so a project naming a missing plugin still opens
    // and its node says what is missing when it runs; editors offer the app's list.
    std::string optionsFrom{};
    // The String setting that holds the chosen option's own settings as one JSON object.
    std::string optionSettingsKey{};
};

// What a running node sees: its settings, its inputs, progress and cancellation.
class PipelineView;

struct NodeContext {
    const nlohmann::json& settings;
    const std::vector<std::optional<PortValue>>& inputs;
    ProgressCallback progress;      // returns false when cancelled
    std::string outputDirectory;    // where export-type nodes write, may be empty
    std::function<void(const std::string&)> log;
    // Live data for views, e.g. topic "training" with each swarm's best per iteration.
    std::function<void(const std::string& topic, const nlohmann::json& data)> publish;
    // The computing node and what lies upstream of it in this run (null outside a run), for
    // nodes that describe how their input was made (Export's report draws the faces).
    int node = 0;
    const PipelineView* upstream = nullptr;
};

struct NodeKind {
    std::string id;     // "load-face"
    std::string title;  // "Load face"
    std::string category;
    std::string description;
    std::vector<PortSpec> inputs;
    std::vector<PortSpec> outputs;
    std::vector<SettingSpec> settings;
    std::vector<bool> optionalInputs;  // same size as inputs; empty = all required
    std::function<std::vector<PortValue>(const NodeContext&)> compute;

    [[nodiscard]] nlohmann::json defaultSettings() const;
    [[nodiscard]] bool inputIsOptional(std::size_t port) const;
};

class NodeRegistry {
public:
    void add(NodeKind kind);
    [[nodiscard]] const NodeKind* find(const std::string& id) const;
    [[nodiscard]] const std::vector<NodeKind>& kinds() const { return kinds_; }

private:
    std::vector<NodeKind> kinds_;
};

using NodeId = int;

struct Node {
    NodeId id = 0;
    std::string kind;
    std::string title;  // user-visible name, defaults to the kind's title
    nlohmann::json settings = nlohmann::json::object();
    double x = 0.0;  // position in the editor
    double y = 0.0;
};

struct Connection {
    NodeId fromNode = 0;
    int fromPort = 0;
    NodeId toNode = 0;
    int toPort = 0;
    friend bool operator==(const Connection&, const Connection&) = default;
};

// Read-only access to nodes, their connections and computed outputs: the graph and an
// evaluator's cache, or a run's own plan (what NodeContext::upstream gives a node).
class PipelineView {
public:
    virtual ~PipelineView() = default;
    [[nodiscard]] virtual std::string kindOf(NodeId node) const = 0;  // "" when unknown
    [[nodiscard]] virtual std::optional<Connection> inputConnection(NodeId node,
                                                                    int port) const = 0;
    // Empty unless the node is up to date.
    [[nodiscard]] virtual std::optional<PortValue> output(NodeId node, int port) const = 0;
};

// Observers hear of every change so views and caches can follow. nodeChanged is a change
// of settings (outputs go stale); moves and renames only change how the node is shown.
struct GraphObserver {
    std::function<void(NodeId)> nodeAdded, nodeRemoved, nodeChanged;
    std::function<void(NodeId)> nodeMoved, nodeRenamed;
    std::function<void(const Connection&)> connected, disconnected;
};

class Graph {
public:
    explicit Graph(const NodeRegistry& registry);

    [[nodiscard]] const NodeRegistry& registry() const { return *registry_; }
    // Throws fm::Error for an unknown kind or a used id. id 0 = next free id.
    NodeId addNode(const std::string& kind, double x = 0, double y = 0, NodeId id = 0);
    void removeNode(NodeId id);  // and its connections
    [[nodiscard]] const Node* node(NodeId id) const;
    [[nodiscard]] const NodeKind& kindOf(NodeId id) const;
    [[nodiscard]] std::vector<NodeId> nodeIds() const;
    [[nodiscard]] const std::vector<Connection>& connections() const { return connections_; }

    // Empty string when the connection is allowed, else the reason (type mismatch, cycle,
    // unknown port, input already connected).
    [[nodiscard]] std::string checkConnection(const Connection& connection) const;
    void connect(const Connection& connection);  // throws fm::Error with the reason
    void disconnect(const Connection& connection);
    [[nodiscard]] std::optional<Connection> inputConnection(NodeId node, int port) const;

    // Validates against the kind's setting specs; throws fm::Error naming the setting.
    void setSetting(NodeId id, const std::string& key, const nlohmann::json& value);
    void setSettings(NodeId id, const nlohmann::json& settings);
    // Both notify only when something changed.
    void setTitle(NodeId id, const std::string& title);
    void moveNode(NodeId id, double x, double y);

    // Nodes in an order where every node comes after its inputs.
    [[nodiscard]] std::vector<NodeId> topologicalOrder() const;
    // `id` and everything downstream of it.
    [[nodiscard]] std::vector<NodeId> downstreamOf(NodeId id) const;
    [[nodiscard]] std::vector<NodeId> upstreamOf(NodeId id) const;

    // Returns a handle for removeObserver.
    int addObserver(GraphObserver observer);
    void removeObserver(int handle);

    // Project document (facemap.project): nodes with kinds, settings, positions; connections.
    [[nodiscard]] nlohmann::json toJson() const;
    // Replaces the graph; errors name `origin` and the JSON field.
    void fromJson(const nlohmann::json& document, const std::string& origin);
    void clear();

private:
    void checkSetting(const NodeKind& kind, const std::string& key, const nlohmann::json& value,
                      NodeId id) const;
    Node& mutableNode(NodeId id);
    bool reaches(NodeId from, NodeId to) const;

    const NodeRegistry* registry_;
    std::map<NodeId, Node> nodes_;
    std::vector<Connection> connections_;
    NodeId nextId_ = 1;
    std::map<int, GraphObserver> observers_;
    int nextObserver_ = 1;
    template <typename Member, typename... Args>
    void notify(Member member, const Args&... args) const;
};

}  // namespace fm::pipeline
