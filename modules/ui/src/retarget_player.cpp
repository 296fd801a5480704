#include "facemap/ui/retarget_player.hpp"

#include <QDateTime>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QSlider>
#include <QStyle>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "facemap/core/error.hpp"
#include "facemap/fec/mapping_table_io.hpp"
#include "facemap/plugin/plugin_manager.hpp"
#include "facemap/retarget/retargeter.hpp"
#include "facemap/ui/face_viewport.hpp"

namespace fm::ui {

RetargetPlayer::RetargetPlayer(QWidget* parent) : QWidget(parent) {
    sourceView_ = new FaceViewport(this);
    targetView_ = new FaceViewport(this);
    auto* views = new QHBoxLayout;
    for (auto [view, caption] :
         {std::pair{sourceView_, tr("Source")}, std::pair{targetView_, tr("Target")}}) {
        auto* column = new QVBoxLayout;
        auto* label = new QLabel(caption, this);
        label->setAlignment(Qt::AlignCenter);
        column->addWidget(label);
        column->addWidget(view, 1);
        view->setMinimumSize(240, 240);
        views->addLayout(column, 1);
    }
    playButton_ = new QToolButton(this);
    playButton_->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
    playButton_->setToolTip(tr("Play / pause (space)"));
    playButton_->setShortcut(Qt::Key_Space);
    slider_ = new QSlider(Qt::Horizontal, this);
    slider_->setRange(0, 0);
    timeLabel_ = new QLabel(this);
    timeLabel_->setMinimumWidth(140);
    exportButton_ = new QPushButton(tr("Export target clip..."), this);
    auto* controls = new QHBoxLayout;
    controls->addWidget(playButton_);
    controls->addWidget(slider_, 1);
    controls->addWidget(timeLabel_);
    controls->addWidget(exportButton_);
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(views, 1);
    layout->addLayout(controls);

    timer_ = new QTimer(this);
    timer_->setInterval(15);
    connect(timer_, &QTimer::timeout, this, &RetargetPlayer::advance);
    connect(playButton_, &QToolButton::clicked, this, [this] { playing() ? pause() : play(); });
    connect(slider_, &QSlider::valueChanged, this, [this](int frame) {
        if (frame >= 0 && frame < frameCount()) {
            playhead_ = sourceClip_.times[static_cast<std::size_t>(frame)];
        }
        showFrame(frame);
    });
    connect(exportButton_, &QPushButton::clicked, this, &RetargetPlayer::exportTargetClip);
    exportButton_->setEnabled(false);
}

RetargetPlayer::~RetargetPlayer() = default;

void RetargetPlayer::setAnimation(const FaceModel& source, const FaceModel& target,
                                  const fec::MappingTable& table, const retarget::Clip& clip) {
    pause();
    const auto sourceRanges = retarget::rangesOf(source);
    const retarget::Retargeter retargeter(table, sourceRanges, retarget::rangesOf(target));
    std::vector<std::string> unmatched;
    const Eigen::MatrixXd values = retarget::channelsFor(clip, retargeter.sourceParameters(),
                                                         retargeter.sourceNeutral(), &unmatched);
    if (unmatched.size() == clip.channels.size()) {
        throw Error("no channel of the clip is a parameter of the source face '" + source.name +
                    "'");
    }
    std::vector<std::string> sourceNames;
    for (const Parameter& p : source.parameters) {
        sourceNames.push_back(p.name);
    }
    sourceClip_ = {};
    sourceClip_.channels = sourceNames;
    sourceClip_.times = clip.times;
    sourceClip_.values = retarget::channelsFor(clip, sourceNames, source.neutralValues());
    targetClip_ = {};
    targetClip_.channels = retargeter.targetParameters();
    targetClip_.times = clip.times;
    targetClip_.values.resize(clip.frameCount(),
                              static_cast<Eigen::Index>(targetClip_.channels.size()));
    for (int f = 0; f < clip.frameCount(); ++f) {
        targetClip_.values.row(f) = retargeter.apply(values.row(f).transpose()).transpose();
    }
    sourceFace_ = &source;
    targetFace_ = &target;
    sourceView_->setMesh(source.neutral);
    targetView_->setMesh(target.neutral);
    slider_->blockSignals(true);
    slider_->setRange(0, std::max(0, clip.frameCount() - 1));
    slider_->setValue(0);
    slider_->blockSignals(false);
    playhead_ = 0.0;
    exportButton_->setEnabled(clip.frameCount() > 0);
    showFrame(0);
}

int RetargetPlayer::frameCount() const {
    return sourceClip_.frameCount();
}

int RetargetPlayer::currentFrame() const {
    return slider_->value();
}

bool RetargetPlayer::playing() const {
    return timer_->isActive();
}

void RetargetPlayer::showFrame(int frame) {
    if (sourceFace_ == nullptr || frame < 0 || frame >= frameCount()) {
        return;
    }
    if (slider_->value() != frame) {
        slider_->blockSignals(true);
        slider_->setValue(frame);
        slider_->blockSignals(false);
    }
    // The target face's parameter vector: the clip's values for the mapped parameters.
    Eigen::VectorXd target = targetFace_->neutralValues();
    for (std::size_t c = 0; c < targetClip_.channels.size(); ++c) {
        const int k = targetFace_->parameterIndex(targetClip_.channels[c]);
        if (k >= 0) {
            target[k] = targetClip_.values(frame, static_cast<Eigen::Index>(c));
        }
    }
    sourceView_->setPositions(sourceFace_->deform(sourceClip_.values.row(frame).transpose()));
    targetView_->setPositions(targetFace_->deform(target));
    timeLabel_->setText(tr("%1 s  frame %2 of %3")
                            .arg(sourceClip_.times[static_cast<std::size_t>(frame)], 0, 'f', 2)
                            .arg(frame + 1)
                            .arg(frameCount()));
    emit frameShown(frame);
}

void RetargetPlayer::play() {
    if (frameCount() < 2) {
        return;
    }
    lastTick_ = QDateTime::currentMSecsSinceEpoch();
    timer_->start();
    playButton_->setIcon(style()->standardIcon(QStyle::SP_MediaPause));
}

void RetargetPlayer::pause() {
    timer_->stop();
    playButton_->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
}

void RetargetPlayer::advance() {
    const qint64 now = QDateTime::currentMSecsSinceEpoch();
    playhead_ += static_cast<double>(now - lastTick_) / 1000.0;
    lastTick_ = now;
    const double duration = sourceClip_.times.back();
    if (playhead_ > duration) {
        playhead_ = duration > 0.0 ? std::fmod(playhead_, duration) : 0.0;  // loop
    }
    // The last frame at or before the playhead.
    const auto it = std::upper_bound(sourceClip_.times.begin(), sourceClip_.times.end(), playhead_);
    showFrame(std::max(0, static_cast<int>(it - sourceClip_.times.begin()) - 1));
}

void RetargetPlayer::exportTargetClip() {
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Export target clip"), QString(), tr("CSV clip (*.csv);;glTF animation (*.gltf)"));
    if (path.isEmpty()) {
        return;
    }
    try {
        if (path.endsWith(".gltf", Qt::CaseInsensitive)) {
            (void)retarget::writeClipGltf(path.toStdString(), *targetFace_, targetClip_);
        } else {
            retarget::writeClipCsv(path.toStdString(), targetClip_);
        }
    } catch (const Error& e) {
        QMessageBox::warning(this, tr("Export target clip"), QString::fromStdString(e.what()));
    }
}

namespace {

// A player window that owns the faces it shows.
class RetargetPlayerWindow : public QWidget {
  public:
    RetargetPlayerWindow(std::unique_ptr<PluginManager> plugins, LoadedFace source,
                         LoadedFace target, QWidget* parent)
        : QWidget(parent, Qt::Window),
          plugins_(std::move(plugins)),
          source_(std::move(source)),
          target_(std::move(target)) {
        setAttribute(Qt::WA_DeleteOnClose);
        player_ = new RetargetPlayer(this);
        auto* layout = new QVBoxLayout(this);
        layout->setContentsMargins(0, 0, 0, 0);
        layout->addWidget(player_);
        resize(1000, 560);
    }
    RetargetPlayer* player() const { return player_; }
    const FaceModel& source() const { return *source_.model; }
    const FaceModel& target() const { return *target_.model; }

