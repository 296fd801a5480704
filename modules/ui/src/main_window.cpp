#include "facemap/ui/main_window.hpp"

#include <unistd.h>
#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QDateTime>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QLayout>
#include <QMenuBar>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTextBrowser>
#include <QTimer>
#include <QUndoStack>
#include <QVBoxLayout>
#include <cerrno>
#include <csignal>
#include <iostream>
#include <optional>

#include "facemap/core/error.hpp"
#include "facemap/core/face_model.hpp"
#include "facemap/pipeline/node_kinds.hpp"
#include "facemap/pipeline/project.hpp"
#include "facemap/ui/face_parameters_panel.hpp"
#include "facemap/ui/face_viewport.hpp"
#include "facemap/ui/fitness_plot.hpp"
#include "facemap/ui/node_editor_model.hpp"
#include "facemap/ui/node_editor_scene.hpp"
#include "facemap/ui/node_editor_view.hpp"
#include "facemap/ui/node_palette.hpp"
#include "facemap/ui/pipeline_runner.hpp"
#include "facemap/ui/properties_panel.hpp"
#include "facemap/ui/retarget_player.hpp"
#include "facemap/ui/review_docks.hpp"

namespace fm::ui {

using pipeline::NodeState;

namespace {

constexpr int maximumRecentFiles = 8;
const char* const recentKey = "recentFiles";
const char* const lastFolderKey = "lastFolder";
const char* const projectFilter = "FaceMap projects (*.fmproj);;All files (*)";

QString recoveryDirectory() {
    return QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) +
           QStringLiteral("/recovery");
}

bool processAlive(qint64 pid) {
    return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
}

QString displayName(const QString& path) {
    return path.isEmpty() ? QObject::tr("Untitled") : QFileInfo(path).fileName();
}

// Whether this process may create files in `folder` (a read-only mount counts as not).
bool writableFolder(const QString& folder) {
    return ::access(QFile::encodeName(folder).constData(), W_OK | X_OK) == 0;
}

}  // namespace

MainWindow::MainWindow(const pipeline::NodeRegistry& registry, QWidget* parent)
    : QMainWindow(parent), graph_(std::make_unique<pipeline::Graph>(registry)) {
    setObjectName(QStringLiteral("mainWindow"));
    model_ = new NodeEditorModel(*graph_, this);
    runner_ = new PipelineRunner(*graph_, this);
    scene_ = new NodeEditorScene(*model_, this);
    view_ = new NodeEditorView(scene_, this);
    view_->setObjectName(QStringLiteral("nodeEditor"));
    setCentralWidget(view_);

    createActions();
    createDocks();
    createMenus();
    attachReviewDocks(*this);  // Review menu; Labelling and Review docks

    runState_ = new QLabel(tr("Ready"), this);
    statusBar()->addPermanentWidget(runState_);

    connect(model_, &NodeEditorModel::statusMessage, this,
            [this](const QString& message) { statusBar()->showMessage(message, 8000); });
    connect(model_->undoStack(), &QUndoStack::cleanChanged, this, &MainWindow::updateTitle);
    connect(model_->undoStack(), &QUndoStack::indexChanged, this, &MainWindow::updateTitle);
    connect(scene_, &NodeEditorScene::currentNodeChanged, properties_, &PropertiesPanel::setNode);
    connect(runner_, &PipelineRunner::nodeStatusChanged, this,
            [this](int node, const pipeline::NodeStatus& status) {
                scene_->setNodeStatus(node, status);
                const pipeline::Node* loaded = graph_->node(node);
                if (status.state == NodeState::UpToDate && loaded != nullptr &&
                    (loaded->kind == pipeline::loadFaceKindId ||
                     loaded->kind == pipeline::robotFaceKindId)) {
                    showFaces();  // the faces appear while the rest of the pipeline runs
                }
                if (status.state == NodeState::Failed && runner_->isRunning()) {
                    ++failedNodes_;
                    const pipeline::Node* n = graph_->node(node);
                    log_->appendPlainText(tr("%1 failed: %2")
                                              .arg(n ? QString::fromStdString(n->title) : "?",
                                                   QString::fromStdString(status.message)));
                }
            });
    connect(runner_, &PipelineRunner::logMessage, this, [this](const QString& line) {
        log_->appendPlainText(QTime::currentTime().toString(QStringLiteral("HH:mm:ss ")) + line);
    });
    connect(runner_, &PipelineRunner::finished, this, &MainWindow::onRunFinished);
    connect(runner_, &PipelineRunner::nodeEvent, this, &MainWindow::onNodeEvent);
    connect(runner_, &PipelineRunner::pausedChanged, this, [this](bool paused) {
        runState_->setText(paused ? tr("Paused") : tr("Running"));
        updateRunActions();
    });
    connect(view_, &NodeEditorView::runToNodeRequested, this, &MainWindow::runTo);
    connect(palette_, &NodePalette::addRequested, view_, &NodeEditorView::addNodeAtCentre);

    autosaveTimer_ = new QTimer(this);
    connect(autosaveTimer_, &QTimer::timeout, this, &MainWindow::autosave);
    setAutosaveInterval(QSettings().value(QStringLiteral("autosave/seconds"), 60).toInt());

    // Docks hidden after they were added (Labelling, Review) left their share in the minimum
    // size; recompute it first, or the window opens larger than a small screen.
    layout()->activate();
    resize(1280, 800);
    // The shares of the columns, once every dock is in (later ones widen their column).
    const auto dockNamed = [this](const char* name) {
        return findChild<QDockWidget*>(QString::fromLatin1(name));
    };
    resizeDocks({dockNamed("paletteDock"), dockNamed("propertiesDock")}, {250, 450}, Qt::Vertical);
    resizeDocks({dockNamed("paletteDock"), dockNamed("facesDock")}, {210, 420}, Qt::Horizontal);
    resizeDocks({dockNamed("facesDock"), dockNamed("parametersDock")}, {400, 300}, Qt::Vertical);
    resizeDocks({dockNamed("trainingDock")}, {240}, Qt::Vertical);
    updateTitle();
    updateRunActions();
}

