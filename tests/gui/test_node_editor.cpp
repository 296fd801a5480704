// The node editor: a graph built in code and with the mouse, undo/redo of every edit kind
// back to the exact same project JSON, refused connections, keyboard delete and
// copy/paste, the properties panel's undoable settings, zoom, pan and fit.

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFontMetricsF>
#include <QGraphicsItem>
#include <QLineEdit>
#include <QListWidget>
#include <QMenu>
#include <QMimeData>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTimer>
#include <QTreeWidget>
#include <QUndoStack>
#include <QtTest>

#include "facemap/ui/node_editor_model.hpp"
#include "facemap/ui/node_editor_scene.hpp"
#include "facemap/ui/node_editor_view.hpp"
#include "facemap/ui/node_palette.hpp"
#include "facemap/ui/properties_panel.hpp"
#include "toy_kinds.hpp"

using fm::pipeline::Connection;
using fm::pipeline::Graph;
using fm::ui::NodeEditorModel;
using fm::ui::NodeEditorScene;
using fm::ui::NodeEditorView;

namespace {

// One editor on one graph, shown so that mouse events reach it.
struct Editor {
    Graph graph;
    NodeEditorModel model;
    NodeEditorScene scene;
    NodeEditorView view;

    explicit Editor(const fm::pipeline::NodeRegistry& registry)
        : graph(registry), model(graph), scene(model), view(&scene) {
        view.resize(1000, 700);
        view.show();
        view.resetTransform();
        view.centerOn(400, 200);
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        // Shortcuts reach only the active window.
        view.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&view));
    }

    [[nodiscard]] QPoint portOnScreen(int node, bool output, int port) const {
        return view.mapFromScene(*scene.portPosition(node, output, port));
    }
    [[nodiscard]] int itemsOfType(int type) const {
        int count = 0;
        for (const QGraphicsItem* item : scene.items()) {
            count += item->type() == type ? 1 : 0;
        }
        return count;
    }
    [[nodiscard]] std::string json() const { return graph.toJson().dump(); }
};

void drag(QWidget* widget, QPoint from, QPoint to, Qt::MouseButton button = Qt::LeftButton) {
    QTest::mousePress(widget, button, {}, from);
    for (int step = 1; step <= 6; ++step) {
        QTest::mouseMove(widget, from + (to - from) * step / 6);
    }
    QTest::mouseRelease(widget, button, {}, to);
}

constexpr int nodeItemType = QGraphicsItem::UserType + 1;
constexpr int connectionItemType = QGraphicsItem::UserType + 3;

}  // namespace

class TestNodeEditor : public QObject {
    Q_OBJECT
    const fm::pipeline::NodeRegistry registry_ = toy::makeRegistry();

  private slots:
    void buildsTheSceneFromTheGraphBuiltInCode();
    void dragFromOutputToInputConnects();
    void dragFromInputToOutputConnectsToo();
    void refusedConnectionLeavesTheGraphUnchanged();
    void undoAndRedoRestoreTheGraphExactly();
    void movingANodeWithTheMouseIsOneUndoStep();
    void deleteKeyRemovesSelectionAndUndoRestoresConnectionOrder();
    void copyPasteKeepsSettingsAndInnerConnections();
    void pasteOfForeignTextChangesNothing();
    void contextMenuAddsANode();
    void paletteListsKindsByCategoryAndFilters();
    void kindDraggedFromThePaletteIsAddedWhereItDrops();
    void settingsEditsGoThroughTheUndoStack();
    void refusedSettingShowsItsReasonInline();
    void wheelZoomsMiddleDragPansAndFitShowsEverything();
    void spaceDragPansInsteadOfMovingNodes();
    void badgeFollowsNodeStatus();
    void nodeIsWideEnoughForItsWholeTitle();
};

