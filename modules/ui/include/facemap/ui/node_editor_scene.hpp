#pragma once
// The node editor's scene: mirrors a graph through NodeEditorModel (never the other way
// round) and turns mouse gestures into model edits: drag from an output port to an input
// port to connect, drag nodes to move them. Node boxes show typed ports and a state badge.

#include <QGraphicsScene>
#include <map>
#include <optional>
#include <vector>

#include "facemap/pipeline/evaluator.hpp"
#include "facemap/pipeline/graph.hpp"

class QGraphicsPathItem;

namespace fm::ui {

class NodeEditorModel;
class NodeItem;
class PortItem;
class ConnectionItem;

// The colour of a port type, shared by ports, connections and the palette.
[[nodiscard]] QColor portColor(pipeline::PortType type);

class NodeEditorScene : public QGraphicsScene {
    Q_OBJECT
  public:
    using NodeId = pipeline::NodeId;

    explicit NodeEditorScene(NodeEditorModel& model, QObject* parent = nullptr);
    ~NodeEditorScene() override;

    [[nodiscard]] NodeEditorModel& model() const { return model_; }

    // Where a port's centre is in scene coordinates (for tests and for drawing).
    [[nodiscard]] std::optional<QPointF> portPosition(NodeId node, bool output, int port) const;
    [[nodiscard]] QRectF nodeRect(NodeId node) const;  // scene coordinates
    [[nodiscard]] std::vector<NodeId> selectedNodes() const;
    [[nodiscard]] std::vector<pipeline::Connection> selectedConnections() const;
    void selectNodes(const std::vector<NodeId>& nodes);
    [[nodiscard]] std::optional<NodeId> nodeAt(QPointF scenePosition) const;
    [[nodiscard]] std::optional<pipeline::Connection> connectionAt(QPointF scenePosition) const;

    // The state badge of a node; call on the GUI thread.
    void setNodeStatus(NodeId node, const pipeline::NodeStatus& status);
    [[nodiscard]] pipeline::NodeStatus nodeStatus(NodeId node) const;

    // Deletes the selected nodes and connections (one undo step).
    void deleteSelection();

  signals:
    // The one selected node, or 0 when none or several are selected.
    void currentNodeChanged(int node);

  protected:
    void mousePressEvent(QGraphicsSceneMouseEvent* event) override;
    void mouseMoveEvent(QGraphicsSceneMouseEvent* event) override;
    void mouseReleaseEvent(QGraphicsSceneMouseEvent* event) override;

  private:
    void rebuild();
    void addNodeItem(NodeId id);
    void removeNodeItem(NodeId id);
    void addConnectionItem(const pipeline::Connection& connection);
    void removeConnectionItem(const pipeline::Connection& connection);
    void updateConnectionsOf(NodeId id);
    [[nodiscard]] PortItem* portAt(QPointF scenePosition) const;
    [[nodiscard]] std::optional<pipeline::Connection> dragConnection(const PortItem* over) const;
    void commitMoves();
    friend class NodeItem;

    NodeEditorModel& model_;
    std::map<NodeId, NodeItem*> nodes_;
    std::vector<ConnectionItem*> connections_;
    std::map<NodeId, pipeline::NodeStatus> statuses_;
    // An in-progress drag from a port: the rubber curve and where it started.
    PortItem* dragFrom_ = nullptr;
    QGraphicsPathItem* dragCurve_ = nullptr;
    PortItem* dragHover_ = nullptr;
    bool moving_ = false;
};

}  // namespace fm::ui