MainWindow::~MainWindow() {
    // Everything that watches the graph goes before the graph does; this window stops
    // listening first, since tearing down the undo history still signals.
    model_->undoStack()->disconnect(this);
    model_->disconnect(this);
    runner_->disconnect(this);
    delete runner_;
    delete properties_;
    delete view_;
    delete scene_;
    delete model_;
    QFile::remove(recoveryFile());
}

void MainWindow::setInteractive(bool interactive) {
    interactive_ = interactive;
}

void MainWindow::setResourceDirectory(const std::filesystem::path& directory) {
    resources_ = directory;
}

void MainWindow::appendLog(const QString& line) {
    log_->appendPlainText(line);
}

void MainWindow::createActions() {
    const auto action = [this](const QString& text, const QKeySequence& key, auto slot) {
        auto* a = new QAction(text, this);
        if (!key.isEmpty()) {
            a->setShortcut(key);
        }
        connect(a, &QAction::triggered, this, slot);
        return a;
    };
    new_ = action(tr("&New"), QKeySequence::New, [this] { newProject(); });
    new_->setStatusTip(tr("Start an empty pipeline"));
    open_ = action(tr("&Open..."), QKeySequence::Open, [this] {
        if (!maybeSave()) {
            return;
        }
        const QString folder = QSettings().value(lastFolderKey, QDir::homePath()).toString();
        const QString path =
            QFileDialog::getOpenFileName(this, tr("Open Project"), folder, tr(projectFilter));
        if (!path.isEmpty()) {
            openProject(path);
        }
    });
    open_->setStatusTip(tr("Open a pipeline project"));
    save_ = action(tr("&Save"), QKeySequence::Save, [this] { saveProject(); });
    saveAs_ = action(tr("Save &As..."), QKeySequence::SaveAs, [this] {
        const QString folder = currentFile_.isEmpty()
                                   ? QSettings().value(lastFolderKey, QDir::homePath()).toString()
                                   : currentFile_;
        const QString path =
            QFileDialog::getSaveFileName(this, tr("Save Project"), folder, tr(projectFilter));
        if (!path.isEmpty()) {
            saveProjectAs(path);
        }
    });
    quit_ = action(tr("&Quit"), QKeySequence::Quit, [this] { close(); });
    quit_->setMenuRole(QAction::QuitRole);

    undo_ = model_->undoStack()->createUndoAction(this, tr("&Undo"));
    undo_->setShortcuts(QKeySequence::Undo);
    redo_ = model_->undoStack()->createRedoAction(this, tr("&Redo"));
    redo_->setShortcuts(QKeySequence::Redo);

    run_ = action(tr("&Run"), QKeySequence(Qt::Key_F5), [this] { runPipeline(); });
    run_->setStatusTip(tr("Run every node that needs running"));
    runSelected_ = action(tr("Run &Selected"), QKeySequence(Qt::SHIFT | Qt::Key_F5), [this] {
        const std::vector<int> selected = scene_->selectedNodes();
        if (!selected.empty()) {
            startRun(selected);
        }
    });
    runSelected_->setStatusTip(tr("Run the selected nodes and what they need"));
    cancel_ = action(tr("&Cancel"), QKeySequence(Qt::Key_Escape), [this] { cancelRun(); });
    cancel_->setStatusTip(tr("Stop the running pipeline"));
    pause_ = action(tr("&Pause"), QKeySequence(Qt::Key_F6),
                    [this] { runner_->setPaused(!runner_->isPaused()); });
    pause_->setStatusTip(tr("Hold the running pipeline at its next progress step"));

    zoomIn_ = action(tr("Zoom &In"), QKeySequence::ZoomIn,
                     [this] { view_->setZoom(view_->zoom() * 1.25); });
    zoomOut_ = action(tr("Zoom &Out"), QKeySequence::ZoomOut,
                      [this] { view_->setZoom(view_->zoom() / 1.25); });
    about_ = action(tr("&About FaceMap Studio"), QKeySequence(), [this] { showAbout(); });
    about_->setMenuRole(QAction::AboutRole);
}