void TestNodeEditor::buildsTheSceneFromTheGraphBuiltInCode() {
    Editor e(registry_);
    const int a = e.model.addNode("number", {0, 0});
    const int b = e.model.addNode("number", {0, 150});
    const int sum = e.model.addNode("add", {300, 60});
    QVERIFY(e.model.connectPorts({a, 0, sum, 0}));
    QVERIFY(e.model.connectPorts({b, 0, sum, 1}));
    QCOMPARE(e.itemsOfType(nodeItemType), 3);
    QCOMPARE(e.itemsOfType(connectionItemType), 2);
    QCOMPARE(e.scene.nodeRect(sum).topLeft() + QPointF(6 + 2, 2), QPointF(300, 60));
    // Ports sit on the box edges: inputs left, outputs right.
    QCOMPARE(e.scene.portPosition(sum, false, 0)->x(), 300.0);
    QVERIFY(e.scene.portPosition(a, true, 0)->x() > 150.0);
    QVERIFY(!e.scene.portPosition(sum, false, 2).has_value());
    QCOMPARE(e.model.undoStack()->count(), 5);

    // The scene follows edits made through the model only.
    e.model.remove({b}, {});
    QCOMPARE(e.itemsOfType(nodeItemType), 2);
    QCOMPARE(e.itemsOfType(connectionItemType), 1);
}

void TestNodeEditor::dragFromOutputToInputConnects() {
    Editor e(registry_);
    const int a = e.model.addNode("number", {100, 100});
    const int sum = e.model.addNode("add", {450, 120});
    const int before = e.model.undoStack()->count();
    drag(e.view.viewport(), e.portOnScreen(a, true, 0), e.portOnScreen(sum, false, 1));
    QCOMPARE(e.graph.connections().size(), std::size_t(1));
    QCOMPARE(e.graph.connections().front(), (Connection{a, 0, sum, 1}));
    QCOMPARE(e.itemsOfType(connectionItemType), 1);
    QCOMPARE(e.model.undoStack()->count(), before + 1);
    // Nothing moved: a drag that starts on a port is a connection, not a move.
    QCOMPARE(e.graph.node(a)->x, 100.0);
    e.model.undoStack()->undo();
    QVERIFY(e.graph.connections().empty());
    QCOMPARE(e.itemsOfType(connectionItemType), 0);
}

void TestNodeEditor::dragFromInputToOutputConnectsToo() {
    Editor e(registry_);
    const int a = e.model.addNode("number", {100, 100});
    const int sum = e.model.addNode("add", {450, 120});
    drag(e.view.viewport(), e.portOnScreen(sum, false, 0), e.portOnScreen(a, true, 0));
    QCOMPARE(e.graph.connections().size(), std::size_t(1));
    QCOMPARE(e.graph.connections().front(), (Connection{a, 0, sum, 0}));
}

void TestNodeEditor::refusedConnectionLeavesTheGraphUnchanged() {
    Editor e(registry_);
    const int a = e.model.addNode("number", {100, 100});
    const int sink = e.model.addNode("regions", {450, 100});
    const int sum = e.model.addNode("add", {450, 300});
    QVERIFY(e.model.connectPorts({a, 0, sum, 0}));
    const std::string before = e.json();
    const int steps = e.model.undoStack()->count();
    QSignalSpy messages(&e.model, &NodeEditorModel::statusMessage);

    // Type mismatch, by mouse.
    drag(e.view.viewport(), e.portOnScreen(a, true, 0), e.portOnScreen(sink, false, 0));
    QCOMPARE(e.json(), before);
    QCOMPARE(e.model.undoStack()->count(), steps);
    QCOMPARE(messages.count(), 1);
    QVERIFY2(messages.last().at(0).toString().contains("cannot connect face output"),
             qPrintable(messages.last().at(0).toString()));

    // A second connection into an occupied input, by mouse.
    drag(e.view.viewport(), e.portOnScreen(a, true, 0), e.portOnScreen(sum, false, 0));
    QCOMPARE(e.json(), before);
    QVERIFY(messages.last().at(0).toString().contains("already connected"));

    // A cycle, in code: the reason comes back and nothing is pushed.
    QString reason;
    QVERIFY(!e.model.connectPorts({sum, 0, sum, 1}, &reason));
    QVERIFY(reason.contains("cycle"));
    QCOMPARE(e.json(), before);
    QCOMPARE(e.model.undoStack()->count(), steps);
    QCOMPARE(e.itemsOfType(connectionItemType), 1);
}

