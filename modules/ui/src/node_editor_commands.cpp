#include "node_editor_commands.hpp"

#include <algorithm>

#include "facemap/ui/node_editor_model.hpp"

namespace fm::ui {

using pipeline::Connection;
using pipeline::Graph;
using pipeline::NodeId;

NodeSnapshot snapshotOf(const Graph& graph, NodeId id) {
    const pipeline::Node& node = *graph.node(id);
    return NodeSnapshot{id, node.kind, node.title, node.settings, QPointF(node.x, node.y)};
}

void restoreConnectionOrder(Graph& graph, const std::vector<Connection>& order) {
    const std::vector<Connection> current = graph.connections();
    std::size_t same = 0;
    while (same < current.size() && same < order.size() && current[same] == order[same]) {
        ++same;
    }
    for (std::size_t i = same; i < current.size(); ++i) {
        graph.disconnect(current[i]);
    }
    for (std::size_t i = same; i < order.size(); ++i) {
        graph.connect(order[i]);
    }
}

namespace {

NodeId recreate(NodeEditorModel& model, const NodeSnapshot& snapshot) {
    Graph& graph = model.graph();
    const NodeId id =
        graph.addNode(snapshot.kind, snapshot.position.x(), snapshot.position.y(), snapshot.id);
    graph.setSettings(id, snapshot.settings);
    if (!snapshot.title.empty()) {
        graph.setTitle(id, snapshot.title);
    }
    return id;
}

}  // namespace

AddNodesCommand::AddNodesCommand(NodeEditorModel& model, std::vector<NodeSnapshot> nodes,
                                 std::vector<IndexedConnection> connections, const QString& text)
    : QUndoCommand(text),
      model_(model),
      nodes_(std::move(nodes)),
      connections_(std::move(connections)) {}

void AddNodesCommand::redo() {
    // The first redo picks fresh ids; later redos reuse them, so commands further up the
    // stack that name these nodes stay valid.
    for (NodeSnapshot& node : nodes_) {
        node.id = recreate(model_, node);
    }
    for (const IndexedConnection& c : connections_) {
        model_.graph().connect(
            {nodes_[c.fromIndex].id, c.fromPort, nodes_[c.toIndex].id, c.toPort});
    }
}

void AddNodesCommand::undo() {
    for (auto c = connections_.rbegin(); c != connections_.rend(); ++c) {
        model_.graph().disconnect(
            {nodes_[c->fromIndex].id, c->fromPort, nodes_[c->toIndex].id, c->toPort});
    }
    for (auto node = nodes_.rbegin(); node != nodes_.rend(); ++node) {
        model_.graph().removeNode(node->id);
    }
}

std::vector<NodeId> AddNodesCommand::ids() const {
    std::vector<NodeId> ids;
    for (const NodeSnapshot& node : nodes_) {
        ids.push_back(node.id);
    }
    return ids;
}

RemoveCommand::RemoveCommand(NodeEditorModel& model, std::vector<NodeId> nodes,
                             std::vector<Connection> connections)
    : model_(model), nodeIds_(std::move(nodes)), connections_(std::move(connections)) {
    const auto count = static_cast<int>(nodeIds_.size());
    if (count == 0) {
        setText(connections_.size() == 1 ? QObject::tr("Disconnect")
                                         : QObject::tr("Remove %n connection(s)", nullptr,
                                                       static_cast<int>(connections_.size())));
    } else {
        setText(QObject::tr("Delete %n node(s)", nullptr, count));
    }
}

void RemoveCommand::redo() {
    Graph& graph = model_.graph();
    connectionsBefore_ = graph.connections();
    removed_.clear();
    for (NodeId id : nodeIds_) {
        if (graph.node(id) != nullptr) {
            removed_.push_back(snapshotOf(graph, id));
        }
    }
    for (const Connection& c : connections_) {
        graph.disconnect(c);
    }
    for (const NodeSnapshot& node : removed_) {
        graph.removeNode(node.id);
    }
}

void RemoveCommand::undo() {
    // Ids ascending: the graph keeps nodes by id, so the insertion order does not matter.
    for (const NodeSnapshot& node : removed_) {
        recreate(model_, node);
    }
    restoreConnectionOrder(model_.graph(), connectionsBefore_);
}

ConnectCommand::ConnectCommand(NodeEditorModel& model, const Connection& connection)
    : QUndoCommand(QObject::tr("Connect")), model_(model), connection_(connection) {}

void ConnectCommand::redo() {
    model_.graph().connect(connection_);
}

void ConnectCommand::undo() {
    model_.graph().disconnect(connection_);
}

MoveNodesCommand::MoveNodesCommand(NodeEditorModel& model, std::map<NodeId, QPointF> from,
                                   std::map<NodeId, QPointF> to)
    : QUndoCommand(QObject::tr("Move %n node(s)", nullptr, static_cast<int>(to.size()))),
      model_(model),
      from_(std::move(from)),
      to_(std::move(to)) {}

void MoveNodesCommand::apply(const std::map<NodeId, QPointF>& positions) {
    for (const auto& [id, position] : positions) {
        model_.graph().moveNode(id, position.x(), position.y());
    }
}

void MoveNodesCommand::redo() {
    apply(to_);
}

void MoveNodesCommand::undo() {
    apply(from_);
}

SetSettingCommand::SetSettingCommand(NodeEditorModel& model, NodeId id, std::string key,
                                     nlohmann::json before, nlohmann::json after)
    : QUndoCommand(QObject::tr("Change %1").arg(QString::fromStdString(key))),
      model_(model),
      id_(id),
      key_(std::move(key)),
      before_(std::move(before)),
      after_(std::move(after)) {}

void SetSettingCommand::redo() {
    model_.graph().setSetting(id_, key_, after_);
}

void SetSettingCommand::undo() {
    model_.graph().setSetting(id_, key_, before_);
}

SetTitleCommand::SetTitleCommand(NodeEditorModel& model, NodeId id, std::string before,
                                 std::string after)
    : QUndoCommand(QObject::tr("Rename node")),
      model_(model),
      id_(id),
      before_(std::move(before)),
      after_(std::move(after)) {}

void SetTitleCommand::redo() {
    model_.graph().setTitle(id_, after_);
}

void SetTitleCommand::undo() {
    model_.graph().setTitle(id_, before_);
}

}  // namespace fm::ui