void MainWindow::createMenus() {
    QMenu* file = menuBar()->addMenu(tr("&File"));
    file->addAction(new_);
    file->addAction(open_);
    recentMenu_ = file->addMenu(tr("Open &Recent"));
    connect(recentMenu_, &QMenu::aboutToShow, this, &MainWindow::rebuildRecentMenu);
    rebuildRecentMenu();
    file->addSeparator();
    file->addAction(save_);
    file->addAction(saveAs_);
    file->addSeparator();
    file->addAction(quit_);

    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    edit->addAction(undo_);
    edit->addAction(redo_);
    edit->addSeparator();
    edit->addAction(view_->cutAction());
    edit->addAction(view_->copyAction());
    edit->addAction(view_->pasteAction());
    edit->addAction(view_->deleteAction());
    edit->addSeparator();
    edit->addAction(view_->selectAllAction());

    viewMenu_ = menuBar()->addMenu(tr("&View"));
    viewMenu_->addAction(view_->fitAction());
    viewMenu_->addAction(zoomIn_);
    viewMenu_->addAction(zoomOut_);
    viewMenu_->addSeparator();
    for (QDockWidget* dock : findChildren<QDockWidget*>()) {
        viewMenu_->addAction(dock->toggleViewAction());
    }

    QMenu* run = menuBar()->addMenu(tr("&Run"));
    run->addAction(run_);
    run->addAction(runSelected_);
    run->addAction(pause_);
    run->addAction(cancel_);
    run->addSeparator();
    run->addAction(tr("Retarget &Player..."), this, [this] { openRetargetPlayer(this); });

    QMenu* help = menuBar()->addMenu(tr("&Help"));
    help->addAction(about_);
    help->addAction(tr("About &Qt"), qApp, &QApplication::aboutQt);
}