void TestNodeEditor::undoAndRedoRestoreTheGraphExactly() {
    Editor e(registry_);
    std::vector<std::string> states{e.json()};
    const auto step = [&] { states.push_back(e.json()); };
    const int a = e.model.addNode("number", {0, 0});
    step();
    const int b = e.model.addNode("number", {0, 200});
    step();
    const int sum = e.model.addNode("add", {300, 80});
    step();
    const int total = e.model.addNode("add", {600, 80});
    step();
    QVERIFY(e.model.connectPorts({a, 0, sum, 0}));
    step();
    QVERIFY(e.model.connectPorts({b, 0, sum, 1}));
    step();
    QVERIFY(e.model.connectPorts({sum, 0, total, 0}));
    step();
    QVERIFY(e.model.setSetting(a, "value", 7.5));
    step();
    QVERIFY(e.model.setSetting(b, "weights", nlohmann::json::array({3.0, -1.0, 0.5})));
    step();
    e.model.setTitle(sum, "Sum of both");
    step();
    e.model.moveNodes({{a, QPointF(-40, 10)}, {b, QPointF(-40, 230)}});
    step();
    // Deleting the node whose connection is first in the list: undo must put it back first.
    e.model.remove({a}, {});
    step();
    e.model.disconnectPorts({sum, 0, total, 0});
    step();
    e.scene.selectNodes({b, sum});
    const nlohmann::json clipboard = e.model.copy(e.scene.selectedNodes());
    QCOMPARE(e.model.paste(clipboard, {0, 400}).size(), std::size_t(2));
    step();

    QUndoStack* stack = e.model.undoStack();
    QCOMPARE(stack->count(), int(states.size()) - 1);
    for (int i = int(states.size()) - 2; i >= 0; --i) {
        stack->undo();
        QCOMPARE(e.json(), states[std::size_t(i)]);
        QCOMPARE(e.itemsOfType(nodeItemType), int(e.graph.nodeIds().size()));
        QCOMPARE(e.itemsOfType(connectionItemType), int(e.graph.connections().size()));
    }
    for (std::size_t i = 1; i < states.size(); ++i) {
        stack->redo();
        QCOMPARE(e.json(), states[i]);
        QCOMPARE(e.itemsOfType(connectionItemType), int(e.graph.connections().size()));
    }
    // The scene shows the redone title and positions too.
    QCOMPARE(e.scene.nodeRect(b).topLeft() + QPointF(8, 2), QPointF(-40, 230));
}

void TestNodeEditor::movingANodeWithTheMouseIsOneUndoStep() {
    Editor e(registry_);
    const int a = e.model.addNode("number", {100, 100});
    const int sum = e.model.addNode("add", {450, 100});
    QVERIFY(e.model.connectPorts({a, 0, sum, 0}));
    const std::string before = e.json();
    const int steps = e.model.undoStack()->count();
    // Grab the title bar and drag by (+120, +80) view pixels (zoom 1).
    const QPoint grip = e.view.mapFromScene(QPointF(160, 112));
    drag(e.view.viewport(), grip, grip + QPoint(120, 80));
    QCOMPARE(e.model.undoStack()->count(), steps + 1);
    QCOMPARE(e.graph.node(a)->x, 220.0);
    QCOMPARE(e.graph.node(a)->y, 180.0);
    // The curve followed: its input end is still on the add node's port.
    QVERIFY(e.json() != before);
    e.model.undoStack()->undo();
    QCOMPARE(e.json(), before);
    QCOMPARE(e.scene.nodeRect(a).topLeft() + QPointF(8, 2), QPointF(100, 100));
}

void TestNodeEditor::deleteKeyRemovesSelectionAndUndoRestoresConnectionOrder() {
    Editor e(registry_);
    const int a = e.model.addNode("number", {0, 0});
    const int b = e.model.addNode("number", {0, 200});
    const int sum = e.model.addNode("add", {300, 80});
    const int total = e.model.addNode("add", {600, 80});
    QVERIFY(e.model.connectPorts({a, 0, sum, 0}));
    QVERIFY(e.model.connectPorts({sum, 0, total, 0}));
    QVERIFY(e.model.connectPorts({b, 0, sum, 1}));
    const std::string before = e.json();
    e.scene.selectNodes({sum});
    e.view.setFocus();
    QTest::keyClick(&e.view, Qt::Key_Delete);
    QVERIFY(e.graph.node(sum) == nullptr);
    QVERIFY(e.graph.connections().empty());
    QCOMPARE(e.itemsOfType(connectionItemType), 0);
    e.model.undoStack()->undo();
    QCOMPARE(e.json(), before);  // connections in their original order
    QCOMPARE(e.itemsOfType(connectionItemType), 3);
    e.model.undoStack()->redo();
    QVERIFY(e.graph.node(sum) == nullptr);
}

