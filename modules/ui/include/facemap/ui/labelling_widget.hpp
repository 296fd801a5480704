#pragma once
// Region labelling (thesis 3.3, Fig. 10): a face viewport where a click picks a vertex and a
// box or a brush stroke selects many, adding them to or removing them from the current
// region; a region list with colours and vertex counts (create, rename, delete); sliders over
// the face's parameters, so vertices that overlap at neutral can be pulled apart and picked
// where they are drawn; undo/redo; save and load of the labels document. The edits
// themselves are fm::review's (no Qt); this widget only turns mouse gestures into them.

#include <QPointer>
#include <QRect>
#include <QWidget>
#include <memory>
#include <optional>
#include <vector>

#include "facemap/core/face_model.hpp"
#include "facemap/core/region.hpp"

class QButtonGroup;
class QCheckBox;
class QLabel;
class QListWidget;
class QRubberBand;
class QSlider;
class QSpinBox;
class QTabWidget;
class QUndoStack;
class QAction;

namespace fm::ui {

class BrushCursor;
class FaceViewport;

class LabellingWidget : public QWidget {
    Q_OBJECT
  public:
    enum class Tool { Pick, Box, Brush };
    explicit LabellingWidget(QWidget* parent = nullptr);
    ~LabellingWidget() override;

    // The face to label (kept alive by `owner`) and its labels to start from (its vertex
    // count is set to the face's). Clears the undo history.
    void setFace(const FaceModel* model, std::shared_ptr<const void> owner, RegionSet labels);
    [[nodiscard]] const FaceModel* face() const { return model_; }
    [[nodiscard]] const RegionSet& labels() const { return labels_; }
    [[nodiscard]] FaceViewport* viewport() const { return viewport_; }
    [[nodiscard]] QUndoStack* undoStack() const { return undo_; }
    [[nodiscard]] QAction* undoAction() const { return undoAction_; }
    [[nodiscard]] QAction* redoAction() const { return redoAction_; }

    void setTool(Tool tool);
    [[nodiscard]] Tool tool() const { return tool_; }
    // Removing instead of adding (also: shift held during a gesture).
    void setRemoving(bool removing);
    [[nodiscard]] bool removing() const { return removing_; }
    void setBrushRadius(int pixels);  // also Ctrl+wheel over the face and the slider
    [[nodiscard]] int brushRadius() const;
    // The circle drawn over the viewport while the brush is the tool (viewport pixels).
    [[nodiscard]] bool brushCursorVisible() const;
    [[nodiscard]] QPoint brushCursorCentre() const;
    [[nodiscard]] int brushCursorRadius() const;
    [[nodiscard]] QSlider* brushSlider() const { return brushSlider_; }

    // Each is one undo step; false (and a message in the status line) when refused.
    bool createRegion(const QString& name);
    bool renameRegion(const QString& from, const QString& to);
    bool deleteRegion(const QString& name);
    bool setCurrentRegion(const QString& name);
    [[nodiscard]] QString currentRegion() const;
    // Adds (or with `remove` removes) vertices to the current region: one undo step.
    bool applyToCurrentRegion(const std::vector<int>& vertices, bool remove);
    // The vertices whose drawn positions fall in a rectangle of viewport pixels; with
    // front-only (the default) not those hidden behind the surface (the back of a head).
    [[nodiscard]] std::vector<int> verticesInBox(const QRect& rectangle) const;
    void setFrontOnly(bool frontOnly);
    [[nodiscard]] bool frontOnly() const;

    // Deforms the face: one parameter of the sliders (clamped to its range).
    void setParameter(int parameter, double value);
    [[nodiscard]] const Eigen::VectorXd& parameterValues() const { return values_; }
    [[nodiscard]] QSlider* parameterSlider(int parameter) const;

    [[nodiscard]] int lastPickedVertex() const { return lastPicked_; }
    [[nodiscard]] QString statusText() const;
    [[nodiscard]] QTabWidget* sideTabs() const { return sideTabs_; }
    [[nodiscard]] QListWidget* regionList() const { return regionList_; }

    // Labels documents (facemap.regions). False with the error in the status line.
    bool saveLabels(const QString& path);
    bool loadLabels(const QString& path);

  signals:
    void labelsChanged();
    void labelsSaved(const QString& path);

  protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

  private:
    friend class LabelsCommand;
    void setLabels(const RegionSet& labels);  // no undo step: what the commands call
    void pushEdit(const QString& text, const RegionSet& after);
    void refreshRegionList();
    void refreshColours();
    void refreshStatus();
    void rebuildSliders();
    void onVertexPicked(int vertex, Qt::KeyboardModifiers modifiers);
    [[nodiscard]] std::vector<int> verticesNear(const QPointF& centre, double radius) const;
    [[nodiscard]] std::vector<int> withoutHidden(std::vector<int> vertices) const;
    void chooseAndSave();
    void chooseAndLoad();
    void promptNewRegion();
    void promptRename();

    const FaceModel* model_ = nullptr;
    std::shared_ptr<const void> owner_;
    RegionSet labels_;
    QString current_;
    Eigen::VectorXd values_;
    Tool tool_ = Tool::Pick;
    bool removing_ = false;
    int lastPicked_ = -1;
    QString message_;

    FaceViewport* viewport_ = nullptr;
    QListWidget* regionList_ = nullptr;
    QLabel* status_ = nullptr;
    QSpinBox* brushRadius_ = nullptr;
    QSlider* brushSlider_ = nullptr;
    BrushCursor* brushCursor_ = nullptr;
    QTabWidget* sideTabs_ = nullptr;
    QCheckBox* frontOnly_ = nullptr;
    std::vector<bool> onTriangle_;  // vertices no triangle uses are never hidden
    QButtonGroup* tools_ = nullptr;
    QWidget* sliders_ = nullptr;
    std::vector<QSlider*> sliderList_;
    QRubberBand* rubberBand_ = nullptr;
    QUndoStack* undo_ = nullptr;
    QAction* undoAction_ = nullptr;
    QAction* redoAction_ = nullptr;

    // A gesture in progress (box or brush): where it started, what the brush touched.
    std::optional<QPoint> gestureStart_;
    std::vector<int> brushed_;
    bool gestureRemoves_ = false;
};

}  // namespace fm::ui