void MainWindow::createDocks() {
    const auto dock = [this](const QString& title, const QString& name, QWidget* content,
                             Qt::DockWidgetArea area) {
        auto* d = new QDockWidget(title, this);
        d->setObjectName(name);
        d->setWidget(content);
        addDockWidget(area, d);
        return d;
    };
    // The side columns run the full height; training and log sit under the editor only,
    // which leaves the editor as wide as a small screen allows.
    setCorner(Qt::BottomLeftCorner, Qt::LeftDockWidgetArea);
    setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
    palette_ = new NodePalette(graph_->registry(), this);
    QDockWidget* paletteDock =
        dock(tr("Nodes"), QStringLiteral("paletteDock"), palette_, Qt::LeftDockWidgetArea);

    properties_ = new PropertiesPanel(*model_, this);
    QDockWidget* propertiesDock = dock(tr("Properties"), QStringLiteral("propertiesDock"),
                                       properties_, Qt::LeftDockWidgetArea);
    splitDockWidget(paletteDock, propertiesDock, Qt::Vertical);

    // Source and target faces side by side (the thesis's review layout).
    auto* faces = new QWidget(this);
    auto* facesColumns = new QVBoxLayout(faces);
    facesColumns->setContentsMargins(2, 2, 2, 2);
    auto* facesLayout = new QHBoxLayout;
    facesColumns->addLayout(facesLayout, 1);
    const auto column = [faces, facesLayout](QLabel*& caption, FaceViewport*& viewport,
                                             const QString& text, const QString& name) {
        auto* box = new QVBoxLayout;
        caption = new QLabel(text, faces);
        caption->setAlignment(Qt::AlignCenter);
        caption->setWordWrap(true);
        // Long face names wrap instead of widening the dock.
        caption->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
        viewport = new FaceViewport(faces);
        viewport->setObjectName(name);
        viewport->setMinimumSize(160, 200);
        box->addWidget(caption);
        box->addWidget(viewport, 1);
        facesLayout->addLayout(box, 1);
    };
    column(sourceCaption_, sourceViewport_, tr("Source: shown after a run"),
           QStringLiteral("sourceViewport"));
    column(targetCaption_, targetViewport_, tr("Target: shown after a run"),
           QStringLiteral("targetViewport"));
    // Both views at once; in a viewport R and W do the same for that one alone.
    auto* viewControls = new QHBoxLayout;
    auto* resetViews = new QPushButton(tr("Reset Views"), faces);
    resetViews->setToolTip(tr("Front view of both faces (R in a viewport: that one)"));
    auto* wireframe = new QCheckBox(tr("Wireframe"), faces);
    wireframe->setObjectName(QStringLiteral("wireframe"));
    wireframe->setToolTip(tr("Triangle edges only (W in a viewport: that one)"));
    auto* hint = new QLabel(tr("Drag: orbit · Shift: pan · Wheel: zoom"), faces);
    hint->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    hint->setEnabled(false);  // greyed: a hint, not a control
    viewControls->addWidget(resetViews);
    viewControls->addWidget(wireframe);
    viewControls->addWidget(hint, 1);
    facesColumns->addLayout(viewControls);
    connect(resetViews, &QPushButton::clicked, this, [this] {
        sourceViewport_->resetView();
        targetViewport_->resetView();
    });
    connect(wireframe, &QCheckBox::toggled, this, [this](bool on) {
        sourceViewport_->setWireframe(on);
        targetViewport_->setWireframe(on);
    });
    for (FaceViewport* viewport : {sourceViewport_, targetViewport_}) {
        connect(viewport, &FaceViewport::wireframeChanged, wireframe, [this, wireframe] {
            const QSignalBlocker blocker(wireframe);
            wireframe->setChecked(sourceViewport_->wireframe() && targetViewport_->wireframe());
        });
        viewport->installEventFilter(this);  // a click picks the face the sliders drive
    }
    QDockWidget* facesDock =
        dock(tr("Faces"), QStringLiteral("facesDock"), faces, Qt::RightDockWidgetArea);

    parametersPanel_ = new FaceParametersPanel(this);
    parametersPanel_->setObjectName(QStringLiteral("faceParameters"));
    QDockWidget* parametersDock = dock(tr("Face Parameters"), QStringLiteral("parametersDock"),
                                       parametersPanel_, Qt::RightDockWidgetArea);
    splitDockWidget(facesDock, parametersDock, Qt::Vertical);
    connect(
        parametersPanel_, &FaceParametersPanel::deformed, this,
        [this](int face, const Positions& positions) {
            if (face < 0 || face >= std::ssize(sliderViewports_)) {
                return;
            }
            try {
                sliderViewports_[static_cast<std::size_t>(face)]->setPositions(positions);
            } catch (const std::exception& error) {
                log_->appendPlainText(
                    tr("Cannot show the deformed face: %1").arg(QString::fromUtf8(error.what())));
            }
        });

    // Training: the live plot and its controls.
    auto* training = new QWidget(this);
    auto* trainingLayout = new QVBoxLayout(training);
    trainingLayout->setContentsMargins(2, 2, 2, 2);
    fitnessPlot_ = new FitnessPlot(training);
    trainingLayout->addWidget(fitnessPlot_, 1);
    auto* buttons = new QHBoxLayout;
    pauseButton_ = new QPushButton(tr("Pause"), training);
    resumeButton_ = new QPushButton(tr("Resume"), training);
    stopButton_ = new QPushButton(tr("Stop"), training);
    auto* logScale = new QCheckBox(tr("Logarithmic"), training);
    seriesBox_ = new QComboBox(training);
    seriesBox_->setSizeAdjustPolicy(QComboBox::AdjustToContents);
    seriesBox_->setPlaceholderText(tr("No training yet"));
    seriesBox_->setToolTip(tr("The trained region the plot shows; the newest follows the run"));
    connect(seriesBox_, &QComboBox::activated, this, [this](int index) {
        // Picking the newest series follows the run again; an older one stays put.
        followLiveSeries_ = index == seriesBox_->count() - 1;
        showTrainingSeries(seriesBox_->itemText(index));
    });
    buttons->addWidget(seriesBox_);
    buttons->addWidget(pauseButton_);
    buttons->addWidget(resumeButton_);
    buttons->addWidget(stopButton_);
    buttons->addStretch();
    buttons->addWidget(logScale);
    trainingLayout->addLayout(buttons);
    connect(pauseButton_, &QPushButton::clicked, this, [this] { runner_->setPaused(true); });
    connect(resumeButton_, &QPushButton::clicked, this, [this] { runner_->setPaused(false); });
    connect(stopButton_, &QPushButton::clicked, this, &MainWindow::cancelRun);
    connect(logScale, &QCheckBox::toggled, fitnessPlot_, &FitnessPlot::setLogarithmic);
    QDockWidget* trainingDock =
        dock(tr("Training"), QStringLiteral("trainingDock"), training, Qt::BottomDockWidgetArea);

    log_ = new QPlainTextEdit(this);
    log_->setReadOnly(true);
    log_->setMaximumBlockCount(5000);
    log_->setObjectName(QStringLiteral("log"));
    QDockWidget* logDock =
        dock(tr("Log"), QStringLiteral("logDock"), log_, Qt::BottomDockWidgetArea);
    tabifyDockWidget(trainingDock, logDock);
    trainingDock->raise();
}

void MainWindow::restoreSettings() {
    QSettings settings;
    restoreGeometry(settings.value(QStringLiteral("window/geometry")).toByteArray());
    restoreState(settings.value(QStringLiteral("window/state")).toByteArray());
}

void MainWindow::writeSettings() const {
    if (!interactive_) {
        return;
    }
    QSettings settings;
    settings.setValue(QStringLiteral("window/geometry"), saveGeometry());
    settings.setValue(QStringLiteral("window/state"), saveState());
}

QStringList MainWindow::recentFiles() const {
    return QSettings().value(recentKey).toStringList();
}

void MainWindow::addRecentFile(const QString& path) {
    const QString absolute = QFileInfo(path).absoluteFilePath();
    QSettings settings;
    settings.setValue(lastFolderKey, QFileInfo(absolute).absolutePath());
    QStringList recent = settings.value(recentKey).toStringList();
    recent.removeAll(absolute);
    recent.prepend(absolute);
    while (recent.size() > maximumRecentFiles) {
        recent.removeLast();
    }
    settings.setValue(recentKey, recent);
}

