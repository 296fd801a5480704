#pragma once
// The studio's Labelling and Review docks and their Review menu, attached to a main window:
// after each run the Review dock shows the first Review node's result (and the run's
// training curves); table edits become that node's overrides and re-run it; Label Source /
// Label Target open a Label regions node's face in the Labelling dock, and saving the labels
// points that node at the saved file.

#include <QObject>
#include <QString>

#include "facemap/pipeline/graph.hpp"
#include "facemap/review/report_images.hpp"
#include "facemap/review/review_data.hpp"

class QDockWidget;

namespace fm::ui {

class LabellingWidget;
class MainWindow;
class ReviewWidget;

class ReviewDocks : public QObject {
    Q_OBJECT
  public:
    explicit ReviewDocks(MainWindow& window);
    [[nodiscard]] LabellingWidget* labelling() const { return labelling_; }
    [[nodiscard]] ReviewWidget* review() const { return review_; }
    [[nodiscard]] QDockWidget* labellingDock() const { return labellingDock_; }
    [[nodiscard]] QDockWidget* reviewDock() const { return reviewDock_; }

    // The n-th Label regions node (0: usually the source's). When its face is not loaded yet,
    // runs only the nodes that load it (not the whole pipeline) and opens it when they are
    // done: true when the face is shown or on its way, false if there is no such node.
    bool labelFace(int labelNodeIndex);
    // Shows the Review node's current result.
    void refreshReview();

  private:
    MainWindow& window_;
    LabellingWidget* labelling_ = nullptr;
    ReviewWidget* review_ = nullptr;
    QDockWidget* labellingDock_ = nullptr;
    QDockWidget* reviewDock_ = nullptr;
    pipeline::NodeId labelNode_ = 0;
    int pendingLabelIndex_ = -1;  // waiting for its face to load
    review::TrainingCurves curves_;
};

// Runs a job on the GUI thread for a worker (the Export node's charts are widgets), waiting
// for it while `progress` says the run goes on; a cancelled run never runs the job.
[[nodiscard]] review::WidgetThreadRunner guiThreadRunner();

// What main_window.cpp calls once: the docks, owned by the window.
ReviewDocks* attachReviewDocks(MainWindow& window);

}  // namespace fm::ui
