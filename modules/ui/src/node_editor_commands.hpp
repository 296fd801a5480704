#pragma once
// The undo commands of the node editor. Each calls the graph and nothing else; undoing a
// command restores the graph exactly, down to the order of its connections, so that
// Graph::toJson() before an edit equals Graph::toJson() after undo.

#include <QPointF>
#include <QUndoCommand>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "facemap/pipeline/graph.hpp"

namespace fm::ui {

class NodeEditorModel;

// What it takes to recreate a node as it was.
struct NodeSnapshot {
    pipeline::NodeId id = 0;  // 0 until the node first exists
    std::string kind;
    std::string title;
    nlohmann::json settings = nlohmann::json::object();
    QPointF position;
};

[[nodiscard]] NodeSnapshot snapshotOf(const pipeline::Graph& graph, pipeline::NodeId id);

// Adds nodes, then connections among them. Connections name nodes by their index in
// `nodes`, so a paste can connect nodes whose ids are only known once they exist.
struct IndexedConnection {
    std::size_t fromIndex = 0;
    int fromPort = 0;
    std::size_t toIndex = 0;
    int toPort = 0;
};

class AddNodesCommand : public QUndoCommand {
  public:
    AddNodesCommand(NodeEditorModel& model, std::vector<NodeSnapshot> nodes,
                    std::vector<IndexedConnection> connections, const QString& text);
    void redo() override;
    void undo() override;
    [[nodiscard]] std::vector<pipeline::NodeId> ids() const;

  private:
    NodeEditorModel& model_;
    std::vector<NodeSnapshot> nodes_;
    std::vector<IndexedConnection> connections_;
};

// Removes nodes (and everything connected to them) and single connections.
class RemoveCommand : public QUndoCommand {
  public:
    RemoveCommand(NodeEditorModel& model, std::vector<pipeline::NodeId> nodes,
                  std::vector<pipeline::Connection> connections);
    void redo() override;
    void undo() override;

  private:
    NodeEditorModel& model_;
    std::vector<pipeline::NodeId> nodeIds_;
    std::vector<pipeline::Connection> connections_;
    std::vector<NodeSnapshot> removed_;
    std::vector<pipeline::Connection> connectionsBefore_;
};

class ConnectCommand : public QUndoCommand {
  public:
    ConnectCommand(NodeEditorModel& model, const pipeline::Connection& connection);
    void redo() override;
    void undo() override;

  private:
    NodeEditorModel& model_;
    pipeline::Connection connection_;
};

class MoveNodesCommand : public QUndoCommand {
  public:
    MoveNodesCommand(NodeEditorModel& model, std::map<pipeline::NodeId, QPointF> from,
                     std::map<pipeline::NodeId, QPointF> to);
    void redo() override;
    void undo() override;

  private:
    void apply(const std::map<pipeline::NodeId, QPointF>& positions);
    NodeEditorModel& model_;
    std::map<pipeline::NodeId, QPointF> from_;
    std::map<pipeline::NodeId, QPointF> to_;
};

class SetSettingCommand : public QUndoCommand {
  public:
    SetSettingCommand(NodeEditorModel& model, pipeline::NodeId id, std::string key,
                      nlohmann::json before, nlohmann::json after);
    void redo() override;
    void undo() override;

  private:
    NodeEditorModel& model_;
    pipeline::NodeId id_;
    std::string key_;
    nlohmann::json before_;
    nlohmann::json after_;
};

class SetTitleCommand : public QUndoCommand {
  public:
    SetTitleCommand(NodeEditorModel& model, pipeline::NodeId id, std::string before,
                    std::string after);
    void redo() override;
    void undo() override;

  private:
    NodeEditorModel& model_;
    pipeline::NodeId id_;
    std::string before_;
    std::string after_;
};

// Puts the graph's connections back into `order` (same set, possibly another order):
// everything from the first difference on is disconnected and connected again in order.
void restoreConnectionOrder(pipeline::Graph& graph, const std::vector<pipeline::Connection>& order);

}  // namespace fm::ui
