#pragma once
// The retarget timeline player: a source clip and its retargeted target clip animated side by
// side (two face viewports), with play/pause, a scrub slider and export of the target clip
// (CSV or glTF, fm::retarget). Frames are shown at the clip's own times; playback loops.

#include <QWidget>
#include <memory>

#include "facemap/core/face_model.hpp"
#include "facemap/fec/mapping_table.hpp"
#include "facemap/retarget/clip.hpp"

class QLabel;
class QSlider;
class QTimer;
class QToolButton;
class QPushButton;

namespace fm::ui {

class FaceViewport;

class RetargetPlayer : public QWidget {
    Q_OBJECT
  public:
    explicit RetargetPlayer(QWidget* parent = nullptr);
    ~RetargetPlayer() override;

    // Retargets `clip` (a clip of `source`) with `table` onto `target`. The faces must outlive
    // the player. Throws fm::Error when no clip channel is a source parameter.
    void setAnimation(const FaceModel& source, const FaceModel& target,
                      const fec::MappingTable& table, const retarget::Clip& clip);

    [[nodiscard]] int frameCount() const;
    [[nodiscard]] int currentFrame() const;
    [[nodiscard]] bool playing() const;
    [[nodiscard]] const retarget::Clip& targetClip() const { return targetClip_; }

  public slots:
    void showFrame(int frame);
    void play();
    void pause();
    // Asks for a file (.csv or .gltf) and writes the target clip there.
    void exportTargetClip();

  signals:
    void frameShown(int frame);

  private:
    void advance();

    const FaceModel* sourceFace_ = nullptr;
    const FaceModel* targetFace_ = nullptr;
    retarget::Clip sourceClip_;  // full source parameter vectors per frame
    retarget::Clip targetClip_;  // target parameters per frame
    FaceViewport* sourceView_ = nullptr;
    FaceViewport* targetView_ = nullptr;
    QSlider* slider_ = nullptr;
    QToolButton* playButton_ = nullptr;
    QPushButton* exportButton_ = nullptr;
    QLabel* timeLabel_ = nullptr;
    QTimer* timer_ = nullptr;
    double playhead_ = 0.0;  // seconds
    qint64 lastTick_ = 0;
};

// Asks for a mapping table and a clip of its source face, loads both faces through the
// default plugins and opens a player window (deleted when closed). Errors go to a message box.
void openRetargetPlayer(QWidget* parent);

}  // namespace fm::ui
