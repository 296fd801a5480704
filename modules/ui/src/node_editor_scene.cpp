#include "facemap/ui/node_editor_scene.hpp"

#include <QGraphicsPathItem>
#include <QGraphicsSceneMouseEvent>
#include <QPen>
#include <algorithm>

#include "facemap/ui/node_editor_model.hpp"
#include "node_editor_items.hpp"

namespace fm::ui {

using pipeline::Connection;
using pipeline::PortType;

QColor portColor(PortType type) {
    switch (type) {
        case PortType::Face:
            return {0x3c, 0x8d, 0xd8};
        case PortType::Regions:
            return {0xe0, 0x9a, 0x2a};
        case PortType::Expressions:
            return {0x4c, 0xae, 0x5a};
        case PortType::Analysis:
            return {0x93, 0x62, 0xc8};
        case PortType::Parameters:
            return {0xd6, 0x4f, 0x4a};
        case PortType::Mapping:
            return {0x1f, 0xa5, 0xa5};
        case PortType::Review:
            return {0x9a, 0x9a, 0x2a};
    }
    return Qt::gray;
}

NodeEditorScene::NodeEditorScene(NodeEditorModel& model, QObject* parent)
    : QGraphicsScene(parent), model_(model) {
    // Room to pan in every direction; the view shows no scroll bars.
    setSceneRect(-20000, -20000, 40000, 40000);
    setBackgroundBrush(QColor(0xf3, 0xf4, 0xf6));
    connect(&model_, &NodeEditorModel::nodeAdded, this, [this](int id) { addNodeItem(id); });
    connect(&model_, &NodeEditorModel::nodeRemoved, this, [this](int id) { removeNodeItem(id); });
    connect(&model_, &NodeEditorModel::nodeMoved, this, [this](int id) {
        const auto found = nodes_.find(id);
        const pipeline::Node* node = model_.graph().node(id);
        if (found != nodes_.end() && node != nullptr) {
            found->second->setPos(node->x, node->y);
        }
    });
    connect(&model_, &NodeEditorModel::nodeRenamed, this, [this](int id) {
        const auto found = nodes_.find(id);
        if (found != nodes_.end()) {
            found->second->setTitle(QString::fromStdString(model_.graph().node(id)->title));
        }
    });
    connect(&model_, &NodeEditorModel::connected, this, [this](int a, int b, int c, int d) {
        addConnectionItem({a, b, c, d});
    });
    connect(&model_, &NodeEditorModel::disconnected, this, [this](int a, int b, int c, int d) {
        removeConnectionItem({a, b, c, d});
    });
    connect(&model_, &NodeEditorModel::reset, this, &NodeEditorScene::rebuild);
    connect(this, &QGraphicsScene::selectionChanged, this, [this] {
        const std::vector<NodeId> selected = selectedNodes();
        emit currentNodeChanged(selected.size() == 1 ? selected.front() : 0);
    });
    rebuild();
}

NodeEditorScene::~NodeEditorScene() {
    // Items call back into the scene while they are destroyed; stop listening first.
    disconnect(this, &QGraphicsScene::selectionChanged, nullptr, nullptr);
    nodes_.clear();
    connections_.clear();
}

void NodeEditorScene::rebuild() {
    QSignalBlocker blocker(this);
    dragFrom_ = nullptr;
    dragHover_ = nullptr;
    if (dragCurve_ != nullptr) {
        delete dragCurve_;
        dragCurve_ = nullptr;
    }
    for (ConnectionItem* item : connections_) {
        delete item;
    }
    connections_.clear();
    for (auto& [id, item] : nodes_) {
        delete item;
    }
    nodes_.clear();
    statuses_.clear();
    for (NodeId id : model_.graph().nodeIds()) {
        addNodeItem(id);
    }
    for (const Connection& c : model_.graph().connections()) {
        addConnectionItem(c);
    }
    blocker.unblock();
    emit currentNodeChanged(0);
}

void NodeEditorScene::addNodeItem(NodeId id) {
    if (nodes_.count(id) != 0) {
        return;
    }
    auto* item = new NodeItem(*this, model_.graph(), id);
    nodes_[id] = item;
    addItem(item);
    const auto status = statuses_.find(id);
    if (status != statuses_.end()) {
        item->setStatus(status->second);
    }
}

void NodeEditorScene::removeNodeItem(NodeId id) {
    const auto found = nodes_.find(id);
    if (found == nodes_.end()) {
        return;
    }
    if (dragFrom_ != nullptr && dragFrom_->nodeId() == id) {
        dragFrom_ = nullptr;
    }
    if (dragHover_ != nullptr && dragHover_->nodeId() == id) {
        dragHover_ = nullptr;
    }
    NodeItem* item = found->second;
    nodes_.erase(found);
    statuses_.erase(id);
    delete item;
}

void NodeEditorScene::addConnectionItem(const Connection& connection) {
    const pipeline::NodeKind& kind = model_.graph().kindOf(connection.fromNode);
    auto* item = new ConnectionItem(
        connection, kind.outputs.at(static_cast<std::size_t>(connection.fromPort)).type);
    connections_.push_back(item);
    addItem(item);
    const auto from = portPosition(connection.fromNode, true, connection.fromPort);
    const auto to = portPosition(connection.toNode, false, connection.toPort);
    if (from && to) {
        item->setEnds(*from, *to);
    }
}

void NodeEditorScene::removeConnectionItem(const Connection& connection) {
    const auto found =
        std::find_if(connections_.begin(), connections_.end(),
                     [&](const ConnectionItem* item) { return item->connection() == connection; });
    if (found != connections_.end()) {
        ConnectionItem* item = *found;
        connections_.erase(found);
        delete item;
    }
}

void NodeEditorScene::updateConnectionsOf(NodeId id) {
    for (ConnectionItem* item : connections_) {
        const Connection& c = item->connection();
        if (c.fromNode == id || c.toNode == id) {
            const auto from = portPosition(c.fromNode, true, c.fromPort);
            const auto to = portPosition(c.toNode, false, c.toPort);
            if (from && to) {
                item->setEnds(*from, *to);
            }
        }
    }
}

std::optional<QPointF> NodeEditorScene::portPosition(NodeId node, bool output, int port) const {
    const auto found = nodes_.find(node);
    if (found == nodes_.end()) {
        return std::nullopt;
    }
    const PortItem* item = found->second->port(output, port);
    if (item == nullptr) {
        return std::nullopt;
    }
    return item->scenePos();
}

QRectF NodeEditorScene::nodeRect(NodeId node) const {
    const auto found = nodes_.find(node);
    return found == nodes_.end() ? QRectF() : found->second->sceneBoundingRect();
}

std::vector<pipeline::NodeId> NodeEditorScene::selectedNodes() const {
    std::vector<NodeId> ids;
    for (const auto& [id, item] : nodes_) {
        if (item->isSelected()) {
            ids.push_back(id);
        }
    }
    return ids;
}

std::vector<Connection> NodeEditorScene::selectedConnections() const {
    std::vector<Connection> selected;
    for (const ConnectionItem* item : connections_) {
        if (item->isSelected()) {
            selected.push_back(item->connection());
        }
    }
    return selected;
}

void NodeEditorScene::selectNodes(const std::vector<NodeId>& nodes) {
    {
        const QSignalBlocker blocker(this);
        clearSelection();
        for (NodeId id : nodes) {
            const auto found = nodes_.find(id);
            if (found != nodes_.end()) {
                found->second->setSelected(true);
            }
        }
    }
    emit selectionChanged();
}

std::optional<pipeline::NodeId> NodeEditorScene::nodeAt(QPointF scenePosition) const {
    for (QGraphicsItem* item : items(scenePosition)) {
        if (item->type() == NodeItem::Type) {
            return static_cast<NodeItem*>(item)->id();
        }
        if (item->type() == PortItem::Type) {
            return static_cast<PortItem*>(item)->nodeId();
        }
    }
    return std::nullopt;
}

std::optional<Connection> NodeEditorScene::connectionAt(QPointF scenePosition) const {
    for (QGraphicsItem* item : items(scenePosition)) {
        if (item->type() == ConnectionItem::Type) {
            return static_cast<ConnectionItem*>(item)->connection();
        }
    }
    return std::nullopt;
}

void NodeEditorScene::setNodeStatus(NodeId node, const pipeline::NodeStatus& status) {
    statuses_[node] = status;
    const auto found = nodes_.find(node);
    if (found != nodes_.end()) {
        found->second->setStatus(status);
    }
}

pipeline::NodeStatus NodeEditorScene::nodeStatus(NodeId node) const {
    const auto found = statuses_.find(node);
    return found == statuses_.end() ? pipeline::NodeStatus{} : found->second;
}

void NodeEditorScene::deleteSelection() {
    model_.remove(selectedNodes(), selectedConnections());
}

PortItem* NodeEditorScene::portAt(QPointF scenePosition) const {
    for (QGraphicsItem* item : items(scenePosition)) {
        if (item->type() == PortItem::Type) {
            return static_cast<PortItem*>(item);
        }
    }
    return nullptr;
}

std::optional<Connection> NodeEditorScene::dragConnection(const PortItem* over) const {
    if (dragFrom_ == nullptr || over == nullptr || over->isOutput() == dragFrom_->isOutput()) {
        return std::nullopt;
    }
    const PortItem* out = dragFrom_->isOutput() ? dragFrom_ : over;
    const PortItem* in = dragFrom_->isOutput() ? over : dragFrom_;
    return Connection{out->nodeId(), out->index(), in->nodeId(), in->index()};
}

void NodeEditorScene::mousePressEvent(QGraphicsSceneMouseEvent* event) {
    if (event->button() == Qt::LeftButton) {
        if (PortItem* port = portAt(event->scenePos())) {
            dragFrom_ = port;
            dragCurve_ = new QGraphicsPathItem;
            dragCurve_->setPen(QPen(portColor(port->portType()), 2.4, Qt::DashLine, Qt::RoundCap));
            dragCurve_->setZValue(3);
            addItem(dragCurve_);
            event->accept();
            return;
        }
        moving_ = true;
    }
    QGraphicsScene::mousePressEvent(event);
}

void NodeEditorScene::mouseMoveEvent(QGraphicsSceneMouseEvent* event) {
    if (dragCurve_ == nullptr) {
        QGraphicsScene::mouseMoveEvent(event);
        return;
    }
    const QPointF start = dragFrom_ != nullptr ? dragFrom_->scenePos() : event->scenePos();
    const bool fromOutput = dragFrom_ == nullptr || dragFrom_->isOutput();
    dragCurve_->setPath(fromOutput ? connectionPath(start, event->scenePos())
                                   : connectionPath(event->scenePos(), start));
    PortItem* over = portAt(event->scenePos());
    if (over != dragHover_) {
        if (dragHover_ != nullptr) {
            dragHover_->setHighlight(PortItem::Highlight::None);
        }
        dragHover_ = nullptr;
        if (const auto candidate = dragConnection(over)) {
            dragHover_ = over;
            over->setHighlight(model_.graph().checkConnection(*candidate).empty()
                                   ? PortItem::Highlight::Accepts
                                   : PortItem::Highlight::Refuses);
        }
    }
    event->accept();
}

void NodeEditorScene::mouseReleaseEvent(QGraphicsSceneMouseEvent* event) {
    if (dragCurve_ != nullptr) {
        delete dragCurve_;
        dragCurve_ = nullptr;
        if (dragHover_ != nullptr) {
            dragHover_->setHighlight(PortItem::Highlight::None);
            dragHover_ = nullptr;
        }
        PortItem* target = portAt(event->scenePos());
        // Dropped on a node's body: its first port of the right direction and type.
        if (target == nullptr && dragFrom_ != nullptr) {
            if (const auto node = nodeAt(event->scenePos()); node && *node != dragFrom_->nodeId()) {
                NodeItem* item = nodes_.at(*node);
                const auto& kind = model_.graph().kindOf(*node);
                const auto& ports = dragFrom_->isOutput() ? kind.inputs : kind.outputs;
                for (int i = 0; i < std::ssize(ports) && target == nullptr; ++i) {
                    if (ports[static_cast<std::size_t>(i)].type == dragFrom_->portType()) {
                        target = item->port(!dragFrom_->isOutput(), i);
                    }
                }
            }
        }
        const auto candidate = dragConnection(target);
        if (candidate) {
            model_.connectPorts(*candidate);
        } else if (target != nullptr && dragFrom_ != nullptr) {
            emit model_.statusMessage(dragFrom_->isOutput() ? tr("Connect an output to an input")
                                                            : tr("Connect an input to an output"));
        }
        dragFrom_ = nullptr;
        event->accept();
        return;
    }
    QGraphicsScene::mouseReleaseEvent(event);
    if (moving_ && event->button() == Qt::LeftButton) {
        moving_ = false;
        commitMoves();
    }
}

void NodeEditorScene::commitMoves() {
    std::map<NodeId, QPointF> positions;
    for (const auto& [id, item] : nodes_) {
        const pipeline::Node* node = model_.graph().node(id);
        if (node != nullptr && item->pos() != QPointF(node->x, node->y)) {
            positions[id] = item->pos();
        }
    }
    model_.moveNodes(positions);
}

}  // namespace fm::ui
