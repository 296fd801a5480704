#include "facemap/ui/node_editor_view.hpp"

#include <QAction>
#include <QApplication>
#include <QClipboard>
#include <QContextMenuEvent>
#include <QInputDialog>
#include <QMenu>
#include <QMimeData>
#include <QScrollBar>
#include <QUndoStack>
#include <QWheelEvent>
#include <cmath>
#include <map>

#include "facemap/ui/node_editor_model.hpp"
#include "facemap/ui/node_editor_scene.hpp"

namespace fm::ui {

NodeEditorView::NodeEditorView(NodeEditorScene* scene, QWidget* parent)
    : QGraphicsView(scene, parent), scene_(scene) {
    setRenderHints(QPainter::Antialiasing | QPainter::TextAntialiasing);
    setDragMode(RubberBandDrag);
    setTransformationAnchor(AnchorUnderMouse);
    setResizeAnchor(AnchorViewCenter);
    setViewportUpdateMode(BoundingRectViewportUpdate);
    setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    setAcceptDrops(true);
    setFocusPolicy(Qt::StrongFocus);
    centerOn(0, 0);

    // The edit actions act only while the editor has focus, so Delete and Ctrl+C keep
    // working in the properties panel's text fields.
    const auto makeAction = [this](const QString& text, QList<QKeySequence> keys) {
        auto* action = new QAction(text, this);
        action->setShortcuts(keys);
        action->setShortcutContext(Qt::WidgetWithChildrenShortcut);
        addAction(action);
        return action;
    };
    delete_ = makeAction(tr("&Delete"), {QKeySequence::Delete, QKeySequence(Qt::Key_Backspace)});
    cut_ = makeAction(tr("Cu&t"), {QKeySequence::Cut});
    copy_ = makeAction(tr("&Copy"), {QKeySequence::Copy});
    paste_ = makeAction(tr("&Paste"), {QKeySequence::Paste});
    selectAll_ = makeAction(tr("Select &All"), {QKeySequence::SelectAll});
    fit_ = makeAction(tr("&Fit to View"), {QKeySequence(Qt::Key_Home)});
    fit_->setStatusTip(tr("Show the whole pipeline"));
    connect(delete_, &QAction::triggered, this, [this] { scene_->deleteSelection(); });
    connect(copy_, &QAction::triggered, this, &NodeEditorView::copySelection);
    connect(cut_, &QAction::triggered, this, [this] {
        copySelection();
        scene_->deleteSelection();
    });
    connect(paste_, &QAction::triggered, this, &NodeEditorView::pasteClipboard);
    connect(selectAll_, &QAction::triggered, this, [this] {
        std::vector<int> all = scene_->model().graph().nodeIds();
        scene_->selectNodes(all);
    });
    connect(fit_, &QAction::triggered, this, &NodeEditorView::fitToView);
}

double NodeEditorView::zoom() const {
    return transform().m11();
}

void NodeEditorView::setZoom(double zoom) {
    const double clamped = std::clamp(zoom, minimumZoom, maximumZoom);
    const double factor = clamped / this->zoom();
    scale(factor, factor);
}

void NodeEditorView::fitToView() {
    QRectF bounds;
    for (int id : scene_->model().graph().nodeIds()) {
        bounds = bounds.united(scene_->nodeRect(id));
    }
    if (bounds.isEmpty()) {
        resetTransform();
        centerOn(0, 0);
        return;
    }
    fitInView(bounds.adjusted(-40, -40, 40, 40), Qt::KeepAspectRatio);
    // Never blow a small pipeline up beyond a readable size.
    if (zoom() > 1.25) {
        setZoom(1.25);
    } else if (zoom() < minimumZoom) {
        setZoom(minimumZoom);
    }
    centerOn(bounds.center());
}

void NodeEditorView::copySelection() {
    const std::vector<int> nodes = scene_->selectedNodes();
    if (nodes.empty()) {
        return;
    }
    const std::string text = scene_->model().copy(nodes).dump(2);
    auto* data = new QMimeData;
    data->setData(clipboardMimeType, QByteArray::fromStdString(text));
    data->setText(QString::fromStdString(text));
    QApplication::clipboard()->setMimeData(data);
    pasteCount_ = 0;
    emit scene_->model().statusMessage(tr("Copied %n node(s)", nullptr, int(nodes.size())));
}

void NodeEditorView::pasteClipboard() {
    const QMimeData* data = QApplication::clipboard()->mimeData();
    if (data == nullptr) {
        return;
    }
    const QByteArray bytes =
        data->hasFormat(clipboardMimeType) ? data->data(clipboardMimeType) : data->text().toUtf8();
    const nlohmann::json clipboard = nlohmann::json::parse(bytes.toStdString(), nullptr, false);
    if (clipboard.is_discarded() || !clipboard.contains("nodes")) {
        emit scene_->model().statusMessage(tr("The clipboard holds no nodes"));
        return;
    }
    // At the cursor when it is over the editor, else a step down and right of the copies.
    QPointF topLeft(1e300, 1e300);
    for (const auto& node : clipboard["nodes"]) {
        if (node.contains("position") && node["position"].is_array() &&
            node["position"].size() == 2 && node["position"][0].is_number() &&
            node["position"][1].is_number()) {
            topLeft.setX(std::min(topLeft.x(), node["position"][0].get<double>()));
            topLeft.setY(std::min(topLeft.y(), node["position"][1].get<double>()));
        }
    }
    if (topLeft.x() > 1e299) {
        topLeft = QPointF();
    }
    const QPoint cursor = viewport()->mapFromGlobal(QCursor::pos());
    QPointF offset;
    if (viewport()->rect().contains(cursor) && underMouse()) {
        offset = mapToScene(cursor) - topLeft;
    } else {
        ++pasteCount_;
        offset = QPointF(40, 40) * pasteCount_;
    }
    const std::vector<int> pasted = scene_->model().paste(clipboard, offset);
    scene_->selectNodes(pasted);
}

void NodeEditorView::addNodeAtCentre(const QString& kind) {
    // Offset a little per node so nodes added in a row do not stack exactly.
    const QPointF centre = mapToScene(viewport()->rect().center()) - QPointF(100, 40);
    const int count = static_cast<int>(scene_->model().graph().nodeIds().size());
    const int id = scene_->model().addNode(kind.toStdString(),
                                           centre + QPointF(count % 5 * 16, count % 5 * 16));
    if (id != 0) {
        scene_->selectNodes({id});
    }
}

void NodeEditorView::wheelEvent(QWheelEvent* event) {
    const double steps = event->angleDelta().y() / 120.0;
    if (steps != 0.0) {
        setZoom(zoom() * std::pow(1.2, steps));
    }
    event->accept();
}

void NodeEditorView::mousePressEvent(QMouseEvent* event) {
    if (event->button() == Qt::MiddleButton) {
        middlePanning_ = true;
        lastPan_ = event->position().toPoint();
        viewport()->setCursor(Qt::ClosedHandCursor);
        event->accept();
        return;
    }
    QGraphicsView::mousePressEvent(event);
}

void NodeEditorView::mouseMoveEvent(QMouseEvent* event) {
    if (middlePanning_) {
        const QPoint now = event->position().toPoint();
        const QPoint delta = now - lastPan_;
        lastPan_ = now;
        horizontalScrollBar()->setValue(horizontalScrollBar()->value() - delta.x());
        verticalScrollBar()->setValue(verticalScrollBar()->value() - delta.y());
        event->accept();
        return;
    }
    QGraphicsView::mouseMoveEvent(event);
}

void NodeEditorView::mouseReleaseEvent(QMouseEvent* event) {
    if (middlePanning_ && event->button() == Qt::MiddleButton) {
        middlePanning_ = false;
        viewport()->unsetCursor();
        event->accept();
        return;
    }
    QGraphicsView::mouseReleaseEvent(event);
}

void NodeEditorView::keyPressEvent(QKeyEvent* event) {
    if (event->key() == Qt::Key_Space && !event->isAutoRepeat() && !spacePanning_) {
        // Space held: the left button pans instead of selecting or moving.
        spacePanning_ = true;
        setInteractive(false);
        setDragMode(ScrollHandDrag);
        event->accept();
        return;
    }
    QGraphicsView::keyPressEvent(event);
}

void NodeEditorView::keyReleaseEvent(QKeyEvent* event) {
    if (event->key() == Qt::Key_Space && !event->isAutoRepeat() && spacePanning_) {
        endSpacePan();
        event->accept();
        return;
    }
    QGraphicsView::keyReleaseEvent(event);
}

void NodeEditorView::focusOutEvent(QFocusEvent* event) {
    endSpacePan();
    QGraphicsView::focusOutEvent(event);
}

void NodeEditorView::endSpacePan() {
    if (!spacePanning_) {
        return;
    }
    spacePanning_ = false;
    setDragMode(RubberBandDrag);
    setInteractive(true);
}

void NodeEditorView::addKindMenu(QMenu* menu, QPointF scenePosition) {
    QMenu* add = menu->addMenu(tr("Add Node"));
    std::map<QString, QMenu*> categories;
    for (const pipeline::NodeKind& kind : scene_->model().registry().kinds()) {
        const QString category =
            kind.category.empty() ? tr("Other") : QString::fromStdString(kind.category);
        QMenu*& sub = categories[category];
        if (sub == nullptr) {
            sub = add->addMenu(category);
        }
        QAction* action = sub->addAction(QString::fromStdString(kind.title));
        action->setStatusTip(QString::fromStdString(kind.description));
        const std::string id = kind.id;
        connect(action, &QAction::triggered, this, [this, id, scenePosition] {
            const int node = scene_->model().addNode(id, scenePosition);
            if (node != 0) {
                scene_->selectNodes({node});
            }
        });
    }
}

void NodeEditorView::contextMenuEvent(QContextMenuEvent* event) {
    if (!isInteractive()) {
        return;
    }
    const QPointF position = mapToScene(event->pos());
    QMenu menu(this);
    if (const auto node = scene_->nodeAt(position)) {
        if (std::find(scene_->selectedNodes().begin(), scene_->selectedNodes().end(), *node) ==
            scene_->selectedNodes().end()) {
            scene_->selectNodes({*node});
        }
        const int id = *node;
        menu.addAction(tr("&Rename..."), this, [this, id] {
            const pipeline::Node* current = scene_->model().graph().node(id);
            if (current == nullptr) {
                return;
            }
            bool ok = false;
            const QString title =
                QInputDialog::getText(this, tr("Rename Node"), tr("Name:"), QLineEdit::Normal,
                                      QString::fromStdString(current->title), &ok);
            if (ok && !title.trimmed().isEmpty()) {
                scene_->model().setTitle(id, title.trimmed().toStdString());
            }
        });
        menu.addAction(tr("Run &to Here"), this, [this, id] { emit runToNodeRequested(id); });
        menu.addSeparator();
        menu.addAction(copy_);
        menu.addAction(cut_);
        menu.addAction(delete_);
    } else if (const auto connection = scene_->connectionAt(position)) {
        const pipeline::Connection c = *connection;
        menu.addAction(tr("&Disconnect"), this, [this, c] { scene_->model().disconnectPorts(c); });
    } else {
        addKindMenu(&menu, position);
        menu.addSeparator();
        menu.addAction(paste_);
        menu.addAction(selectAll_);
        menu.addAction(fit_);
    }
    menu.exec(event->globalPos());
}

void NodeEditorView::dragEnterEvent(QDragEnterEvent* event) {
    if (event->mimeData()->hasFormat(kindMimeType)) {
        event->acceptProposedAction();
        return;
    }
    QGraphicsView::dragEnterEvent(event);
}

void NodeEditorView::dragMoveEvent(QDragMoveEvent* event) {
    if (event->mimeData()->hasFormat(kindMimeType)) {
        event->acceptProposedAction();
        return;
    }
    QGraphicsView::dragMoveEvent(event);
}

void NodeEditorView::dropEvent(QDropEvent* event) {
    if (event->mimeData()->hasFormat(kindMimeType)) {
        const std::string kind = event->mimeData()->data(kindMimeType).toStdString();
        const int node = scene_->model().addNode(
            kind, mapToScene(event->position().toPoint()) - QPointF(20, 14));
        if (node != 0) {
            scene_->selectNodes({node});
        }
        event->acceptProposedAction();
        return;
    }
    QGraphicsView::dropEvent(event);
}

void NodeEditorView::drawBackground(QPainter* painter, const QRectF& rect) {
    painter->fillRect(rect, scene_->backgroundBrush());
    // A grid every 25 units, a stronger one every 125; the fine grid fades when far out.
    const auto drawGrid = [&](double step, const QColor& color) {
        const double left = std::floor(rect.left() / step) * step;
        const double top = std::floor(rect.top() / step) * step;
        QVector<QLineF> lines;
        for (double x = left; x < rect.right(); x += step) {
            lines.append(QLineF(x, rect.top(), x, rect.bottom()));
        }
        for (double y = top; y < rect.bottom(); y += step) {
            lines.append(QLineF(rect.left(), y, rect.right(), y));
        }
        painter->setPen(QPen(color, 0));
        painter->drawLines(lines);
    };
    if (zoom() > 0.45) {
        drawGrid(25, QColor(0xe6, 0xe8, 0xec));
    }
    drawGrid(125, QColor(0xd8, 0xdb, 0xe1));
}

}  // namespace fm::ui