void MainWindow::rebuildRecentMenu() {
    recentMenu_->clear();
    const QStringList recent = recentFiles();
    for (int i = 0; i < recent.size(); ++i) {
        const QString path = recent[i];
        QAction* a = recentMenu_->addAction(
            QStringLiteral("&%1 %2").arg(i + 1).arg(QFileInfo(path).fileName()));
        a->setStatusTip(path);
        a->setToolTip(path);
        connect(a, &QAction::triggered, this, [this, path] {
            if (!maybeSave()) {
                return;
            }
            if (!openProject(path) && !QFileInfo::exists(path)) {
                QSettings settings;
                QStringList list = settings.value(recentKey).toStringList();
                list.removeAll(path);
                settings.setValue(recentKey, list);
            }
        });
    }
    if (!recent.isEmpty()) {
        recentMenu_->addSeparator();
    }
    QAction* clear =
        recentMenu_->addAction(tr("&Clear Recent"), this, [] { QSettings().remove(recentKey); });
    clear->setEnabled(!recent.isEmpty());
}

bool MainWindow::isModified() const {
    return !model_->undoStack()->isClean() || recoveredChanges_;
}

void MainWindow::updateTitle() {
    setWindowTitle(QStringLiteral("%1[*] \u2014 FaceMap Studio").arg(displayName(currentFile_)));
    setWindowModified(isModified());
}

void MainWindow::setCurrentFile(const QString& path) {
    currentFile_ = path.isEmpty() ? QString() : QFileInfo(path).absoluteFilePath();
    updateTitle();
}

void MainWindow::reportError(const QString& title, const QString& message) {
    statusBar()->showMessage(message, 15000);
    log_->appendPlainText(message);
    if (interactive_) {
        QMessageBox::critical(this, title, message);
    } else {
        std::cerr << title.toStdString() << ": " << message.toStdString() << "\n";
    }
}

