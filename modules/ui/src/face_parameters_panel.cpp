#include "facemap/ui/face_parameters_panel.hpp"

#include <QComboBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QSlider>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

namespace fm::ui {

FaceParametersPanel::FaceParametersPanel(QWidget* parent) : QWidget(parent) {
    pool_.setMaxThreadCount(1);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);

    auto* top = new QHBoxLayout;
    faceBox_ = new QComboBox(this);
    faceBox_->setObjectName(QStringLiteral("faceBox"));
    faceBox_->setPlaceholderText(tr("No face loaded yet"));
    faceBox_->setToolTip(tr("The face the sliders drive (clicking a viewport picks its face)"));
    faceBox_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    faceBox_->setMinimumContentsLength(12);
    reset_ = new QPushButton(tr("Neutral"), this);
    reset_->setObjectName(QStringLiteral("resetToNeutral"));
    reset_->setToolTip(tr("Every parameter of this face back to its neutral value"));
    top->addWidget(faceBox_, 1);
    top->addWidget(reset_);
    layout->addLayout(top);

    filter_ = new QLineEdit(this);
    filter_->setPlaceholderText(tr("Filter parameters"));
    filter_->setClearButtonEnabled(true);
    layout->addWidget(filter_);

    auto* scroll = new QScrollArea(this);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    sliders_ = new QWidget(scroll);
    grid_ = new QGridLayout(sliders_);
    grid_->setContentsMargins(2, 2, 2, 2);
    grid_->setVerticalSpacing(1);
    grid_->setColumnStretch(1, 1);
    scroll->setWidget(sliders_);
    layout->addWidget(scroll, 1);

    status_ = new QLabel(tr("Run the pipeline to load the faces"), this);
    status_->setWordWrap(true);
    status_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    layout->addWidget(status_);

    connect(faceBox_, &QComboBox::activated, this, [this](int index) { setCurrentFace(index); });
    connect(reset_, &QPushButton::clicked, this, &FaceParametersPanel::resetToNeutral);
    connect(filter_, &QLineEdit::textChanged, this, &FaceParametersPanel::applyFilter);
    reset_->setEnabled(false);
}

FaceParametersPanel::~FaceParametersPanel() {
    // The job refers to this panel's results slot; it must end before the panel does.
    pool_.waitForDone();
}

void FaceParametersPanel::setFaces(std::vector<Face> faces) {
    const bool same = std::equal(
        faces.begin(), faces.end(), faces_.begin(), faces_.end(),
        [](const Face& a, const Face& b) { return a.model == b.model && a.caption == b.caption; });
    if (same) {
        return;  // a run reported the cached faces again: keep the sliders where they are
    }
    std::vector<Eigen::VectorXd> values;
    for (const Face& face : faces) {
        Eigen::VectorXd start = face.model->neutralValues();
        for (std::size_t i = 0; i < faces_.size(); ++i) {
            if (faces_[i].model == face.model) {
                start = values_[i];
            }
        }
        values.push_back(std::move(start));
    }
    const int previous = current_;
    faces_ = std::move(faces);
    values_ = std::move(values);
    ++epoch_;
    pending_.clear();
    faceBox_->clear();
    for (const Face& face : faces_) {
        faceBox_->addItem(face.caption);
    }
    current_ = -1;
    setCurrentFace(faces_.empty() ? -1 : std::clamp(previous, 0, faceCount() - 1));
    // Faces that kept their values show them again.
    for (int face = 0; face < faceCount(); ++face) {
        if (values_[static_cast<std::size_t>(face)] !=
            faces_[static_cast<std::size_t>(face)].model->neutralValues()) {
            requestDeformation(face);
        }
    }
}

void FaceParametersPanel::setCurrentFace(int face) {
    if (face < -1 || face >= faceCount() || face == current_) {
        return;
    }
    current_ = face;
    faceBox_->setCurrentIndex(face);
    rebuildSliders();
    emit currentFaceChanged(face);
}

Eigen::VectorXd FaceParametersPanel::values(int face) const {
    if (face < 0 || face >= faceCount()) {
        return {};
    }
    return values_[static_cast<std::size_t>(face)];
}

void FaceParametersPanel::rebuildSliders() {
    for (Row& row : rows_) {
        delete row.name;
        delete row.slider;
        delete row.value;
    }
    rows_.clear();
    reset_->setEnabled(current_ >= 0);
    if (current_ < 0) {
        status_->setText(tr("Run the pipeline to load the faces"));
        return;
    }
    const FaceModel& model = *faces_[static_cast<std::size_t>(current_)].model;
    for (int i = 0; i < model.parameterCount(); ++i) {
        const Parameter& parameter = model.parameters[static_cast<std::size_t>(i)];
        Row row;
        row.name = new QLabel(QString::fromStdString(parameter.name), sliders_);
        QString tip = QStringLiteral("<b>%1</b> (%2)<br>range %3 .. %4, neutral %5")
                          .arg(QString::fromStdString(parameter.name).toHtmlEscaped(),
                               QString::fromStdString(parameter.group).toHtmlEscaped())
                          .arg(parameter.minimum, 0, 'g', 4)
                          .arg(parameter.maximum, 0, 'g', 4)
                          .arg(parameter.neutral, 0, 'g', 4);
        if (!parameter.description.empty()) {
            tip += QStringLiteral("<br>") +
                   QString::fromStdString(parameter.description).toHtmlEscaped();
        }
        row.name->setToolTip(tip);
        row.slider = new QSlider(Qt::Horizontal, sliders_);
        row.slider->setObjectName(QStringLiteral("parameter:") +
                                  QString::fromStdString(parameter.name));
        row.slider->setRange(0, kSliderSteps);
        row.slider->setToolTip(tip);
        row.slider->setMinimumWidth(80);
        row.value = new QLabel(sliders_);
        row.value->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
        row.value->setMinimumWidth(row.value->fontMetrics().horizontalAdvance("-0.000"));
        grid_->addWidget(row.name, i, 0);
        grid_->addWidget(row.slider, i, 1);
        grid_->addWidget(row.value, i, 2);
        rows_.push_back(row);
        row.slider->setValue(sliderPosition(i, values_[static_cast<std::size_t>(current_)][i]));
        updateValueLabel(i);
        connect(row.slider, &QSlider::valueChanged, this,
                [this, i](int position) { onSliderMoved(i, position); });
    }
    status_->setText(
        tr("%n parameter(s); drag a slider to deform the face", nullptr, model.parameterCount()));
    applyFilter();
}