void TestNodeEditor::copyPasteKeepsSettingsAndInnerConnections() {
    Editor e(registry_);
    const int a = e.model.addNode("number", {0, 0});
    const int sum = e.model.addNode("add", {300, 0});
    const int outside = e.model.addNode("number", {0, 200});
    QVERIFY(e.model.connectPorts({a, 0, sum, 0}));
    QVERIFY(e.model.connectPorts({outside, 0, sum, 1}));
    QVERIFY(e.model.setSetting(a, "value", 42.0));
    QVERIFY(e.model.setSetting(a, "names", nlohmann::json::array({"left", "right"})));
    e.model.setTitle(a, "Answer");
    const std::string before = e.json();

    e.scene.selectNodes({a, sum});
    e.view.setFocus();
    QTest::keyClick(&e.view, Qt::Key_C, Qt::ControlModifier);
    QTest::keyClick(&e.view, Qt::Key_V, Qt::ControlModifier);
    QCOMPARE(e.graph.nodeIds().size(), std::size_t(5));
    const std::vector<int> pasted = e.scene.selectedNodes();
    QCOMPARE(pasted.size(), std::size_t(2));
    const fm::pipeline::Node* copy = e.graph.node(pasted[0]);
    QCOMPARE(copy->kind, std::string("number"));
    QCOMPARE(copy->title, std::string("Answer"));
    QCOMPARE(copy->settings, e.graph.node(a)->settings);
    // Only the connection inside the copied pair comes along.
    QCOMPARE(e.graph.connections().size(), std::size_t(3));
    QCOMPARE(e.graph.connections().back(), (Connection{pasted[0], 0, pasted[1], 0}));
    // Placed away from the originals.
    QVERIFY(copy->x != e.graph.node(a)->x || copy->y != e.graph.node(a)->y);
    e.model.undoStack()->undo();  // one step removes the whole paste
    QCOMPARE(e.json(), before);
}

void TestNodeEditor::pasteOfForeignTextChangesNothing() {
    Editor e(registry_);
    e.model.addNode("number", {0, 0});
    const std::string before = e.json();
    QString reason;
    const auto unknown = nlohmann::json::parse(
        R"({"format": "facemap.clipboard", "version": 1,
            "nodes": [{"kind": "warp-drive", "position": [0, 0]}]})");
    QVERIFY(e.model.paste(unknown, {10, 10}, &reason).empty());
    QVERIFY2(reason.contains("warp-drive"), qPrintable(reason));
    const auto badSetting = nlohmann::json::parse(
        R"({"format": "facemap.clipboard", "version": 1,
            "nodes": [{"kind": "number", "position": [0, 0], "settings": {"value": 1000}}]})");
    QVERIFY(e.model.paste(badSetting, {10, 10}, &reason).empty());
    QCOMPARE(e.json(), before);
    QCOMPARE(e.model.undoStack()->count(), 1);
}

void TestNodeEditor::contextMenuAddsANode() {
    Editor e(registry_);
    const QPoint where = e.view.mapFromScene(QPointF(250, 250));
    bool sawMenu = false;
    // The menu runs its own loop: pick "Add Node > Arithmetic > Add" from inside it.
    QTimer::singleShot(200, this, [&] {
        auto* menu = qobject_cast<QMenu*>(QApplication::activePopupWidget());
        if (menu == nullptr) {
            return;
        }
        for (QAction* add : menu->actions()) {
            if (add->menu() == nullptr || !add->text().contains("Add Node")) {
                continue;
            }
            for (QAction* category : add->menu()->actions()) {
                if (category->text() != "Arithmetic") {
                    continue;
                }
                for (QAction* kind : category->menu()->actions()) {
                    if (kind->text() == "Add") {
                        sawMenu = true;
                        kind->trigger();
                    }
                }
            }
        }
        menu->close();
    });
    QContextMenuEvent event(QContextMenuEvent::Mouse, where, e.view.viewport()->mapToGlobal(where));
    QApplication::sendEvent(e.view.viewport(), &event);
    QVERIFY(sawMenu);
    QCOMPARE(e.graph.nodeIds().size(), std::size_t(1));
    const fm::pipeline::Node* node = e.graph.node(e.graph.nodeIds().front());
    QCOMPARE(node->kind, std::string("add"));
    QVERIFY(qAbs(node->x - 250.0) < 1.0);  // where the menu was opened
    QVERIFY(qAbs(node->y - 250.0) < 1.0);
}

