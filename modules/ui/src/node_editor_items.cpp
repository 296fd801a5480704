#include "node_editor_items.hpp"

#include <QFontMetricsF>
#include <QPainter>
#include <QPainterPathStroker>
#include <QStyleOptionGraphicsItem>
#include <algorithm>
#include <cmath>

#include "facemap/ui/node_editor_scene.hpp"

namespace fm::ui {

using pipeline::NodeState;

namespace {

QColor stateColor(NodeState state) {
    switch (state) {
        case NodeState::UpToDate:
            return {0x3f, 0xa3, 0x4d};
        case NodeState::NeedsRunning:
            return {0xc9, 0x8a, 0x00};
        case NodeState::Running:
            return {0x2d, 0x7f, 0xf9};
        case NodeState::Failed:
            return {0xd0, 0x34, 0x2c};
    }
    return Qt::gray;
}

}  // namespace

NodeItem::NodeItem(NodeEditorScene& scene, const pipeline::Graph& graph, pipeline::NodeId id)
    : scene_(scene), id_(id) {
    const pipeline::Node& node = *graph.node(id);
    const pipeline::NodeKind& kind = graph.kindOf(id);
    title_ = QString::fromStdString(node.title);
    description_ = QString::fromStdString(kind.description);
    // The header takes the colour of what the node makes, so a pipeline reads by colour.
    accent_ = !kind.outputs.empty()  ? portColor(kind.outputs.front().type)
              : !kind.inputs.empty() ? portColor(kind.inputs.front().type)
                                     : QColor(0x60, 0x66, 0x70);
    setFlags(ItemIsMovable | ItemIsSelectable | ItemSendsGeometryChanges);
    setAcceptHoverEvents(true);
    setZValue(1);
    setPos(node.x, node.y);
    width_ = widthForTitle();
    for (int i = 0; i < std::ssize(kind.inputs); ++i) {
        inputs_.push_back(new PortItem(this, false, i, kind.inputs[static_cast<std::size_t>(i)]));
    }
    for (int i = 0; i < std::ssize(kind.outputs); ++i) {
        outputs_.push_back(new PortItem(this, true, i, kind.outputs[static_cast<std::size_t>(i)]));
    }
    updateToolTip();
}

double NodeItem::height() const {
    const auto rows = static_cast<double>(std::max(inputs_.size(), outputs_.size()));
    return layout::portTop + rows * layout::portRow + layout::badgeHeight + 4.0;
}

double NodeItem::widthForTitle() const {
    QFont titleFont = scene_.font();
    titleFont.setBold(true);
    const double titleWidth = QFontMetricsF(titleFont).horizontalAdvance(title_);
    return std::max(layout::nodeWidth, std::ceil(titleWidth + 2 * layout::titleMargin + 2));
}

QRectF NodeItem::boundingRect() const {
    // A little room for the selection outline and the ports that stick out.
    return QRectF(-layout::portRadius - 2, -2, width_ + 2 * layout::portRadius + 4, height() + 4);
}

PortItem* NodeItem::port(bool output, int index) const {
    const auto& ports = output ? outputs_ : inputs_;
    return index >= 0 && index < std::ssize(ports) ? ports[static_cast<std::size_t>(index)]
                                                   : nullptr;
}

void NodeItem::setTitle(const QString& title) {
    title_ = title;
    const double width = widthForTitle();
    if (width != width_) {
        prepareGeometryChange();
        width_ = width;
        for (PortItem* output : outputs_) {
            output->placeOnNode();
        }
        scene_.updateConnectionsOf(id_);
    }
    updateToolTip();
    update();
}

void NodeItem::setStatus(const pipeline::NodeStatus& status) {
    status_ = status;
    updateToolTip();
    update();
}

void NodeItem::updateToolTip() {
    QString tip = "<b>" + title_.toHtmlEscaped() + "</b>";
    if (!description_.isEmpty()) {
        tip += "<br>" + description_.toHtmlEscaped();
    }
    tip += "<br><i>" + QString::fromStdString(pipeline::toString(status_.state)) + "</i>";
    if (!status_.message.empty()) {
        tip += ": " + QString::fromStdString(status_.message).toHtmlEscaped();
    }
    setToolTip(tip);
}

void NodeItem::paint(QPainter* painter, const QStyleOptionGraphicsItem* option,
                     QWidget* /*widget*/) {
    const QRectF body(0, 0, width_, height());
    // Zoomed far out (a whole pipeline fitted into a small window), small text is noise:
    // the title grows to fill its bar and port and badge texts are left out.
    const double detail = option->levelOfDetailFromTransform(painter->worldTransform());
    const bool overview = detail < 0.55;
    painter->setRenderHint(QPainter::Antialiasing);

    // Soft shadow, body, header.
    painter->setPen(Qt::NoPen);
    painter->setBrush(QColor(0, 0, 0, 28));
    painter->drawRoundedRect(body.translated(2, 3), 7, 7);
    painter->setBrush(QColor(0xfc, 0xfc, 0xfd));
    painter->drawRoundedRect(body, 7, 7);

    QPainterPath header;
    header.setFillRule(Qt::WindingFill);
    header.addRoundedRect(QRectF(0, 0, width_, layout::headerHeight), 7, 7);
    header.addRect(QRectF(0, layout::headerHeight - 8, width_, 8));
    painter->setBrush(accent_.darker(135));
    painter->drawPath(header.simplified());

    const QFont baseFont = painter->font();
    QFont titleFont = baseFont;
    titleFont.setBold(true);
    const QRectF titleRect(layout::titleMargin, 0, width_ - 2 * layout::titleMargin,
                           layout::headerHeight);
    if (overview) {
        titleFont.setPixelSize(static_cast<int>(layout::headerHeight * 0.7));
        // Smaller rather than cut short: the node is as wide as the title at the normal size.
        const double needed = QFontMetricsF(titleFont).horizontalAdvance(title_);
        if (needed > titleRect.width()) {
            titleFont.setPixelSize(
                std::max(1, static_cast<int>(titleFont.pixelSize() * titleRect.width() / needed)));
        }
    }
    painter->setFont(titleFont);
    painter->setPen(Qt::white);
    painter->drawText(
        titleRect, Qt::AlignVCenter | Qt::AlignLeft,
        QFontMetricsF(titleFont).elidedText(title_, Qt::ElideRight, titleRect.width()));

    // Port names beside their ports.
    QFont portFont = baseFont;
    portFont.setPointSizeF(baseFont.pointSizeF() * 0.9);
    painter->setFont(portFont);
    painter->setPen(QColor(0x30, 0x34, 0x3a));
    const double half = width_ / 2 - 14;
    for (const PortItem* item : overview ? std::vector<PortItem*>{} : inputs_) {
        const double y = layout::portTop + item->index() * layout::portRow;
        painter->drawText(QRectF(12, y, half, layout::portRow), Qt::AlignVCenter | Qt::AlignLeft,
                          item->name());
    }
    for (const PortItem* item : overview ? std::vector<PortItem*>{} : outputs_) {
        const double y = layout::portTop + item->index() * layout::portRow;
        painter->drawText(QRectF(width_ - 12 - half, y, half, layout::portRow),
                          Qt::AlignVCenter | Qt::AlignRight, item->name());
    }

    // The state badge: a dot and the state, a progress bar while running.
    const QRectF badge(8, height() - layout::badgeHeight, width_ - 16, layout::badgeHeight - 6);
    const QColor color = stateColor(status_.state);
    painter->setPen(Qt::NoPen);
    painter->setBrush(color.lighter(185));
    painter->drawRoundedRect(badge, 4, 4);
    if (status_.state == NodeState::Running) {
        QRectF filled = badge;
        filled.setWidth(badge.width() * std::clamp(status_.progress, 0.0, 1.0));
        painter->setBrush(color.lighter(140));
        painter->drawRoundedRect(filled, 4, 4);
    }
    painter->setBrush(color);
    painter->drawEllipse(QPointF(badge.left() + 9, badge.center().y()), 4, 4);
    QString text = QString::fromStdString(pipeline::toString(status_.state));
    if (status_.state == NodeState::Running) {
        text += QStringLiteral(" %1%").arg(qRound(std::clamp(status_.progress, 0.0, 1.0) * 100));
    } else if (status_.state == NodeState::Failed && !status_.message.empty()) {
        text += ": " + QString::fromStdString(status_.message);
    }
    if (!overview) {
        painter->setPen(color.darker(160));
        const QRectF textRect = badge.adjusted(18, 0, -4, 0);
        painter->drawText(
            textRect, Qt::AlignVCenter | Qt::AlignLeft,
            QFontMetricsF(portFont).elidedText(text, Qt::ElideRight, textRect.width()));
    }

    // Outline, thicker when selected.
    painter->setBrush(Qt::NoBrush);
    painter->setPen(isSelected() ? QPen(QColor(0x2d, 0x7f, 0xf9), 2.5)
                                 : QPen(QColor(0x8a, 0x90, 0x98), 1.0));
    painter->drawRoundedRect(body, 7, 7);
}

QVariant NodeItem::itemChange(GraphicsItemChange change, const QVariant& value) {
    if (change == ItemPositionHasChanged) {
        scene_.updateConnectionsOf(id_);
    }
    return QGraphicsItem::itemChange(change, value);
}

PortItem::PortItem(NodeItem* node, bool output, int index, const pipeline::PortSpec& spec)
    : QGraphicsItem(node),
      node_(node),
      output_(output),
      index_(index),
      type_(spec.type),
      name_(QString::fromStdString(spec.name)) {
    setAcceptHoverEvents(true);
    setZValue(2);
    placeOnNode();
    setToolTip(QStringLiteral("%1 %2 '%3'")
                   .arg(QString::fromStdString(pipeline::toString(type_)),
                        output ? QObject::tr("output") : QObject::tr("input"), name_));
    setCursor(Qt::CrossCursor);
}

void PortItem::placeOnNode() {
    setPos(output_ ? node_->width() : 0.0,
           layout::portTop + index_ * layout::portRow + layout::portRow / 2);
}

QRectF PortItem::boundingRect() const {
    const double r = layout::portRadius + 4;
    return QRectF(-r, -r, 2 * r, 2 * r);
}

QPainterPath PortItem::shape() const {
    QPainterPath path;
    path.addEllipse(boundingRect());
    return path;
}

void PortItem::setHighlight(Highlight highlight) {
    highlight_ = highlight;
    update();
}

void PortItem::paint(QPainter* painter, const QStyleOptionGraphicsItem* /*option*/,
                     QWidget* /*widget*/) {
    painter->setRenderHint(QPainter::Antialiasing);
    const double r = layout::portRadius + (hovered_ || highlight_ != Highlight::None ? 1.5 : 0.0);
    if (highlight_ != Highlight::None) {
        painter->setPen(QPen(
            highlight_ == Highlight::Accepts ? QColor(0x3f, 0xa3, 0x4d) : QColor(0xd0, 0x34, 0x2c),
            3));
        painter->setBrush(Qt::NoBrush);
        painter->drawEllipse(QPointF(0, 0), r + 2.5, r + 2.5);
    }
    painter->setPen(QPen(Qt::white, 1.5));
    painter->setBrush(portColor(type_));
    painter->drawEllipse(QPointF(0, 0), r, r);
}

void PortItem::hoverEnterEvent(QGraphicsSceneHoverEvent* event) {
    hovered_ = true;
    update();
    QGraphicsItem::hoverEnterEvent(event);
}

void PortItem::hoverLeaveEvent(QGraphicsSceneHoverEvent* event) {
    hovered_ = false;
    update();
    QGraphicsItem::hoverLeaveEvent(event);
}

QPainterPath connectionPath(QPointF from, QPointF to) {
    // Horizontal tangents at both ends, as long as half the distance (at least 40).
    const double reach = std::max(40.0, std::abs(to.x() - from.x()) * 0.5);
    QPainterPath path(from);
    path.cubicTo(from + QPointF(reach, 0), to - QPointF(reach, 0), to);
    return path;
}

ConnectionItem::ConnectionItem(const pipeline::Connection& connection, pipeline::PortType type)
    : connection_(connection), color_(portColor(type)) {
    setFlags(ItemIsSelectable);
    setZValue(0);
    setToolTip(QString::fromStdString(pipeline::toString(type)));
}

void ConnectionItem::setEnds(QPointF from, QPointF to) {
    setPath(connectionPath(from, to));
}

QPainterPath ConnectionItem::shape() const {
    QPainterPathStroker stroker;
    stroker.setWidth(12);
    return stroker.createStroke(path());
}

void ConnectionItem::paint(QPainter* painter, const QStyleOptionGraphicsItem* /*option*/,
                           QWidget* /*widget*/) {
    painter->setRenderHint(QPainter::Antialiasing);
    painter->setBrush(Qt::NoBrush);
    if (isSelected()) {
        painter->setPen(QPen(QColor(0x2d, 0x7f, 0xf9, 110), 9, Qt::SolidLine, Qt::RoundCap));
        painter->drawPath(path());
    }
    painter->setPen(QPen(color_.darker(110), 2.6, Qt::SolidLine, Qt::RoundCap));
    painter->drawPath(path());
}

}  // namespace fm::ui