bool MainWindow::maybeSave() {
    if (!isModified() || !interactive_) {
        return true;
    }
    const auto answer = QMessageBox::warning(
        this, tr("Unsaved Changes"),
        tr("The project \"%1\" has unsaved changes.\nSave them first?")
            .arg(displayName(currentFile_)),
        QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
    if (answer == QMessageBox::Save) {
        return saveProject();
    }
    return answer == QMessageBox::Discard;
}

void MainWindow::newProject() {
    if (runner_->isRunning() || !maybeSave()) {
        return;
    }
    model_->clear();
    recoveredChanges_ = false;
    clearTraining();
    clearFaces();
    setCurrentFile({});
    view_->fitToView();
    statusBar()->showMessage(tr("New project"), 4000);
}

bool MainWindow::openProject(const QString& path) {
    if (runner_->isRunning()) {
        reportError(tr("Cannot Open Project"), tr("Stop the running pipeline first."));
        return false;
    }
    try {
        model_->loadFile(path.toStdString());
    } catch (const std::exception& error) {
        // fm::Error already names the file and the field; anything else gets the file.
        const QString what = QString::fromUtf8(error.what());
        reportError(tr("Cannot Open Project"),
                    dynamic_cast<const Error*>(&error) ? what : path + ": " + what);
        return false;
    }
    recoveredChanges_ = false;
    model_->undoStack()->setClean();
    clearTraining();
    clearFaces();
    setCurrentFile(path);
    if (interactive_) {
        addRecentFile(path);
    }
    QTimer::singleShot(0, this, &MainWindow::fitToView);
    statusBar()->showMessage(tr("Opened %1").arg(QDir::toNativeSeparators(path)), 5000);
    return true;
}

bool MainWindow::saveProject() {
    if (currentFile_.isEmpty()) {
        if (!interactive_) {
            return false;
        }
        const QString folder = QSettings().value(lastFolderKey, QDir::homePath()).toString();
        const QString path = QFileDialog::getSaveFileName(
            this, tr("Save Project"), folder + "/untitled.fmproj", tr(projectFilter));
        return !path.isEmpty() && saveProjectAs(path);
    }
    return saveProjectAs(currentFile_);
}

bool MainWindow::saveProjectAs(const QString& requested) {
    QString path = requested;
    if (QFileInfo(path).suffix().isEmpty()) {
        path += QStringLiteral(".fmproj");
    }
    try {
        pipeline::saveProject(std::filesystem::path(path.toStdString()), *graph_);
    } catch (const std::exception& error) {
        reportError(tr("Cannot Save Project"), QString::fromUtf8(error.what()));
        return false;
    }
    model_->undoStack()->setClean();
    recoveredChanges_ = false;
    setCurrentFile(path);
    if (interactive_) {
        addRecentFile(path);
    }
    autosave();  // nothing unsaved any more: drops the recovery file
    statusBar()->showMessage(tr("Saved %1").arg(QDir::toNativeSeparators(path)), 5000);
    return true;
}

void MainWindow::setAutosaveInterval(int seconds) {
    autosaveTimer_->stop();
    if (seconds > 0) {
        autosaveTimer_->start(seconds * 1000);
    }
}

QString MainWindow::recoveryFile() const {
    return recoveryDirectory() +
           QStringLiteral("/recovery-%1.fmproj").arg(QCoreApplication::applicationPid());
}

void MainWindow::autosave() {
    const QString path = recoveryFile();
    if (!isModified()) {
        QFile::remove(path);
        return;
    }
    const nlohmann::json annotations = {
        {"recoveryOf", currentFile_.toStdString()},
        {"savedAt", QDateTime::currentDateTime().toString(Qt::ISODate).toStdString()}};
    try {
        QDir().mkpath(recoveryDirectory());
        pipeline::saveProject(std::filesystem::path(path.toStdString()), *graph_, annotations);
    } catch (const std::exception& error) {
        // Autosave runs from a timer: tell the log, never interrupt with a dialog.
        log_->appendPlainText(tr("Autosave failed: %1").arg(QString::fromUtf8(error.what())));
    }
}

QStringList MainWindow::orphanedRecoveryFiles() {
    QStringList orphans;
    const QDir folder(recoveryDirectory());
    for (const QFileInfo& info :
         folder.entryInfoList({QStringLiteral("recovery-*.fmproj")}, QDir::Files, QDir::Time)) {
        bool ok = false;
        const qint64 pid = info.completeBaseName().mid(9).toLongLong(&ok);
        if (ok && pid != QCoreApplication::applicationPid() && !processAlive(pid)) {
            orphans << info.absoluteFilePath();
        }
    }
    return orphans;
}

bool MainWindow::offerRecovery() {
    if (!interactive_) {
        return false;
    }
    for (const QString& path : orphanedRecoveryFiles()) {
        QString original;
        QString savedAt;
        try {
            // Read into a scratch graph: a recovery file that does not load is not offered.
            pipeline::Graph scratch(graph_->registry());
            const nlohmann::json annotations =
                pipeline::loadProject(std::filesystem::path(path.toStdString()), scratch);
            original = QString::fromStdString(annotations.value("recoveryOf", ""));
            savedAt = QString::fromStdString(annotations.value("savedAt", ""));
        } catch (const std::exception& error) {
            log_->appendPlainText(tr("Ignoring an unreadable recovery file: %1")
                                      .arg(QString::fromUtf8(error.what())));
            QFile::remove(path);
            continue;
        }
        QMessageBox box(QMessageBox::Question, tr("Recover Unsaved Changes"),
                        tr("FaceMap Studio did not close properly. Unsaved changes to \"%1\" "
                           "were saved automatically at %2.\n\nRecover them?")
                            .arg(displayName(original),
                                 QDateTime::fromString(savedAt, Qt::ISODate)
                                     .toString(QLocale().dateTimeFormat(QLocale::ShortFormat))),
                        QMessageBox::NoButton, this);
        QPushButton* recover = box.addButton(tr("&Recover"), QMessageBox::AcceptRole);
        QPushButton* discard = box.addButton(tr("&Discard"), QMessageBox::DestructiveRole);
        box.addButton(tr("&Later"), QMessageBox::RejectRole);
        box.setDefaultButton(recover);
        box.exec();
        if (box.clickedButton() == recover) {
            return recoverFrom(path);
        }
        if (box.clickedButton() == discard) {
            QFile::remove(path);
        }
    }
    return false;
}

bool MainWindow::recoverFrom(const QString& recoveryPath) {
    QString original;
    try {
        const nlohmann::json annotations = model_->loadFile(recoveryPath.toStdString());
        original = QString::fromStdString(annotations.value("recoveryOf", ""));
    } catch (const std::exception& error) {
        reportError(tr("Cannot Recover"), QString::fromUtf8(error.what()));
        return false;
    }
    recoveredChanges_ = true;
    clearTraining();
    clearFaces();
    setCurrentFile(original);
    QFile::remove(recoveryPath);
    autosave();  // this process's own recovery file takes over
    QTimer::singleShot(0, this, &MainWindow::fitToView);
    statusBar()->showMessage(tr("Recovered unsaved changes to %1").arg(displayName(original)),
                             8000);
    return true;
}

QString MainWindow::outputDirectory() const {
    // Next to the project, where a user looks for it; but a shipped example lives among the
    // resources (the source tree, or a read-only /usr/share when installed), which a run must
    // not write into: its output goes under the application's data folder instead.
    const QString appData =
        QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + "/output";
    if (currentFile_.isEmpty()) {
        return appData + "/untitled";
    }
    const QFileInfo project(currentFile_);
    const QString name = project.completeBaseName() + "-output";
    const QString folder = QFileInfo(project.absolutePath()).canonicalFilePath();
    const QString resources =
        QFileInfo(QString::fromStdString(resources_.string())).canonicalFilePath();
    const bool shipped = !resources_.empty() && !resources.isEmpty() &&
                         (folder == resources || folder.startsWith(resources + "/"));
    if (!folder.isEmpty() && !shipped && writableFolder(folder)) {
        return folder + "/" + name;
    }
    return appData + "/" + name;
}

void MainWindow::runPipeline() {
    startRun({});
}

void MainWindow::runTo(int node) {
    startRun({node});
}

void MainWindow::startRun(const std::vector<pipeline::NodeId>& targets) {
    if (runner_->isRunning()) {
        return;
    }
    if (graph_->nodeIds().empty()) {
        statusBar()->showMessage(tr("Nothing to run: add nodes from the palette"), 5000);
        emit runFinished(false);
        return;
    }
    // A training node about to run again starts a fresh plot; a cached one keeps its curves.
    for (int id : graph_->nodeIds()) {
        for (const auto& port : graph_->kindOf(id).outputs) {
            if (port.type == pipeline::PortType::Parameters &&
                runner_->evaluator().status(id).state != NodeState::UpToDate) {
                clearTraining();
            }
        }
    }
    failedNodes_ = 0;
    if (!runner_->start(targets, outputDirectory())) {
        emit runFinished(false);
        return;
    }
    runState_->setText(tr("Running"));
    const QString output = QDir::toNativeSeparators(outputDirectory());
    statusBar()->showMessage(tr("Running the pipeline; output in %1").arg(output));
    log_->appendPlainText(tr("Run started; output in %1").arg(output));
    updateRunActions();
}

void MainWindow::cancelRun() {
    if (runner_->isRunning()) {
        runner_->cancel();
        statusBar()->showMessage(tr("Cancelling..."));
    }
}

void MainWindow::onRunFinished(bool ok) {
    updateRunActions();
    QString message;
    if (ok) {
        message =
            tr("Pipeline finished; output in %1").arg(QDir::toNativeSeparators(outputDirectory()));
    } else if (failedNodes_ > 0) {
        message = tr("Pipeline stopped: %n node(s) failed", nullptr, failedNodes_);
    } else {
        message = tr("Pipeline cancelled or incomplete");
    }
    runState_->setText(ok ? tr("Up to date") : tr("Stopped"));
    statusBar()->showMessage(message, 10000);
    log_->appendPlainText(message);
    showFaces();
    emit runFinished(ok);
}

void MainWindow::showFaces() {
    // The first face-loading node (by id) is the source, the second the target, each in its
    // slot once it has run; a Robot face node's recording counts as loaded (its sliders move
    // the measured face).
    std::vector<std::optional<pipeline::PortValue>> faces;
    for (int id : graph_->nodeIds()) {
        const std::string& kind = graph_->node(id)->kind;
        if (kind != pipeline::loadFaceKindId && kind != pipeline::robotFaceKindId) {
            continue;
        }
        const auto& outputs = graph_->kindOf(id).outputs;
        for (int port = 0; port < std::ssize(outputs); ++port) {
            if (outputs[static_cast<std::size_t>(port)].type != pipeline::PortType::Face) {
                continue;
            }
            faces.push_back(runner_->evaluator().output(id, port));
        }
    }
    std::vector<FaceParametersPanel::Face> sliderFaces;
    sliderViewports_.clear();
    const auto show = [this, &sliderFaces](int slot, FaceViewport* viewport, QLabel* caption,
                                           const QString& role, const pipeline::PortValue& face) {
        try {
            const FaceModel& model = pipeline::faceModelOf(face);
            const QString name =
                QString::fromStdString(model.title.empty() ? model.name : model.title);
            if (shownFaces_[slot] == face.data) {
                sliderFaces.push_back({role + ": " + name, face.data, &model});
                sliderViewports_.push_back(viewport);
                return;  // the same face: keep the view and what the sliders did to it
            }
            const RegionSet* regions = pipeline::faceRegionsOf(face);
            viewport->setMesh(model.neutral);
            if (regions != nullptr) {
                viewport->setRegionColours(*regions);
            }
            viewport->setFraming(headFraming(model.neutral, regions));
            shownFaces_[slot] = face.data;
            caption->setText(
                QStringLiteral("%1: %2 (%3 vertices)").arg(role, name).arg(model.vertexCount()));
            sliderFaces.push_back({role + ": " + name, face.data, &model});
            sliderViewports_.push_back(viewport);
        } catch (const std::exception& error) {
            caption->setText(role + ": " + QString::fromUtf8(error.what()));
        }
    };
    if (!faces.empty() && faces[0]) {
        show(0, sourceViewport_, sourceCaption_, tr("Source"), *faces[0]);
    }
    if (faces.size() > 1 && faces[1]) {
        show(1, targetViewport_, targetCaption_, tr("Target"), *faces[1]);
    }
    parametersPanel_->setFaces(std::move(sliderFaces));
}

bool MainWindow::eventFilter(QObject* watched, QEvent* event) {
    if (event->type() == QEvent::MouseButtonPress || event->type() == QEvent::FocusIn) {
        for (int face = 0; face < std::ssize(sliderViewports_); ++face) {
            if (watched == sliderViewports_[static_cast<std::size_t>(face)]) {
                parametersPanel_->setCurrentFace(face);
            }
        }
    }
    return QMainWindow::eventFilter(watched, event);
}

void MainWindow::clearFaces() {
    // A new project: its faces appear when it runs; until then none of the old ones.
    for (auto& shown : shownFaces_) {
        shown.reset();
    }
    sliderViewports_.clear();
    parametersPanel_->setFaces({});
    for (FaceViewport* viewport : {sourceViewport_, targetViewport_}) {
        viewport->setMesh(Positions(0, 3), {});
    }
    sourceCaption_->setText(tr("Source: shown after a run"));
    targetCaption_->setText(tr("Target: shown after a run"));
}

QStringList MainWindow::trainingSeries() const {
    QStringList names;
    for (int i = 0; i < seriesBox_->count(); ++i) {
        names << seriesBox_->itemText(i);
    }
    return names;
}

void MainWindow::showTrainingSeries(const QString& series) {
    const auto found = training_.find(series);
    if (found == training_.end()) {
        return;
    }
    shownSeries_ = series;
    seriesBox_->setCurrentText(series);
    fitnessPlot_->clear();
    for (const TrainingIteration& record : found->second) {
        fitnessPlot_->appendIteration(record.iteration, record.swarmBest, record.median);
    }
}

void MainWindow::clearTraining() {
    training_.clear();
    shownSeries_.clear();
    followLiveSeries_ = true;
    seriesBox_->clear();
    fitnessPlot_->clear();
}

void MainWindow::onNodeEvent(int node, const QString& topic, const nlohmann::json& data) {
    if (topic != QLatin1String("training") || !data.is_object()) {
        return;
    }
    try {
        TrainingIteration record;
        record.iteration = data.at("iteration").get<int>();
        for (const auto& value : data.at("swarmBest")) {
            record.swarmBest.append(value.get<double>());
        }
        record.median = data.at("median").get<double>();
        // Several training nodes: their series are told apart by the node's name.
        QString series = QString::fromStdString(data.value("region", std::string("training")));
        int trainingNodes = 0;
        for (int id : graph_->nodeIds()) {
            for (const auto& port : graph_->kindOf(id).outputs) {
                trainingNodes += port.type == pipeline::PortType::Parameters ? 1 : 0;
            }
        }
        if (const pipeline::Node* n = graph_->node(node); n != nullptr && trainingNodes > 1) {
            series = QString::fromStdString(n->title) + ": " + series;
        }
        auto& records = training_[series];
        records.push_back(record);
        if (seriesBox_->findText(series) < 0) {
            seriesBox_->addItem(series);
        }
        if (followLiveSeries_ && shownSeries_ != series) {
            showTrainingSeries(series);  // a new region began: its (one-point) curve
        } else if (shownSeries_ == series) {
            fitnessPlot_->appendIteration(record.iteration, record.swarmBest, record.median);
        }
    } catch (const std::exception& error) {
        log_->appendPlainText(tr("Unreadable training data: %1").arg(error.what()));
    }
}

void MainWindow::updateRunActions() {
    const bool running = runner_->isRunning();
    const bool paused = runner_->isPaused();
    run_->setEnabled(!running);
    runSelected_->setEnabled(!running);
    cancel_->setEnabled(running);
    pause_->setEnabled(running);
    pause_->setText(paused ? tr("&Resume") : tr("&Pause"));
    pauseButton_->setEnabled(running && !paused);
    resumeButton_->setEnabled(running && paused);
    stopButton_->setEnabled(running);
    new_->setEnabled(!running);
    open_->setEnabled(!running);
}

void MainWindow::fitToView() {
    view_->fitToView();
}

QString MainWindow::provenanceHtml() const {
    QString html;
    const QDir faces(QString::fromStdString((resources_ / "faces").string()));
    for (const QString& name : faces.entryList(QDir::Dirs | QDir::NoDotAndDotDot, QDir::Name)) {
        const QDir folder(faces.filePath(name));
        for (const QString& notice :
             folder.entryList({QStringLiteral("NOTICE*")}, QDir::Files, QDir::Name)) {
            QFile file(folder.filePath(notice));
            if (file.open(QIODevice::ReadOnly | QIODevice::Text)) {
                html += QStringLiteral("<h4>%1</h4><pre style='white-space: pre-wrap'>%2</pre>")
                            .arg(name.toHtmlEscaped(),
                                 QString::fromUtf8(file.readAll()).toHtmlEscaped());
            }
        }
    }
    return html.isEmpty() ? tr("<p><i>No face NOTICE files were found in %1.</i></p>")
                                .arg(faces.absolutePath().toHtmlEscaped())
                          : html;
}

void MainWindow::showAbout() {
    QDialog dialog(this);
    dialog.setWindowTitle(tr("About FaceMap Studio"));
    auto* text = new QTextBrowser(&dialog);
    text->setOpenExternalLinks(true);
    text->setHtml(tr("<h2>FaceMap Studio %1</h2>"
                     "<p>Facial expression cloning with fuzzy membership functions: lay out "
                     "the cloning pipeline as nodes, run it, watch the training and review the "
                     "mappings.</p><p>Built with Qt %2.</p><h3>The faces and where they come "
                     "from</h3>")
                      .arg(QApplication::applicationVersion(), QString::fromLatin1(qVersion())) +
                  provenanceHtml());
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, &dialog);
    connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
    auto* layout = new QVBoxLayout(&dialog);
    layout->addWidget(text);
    layout->addWidget(buttons);
    dialog.resize(640, 560);
    dialog.exec();
}

void MainWindow::closeEvent(QCloseEvent* event) {
    if (runner_->isRunning()) {
        if (interactive_ &&
            QMessageBox::question(this, tr("Pipeline Running"),
                                  tr("The pipeline is still running. Stop it and quit?")) !=
                QMessageBox::Yes) {
            event->ignore();
            return;
        }
        runner_->cancel();
        runner_->waitForFinished();
    }
    if (!maybeSave()) {
        event->ignore();
        return;
    }
    writeSettings();
    QFile::remove(recoveryFile());
    event->accept();
}

}  // namespace fm::ui
