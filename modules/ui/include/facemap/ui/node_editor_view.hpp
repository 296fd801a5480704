#pragma once
// The node editor's view: zoom with the wheel, pan with the middle button or space+drag,
// fit to view, a context menu to add nodes, drops from the palette, and the edit actions
// (delete, cut, copy, paste, select all) that act while the editor has focus.

#include <QGraphicsView>
#include <string>

class QAction;

namespace fm::ui {

class NodeEditorScene;

class NodeEditorView : public QGraphicsView {
    Q_OBJECT
  public:
    // Drag-and-drop format of a node kind id (the palette offers it).
    static constexpr const char* kindMimeType = "application/x-facemap-node-kind";
    static constexpr const char* clipboardMimeType = "application/x-facemap-nodes";

    explicit NodeEditorView(NodeEditorScene* scene, QWidget* parent = nullptr);

    [[nodiscard]] NodeEditorScene* editorScene() const { return scene_; }
    [[nodiscard]] QAction* deleteAction() const { return delete_; }
    [[nodiscard]] QAction* cutAction() const { return cut_; }
    [[nodiscard]] QAction* copyAction() const { return copy_; }
    [[nodiscard]] QAction* pasteAction() const { return paste_; }
    [[nodiscard]] QAction* selectAllAction() const { return selectAll_; }
    [[nodiscard]] QAction* fitAction() const { return fit_; }

    [[nodiscard]] double zoom() const;
    void setZoom(double zoom);  // clamped to [minimumZoom, maximumZoom]
    static constexpr double minimumZoom = 0.15;
    static constexpr double maximumZoom = 3.0;

  public slots:
    void fitToView();
    void copySelection();
    void pasteClipboard();
    // Adds a node of `kind` at the centre of what is visible, or at `scenePosition`.
    void addNodeAtCentre(const QString& kind);

  signals:
    void runToNodeRequested(int node);

  protected:
    void wheelEvent(QWheelEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void keyReleaseEvent(QKeyEvent* event) override;
    void focusOutEvent(QFocusEvent* event) override;
    void contextMenuEvent(QContextMenuEvent* event) override;
    void dragEnterEvent(QDragEnterEvent* event) override;
    void dragMoveEvent(QDragMoveEvent* event) override;
    void dropEvent(QDropEvent* event) override;
    void drawBackground(QPainter* painter, const QRectF& rect) override;

  private:
    void endSpacePan();
    void addKindMenu(QMenu* menu, QPointF scenePosition);

    NodeEditorScene* scene_;
    QAction* delete_;
    QAction* cut_;
    QAction* copy_;
    QAction* paste_;
    QAction* selectAll_;
    QAction* fit_;
    bool middlePanning_ = false;
    bool spacePanning_ = false;
    QPoint lastPan_;
    int pasteCount_ = 0;
};

}  // namespace fm::ui
