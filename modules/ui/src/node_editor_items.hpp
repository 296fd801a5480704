#pragma once
// The graphics items of the node editor: node boxes, their ports, connection curves.
// They only draw and hold ids; edits go through the scene to the model.

#include <QGraphicsItem>
#include <QGraphicsPathItem>
#include <vector>

#include "facemap/pipeline/evaluator.hpp"
#include "facemap/pipeline/graph.hpp"

namespace fm::ui {

class NodeEditorScene;
class PortItem;

namespace layout {
// The narrowest node; a node is wider when its title needs it (NodeItem::width()).
constexpr double nodeWidth = 200.0;
constexpr double titleMargin = 10.0;
constexpr double headerHeight = 28.0;
constexpr double portTop = headerHeight + 8.0;
constexpr double portRow = 22.0;
constexpr double badgeHeight = 26.0;
constexpr double portRadius = 6.0;
}  // namespace layout

class NodeItem : public QGraphicsItem {
  public:
    NodeItem(NodeEditorScene& scene, const pipeline::Graph& graph, pipeline::NodeId id);

    [[nodiscard]] pipeline::NodeId id() const { return id_; }
    [[nodiscard]] QRectF boundingRect() const override;
    void paint(QPainter* painter, const QStyleOptionGraphicsItem* option, QWidget* widget) override;
    [[nodiscard]] PortItem* port(bool output, int index) const;
    [[nodiscard]] const std::vector<PortItem*>& inputs() const { return inputs_; }
    [[nodiscard]] double width() const { return width_; }
    void setTitle(const QString& title);
    void setStatus(const pipeline::NodeStatus& status);
    [[nodiscard]] const pipeline::NodeStatus& status() const { return status_; }

    enum { Type = UserType + 1 };
    [[nodiscard]] int type() const override { return Type; }

  protected:
    QVariant itemChange(GraphicsItemChange change, const QVariant& value) override;

  private:
    [[nodiscard]] double height() const;
    // Wide enough for the whole title in the scene's bold font, at least layout::nodeWidth.
    [[nodiscard]] double widthForTitle() const;
    void updateToolTip();

    NodeEditorScene& scene_;
    pipeline::NodeId id_;
    QString title_;
    QString description_;
    QColor accent_;
    double width_ = layout::nodeWidth;
    std::vector<PortItem*> inputs_;
    std::vector<PortItem*> outputs_;
    pipeline::NodeStatus status_;
};

class PortItem : public QGraphicsItem {
  public:
    enum class Highlight { None, Accepts, Refuses };

    PortItem(NodeItem* node, bool output, int index, const pipeline::PortSpec& spec);

    [[nodiscard]] pipeline::NodeId nodeId() const { return node_->id(); }
    [[nodiscard]] bool isOutput() const { return output_; }
    [[nodiscard]] int index() const { return index_; }
    [[nodiscard]] pipeline::PortType portType() const { return type_; }
    [[nodiscard]] QString name() const { return name_; }
    void setHighlight(Highlight highlight);
    // Beside the node's left edge (inputs) or right edge (outputs).
    void placeOnNode();

    [[nodiscard]] QRectF boundingRect() const override;
    [[nodiscard]] QPainterPath shape() const override;
    void paint(QPainter* painter, const QStyleOptionGraphicsItem* option, QWidget* widget) override;

    enum { Type = UserType + 2 };
    [[nodiscard]] int type() const override { return Type; }

  protected:
    void hoverEnterEvent(QGraphicsSceneHoverEvent* event) override;
    void hoverLeaveEvent(QGraphicsSceneHoverEvent* event) override;

  private:
    NodeItem* node_;
    bool output_;
    int index_;
    pipeline::PortType type_;
    QString name_;
    bool hovered_ = false;
    Highlight highlight_ = Highlight::None;
};

// A cubic curve from an output port to an input port.
[[nodiscard]] QPainterPath connectionPath(QPointF from, QPointF to);

class ConnectionItem : public QGraphicsPathItem {
  public:
    ConnectionItem(const pipeline::Connection& connection, pipeline::PortType type);
    [[nodiscard]] const pipeline::Connection& connection() const { return connection_; }
    void setEnds(QPointF from, QPointF to);
    [[nodiscard]] QPainterPath shape() const override;
    void paint(QPainter* painter, const QStyleOptionGraphicsItem* option, QWidget* widget) override;

    enum { Type = UserType + 3 };
    [[nodiscard]] int type() const override { return Type; }

  private:
    pipeline::Connection connection_;
    QColor color_;
};

}  // namespace fm::ui
