#include "facemap/ui/labelling_widget.hpp"

#include <QAction>
#include <QButtonGroup>
#include <QCheckBox>
#include <QFileDialog>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QListWidget>
#include <QMouseEvent>
#include <QPainter>
#include <QPixmap>
#include <QPushButton>
#include <QRadioButton>
#include <QRubberBand>
#include <QScrollArea>
#include <QSlider>
#include <QSpinBox>
#include <QSplitter>
#include <QStyle>
#include <QTabWidget>
#include <QToolButton>
#include <QUndoCommand>
#include <QUndoStack>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <algorithm>

#include "facemap/core/error.hpp"
#include "facemap/io/documents.hpp"
#include "facemap/render/face_scene.hpp"
#include "facemap/review/region_editing.hpp"
#include "facemap/ui/face_viewport.hpp"

namespace fm::ui {

// One labelling step: the labels before and after (a few hundred ints), so undo needs no
// inverse of each edit.
class LabelsCommand : public QUndoCommand {
  public:
    LabelsCommand(LabellingWidget* widget, const QString& text, RegionSet before, RegionSet after,
                  QString currentAfter)
        : QUndoCommand(text),
          widget_(widget),
          before_(std::move(before)),
          after_(std::move(after)),
          currentBefore_(widget->current_),
          currentAfter_(std::move(currentAfter)) {}
    void undo() override {
        widget_->current_ = currentBefore_;
        widget_->setLabels(before_);
    }
    void redo() override {
        widget_->current_ = currentAfter_;
        widget_->setLabels(after_);
    }

  private:
    LabellingWidget* widget_;
    RegionSet before_, after_;
    QString currentBefore_, currentAfter_;
};

// The brush's reach drawn over the viewport as a circle that follows the mouse; it covers
// the whole viewport and lets every mouse event through to it.
class BrushCursor : public QWidget {
  public:
    explicit BrushCursor(QWidget* viewport) : QWidget(viewport) {
        setAttribute(Qt::WA_TransparentForMouseEvents);
        setAttribute(Qt::WA_NoSystemBackground);
        setAttribute(Qt::WA_TranslucentBackground);
        setGeometry(viewport->rect());
    }
    void setCentre(const QPoint& centre) {
        if (centre_ != centre) {
            centre_ = centre;
            update();
        }
    }
    void setRadius(int radius) {
        if (radius_ != radius) {
            radius_ = radius;
            update();
        }
    }
    [[nodiscard]] QPoint centre() const { return centre_; }
    [[nodiscard]] int radius() const { return radius_; }

  protected:
    void paintEvent(QPaintEvent*) override {
        QPainter painter(this);
        painter.setRenderHint(QPainter::Antialiasing);
        painter.setBrush(QColor(255, 255, 255, 40));
        // A dark ring inside a light one: visible on the grey background and on the face.
        painter.setPen(QPen(QColor(20, 20, 20, 220), 3.0));
        painter.drawEllipse(QPointF(centre_), radius_, radius_);
        painter.setBrush(Qt::NoBrush);
        painter.setPen(QPen(QColor(255, 230, 80), 1.5));
        painter.drawEllipse(QPointF(centre_), radius_, radius_);
        painter.drawLine(centre_ - QPoint(3, 0), centre_ + QPoint(3, 0));
        painter.drawLine(centre_ - QPoint(0, 3), centre_ + QPoint(0, 3));
    }

