#pragma once
// Sliders over a face's parameters that deform it live: pick a face (source or target), move
// a slider over the parameter's range, and the deformed positions come back through
// deformed(). Deformation runs on a worker thread, one job at a time: slider events that
// arrive while a job runs are coalesced into one job with the latest values, so a big face
// (the ARKit head has about 5,000 vertices and 52 morph targets) never blocks the GUI and never
// falls behind. Each face keeps its own values while another one is shown.

#include <QString>
#include <QThreadPool>
#include <QWidget>
#include <memory>
#include <vector>

#include "facemap/core/face_model.hpp"

class QComboBox;
class QGridLayout;
class QLabel;
class QLineEdit;
class QPushButton;
class QSlider;

namespace fm::ui {

class FaceParametersPanel : public QWidget {
    Q_OBJECT
  public:
    // One face the panel can drive. `owner` keeps `model` alive (e.g. a pipeline port value).
    struct Face {
        QString caption;
        std::shared_ptr<const void> owner;
        const FaceModel* model = nullptr;
    };
    // Slider positions per parameter range.
    static constexpr int kSliderSteps = 1000;

    explicit FaceParametersPanel(QWidget* parent = nullptr);
    ~FaceParametersPanel() override;  // waits for a running deformation

    // Replaces the faces; every parameter starts at its neutral value. A face equal (same
    // model) to one shown before keeps its values.
    void setFaces(std::vector<Face> faces);
    [[nodiscard]] int faceCount() const { return static_cast<int>(faces_.size()); }
    [[nodiscard]] const Face& face(int index) const {
        return faces_.at(static_cast<std::size_t>(index));
    }
    void setCurrentFace(int face);
    [[nodiscard]] int currentFace() const { return current_; }

    // The values of a face's parameters (its neutral values until a slider moves).
    [[nodiscard]] Eigen::VectorXd values(int face) const;
    // Sets one parameter of the current face (clamped to its range), as its slider would.
    void setValue(int parameter, double value);
    void resetToNeutral();  // the current face

    // The current face's slider for a parameter (null when out of range), for tests.
    [[nodiscard]] QSlider* slider(int parameter) const;
    // True while a deformation is running or waiting to run.
    [[nodiscard]] bool isDeforming() const { return running_ || !pending_.empty(); }
    // Deformations computed since construction (fewer than slider events when coalesced).
    [[nodiscard]] int deformationCount() const { return deformations_; }

  signals:
    // The face's positions for its latest values (GUI thread).
    void deformed(int face, const fm::Positions& positions);
    void currentFaceChanged(int face);

  private:
    void rebuildSliders();
    void applyFilter();
    void onSliderMoved(int parameter, int position);
    void updateValueLabel(int parameter);
    void requestDeformation(int face);
    void startNext();
    void finish(int face, unsigned epoch, const Positions& positions, const QString& error);
    [[nodiscard]] int sliderPosition(int parameter, double value) const;

    struct Row {
        QLabel* name = nullptr;
        QSlider* slider = nullptr;
        QLabel* value = nullptr;
    };
    std::vector<Face> faces_;
    std::vector<Eigen::VectorXd> values_;
    int current_ = -1;
    std::vector<Row> rows_;
    QComboBox* faceBox_ = nullptr;
    QLineEdit* filter_ = nullptr;
    QPushButton* reset_ = nullptr;
    QLabel* status_ = nullptr;
    QWidget* sliders_ = nullptr;
    QGridLayout* grid_ = nullptr;

    QThreadPool pool_;          // one worker: jobs never overlap
    bool running_ = false;      // a job is on the worker
    std::vector<int> pending_;  // faces whose values changed since their last job started
    unsigned epoch_ = 0;        // bumped by setFaces: results for older faces are dropped
    int deformations_ = 0;
};

}  // namespace fm::ui