void FaceParametersPanel::applyFilter() {
    const QString text = filter_->text().trimmed();
    for (Row& row : rows_) {
        const bool shown = text.isEmpty() || row.name->text().contains(text, Qt::CaseInsensitive);
        row.name->setVisible(shown);
        row.slider->setVisible(shown);
        row.value->setVisible(shown);
    }
}

int FaceParametersPanel::sliderPosition(int parameter, double value) const {
    const Parameter& p = faces_[static_cast<std::size_t>(current_)]
                             .model->parameters[static_cast<std::size_t>(parameter)];
    const double span = p.maximum - p.minimum;
    if (span <= 0.0) {
        return 0;
    }
    return static_cast<int>(std::lround((value - p.minimum) / span * kSliderSteps));
}

void FaceParametersPanel::onSliderMoved(int parameter, int position) {
    const Parameter& p = faces_[static_cast<std::size_t>(current_)]
                             .model->parameters[static_cast<std::size_t>(parameter)];
    double value = p.minimum + (p.maximum - p.minimum) * position / kSliderSteps;
    // The neutral value exactly when the slider sits on its step (sliders are quantised).
    if (position == sliderPosition(parameter, p.neutral)) {
        value = p.neutral;
    }
    Eigen::VectorXd& values = values_[static_cast<std::size_t>(current_)];
    if (values[parameter] == value) {
        return;
    }
    values[parameter] = value;
    updateValueLabel(parameter);
    requestDeformation(current_);
}

void FaceParametersPanel::setValue(int parameter, double value) {
    if (current_ < 0 || parameter < 0 || parameter >= static_cast<int>(rows_.size())) {
        return;
    }
    const Parameter& p = faces_[static_cast<std::size_t>(current_)]
                             .model->parameters[static_cast<std::size_t>(parameter)];
    value = std::clamp(value, p.minimum, p.maximum);
    Eigen::VectorXd& values = values_[static_cast<std::size_t>(current_)];
    if (values[parameter] == value) {
        return;
    }
    values[parameter] = value;
    {
        const QSignalBlocker blocker(rows_[static_cast<std::size_t>(parameter)].slider);
        rows_[static_cast<std::size_t>(parameter)].slider->setValue(
            sliderPosition(parameter, value));
    }
    updateValueLabel(parameter);
    requestDeformation(current_);
}

void FaceParametersPanel::resetToNeutral() {
    if (current_ < 0) {
        return;
    }
    values_[static_cast<std::size_t>(current_)] =
        faces_[static_cast<std::size_t>(current_)].model->neutralValues();
    for (int i = 0; i < static_cast<int>(rows_.size()); ++i) {
        const QSignalBlocker blocker(rows_[static_cast<std::size_t>(i)].slider);
        rows_[static_cast<std::size_t>(i)].slider->setValue(
            sliderPosition(i, values_[static_cast<std::size_t>(current_)][i]));
        updateValueLabel(i);
    }
    requestDeformation(current_);
}

QSlider* FaceParametersPanel::slider(int parameter) const {
    if (parameter < 0 || parameter >= static_cast<int>(rows_.size())) {
        return nullptr;
    }
    return rows_[static_cast<std::size_t>(parameter)].slider;
}

void FaceParametersPanel::updateValueLabel(int parameter) {
    rows_[static_cast<std::size_t>(parameter)].value->setText(
        QString::number(values_[static_cast<std::size_t>(current_)][parameter], 'f', 3));
}

void FaceParametersPanel::requestDeformation(int face) {
    if (std::find(pending_.begin(), pending_.end(), face) == pending_.end()) {
        pending_.push_back(face);
    }
    startNext();
}

void FaceParametersPanel::startNext() {
    if (running_ || pending_.empty()) {
        return;
    }
    const int face = pending_.front();
    pending_.erase(pending_.begin());
    running_ = true;
    // The job holds what it reads: the face (through its owner) and a copy of the values.
    const Face target = faces_[static_cast<std::size_t>(face)];
    const Eigen::VectorXd values = values_[static_cast<std::size_t>(face)];
    const unsigned epoch = epoch_;
    pool_.start([this, target, values, face, epoch] {
        Positions positions;
        QString error;
        try {
            positions = target.model->deform(values);
        } catch (const std::exception& failure) {
            error = QString::fromUtf8(failure.what());
        }
        QMetaObject::invokeMethod(
            this,
            [this, face, epoch, positions = std::move(positions), error] {
                finish(face, epoch, positions, error);
            },
            Qt::QueuedConnection);
    });
}

void FaceParametersPanel::finish(int face, unsigned epoch, const Positions& positions,
                                 const QString& error) {
    running_ = false;
    if (epoch == epoch_) {
        if (error.isEmpty()) {
            ++deformations_;
            emit deformed(face, positions);
        } else {
            status_->setText(tr("Cannot deform: %1").arg(error));
        }
    }
    startNext();
}

}  // namespace fm::ui
