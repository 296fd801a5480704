#include "facemap/ui/node_editor_model.hpp"

#include <QUndoStack>
#include <set>

#include "facemap/core/error.hpp"
#include "facemap/pipeline/project.hpp"
#include "node_editor_commands.hpp"

namespace fm::ui {

using pipeline::Connection;
using pipeline::Graph;

NodeEditorModel::NodeEditorModel(Graph& graph, QObject* parent)
    : QObject(parent), graph_(graph), undoStack_(new QUndoStack(this)) {
    pipeline::GraphObserver observer;
    observer.nodeAdded = [this](NodeId id) {
        if (!loading_) {
            emit nodeAdded(id);
        }
    };
    observer.nodeRemoved = [this](NodeId id) {
        if (!loading_) {
            emit nodeRemoved(id);
        }
    };
    observer.nodeChanged = [this](NodeId id) {
        if (!loading_) {
            emit nodeSettingsChanged(id);
        }
    };
    observer.nodeMoved = [this](NodeId id) {
        if (!loading_) {
            emit nodeMoved(id);
        }
    };
    observer.nodeRenamed = [this](NodeId id) {
        if (!loading_) {
            emit nodeRenamed(id);
        }
    };
    observer.connected = [this](const Connection& c) {
        if (!loading_) {
            emit connected(c.fromNode, c.fromPort, c.toNode, c.toPort);
        }
    };
    observer.disconnected = [this](const Connection& c) {
        if (!loading_) {
            emit disconnected(c.fromNode, c.fromPort, c.toNode, c.toPort);
        }
    };
    observerHandle_ = graph_.addObserver(std::move(observer));
}

NodeEditorModel::~NodeEditorModel() {
    // The commands refer to this model; they go before the observer does.
    undoStack_->clear();
    graph_.removeObserver(observerHandle_);
}

namespace {

bool refuse(NodeEditorModel& model, QString* reason, const QString& message) {
    if (reason != nullptr) {
        *reason = message;
    }
    emit model.statusMessage(message);
    return false;
}

}  // namespace

pipeline::NodeId NodeEditorModel::addNode(const std::string& kind, QPointF position,
                                          QString* reason) {
    const pipeline::NodeKind* spec = registry().find(kind);
    if (spec == nullptr) {
        refuse(*this, reason, tr("Unknown node kind '%1'").arg(QString::fromStdString(kind)));
        return 0;
    }
    NodeSnapshot node;
    node.kind = kind;
    node.title = spec->title;
    node.settings = spec->defaultSettings();
    node.position = position;
    auto* command = new AddNodesCommand(*this, {node}, {},
                                        tr("Add %1").arg(QString::fromStdString(spec->title)));
    undoStack_->push(command);
    return command->ids().front();
}

bool NodeEditorModel::connectPorts(const Connection& connection, QString* reason) {
    const std::string problem = graph_.checkConnection(connection);
    if (!problem.empty()) {
        return refuse(*this, reason, QString::fromStdString(problem));
    }
    undoStack_->push(new ConnectCommand(*this, connection));
    return true;
}

void NodeEditorModel::disconnectPorts(const Connection& connection) {
    remove({}, {connection});
}

void NodeEditorModel::remove(const std::vector<NodeId>& nodes,
                             const std::vector<Connection>& connections) {
    std::vector<NodeId> existing;
    for (NodeId id : std::set<NodeId>(nodes.begin(), nodes.end())) {
        if (graph_.node(id) != nullptr) {
            existing.push_back(id);
        }
    }
    std::vector<Connection> present;
    for (const Connection& c : connections) {
        const auto& all = graph_.connections();
        if (std::find(all.begin(), all.end(), c) != all.end() &&
            std::find(present.begin(), present.end(), c) == present.end()) {
            present.push_back(c);
        }
    }
    if (existing.empty() && present.empty()) {
        return;
    }
    undoStack_->push(new RemoveCommand(*this, existing, present));
}

void NodeEditorModel::moveNodes(const std::map<NodeId, QPointF>& positions) {
    std::map<NodeId, QPointF> from;
    std::map<NodeId, QPointF> to;
    for (const auto& [id, position] : positions) {
        const pipeline::Node* node = graph_.node(id);
        if (node != nullptr && QPointF(node->x, node->y) != position) {
            from[id] = QPointF(node->x, node->y);
            to[id] = position;
        }
    }
    if (!to.empty()) {
        undoStack_->push(new MoveNodesCommand(*this, std::move(from), std::move(to)));
    }
}

bool NodeEditorModel::setSetting(NodeId id, const std::string& key, const nlohmann::json& value,
                                 QString* reason) {
    const pipeline::Node* node = graph_.node(id);
    if (node == nullptr) {
        return refuse(*this, reason, tr("No node %1").arg(id));
    }
    const nlohmann::json before = node->settings.value(key, nlohmann::json());
    if (before == value) {
        return true;
    }
    // The graph validates against the setting's spec; trying it is the check. The command's
    // first redo then sets the same value again, which the graph ignores.
    try {
        graph_.setSetting(id, key, value);
    } catch (const Error& error) {
        return refuse(*this, reason, QString::fromStdString(error.message()));
    }
    undoStack_->push(new SetSettingCommand(*this, id, key, before, value));
    return true;
}

void NodeEditorModel::setTitle(NodeId id, const std::string& title) {
    const pipeline::Node* node = graph_.node(id);
    if (node == nullptr || node->title == title) {
        return;
    }
    undoStack_->push(new SetTitleCommand(*this, id, node->title, title));
}

nlohmann::json NodeEditorModel::copy(const std::vector<NodeId>& nodes) const {
    nlohmann::json clipboard = {{"format", "facemap.clipboard"},
                                {"version", 1},
                                {"nodes", nlohmann::json::array()},
                                {"connections", nlohmann::json::array()}};
    std::map<NodeId, std::size_t> index;
    for (NodeId id : std::set<NodeId>(nodes.begin(), nodes.end())) {
        const pipeline::Node* node = graph_.node(id);
        if (node == nullptr) {
            continue;
        }
        index[id] = clipboard["nodes"].size();
        clipboard["nodes"].push_back({{"kind", node->kind},
                                      {"title", node->title},
                                      {"settings", node->settings},
                                      {"position", {node->x, node->y}}});
    }
    for (const Connection& c : graph_.connections()) {
        if (index.count(c.fromNode) != 0 && index.count(c.toNode) != 0) {
            clipboard["connections"].push_back(
                {{"from", {index[c.fromNode], c.fromPort}}, {"to", {index[c.toNode], c.toPort}}});
        }
    }
    return clipboard;
}

std::vector<pipeline::NodeId> NodeEditorModel::paste(const nlohmann::json& clipboard,
                                                     QPointF offset, QString* reason) {
    std::vector<NodeSnapshot> nodes;
    std::vector<IndexedConnection> connections;
    // Everything is checked on a scratch graph first: a bad clipboard changes nothing.
    try {
        if (!clipboard.is_object() || clipboard.value("format", "") != "facemap.clipboard" ||
            !clipboard.contains("nodes") || !clipboard["nodes"].is_array()) {
            throw Error("the clipboard holds no FaceMap nodes");
        }
        Graph scratch(registry());
        std::vector<NodeId> scratchIds;
        for (const auto& entry : clipboard["nodes"]) {
            NodeSnapshot node;
            node.kind = entry.at("kind").get<std::string>();
            node.title = entry.value("title", "");
            const auto& position = entry.at("position");
            node.position =
                QPointF(position.at(0).get<double>(), position.at(1).get<double>()) + offset;
            const NodeId id = scratch.addNode(node.kind);
            scratch.setSettings(id, entry.value("settings", nlohmann::json::object()));
            node.settings = scratch.node(id)->settings;
            scratchIds.push_back(id);
            nodes.push_back(std::move(node));
        }
        for (const auto& entry : clipboard.value("connections", nlohmann::json::array())) {
            IndexedConnection c{
                entry.at("from").at(0).get<std::size_t>(), entry.at("from").at(1).get<int>(),
                entry.at("to").at(0).get<std::size_t>(), entry.at("to").at(1).get<int>()};
            if (c.fromIndex >= nodes.size() || c.toIndex >= nodes.size()) {
                throw Error("a copied connection names a node that was not copied");
            }
            scratch.connect({scratchIds[c.fromIndex], c.fromPort, scratchIds[c.toIndex], c.toPort});
            connections.push_back(c);
        }
    } catch (const std::exception& error) {
        refuse(*this, reason, tr("Cannot paste: %1").arg(QString::fromUtf8(error.what())));
        return {};
    }
    if (nodes.empty()) {
        return {};
    }
    auto* command = new AddNodesCommand(
        *this, std::move(nodes), std::move(connections),
        tr("Paste %n node(s)", nullptr, static_cast<int>(clipboard["nodes"].size())));
    undoStack_->push(command);
    return command->ids();
}

void NodeEditorModel::load(const nlohmann::json& project, const std::string& origin) {
    Graph probe(registry());
    probe.fromJson(project, origin);  // throws with the field; the real graph is untouched
    loading_ = true;
    try {
        graph_.fromJson(project, origin);
    } catch (...) {
        loading_ = false;
        throw;
    }
    loading_ = false;
    undoStack_->clear();
    emit reset();
}

nlohmann::json NodeEditorModel::loadFile(const std::string& path) {
    nlohmann::json annotations;
    loading_ = true;
    try {
        annotations = pipeline::loadProject(path, graph_);  // the graph is unchanged on error
    } catch (...) {
        loading_ = false;
        throw;
    }
    loading_ = false;
    undoStack_->clear();
    emit reset();
    return annotations;
}

void NodeEditorModel::clear() {
    loading_ = true;
    graph_.clear();
    loading_ = false;
    undoStack_->clear();
    emit reset();
}

}  // namespace fm::ui
