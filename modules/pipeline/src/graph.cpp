#include "facemap/pipeline/graph.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "facemap/core/error.hpp"

namespace fm::pipeline {

std::string toString(PortType type) {
    switch (type) {
        case PortType::Face:
            return "face";
        case PortType::Regions:
            return "regions";
        case PortType::Expressions:
            return "expressions";
        case PortType::Analysis:
            return "analysis";
        case PortType::Parameters:
            return "parameters";
        case PortType::Mapping:
            return "mapping";
        case PortType::Review:
            return "review";
    }
    return "unknown";
}

nlohmann::json NodeKind::defaultSettings() const {
    nlohmann::json settings = nlohmann::json::object();
    for (const SettingSpec& spec : this->settings) {
        settings[spec.key] = spec.defaultValue;
    }
    return settings;
}

bool NodeKind::inputIsOptional(std::size_t port) const {
    return port < optionalInputs.size() && optionalInputs[port];
}

void NodeRegistry::add(NodeKind kind) {
    if (find(kind.id) != nullptr) {
        throw Error("node kind '" + kind.id + "' is registered twice");
    }
    kinds_.push_back(std::move(kind));
}

const NodeKind* NodeRegistry::find(const std::string& id) const {
    for (const NodeKind& kind : kinds_) {
        if (kind.id == id) {
            return &kind;
        }
    }
    return nullptr;
}

Graph::Graph(const NodeRegistry& registry) : registry_(&registry) {}

int Graph::addObserver(GraphObserver observer) {
    observers_[nextObserver_] = std::move(observer);
    return nextObserver_++;
}

void Graph::removeObserver(int handle) { observers_.erase(handle); }

template <typename Member, typename... Args>
void Graph::notify(Member member, const Args&... args) const {
    for (const auto& [handle, observer] : observers_) {
        if (observer.*member) {
            (observer.*member)(args...);
        }
    }
}

NodeId Graph::addNode(const std::string& kind, double x, double y, NodeId id) {
    const NodeKind* spec = registry_->find(kind);
    if (spec == nullptr) {
        throw Error("unknown node kind '" + kind + "'");
    }
    if (id == 0) {
        id = nextId_;
    }
    if (id < 0 || nodes_.count(id) != 0) {
        throw Error("node id " + std::to_string(id) + " is already used");
    }
    nextId_ = std::max(nextId_, id + 1);
    Node node;
    node.id = id;
    node.kind = kind;
    node.title = spec->title;
    node.settings = spec->defaultSettings();
    node.x = x;
    node.y = y;
    nodes_[id] = std::move(node);
    notify(&GraphObserver::nodeAdded, id);
    return id;
}

void Graph::removeNode(NodeId id) {
    if (nodes_.count(id) == 0) {
        return;
    }
    // Downstream nodes lose an input: tell observers before the connections go.
    std::vector<Connection> touching;
    for (const Connection& c : connections_) {
        if (c.fromNode == id || c.toNode == id) {
            touching.push_back(c);
        }
    }
    for (const Connection& c : touching) {
        disconnect(c);
    }
    nodes_.erase(id);
    notify(&GraphObserver::nodeRemoved, id);
}

const Node* Graph::node(NodeId id) const {
    const auto found = nodes_.find(id);
    return found == nodes_.end() ? nullptr : &found->second;
}

Node& Graph::mutableNode(NodeId id) {
    const auto found = nodes_.find(id);
    if (found == nodes_.end()) {
        throw Error("no node with id " + std::to_string(id));
    }
    return found->second;
}

const NodeKind& Graph::kindOf(NodeId id) const {
    const Node* n = node(id);
    if (n == nullptr) {
        throw Error("no node with id " + std::to_string(id));
    }
    return *registry_->find(n->kind);
}

std::vector<NodeId> Graph::nodeIds() const {
    std::vector<NodeId> ids;
    for (const auto& [id, n] : nodes_) {
        ids.push_back(id);
    }
    return ids;
}

bool Graph::reaches(NodeId from, NodeId to) const {
    std::vector<NodeId> stack{from};
    std::set<NodeId> seen;
    while (!stack.empty()) {
        const NodeId current = stack.back();
        stack.pop_back();
        if (current == to) {
            return true;
        }
        if (!seen.insert(current).second) {
            continue;
        }
        for (const Connection& c : connections_) {
            if (c.fromNode == current) {
                stack.push_back(c.toNode);
            }
        }
    }
    return false;
}

std::string Graph::checkConnection(const Connection& connection) const {
    const Node* from = node(connection.fromNode);
    const Node* to = node(connection.toNode);
    if (from == nullptr || to == nullptr) {
        return "no such node";
    }
    const NodeKind& fromKind = kindOf(connection.fromNode);
    const NodeKind& toKind = kindOf(connection.toNode);
    if (connection.fromPort < 0 || connection.fromPort >= std::ssize(fromKind.outputs)) {
        return "'" + from->title + "' has no output " + std::to_string(connection.fromPort);
    }
    if (connection.toPort < 0 || connection.toPort >= std::ssize(toKind.inputs)) {
        return "'" + to->title + "' has no input " + std::to_string(connection.toPort);
    }
    const PortSpec& out = fromKind.outputs[static_cast<std::size_t>(connection.fromPort)];
    const PortSpec& in = toKind.inputs[static_cast<std::size_t>(connection.toPort)];
    if (out.type != in.type) {
        return "cannot connect " + toString(out.type) + " output '" + out.name + "' to " +
               toString(in.type) + " input '" + in.name + "'";
    }
    if (connection.fromNode == connection.toNode || reaches(connection.toNode, connection.fromNode)) {
        return "connecting '" + from->title + "' to '" + to->title + "' would make a cycle";
    }
    if (inputConnection(connection.toNode, connection.toPort)) {
        return "input '" + in.name + "' of '" + to->title + "' is already connected";
    }
    return {};
}

void Graph::connect(const Connection& connection) {
    const std::string problem = checkConnection(connection);
    if (!problem.empty()) {
        throw Error(problem);
    }
    connections_.push_back(connection);
    notify(&GraphObserver::connected, connection);
}

void Graph::disconnect(const Connection& connection) {
    const auto found = std::find(connections_.begin(), connections_.end(), connection);
    if (found == connections_.end()) {
        return;
    }
    connections_.erase(found);
    notify(&GraphObserver::disconnected, connection);
}

std::optional<Connection> Graph::inputConnection(NodeId nodeId, int port) const {
    for (const Connection& c : connections_) {
        if (c.toNode == nodeId && c.toPort == port) {
            return c;
        }
    }
    return std::nullopt;
}

void Graph::checkSetting(const NodeKind& kind, const std::string& key,
                         const nlohmann::json& value, NodeId id) const {
    const auto spec = std::find_if(kind.settings.begin(), kind.settings.end(),
                                   [&](const SettingSpec& s) { return s.key == key; });
    const std::string where = "node " + std::to_string(id) + " (" + kind.title + ")";
    if (spec == kind.settings.end()) {
        throw Error::atField(where, key, "'" + kind.id + "' has no setting '" + key + "'");
    }
    const auto fail = [&](const std::string& message) {
        throw Error::atField(where, key, message);
    };
    switch (spec->type) {
        case SettingType::String:
        case SettingType::Path:
            if (!value.is_string()) {
                fail("expected text");
            }
            break;
        case SettingType::Choice:
            if (!value.is_string() || std::find(spec->choices.begin(), spec->choices.end(),
                                                value.get<std::string>()) == spec->choices.end()) {
                std::string list;
                for (const std::string& c : spec->choices) {
                    list += (list.empty() ? "" : ", ") + c;
                }
                fail("expected one of: " + list);
            }
            break;
        case SettingType::Boolean:
            if (!value.is_boolean()) {
                fail("expected true or false");
            }
            break;
        case SettingType::Number:
        case SettingType::Integer: {
            if (!value.is_number() || (spec->type == SettingType::Integer && !value.is_number_integer())) {
                fail(spec->type == SettingType::Integer ? "expected a whole number"
                                                        : "expected a number");
            }
            const double number = value.get<double>();
            if (!std::isfinite(number) || number < spec->minimum || number > spec->maximum) {
                fail("must be within [" + std::to_string(spec->minimum) + ", " +
                     std::to_string(spec->maximum) + "]");
            }
            break;
        }
        case SettingType::StringList:
            if (!value.is_array() ||
                !std::all_of(value.begin(), value.end(), [](const auto& v) { return v.is_string(); })) {
                fail("expected a list of text");
            }
            break;
        case SettingType::NumberList:
            if (!value.is_array() ||
                !std::all_of(value.begin(), value.end(), [](const auto& v) { return v.is_number(); })) {
                fail("expected a list of numbers");
            }
            break;
    }
}

void Graph::setSetting(NodeId id, const std::string& key, const nlohmann::json& value) {
    Node& n = mutableNode(id);
    checkSetting(*registry_->find(n.kind), key, value, id);
    if (n.settings.contains(key) && n.settings[key] == value) {
        return;
    }
    n.settings[key] = value;
    notify(&GraphObserver::nodeChanged, id);
}

void Graph::setSettings(NodeId id, const nlohmann::json& settings) {
    Node& n = mutableNode(id);
    const NodeKind& kind = *registry_->find(n.kind);
    nlohmann::json merged = kind.defaultSettings();
    for (const auto& [key, value] : settings.items()) {
        checkSetting(kind, key, value, id);
        merged[key] = value;
    }
    if (merged == n.settings) {
        return;
    }
    n.settings = std::move(merged);
    notify(&GraphObserver::nodeChanged, id);
}

void Graph::setTitle(NodeId id, const std::string& title) {
    Node& n = mutableNode(id);
    if (n.title == title) {
        return;
    }
    n.title = title;
    notify(&GraphObserver::nodeRenamed, id);
}

void Graph::moveNode(NodeId id, double x, double y) {
    Node& n = mutableNode(id);
    if (n.x == x && n.y == y) {
        return;
    }
    n.x = x;
    n.y = y;
    notify(&GraphObserver::nodeMoved, id);
}

std::vector<NodeId> Graph::topologicalOrder() const {
    std::map<NodeId, int> pending;
    for (const auto& [id, n] : nodes_) {
        pending[id] = 0;
    }
    for (const Connection& c : connections_) {
        ++pending[c.toNode];
    }
    std::vector<NodeId> order;
    std::vector<NodeId> ready;
    for (const auto& [id, count] : pending) {
        if (count == 0) {
            ready.push_back(id);
        }
    }
    // Lowest id first among ready nodes: a stable order for logs and tests.
    while (!ready.empty()) {
        std::sort(ready.begin(), ready.end(), std::greater<>());
        const NodeId id = ready.back();
        ready.pop_back();
        order.push_back(id);
        for (const Connection& c : connections_) {
            if (c.fromNode == id && --pending[c.toNode] == 0) {
                ready.push_back(c.toNode);
            }
        }
    }
    return order;
}

std::vector<NodeId> Graph::downstreamOf(NodeId id) const {
    std::vector<NodeId> result;
    for (NodeId candidate : topologicalOrder()) {
        if (reaches(id, candidate)) {
            result.push_back(candidate);
        }
    }
    return result;
}

std::vector<NodeId> Graph::upstreamOf(NodeId id) const {
    std::vector<NodeId> result;
    for (NodeId candidate : topologicalOrder()) {
        if (reaches(candidate, id)) {
            result.push_back(candidate);
        }
    }
    return result;
}

nlohmann::json Graph::toJson() const {
    nlohmann::json document;
    document["nodes"] = nlohmann::json::array();
    for (const auto& [id, n] : nodes_) {
        document["nodes"].push_back({{"id", id},
                                     {"kind", n.kind},
                                     {"title", n.title},
                                     {"position", {n.x, n.y}},
                                     {"settings", n.settings}});
    }
    document["connections"] = nlohmann::json::array();
    for (const Connection& c : connections_) {
        document["connections"].push_back({{"from", {c.fromNode, c.fromPort}},
                                           {"to", {c.toNode, c.toPort}}});
    }
    return document;
}

void Graph::clear() {
    for (NodeId id : nodeIds()) {
        removeNode(id);
    }
    nextId_ = 1;
}

void Graph::fromJson(const nlohmann::json& document, const std::string& origin) {
    clear();
    const auto field = [&](const std::string& pointer, const std::string& message) {
        return Error::atField(origin, pointer, message);
    };
    if (!document.contains("nodes") || !document["nodes"].is_array()) {
        throw field("/nodes", "expected a list of nodes");
    }
    std::size_t index = 0;
    for (const auto& entry : document["nodes"]) {
        const std::string pointer = "/nodes/" + std::to_string(index++);
        if (!entry.is_object() || !entry.contains("id") || !entry["id"].is_number_integer() ||
            !entry.contains("kind") || !entry["kind"].is_string()) {
            throw field(pointer, "a node needs an integer \"id\" and a \"kind\"");
        }
        const std::string kind = entry["kind"].get<std::string>();
        if (registry_->find(kind) == nullptr) {
            throw field(pointer + "/kind", "unknown node kind '" + kind + "' (a missing plugin?)");
        }
        double x = 0;
        double y = 0;
        if (entry.contains("position") && entry["position"].is_array() &&
            entry["position"].size() == 2) {
            x = entry["position"][0].get<double>();
            y = entry["position"][1].get<double>();
        }
        NodeId id = 0;
        try {
            id = addNode(kind, x, y, entry["id"].get<int>());
            if (entry.contains("settings")) {
                setSettings(id, entry["settings"]);
            }
        } catch (const Error& error) {
            throw field(pointer, error.what());
        }
        if (entry.contains("title") && entry["title"].is_string()) {
            setTitle(id, entry["title"].get<std::string>());
        }
    }
    index = 0;
    for (const auto& entry : document.value("connections", nlohmann::json::array())) {
        const std::string pointer = "/connections/" + std::to_string(index++);
        const auto pair = [&](const char* key) -> std::pair<int, int> {
            if (!entry.contains(key) || !entry[key].is_array() || entry[key].size() != 2 ||
                !entry[key][0].is_number_integer() || !entry[key][1].is_number_integer()) {
                throw field(pointer + "/" + key, "expected [node id, port]");
            }
            return {entry[key][0].get<int>(), entry[key][1].get<int>()};
        };
        const auto [fromNode, fromPort] = pair("from");
        const auto [toNode, toPort] = pair("to");
        const Connection connection{fromNode, fromPort, toNode, toPort};
        const std::string problem = checkConnection(connection);
        if (!problem.empty()) {
            throw field(pointer, problem);
        }
        connect(connection);
    }
}

}  // namespace fm::pipeline