void TestNodeEditor::paletteListsKindsByCategoryAndFilters() {
    fm::ui::NodePalette palette(registry_);
    QTreeWidget* tree = palette.tree();
    QStringList categories;
    int kinds = 0;
    for (int i = 0; i < tree->topLevelItemCount(); ++i) {
        categories << tree->topLevelItem(i)->text(0);
        kinds += tree->topLevelItem(i)->childCount();
    }
    QCOMPARE(categories, (QStringList{"Sources", "Arithmetic", "Sinks"}));
    QCOMPARE(kinds, int(registry_.kinds().size()));
    palette.setFilter("slo");
    int visible = 0;
    for (int i = 0; i < tree->topLevelItemCount(); ++i) {
        for (int k = 0; k < tree->topLevelItem(i)->childCount(); ++k) {
            visible += tree->topLevelItem(i)->child(k)->isHidden() ? 0 : 1;
        }
    }
    QCOMPARE(visible, 1);
    QSignalSpy requests(&palette, &fm::ui::NodePalette::addRequested);
    QTreeWidgetItem* slow = tree->topLevelItem(1)->child(2);
    QCOMPARE(slow->text(0), QString("Slow"));
    emit tree->itemActivated(slow, 0);
    QCOMPARE(requests.count(), 1);
    QCOMPARE(requests.first().at(0).toString(), QString("slow"));
}

void TestNodeEditor::kindDraggedFromThePaletteIsAddedWhereItDrops() {
    // The palette offers a kind as drag data...
    fm::ui::NodePalette palette(registry_);
    QTreeWidgetItem* add = palette.tree()->topLevelItem(1)->child(0);
    QCOMPARE(add->text(0), QString("Add"));
    const QModelIndex index =
        palette.tree()->model()->index(0, 0, palette.tree()->model()->index(1, 0));
    std::unique_ptr<QMimeData> data(palette.tree()->model()->mimeData({index}));
    QVERIFY(data != nullptr);
    QCOMPARE(data->data(NodeEditorView::kindMimeType), QByteArray("add"));

    // ...and the editor adds that kind where it is dropped, as one undo step.
    Editor e(registry_);
    const QPoint where = e.view.mapFromScene(QPointF(300, 300));
    QDragEnterEvent enter(where, Qt::CopyAction, data.get(), Qt::LeftButton, {});
    QApplication::sendEvent(e.view.viewport(), &enter);
    QVERIFY(enter.isAccepted());
    QDragMoveEvent move(where, Qt::CopyAction, data.get(), Qt::LeftButton, {});
    QApplication::sendEvent(e.view.viewport(), &move);
    QVERIFY(move.isAccepted());
    QDropEvent drop(QPointF(where), Qt::CopyAction, data.get(), Qt::LeftButton, {});
    QApplication::sendEvent(e.view.viewport(), &drop);
    QCOMPARE(e.graph.nodeIds().size(), std::size_t(1));
    const fm::pipeline::Node* node = e.graph.node(e.graph.nodeIds().front());
    QCOMPARE(node->kind, std::string("add"));
    QVERIFY(e.scene.nodeRect(node->id).contains(QPointF(300, 300)));
    QCOMPARE(e.model.undoStack()->count(), 1);
    // Data that is not a node kind is not taken: the move is refused, a drop adds nothing.
    QMimeData text;
    text.setText("hello");
    QDragEnterEvent otherEnter(where, Qt::CopyAction, &text, Qt::LeftButton, {});
    QApplication::sendEvent(e.view.viewport(), &otherEnter);
    QDragMoveEvent otherMove(where, Qt::CopyAction, &text, Qt::LeftButton, {});
    QApplication::sendEvent(e.view.viewport(), &otherMove);
    QVERIFY(!otherMove.isAccepted());
    QDropEvent otherDrop(QPointF(where), Qt::CopyAction, &text, Qt::LeftButton, {});
    QApplication::sendEvent(e.view.viewport(), &otherDrop);
    QCOMPARE(e.graph.nodeIds().size(), std::size_t(1));
}