  private:
    std::unique_ptr<PluginManager> plugins_;  // the faces' plugins stay loaded
    LoadedFace source_;
    LoadedFace target_;
    RetargetPlayer* player_ = nullptr;
};

}  // namespace

void openRetargetPlayer(QWidget* parent) {
    const QString tablePath = QFileDialog::getOpenFileName(
        parent, QObject::tr("Mapping table"), QString(), QObject::tr("Mapping table (*.json)"));
    if (tablePath.isEmpty()) {
        return;
    }
    const QString clipPath =
        QFileDialog::getOpenFileName(parent, QObject::tr("Clip of the source face"), QString(),
                                     QObject::tr("Clips (*.csv *.gltf *.glb)"));
    if (clipPath.isEmpty()) {
        return;
    }
    try {
        const fec::MappingTable table = fec::loadMappingTable(tablePath.toStdString());
        const retarget::Clip clip = retarget::readClip(clipPath.toStdString());
        auto plugins = std::make_unique<PluginManager>();
        plugins->loadDefaults();
        LoadedFace source = plugins->loadFace(table.sourceFace);
        LoadedFace target = plugins->loadFace(table.targetFace);
        auto* window = new RetargetPlayerWindow(std::move(plugins), std::move(source),
                                                std::move(target), parent);
        window->setWindowTitle(QObject::tr("Retarget: %1 -> %2")
                                   .arg(QString::fromStdString(table.sourceFace),
                                        QString::fromStdString(table.targetFace)));
        window->player()->setAnimation(window->source(), window->target(), table, clip);
        window->show();
    } catch (const Error& e) {
        QMessageBox::warning(parent, QObject::tr("Retarget player"),
                             QString::fromStdString(e.what()));
    }
}

}  // namespace fm::ui