  private:
    QPoint centre_;
    int radius_ = 18;
};

namespace {

constexpr int kSliderSteps = 200;

QIcon colourIcon(const std::array<std::uint8_t, 3>& colour) {
    QPixmap pixmap(14, 14);
    pixmap.fill(QColor(colour[0], colour[1], colour[2]));
    return QIcon(pixmap);
}

}  // namespace

LabellingWidget::LabellingWidget(QWidget* parent) : QWidget(parent) {
    undo_ = new QUndoStack(this);
    undoAction_ = undo_->createUndoAction(this, tr("Undo labelling"));
    redoAction_ = undo_->createRedoAction(this, tr("Redo labelling"));
    // No Ctrl+Z here: it would clash with the node editor's undo in the same window.

    viewport_ = new FaceViewport(this);
    viewport_->setObjectName(QStringLiteral("labellingViewport"));
    viewport_->installEventFilter(this);
    viewport_->setMinimumSize(240, 180);
    connect(viewport_, &FaceViewport::vertexPicked, this, &LabellingWidget::onVertexPicked);
    rubberBand_ = new QRubberBand(QRubberBand::Rectangle, viewport_);

    brushCursor_ = new BrushCursor(viewport_);
    brushCursor_->hide();

    // Tools in two short rows, so the dock works about 420 px wide.
    auto* toolRow = new QHBoxLayout;
    tools_ = new QButtonGroup(this);
    const auto toolButton = [&](const QString& text, Tool tool, const QString& tip) {
        auto* button = new QToolButton(this);
        button->setText(text);
        button->setCheckable(true);
        button->setToolTip(tip);
        tools_->addButton(button, static_cast<int>(tool));
        toolRow->addWidget(button);
    };
    toolButton(tr("Pick"), Tool::Pick, tr("Click a vertex; drag to orbit"));
    toolButton(tr("Box"), Tool::Box, tr("Drag a rectangle"));
    toolButton(tr("Brush"), Tool::Brush,
               tr("Paint over vertices; Ctrl+wheel changes the brush radius"));
    tools_->button(0)->setChecked(true);
    connect(tools_, &QButtonGroup::idClicked, this,
            [this](int id) { setTool(static_cast<Tool>(id)); });
    auto* add = new QRadioButton(tr("Add"), this);
    auto* remove = new QRadioButton(tr("Remove"), this);
    add->setChecked(true);
    connect(remove, &QRadioButton::toggled, this, [this](bool on) { removing_ = on; });
    toolRow->addSpacing(6);
    toolRow->addWidget(add);
    toolRow->addWidget(remove);
    toolRow->addStretch();
    // Icons only: the undo actions' texts grow with the command's name.
    const auto historyButton = [&](QAction* action, QStyle::StandardPixmap icon) {
        action->setIcon(style()->standardIcon(icon));
        auto* b = new QToolButton(this);
        b->setDefaultAction(action);
        b->setToolButtonStyle(Qt::ToolButtonIconOnly);
        toolRow->addWidget(b);
    };
    historyButton(undoAction_, QStyle::SP_ArrowBack);
    historyButton(redoAction_, QStyle::SP_ArrowForward);

    auto* brushRow = new QHBoxLayout;
    brushRow->addWidget(new QLabel(tr("Brush"), this));
    brushSlider_ = new QSlider(Qt::Horizontal, this);
    brushSlider_->setObjectName(QStringLiteral("brushRadiusSlider"));
    brushSlider_->setRange(2, 200);
    brushSlider_->setToolTip(tr("Brush radius in pixels (Ctrl+wheel over the face)"));
    brushRadius_ = new QSpinBox(this);
    brushRadius_->setRange(2, 200);
    brushRadius_->setSuffix(tr(" px"));
    connect(brushSlider_, &QSlider::valueChanged, brushRadius_, &QSpinBox::setValue);
    connect(brushRadius_, &QSpinBox::valueChanged, this, [this](int radius) {
        const QSignalBlocker blocker(brushSlider_);
        brushSlider_->setValue(radius);
        brushCursor_->setRadius(radius);
    });
    brushRadius_->setValue(18);
    brushRow->addWidget(brushSlider_, 1);
    brushRow->addWidget(brushRadius_);
    frontOnly_ = new QCheckBox(tr("Front only"), this);
    frontOnly_->setChecked(true);
    frontOnly_->setToolTip(tr("Box and brush leave out vertices hidden behind the surface"));
    brushRow->addWidget(frontOnly_);

    // Region list and its buttons.
    regionList_ = new QListWidget(this);
    regionList_->setObjectName(QStringLiteral("regionList"));
    regionList_->setMinimumHeight(48);
    connect(regionList_, &QListWidget::currentRowChanged, this, [this](int row) {
        if (row >= 0 && row < static_cast<int>(labels_.regions.size())) {
            current_ = QString::fromStdString(labels_.regions[static_cast<std::size_t>(row)].name);
            viewport_->setHighlightedVertices(
                labels_.regions[static_cast<std::size_t>(row)].vertices);
            refreshStatus();
        }
    });
    auto* regionButtons = new QGridLayout;
    int buttonIndex = 0;
    const auto button = [&](const QString& text, auto slot) {
        auto* b = new QPushButton(text, this);
        connect(b, &QPushButton::clicked, this, slot);
        regionButtons->addWidget(b, buttonIndex / 3, buttonIndex % 3);
        ++buttonIndex;
    };
    button(tr("New…"), [this] { promptNewRegion(); });
    button(tr("Rename…"), [this] { promptRename(); });
    button(tr("Delete"), [this] { deleteRegion(current_); });
    button(tr("Load…"), [this] { chooseAndLoad(); });
    button(tr("Save…"), [this] { chooseAndSave(); });

    // Parameter sliders.
    auto* scroll = new QScrollArea(this);
    scroll->setWidgetResizable(true);
    sliders_ = new QWidget(scroll);
    new QGridLayout(sliders_);
    scroll->setWidget(sliders_);

    // Below the face, regions and parameters share one tab area (collapsible by the splitter).
    auto* regionsPage = new QWidget(this);
    auto* regionsLayout = new QVBoxLayout(regionsPage);
    regionsLayout->setContentsMargins(2, 2, 2, 2);
    regionsLayout->addWidget(regionList_, 1);
    regionsLayout->addLayout(regionButtons);
    auto* parametersPage = new QWidget(this);
    auto* parametersLayout = new QVBoxLayout(parametersPage);
    parametersLayout->setContentsMargins(2, 2, 2, 2);
    auto* parametersHint =
        new QLabel(tr("Deform the face to pull apart overlapping vertices"), parametersPage);
    parametersHint->setWordWrap(true);
    parametersLayout->addWidget(parametersHint);
    parametersLayout->addWidget(scroll, 1);
    sideTabs_ = new QTabWidget(this);
    sideTabs_->setObjectName(QStringLiteral("labellingTabs"));
    sideTabs_->addTab(regionsPage, tr("Regions"));
    sideTabs_->addTab(parametersPage, tr("Parameters"));

    auto* top = new QWidget(this);
    auto* topLayout = new QVBoxLayout(top);
    topLayout->setContentsMargins(0, 0, 0, 0);
    topLayout->addLayout(toolRow);
    topLayout->addLayout(brushRow);
    topLayout->addWidget(viewport_, 1);
    status_ = new QLabel(this);
    status_->setObjectName(QStringLiteral("labellingStatus"));
    status_->setWordWrap(true);
    status_->setMinimumWidth(100);
    topLayout->addWidget(status_);
    auto* splitter = new QSplitter(Qt::Vertical, this);
    splitter->addWidget(top);
    splitter->addWidget(sideTabs_);
    splitter->setStretchFactor(0, 3);
    splitter->setStretchFactor(1, 2);
    splitter->setChildrenCollapsible(true);  // drag the tabs away to give the face the room
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->addWidget(splitter);
    refreshStatus();
}

LabellingWidget::~LabellingWidget() = default;

void LabellingWidget::setFace(const FaceModel* model, std::shared_ptr<const void> owner,
                              RegionSet labels) {
    model_ = model;
    owner_ = std::move(owner);
    undo_->clear();
    lastPicked_ = -1;
    message_.clear();
    if (model_ == nullptr) {
        labels_ = {};
        current_.clear();
        values_.resize(0);
        rebuildSliders();
        refreshRegionList();
        refreshStatus();
        return;
    }
    labels.faceName = model_->name;
    labels.vertexCount = model_->vertexCount();
    values_ = model_->neutralValues();
    onTriangle_.assign(static_cast<std::size_t>(model_->vertexCount()), false);
    for (const Triangle& triangle : model_->neutral.triangles) {
        for (int corner : triangle) {
            onTriangle_[static_cast<std::size_t>(corner)] = true;
        }
    }
    viewport_->setMesh(model_->neutral);
    viewport_->scene().setVertexPointsVisible(true, 4.0, std::nullopt);
    current_ =
        labels.regions.empty() ? QString() : QString::fromStdString(labels.regions.front().name);
    rebuildSliders();
    setLabels(labels);
    viewport_->resetView();
}

void LabellingWidget::setLabels(const RegionSet& labels) {
    labels_ = labels;
    if (labels_.find(current_.toStdString()) == nullptr) {
        current_ = labels_.regions.empty() ? QString()
                                           : QString::fromStdString(labels_.regions.back().name);
    }
    refreshRegionList();
    refreshColours();
    refreshStatus();
    emit labelsChanged();
}

void LabellingWidget::pushEdit(const QString& text, const RegionSet& after) {
    undo_->push(new LabelsCommand(this, text, labels_, after, current_));
}

void LabellingWidget::refreshRegionList() {
    const QSignalBlocker blocker(regionList_);
    regionList_->clear();
    int currentRow = -1;
    for (std::size_t r = 0; r < labels_.regions.size(); ++r) {
        const Region& region = labels_.regions[r];
        auto* item = new QListWidgetItem(colourIcon(region.colour),
                                         tr("%1  (%2 vertices)")
                                             .arg(QString::fromStdString(region.name))
                                             .arg(region.vertices.size()),
                                         regionList_);
        item->setData(Qt::UserRole, QString::fromStdString(region.name));
        if (QString::fromStdString(region.name) == current_) {
            currentRow = static_cast<int>(r);
        }
    }
    regionList_->setCurrentRow(currentRow);
}

void LabellingWidget::refreshColours() {
    if (model_ == nullptr) {
        return;
    }
    viewport_->setRegionColours(labels_);
    const Region* region = labels_.find(current_.toStdString());
    viewport_->setHighlightedVertices(region ? region->vertices : std::vector<int>{});
}

QString LabellingWidget::statusText() const {
    if (model_ == nullptr) {
        return tr("No face to label: choose Review > Label Source Face (or Target Face).");
    }
    QString text = tr("%1: %2 vertices, %3 regions")
                       .arg(QString::fromStdString(model_->name))
                       .arg(model_->vertexCount())
                       .arg(labels_.regions.size());
    if (const Region* region = labels_.find(current_.toStdString())) {
        text += tr(" | current: %1 (%2 vertices)").arg(current_).arg(region->vertices.size());
    }
    if (lastPicked_ >= 0) {
        QStringList in;
        for (const std::string& name : review::regionsOfVertex(labels_, lastPicked_)) {
            in << QString::fromStdString(name);
        }
        text += tr(" | vertex %1 in %2")
                    .arg(lastPicked_)
                    .arg(in.isEmpty() ? tr("no region") : in.join(QStringLiteral(", ")));
    }
    if (!message_.isEmpty()) {
        text += QStringLiteral(" | ") + message_;
    }
    return text;
}

void LabellingWidget::refreshStatus() {
    status_->setText(statusText());
}

void LabellingWidget::rebuildSliders() {
    auto* grid = static_cast<QGridLayout*>(sliders_->layout());
    while (QLayoutItem* item = grid->takeAt(0)) {
        delete item->widget();
        delete item;
    }
    sliderList_.clear();
    if (model_ == nullptr) {
        return;
    }
    for (int p = 0; p < model_->parameterCount(); ++p) {
        const Parameter& parameter = model_->parameters[static_cast<std::size_t>(p)];
        auto* name = new QLabel(QString::fromStdString(parameter.name), sliders_);
        auto* slider = new QSlider(Qt::Horizontal, sliders_);
        slider->setRange(0, kSliderSteps);
        const double span = parameter.maximum - parameter.minimum;
        slider->setValue(span > 0
                             ? static_cast<int>(std::lround(
                                   (parameter.neutral - parameter.minimum) / span * kSliderSteps))
                             : 0);
        connect(slider, &QSlider::valueChanged, this, [this, p](int position) {
            const Parameter& par = model_->parameters[static_cast<std::size_t>(p)];
            const double value =
                par.minimum + (par.maximum - par.minimum) * position / kSliderSteps;
            if (values_[p] != value) {
                values_[p] = value;
                viewport_->setPositions(model_->deform(values_));
            }
        });
        grid->addWidget(name, p, 0);
        grid->addWidget(slider, p, 1);
        sliderList_.push_back(slider);
    }
    grid->setColumnStretch(1, 1);
    grid->setRowStretch(model_->parameterCount(), 1);
}

void LabellingWidget::setParameter(int parameter, double value) {
    if (model_ == nullptr || parameter < 0 || parameter >= model_->parameterCount()) {
        return;
    }
    const Parameter& par = model_->parameters[static_cast<std::size_t>(parameter)];
    values_[parameter] = std::clamp(value, par.minimum, par.maximum);
    {
        const QSignalBlocker blocker(sliderList_[static_cast<std::size_t>(parameter)]);
        const double span = par.maximum - par.minimum;
        sliderList_[static_cast<std::size_t>(parameter)]->setValue(
            span > 0 ? static_cast<int>(
                           std::lround((values_[parameter] - par.minimum) / span * kSliderSteps))
                     : 0);
    }
    viewport_->setPositions(model_->deform(values_));
}

QSlider* LabellingWidget::parameterSlider(int parameter) const {
    return parameter >= 0 && parameter < static_cast<int>(sliderList_.size())
               ? sliderList_[static_cast<std::size_t>(parameter)]
               : nullptr;
}

void LabellingWidget::setTool(Tool tool) {
    tool_ = tool;
    if (QAbstractButton* b = tools_->button(static_cast<int>(tool))) {
        b->setChecked(true);
    }
    viewport_->setPickingEnabled(tool == Tool::Pick);
    // The brush circle follows the mouse without a button held.
    viewport_->setMouseTracking(tool == Tool::Brush);
    if (tool != Tool::Brush) {
        brushCursor_->hide();
    } else if (viewport_->underMouse()) {
        brushCursor_->setCentre(viewport_->mapFromGlobal(QCursor::pos()));
        brushCursor_->show();
    }
}

bool LabellingWidget::brushCursorVisible() const {
    return brushCursor_->isVisible();
}
QPoint LabellingWidget::brushCursorCentre() const {
    return brushCursor_->centre();
}
int LabellingWidget::brushCursorRadius() const {
    return brushCursor_->radius();
}

void LabellingWidget::setRemoving(bool removing) {
    removing_ = removing;
}
void LabellingWidget::setBrushRadius(int pixels) {
    brushRadius_->setValue(pixels);
}
int LabellingWidget::brushRadius() const {
    return brushRadius_->value();
}

bool LabellingWidget::createRegion(const QString& name) {
    RegionSet after = labels_;
    try {
        review::addRegion(after, name.trimmed().toStdString(), review::nextRegionColour(after));
    } catch (const Error& error) {
        message_ = QString::fromUtf8(error.what());
        refreshStatus();
        return false;
    }
    message_.clear();
    undo_->push(
        new LabelsCommand(this, tr("New region %1").arg(name), labels_, after, name.trimmed()));
    return true;
}

bool LabellingWidget::renameRegion(const QString& from, const QString& to) {
    RegionSet after = labels_;
    try {
        review::renameRegion(after, from.toStdString(), to.trimmed().toStdString());
    } catch (const Error& error) {
        message_ = QString::fromUtf8(error.what());
        refreshStatus();
        return false;
    }
    message_.clear();
    undo_->push(new LabelsCommand(this, tr("Rename %1 to %2").arg(from, to), labels_, after,
                                  current_ == from ? to.trimmed() : current_));
    return true;
}

bool LabellingWidget::deleteRegion(const QString& name) {
    RegionSet after = labels_;
    try {
        review::removeRegion(after, name.toStdString());
    } catch (const Error& error) {
        message_ = QString::fromUtf8(error.what());
        refreshStatus();
        return false;
    }
    message_.clear();
    pushEdit(tr("Delete region %1").arg(name), after);
    return true;
}

bool LabellingWidget::setCurrentRegion(const QString& name) {
    if (labels_.find(name.toStdString()) == nullptr) {
        return false;
    }
    current_ = name;
    refreshRegionList();
    refreshColours();
    refreshStatus();
    return true;
}

QString LabellingWidget::currentRegion() const {
    return current_;
}

bool LabellingWidget::applyToCurrentRegion(const std::vector<int>& vertices, bool remove) {
    if (labels_.find(current_.toStdString()) == nullptr) {
        message_ = tr("create or choose a region first");
        refreshStatus();
        return false;
    }
    RegionSet after = labels_;
    int changed = 0;
    try {
        changed = remove ? review::removeVertices(after, current_.toStdString(), vertices)
                         : review::addVertices(after, current_.toStdString(), vertices);
    } catch (const Error& error) {
        message_ = QString::fromUtf8(error.what());
        refreshStatus();
        return false;
    }
    message_ = remove ? tr("%1 removed").arg(changed) : tr("%1 added").arg(changed);
    if (changed == 0) {
        refreshStatus();
        return true;
    }
    pushEdit(remove ? tr("Remove %1 vertices from %2").arg(changed).arg(current_)
                    : tr("Add %1 vertices to %2").arg(changed).arg(current_),
             after);
    return true;
}

std::vector<int> LabellingWidget::verticesInBox(const QRect& rectangle) const {
    if (model_ == nullptr) {
        return {};
    }
    std::vector<Eigen::Vector2d> projected;
    projected.reserve(static_cast<std::size_t>(model_->vertexCount()));
    for (int v = 0; v < model_->vertexCount(); ++v) {
        const QPointF p = viewport_->vertexPosition(v);
        projected.emplace_back(p.x(), p.y());
    }
    const QRectF r = QRectF(rectangle).normalized();
    return withoutHidden(
        review::verticesInRectangle(projected, {r.left(), r.top()}, {r.right(), r.bottom()}));
}

void LabellingWidget::setFrontOnly(bool frontOnly) {
    frontOnly_->setChecked(frontOnly);
}
bool LabellingWidget::frontOnly() const {
    return frontOnly_->isChecked();
}

std::vector<int> LabellingWidget::withoutHidden(std::vector<int> vertices) const {
    if (!frontOnly()) {
        return vertices;
    }
    // Seen when a pick at its own drawn position lands on a triangle it is a corner of.
    std::erase_if(vertices, [this](int v) {
        return onTriangle_[static_cast<std::size_t>(v)] &&
               viewport_->vertexAt(viewport_->vertexPosition(v)) != v;
    });
    return vertices;
}

std::vector<int> LabellingWidget::verticesNear(const QPointF& centre, double radius) const {
    std::vector<Eigen::Vector2d> projected;
    for (int v = 0; model_ && v < model_->vertexCount(); ++v) {
        const QPointF p = viewport_->vertexPosition(v);
        projected.emplace_back(p.x(), p.y());
    }
    return withoutHidden(review::verticesInCircle(projected, {centre.x(), centre.y()}, radius));
}

void LabellingWidget::onVertexPicked(int vertex, Qt::KeyboardModifiers modifiers) {
    if (tool_ != Tool::Pick || vertex < 0) {
        return;
    }
    lastPicked_ = vertex;
    const bool remove = removing_ || modifiers.testFlag(Qt::ShiftModifier);
    if (!applyToCurrentRegion({vertex}, remove)) {
        return;
    }
    refreshStatus();
}

bool LabellingWidget::eventFilter(QObject* watched, QEvent* event) {
    if (watched == viewport_ && event->type() == QEvent::Resize) {
        brushCursor_->setGeometry(viewport_->rect());
    }
    if (watched != viewport_ || tool_ == Tool::Pick || model_ == nullptr) {
        return QWidget::eventFilter(watched, event);
    }
    if (tool_ == Tool::Brush) {
        switch (event->type()) {
            case QEvent::Leave:
                brushCursor_->hide();
                break;
            case QEvent::Enter:
                brushCursor_->show();
                break;
            case QEvent::Wheel: {
                auto* wheel = static_cast<QWheelEvent*>(event);
                if (wheel->modifiers().testFlag(Qt::ControlModifier)) {
                    // One notch (120) = 2 px; trackpads send smaller steps.
                    const int steps = wheel->angleDelta().y() / 60;
                    setBrushRadius(brushRadius() + (steps != 0                    ? steps
                                                    : wheel->angleDelta().y() > 0 ? 1
                                                    : wheel->angleDelta().y() < 0 ? -1
                                                                                  : 0));
                    brushCursor_->setCentre(wheel->position().toPoint());
                    return true;
                }
                break;
            }
            default:
                break;
        }
    }
    auto* mouse = dynamic_cast<QMouseEvent*>(event);
    if (mouse == nullptr) {
        return QWidget::eventFilter(watched, event);
    }
    const QPoint at = mouse->position().toPoint();
    if (tool_ == Tool::Brush) {
        brushCursor_->setCentre(at);
        brushCursor_->show();
        if (event->type() == QEvent::MouseMove && !gestureStart_) {
            // Hover only moves the circle; a held middle/right button still pans and zooms.
            return mouse->buttons() == Qt::NoButton;
        }
    }
    switch (event->type()) {
        case QEvent::MouseButtonPress:
            if (mouse->button() != Qt::LeftButton) {
                return false;  // middle/right still pan and zoom
            }
            gestureStart_ = at;
            gestureRemoves_ = removing_ || mouse->modifiers().testFlag(Qt::ShiftModifier);
            brushed_.clear();
            if (tool_ == Tool::Box) {
                rubberBand_->setGeometry(QRect(at, QSize()));
                rubberBand_->show();
            } else {
                brushed_ = verticesNear(at, brushRadius());
            }
            return true;
        case QEvent::MouseMove:
            if (!gestureStart_) {
                return false;
            }
            if (tool_ == Tool::Box) {
                rubberBand_->setGeometry(QRect(*gestureStart_, at).normalized());
            } else {
                for (int v : verticesNear(at, brushRadius())) {
                    brushed_.push_back(v);
                }
            }
            return true;
        case QEvent::MouseButtonRelease: {
            if (!gestureStart_ || mouse->button() != Qt::LeftButton) {
                return false;
            }
            std::vector<int> chosen;
            if (tool_ == Tool::Box) {
                rubberBand_->hide();
                chosen = verticesInBox(QRect(*gestureStart_, at));
            } else {
                for (int v : verticesNear(at, brushRadius())) {
                    brushed_.push_back(v);
                }
                chosen = brushed_;
            }
            gestureStart_.reset();
            applyToCurrentRegion(chosen, gestureRemoves_);
            return true;
        }
        default:
            return QWidget::eventFilter(watched, event);
    }
}

bool LabellingWidget::saveLabels(const QString& path) {
    try {
        io::saveRegions(path.toStdString(), labels_);
    } catch (const Error& error) {
        message_ = QString::fromUtf8(error.what());
        refreshStatus();
        return false;
    }
    message_ = tr("saved %1").arg(path);
    undo_->setClean();
    refreshStatus();
    emit labelsSaved(path);
    return true;
}

bool LabellingWidget::loadLabels(const QString& path) {
    RegionSet loaded;
    try {
        loaded = io::loadRegions(path.toStdString());
        if (model_ != nullptr && loaded.vertexCount != 0 &&
            loaded.vertexCount != model_->vertexCount()) {
            throw Error::inFile(path.toStdString(), "labels made for " +
                                                        std::to_string(loaded.vertexCount) +
                                                        " vertices, the face has " +
                                                        std::to_string(model_->vertexCount()));
        }
        if (model_ != nullptr) {
            loaded.vertexCount = model_->vertexCount();
            loaded.normalise(path.toStdString());
        }
    } catch (const Error& error) {
        message_ = QString::fromUtf8(error.what());
        refreshStatus();
        return false;
    }
    message_ = tr("loaded %1").arg(path);
    pushEdit(tr("Load labels"), loaded);
    return true;
}

void LabellingWidget::chooseAndSave() {
    const QString path =
        QFileDialog::getSaveFileName(this, tr("Save labels"), QString(), tr("Labels (*.json)"));
    if (!path.isEmpty()) {
        saveLabels(path);
    }
}

void LabellingWidget::chooseAndLoad() {
    const QString path =
        QFileDialog::getOpenFileName(this, tr("Load labels"), QString(), tr("Labels (*.json)"));
    if (!path.isEmpty()) {
        loadLabels(path);
    }
}

void LabellingWidget::promptNewRegion() {
    bool ok = false;
    const QString name = QInputDialog::getText(this, tr("New region"), tr("Name:"),
                                               QLineEdit::Normal, QString(), &ok);
    if (ok) {
        createRegion(name);
    }
}

void LabellingWidget::promptRename() {
    if (current_.isEmpty()) {
        return;
    }
    bool ok = false;
    const QString name = QInputDialog::getText(this, tr("Rename region"), tr("Name:"),
                                               QLineEdit::Normal, current_, &ok);
    if (ok) {
        renameRegion(current_, name);
    }
}

}  // namespace fm::ui