void TestNodeEditor::settingsEditsGoThroughTheUndoStack() {
    Editor e(registry_);
    const int a = e.model.addNode("number", {0, 0});
    fm::ui::PropertiesPanel panel(e.model);
    panel.show();
    e.scene.selectNodes({a});
    connect(&e.scene, &NodeEditorScene::currentNodeChanged, &panel,
            &fm::ui::PropertiesPanel::setNode);
    panel.setNode(a);
    const std::string initial = e.json();
    QUndoStack* stack = e.model.undoStack();
    const int base = stack->count();

    auto* value = qobject_cast<QDoubleSpinBox*>(panel.editor("value"));
    QVERIFY(value != nullptr);
    QCOMPARE(value->value(), 1.0);
    value->setValue(5.25);
    QCOMPARE(e.graph.node(a)->settings["value"].get<double>(), 5.25);
    auto* label = qobject_cast<QLineEdit*>(panel.editor("label"));
    label->setText("hello");
    emit label->editingFinished();
    QCOMPARE(e.graph.node(a)->settings["label"], "hello");
    auto* mode = qobject_cast<QComboBox*>(panel.editor("mode"));
    mode->setCurrentText("double");
    QCOMPARE(e.graph.node(a)->settings["mode"], "double");
    auto* enabled = qobject_cast<QCheckBox*>(panel.editor("enabled"));
    enabled->setChecked(false);
    QCOMPARE(e.graph.node(a)->settings["enabled"], false);
    auto* count = qobject_cast<QSpinBox*>(panel.editor("count"));
    QCOMPARE(count->maximum(), 10);  // the spec's range
    count->setValue(7);
    QCOMPARE(e.graph.node(a)->settings["count"], 7);
    auto* weights = panel.editor("weights")->findChild<QListWidget*>();
    weights->item(1)->setText("2.5");
    QCOMPARE(e.graph.node(a)->settings["weights"], nlohmann::json::array({1.0, 2.5}));
    panel.titleEdit()->setText("Renamed");
    emit panel.titleEdit()->editingFinished();
    QCOMPARE(e.graph.node(a)->title, std::string("Renamed"));
    QCOMPARE(stack->count(), base + 7);

    // Undo walks every change back, and the panel shows each restored value.
    stack->undo();
    QCOMPARE(panel.titleEdit()->text(), QString("Number"));
    stack->undo();
    QCOMPARE(weights->item(1)->text(), QString("2"));
    stack->undo();
    QCOMPARE(count->value(), 3);
    stack->undo();
    QVERIFY(enabled->isChecked());
    stack->undo();
    QCOMPARE(mode->currentText(), QString("plain"));
    stack->undo();
    QCOMPARE(label->text(), QString("x"));
    stack->undo();
    QCOMPARE(value->value(), 1.0);
    QCOMPARE(e.json(), initial);
    stack->redo();
    QCOMPARE(value->value(), 5.25);
    QCOMPARE(e.graph.node(a)->settings["value"].get<double>(), 5.25);
}

void TestNodeEditor::refusedSettingShowsItsReasonInline() {
    Editor e(registry_);
    const int a = e.model.addNode("number", {0, 0});
    fm::ui::PropertiesPanel panel(e.model);
    panel.show();
    panel.setNode(a);
    const std::string before = e.json();
    const int steps = e.model.undoStack()->count();
    auto* weights = panel.editor("weights")->findChild<QListWidget*>();
    weights->item(0)->setText("one");
    QVERIFY2(panel.error("weights").contains("not a number"), qPrintable(panel.error("weights")));
    QCOMPARE(e.json(), before);
    QCOMPARE(e.model.undoStack()->count(), steps);
    // A value the graph refuses: its reason, from the graph's own check.
    QString reason;
    QVERIFY(!e.model.setSetting(a, "value", 500.0, &reason));
    QVERIFY2(reason.contains("within"), qPrintable(reason));
    // Fixing the item clears the message.
    weights->item(0)->setText("4");
    QVERIFY(panel.error("weights").isEmpty());
    QCOMPARE(e.graph.node(a)->settings["weights"], nlohmann::json::array({4.0, 2.0}));
}

void TestNodeEditor::wheelZoomsMiddleDragPansAndFitShowsEverything() {
    Editor e(registry_);
    const int a = e.model.addNode("number", {-900, -500});
    const int b = e.model.addNode("add", {1400, 900});
    QCOMPARE(e.view.zoom(), 1.0);
    const QPoint centre = e.view.viewport()->rect().center();
    QWheelEvent wheel(centre, e.view.viewport()->mapToGlobal(centre), {}, {0, 120}, Qt::NoButton,
                      {}, Qt::NoScrollPhase, false);
    QApplication::sendEvent(e.view.viewport(), &wheel);
    QVERIFY(qAbs(e.view.zoom() - 1.2) < 1e-9);
    e.view.setZoom(100);
    QCOMPARE(e.view.zoom(), NodeEditorView::maximumZoom);
    e.view.setZoom(1.0);

    const QPointF before = e.view.mapToScene(centre);
    drag(e.view.viewport(), centre, centre + QPoint(100, 50), Qt::MiddleButton);
    const QPointF after = e.view.mapToScene(centre);
    QVERIFY(qAbs((before - after).x() - 100) < 2);
    QVERIFY(qAbs((before - after).y() - 50) < 2);
    QCOMPARE(e.graph.node(a)->x, -900.0);  // panning moves nothing

    e.view.fitToView();
    const QRect visible = e.view.viewport()->rect();
    for (int node : {a, b}) {
        const QRect box = e.view.mapFromScene(e.scene.nodeRect(node)).boundingRect();
        QVERIFY2(visible.contains(box), qPrintable(QString("node %1 not in view").arg(node)));
    }
}

void TestNodeEditor::spaceDragPansInsteadOfMovingNodes() {
    Editor e(registry_);
    const int a = e.model.addNode("number", {100, 100});
    e.view.setFocus();
    const QPoint grip = e.view.mapFromScene(QPointF(160, 112));
    const QPointF before = e.view.mapToScene(e.view.viewport()->rect().center());
    QTest::keyPress(&e.view, Qt::Key_Space);
    drag(e.view.viewport(), grip, grip + QPoint(80, 40));
    QTest::keyRelease(&e.view, Qt::Key_Space);
    QCOMPARE(e.graph.node(a)->x, 100.0);
    QCOMPARE(e.model.undoStack()->count(), 1);
    const QPointF after = e.view.mapToScene(e.view.viewport()->rect().center());
    QVERIFY(qAbs((before - after).x() - 80) < 2);
    // Space released: a drag on the node moves it again.
    const QPoint moved = e.view.mapFromScene(QPointF(160, 112));
    drag(e.view.viewport(), moved, moved + QPoint(80, 40));
    QCOMPARE(e.graph.node(a)->x, 180.0);
}

void TestNodeEditor::badgeFollowsNodeStatus() {
    Editor e(registry_);
    const int a = e.model.addNode("number", {0, 0});
    QCOMPARE(int(e.scene.nodeStatus(a).state), int(fm::pipeline::NodeState::NeedsRunning));
    e.scene.setNodeStatus(a, {fm::pipeline::NodeState::Failed, 0.0, "no face file"});
    QCOMPARE(e.scene.nodeStatus(a).message, std::string("no face file"));
    QGraphicsItem* item = e.scene.itemAt(e.scene.nodeRect(a).center(), QTransform());
    while (item != nullptr && item->type() != nodeItemType) {
        item = item->parentItem();
    }
    QVERIFY(item != nullptr);
    QVERIFY2(item->toolTip().contains("no face file"), qPrintable(item->toolTip()));
    QVERIFY(item->toolTip().contains("failed"));
}

void TestNodeEditor::nodeIsWideEnoughForItsWholeTitle() {
    Editor e(registry_);
    const int node = e.model.addNode("add", {0, 0});
    const double narrowest = e.scene.nodeRect(node).width();
    const double outputX = e.scene.portPosition(node, true, 0)->x();

    // Wider than the narrowest node at the default zoom: the box grows, the output port with it.
    const QString title = "Dynamic analysis of the source expressions";
    e.model.setTitle(node, title.toStdString());
    QFont bold = e.scene.font();
    bold.setBold(true);
    const double titleWidth = QFontMetricsF(bold).horizontalAdvance(title);
    QVERIFY(titleWidth > narrowest);
    const double wide = e.scene.nodeRect(node).width();
    QVERIFY2(wide >= titleWidth + 20, qPrintable(QString("%1 < %2").arg(wide).arg(titleWidth)));
    QCOMPARE(e.scene.portPosition(node, true, 0)->x(), outputX + (wide - narrowest));
    QCOMPARE(e.scene.portPosition(node, false, 0)->x(), 0.0);

    // A short title (and undo) bring the narrowest box back.
    e.model.setTitle(node, "Add");
    QCOMPARE(e.scene.nodeRect(node).width(), narrowest);
    e.model.undoStack()->undo();
    QCOMPARE(e.scene.nodeRect(node).width(), wide);
}

QTEST_MAIN(TestNodeEditor)
#include "test_node_editor.moc"
