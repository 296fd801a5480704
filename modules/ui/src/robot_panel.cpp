#include "facemap/ui/robot_panel.hpp"

#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QProgressBar>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>
#include <utility>

#include "facemap/core/error.hpp"
#include "facemap/core/expression.hpp"
#include "facemap/core/face_model.hpp"
#include "facemap/core/progress.hpp"
#include "facemap/pipeline/mapping_values.hpp"
#include "facemap/pipeline/node_kinds.hpp"
#include "facemap/plugin/plugin_manager.hpp"
#include "facemap/retarget/clip.hpp"
#include "facemap/robot/playback.hpp"
#include "facemap/robot/safe_robot.hpp"
#include "facemap/ui/face_parameters_panel.hpp"
#include "facemap/ui/main_window.hpp"
#include "facemap/ui/node_editor_model.hpp"
#include "facemap/ui/pipeline_runner.hpp"
#include "facemap/ui/properties_panel.hpp"

namespace fm::ui {

// The connection: made, used and dropped only by jobs on the worker thread.
struct RobotPanel::Live {
    std::unique_ptr<robot::RobotDriver> driver;
    std::unique_ptr<robot::SafeRobot> safe;
    void drop() {
        if (safe) {
            try {
                safe->disconnect();
            } catch (const std::exception&) {
                // Dropping a connection that already failed: nothing more to tell.
            }
        }
        safe.reset();
        driver.reset();
    }
};

// One thread that runs queued jobs in order, for the panel's whole life.
class RobotPanel::Worker {
  public:
    Worker() : thread_([this] { loop(); }) {}
    ~Worker() {
        {
            const std::lock_guard lock(mutex_);
            quit_ = true;
        }
        wake_.notify_all();
        thread_.join();
    }
    Worker(const Worker&) = delete;
    Worker& operator=(const Worker&) = delete;

    void post(std::function<void()> job) {
        {
            const std::lock_guard lock(mutex_);
            jobs_.push_back(std::move(job));
        }
        wake_.notify_all();
    }

  private:
    void loop() {
        while (true) {
            std::function<void()> job;
            {
                std::unique_lock lock(mutex_);
                wake_.wait(lock, [this] { return quit_ || !jobs_.empty(); });
                if (jobs_.empty()) {
                    return;  // quit once every queued job (the last one lets go of the robot) ran
                }
                job = std::move(jobs_.front());
                jobs_.pop_front();
            }
            job();
        }
    }

    std::mutex mutex_;
    std::condition_variable wake_;
    std::deque<std::function<void()>> jobs_;
    bool quit_ = false;
    std::thread thread_;  // last: starts after the members it uses exist
};

namespace {

QString valueText(double value) {
    return std::isfinite(value) ? QString::number(value, 'f', 2) : QStringLiteral("\u2013");
}

// Runs `onExit` when the scope ends, however it ends.
template <typename F>
class ScopeExit {
  public:
    explicit ScopeExit(F f) : f_(std::move(f)) {}
    ~ScopeExit() { f_(); }
    ScopeExit(const ScopeExit&) = delete;
    ScopeExit& operator=(const ScopeExit&) = delete;

  private:
    F f_;
};

}  // namespace

RobotPanel::RobotPanel(MainWindow& window, std::shared_ptr<const PluginManager> plugins,
                       QWidget* parent)
    : QWidget(parent),
      window_(window),
      plugins_(std::move(plugins)),
      worker_(std::make_unique<Worker>()),
      live_(std::make_shared<Live>()) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);

    auto* top = new QHBoxLayout;
    driverLabel_ = new QLabel(this);
    driverLabel_->setObjectName(QStringLiteral("robotDriver"));
    connect_ = new QPushButton(tr("Connect"), this);
    connect_->setObjectName(QStringLiteral("robotConnect"));
    connect_->setToolTip(tr("Connect to the Robot face node's driver with its settings"));
    record_ = new QPushButton(tr("Record"), this);
    record_->setObjectName(QStringLiteral("robotRecord"));
    record_->setToolTip(
        tr("Run the Robot face node: measure every single-actuator pose; the "
           "pipeline continues from this recording"));
    cancel_ = new QPushButton(tr("Cancel"), this);
    cancel_->setObjectName(QStringLiteral("robotCancel"));
    progress_ = new QProgressBar(this);
    progress_->setRange(0, 1000);
    progress_->setTextVisible(false);
    progress_->setMaximumWidth(120);
    top->addWidget(driverLabel_, 1);
    top->addWidget(connect_);
    top->addWidget(record_);
    top->addWidget(progress_);
    top->addWidget(cancel_);
    layout->addLayout(top);

    status_ = new QLabel(this);
    status_->setObjectName(QStringLiteral("robotStatus"));
    status_->setWordWrap(true);
    status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(status_);

    auto* body = new QHBoxLayout;
    auto* left = new QVBoxLayout;
    list_ = new QListWidget(this);
    list_->setObjectName(QStringLiteral("robotExpressions"));
    list_->setSelectionMode(QAbstractItemView::ExtendedSelection);
    // Long rows must not squeeze the actuator table: they scroll, their tooltip has them all.
    list_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Expanding);
    list_->setMinimumWidth(140);
    list_->setToolTip(
        tr("Mapped expressions from the run's lookup table; select several to "
           "play them in order"));
    left->addWidget(list_, 1);
    auto* controls = new QHBoxLayout;
    play_ = new QPushButton(tr("Play"), this);
    play_->setObjectName(QStringLiteral("robotPlay"));
    play_->setToolTip(tr("Play the selected rows top to bottom, within the limits and speeds"));
    stop_ = new QPushButton(tr("Stop"), this);
    stop_->setObjectName(QStringLiteral("robotStop"));
    stop_->setToolTip(tr("Stop and take the face back to neutral"));
    hold_ = new QDoubleSpinBox(this);
    hold_->setRange(0.0, 60.0);
    hold_->setSingleStep(0.25);
    hold_->setValue(0.5);
    hold_->setSuffix(tr(" s hold"));
    clip_ = new QPushButton(tr("Play Clip\u2026"), this);
    clip_->setObjectName(QStringLiteral("robotClip"));
    clip_->setToolTip(
        tr("Retarget a clip of the source face (CSV or glTF) through the lookup "
           "table and play it on the robot at the clip's times"));
    controls->addWidget(play_);
    controls->addWidget(clip_);
    controls->addWidget(stop_);
    controls->addWidget(hold_);
    controls->addStretch();
    body->addLayout(left, 2);

    table_ = new QTableWidget(0, 4, this);
    table_->setObjectName(QStringLiteral("robotActuators"));
    table_->setHorizontalHeaderLabels(
        {tr("Actuator"), tr("Limits"), tr("Commanded"), tr("Measured")});
    table_->verticalHeader()->hide();
    table_->verticalHeader()->setDefaultSectionSize(fontMetrics().height() + 6);
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    table_->horizontalHeader()->setStretchLastSection(true);
    body->addWidget(table_, 5);
    layout->addLayout(body, 1);
    layout->addLayout(controls);

    connect(connect_, &QPushButton::clicked, this, [this] {
        if (connected_) {
            disconnectRobot();
        } else {
            connectRobot();
        }
    });
    connect(record_, &QPushButton::clicked, this, &RobotPanel::record);
    connect(cancel_, &QPushButton::clicked, this, &RobotPanel::cancelRecording);
    connect(play_, &QPushButton::clicked, this, &RobotPanel::playSelected);
    connect(stop_, &QPushButton::clicked, this, &RobotPanel::stop);
    connect(clip_, &QPushButton::clicked, this, &RobotPanel::chooseClip);

    PipelineRunner* runner = window_.runner();
    connect(runner, &PipelineRunner::nodeStatusChanged, this,
            [this](int node, const pipeline::NodeStatus& status) {
                if (node != robotNode()) {
                    return;
                }
                if (status.state == pipeline::NodeState::Running) {
                    progress_->setValue(static_cast<int>(std::lround(status.progress * 1000)));
                    if (recording_ && !status.message.empty()) {
                        setStatus(tr("Recording: %1").arg(QString::fromStdString(status.message)),
                                  false);
                    }
                } else if (status.state == pipeline::NodeState::Failed && recording_) {
                    setStatus(
                        tr("Recording failed: %1").arg(QString::fromStdString(status.message)),
                        true);
                }
            });
    connect(runner, &PipelineRunner::finished, this, &RobotPanel::onRunFinished);
    connect(&window_, &MainWindow::runFinished, this, [this] { refreshExpressions(); });
    setStatus(tr("Not connected. Connect to play expressions; Record measures the robot's "
                 "expressions through the Robot face node."),
              false);
    updateButtons();
}

RobotPanel::~RobotPanel() {
    stopRequested_ = true;  // a playing job stops at its next tick
    worker_->post([live = live_] { live->drop(); });
    worker_.reset();  // joins: no job outlives the panel
}

int RobotPanel::robotNode() const {
    for (int id : window_.graph().nodeIds()) {
        if (window_.graph().node(id)->kind == pipeline::robotFaceKindId) {
            return id;
        }
    }
    return 0;
}

QString RobotPanel::statusText() const {
    return status_->text();
}

void RobotPanel::setStatus(const QString& text, bool error) {
    status_->setText(text);
    status_->setStyleSheet(error ? QStringLiteral("color: #c62828;") : QString());
}

void RobotPanel::updateButtons() {
    const int node = robotNode();
    QString driver = tr("No Robot face node in this project");
    if (node != 0) {
        const auto& settings = window_.graph().node(node)->settings;
        driver = tr("Driver: %1").arg(QString::fromStdString(settings.value("driver", "")));
    }
    driverLabel_->setText(driver);
    const bool running = window_.runner()->isRunning();
    connect_->setText(connected_ ? tr("Disconnect") : tr("Connect"));
    connect_->setEnabled(node != 0 && !recording_ && (!busy_ || connected_));
    record_->setEnabled(node != 0 && !running && !busy_);
    cancel_->setEnabled(recording_);
    progress_->setVisible(recording_);
    play_->setEnabled(connected_ && !busy_ && !rows_.empty());
    clip_->setEnabled(connected_ && !busy_ && mappingTable_ != nullptr);
    stop_->setEnabled(connected_);
}

void RobotPanel::runJob(const QString& what, std::function<void(Live&)> job, bool needsConnection) {
    busy_ = true;
    updateButtons();
    emit busyChanged(true);
    worker_->post([this, what, job = std::move(job), needsConnection, live = live_] {
        QString failure;
        bool cancelled = false;
        try {
            if (needsConnection && !live->safe) {
                throw Error("the robot is not connected");
            }
            job(*live);
        } catch (const Cancelled&) {
            cancelled = true;
        } catch (const std::exception& error) {
            failure = QString::fromUtf8(error.what());
        }
        QMetaObject::invokeMethod(
            this,
            [this, what, failure, cancelled] {
                busy_ = false;
                if (cancelled) {
                    setStatus(tr("%1: stopped").arg(what), false);
                } else if (!failure.isEmpty()) {
                    setStatus(tr("%1 failed: %2").arg(what, failure), true);
                    window_.appendLog(tr("Robot: %1 failed: %2").arg(what, failure));
                }
                updateButtons();
                emit busyChanged(false);
                emit jobFinished(failure.isEmpty() && !cancelled);
            },
            Qt::QueuedConnection);
    });
}

void RobotPanel::showValues(const Eigen::VectorXd& commanded, const Eigen::VectorXd& measured) {
    table_->setRowCount(static_cast<int>(actuators_.size()));
    for (std::size_t i = 0; i < actuators_.size(); ++i) {
        const robot::Actuator& a = actuators_[i];
        const auto k = static_cast<Eigen::Index>(i);
        const int row = static_cast<int>(i);
        const QString cells[4] = {
            QString::fromStdString(a.name),
            QStringLiteral("%1 \u2026 %2 %3")
                .arg(QString::number(a.minimum, 'g', 4), QString::number(a.maximum, 'g', 4),
                     QString::fromStdString(a.unit)),
            k < commanded.size() ? valueText(commanded[k]) : QStringLiteral("\u2013"),
            k < measured.size() ? valueText(measured[k]) : QStringLiteral("\u2013")};
        for (int column = 0; column < 4; ++column) {
            QTableWidgetItem* item = table_->item(row, column);
            if (item == nullptr) {
                item = new QTableWidgetItem;
                if (column >= 2) {
                    item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
                }
                table_->setItem(row, column, item);
            }
            item->setText(cells[column]);
        }
    }
}

void RobotPanel::connectRobot() {
    const int node = robotNode();
    if (node == 0) {
        setStatus(tr("This project has no Robot face node: add one from the Nodes palette."), true);
        return;
    }
    const auto& settings = window_.graph().node(node)->settings;
    const std::string id = settings.value("driver", "");
    const RobotDriverPlugin* plugin = plugins_ ? plugins_->robotDriverPlugin(id) : nullptr;
    if (plugin == nullptr) {
        QString known;
        if (plugins_) {
            for (const PluginInfo& info : plugins_->robotDrivers()) {
                known += (known.isEmpty() ? "" : ", ") + QString::fromStdString(info.id);
            }
        }
        setStatus(tr("No robot-driver plugin '%1' is loaded (loaded: %2). Choose a driver in "
                     "the Robot face node's properties.")
                      .arg(QString::fromStdString(id), known.isEmpty() ? tr("none") : known),
                  true);
        return;
    }
    nlohmann::json config;
    try {
        const std::string text = settings.value("config", "{}");
        config = text.empty() ? nlohmann::json::object() : nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& error) {
        setStatus(tr("The driver config is not JSON: %1").arg(QString::fromUtf8(error.what())),
                  true);
        return;
    }
    setStatus(tr("Connecting to %1\u2026").arg(QString::fromStdString(id)), false);
    const QString name = QString::fromStdString(id);
    runJob(
        tr("Connect"),
        [this, plugin, config, name](Live& live) {
            live.drop();
            try {
                live.driver = plugin->create(config);
                live.safe = std::make_unique<robot::SafeRobot>(*live.driver);
                live.safe->log = [this](const std::string& line) {
                    const QString text = QString::fromStdString(line);
                    QMetaObject::invokeMethod(
                        this, [this, text] { window_.appendLog(tr("Robot: %1").arg(text)); },
                        Qt::QueuedConnection);
                };
                live.safe->connect();
            } catch (...) {
                live.drop();
                throw;
            }
            const std::vector<robot::Actuator> actuators = live.safe->actuators();
            const Eigen::VectorXd target = live.safe->lastTarget();
            const Eigen::VectorXd positions = live.safe->positions();
            QMetaObject::invokeMethod(
                this,
                [this, actuators, target, positions, name] {
                    actuators_ = actuators;
                    connected_ = true;
                    measured_ = positions;
                    showValues(target, positions);
                    // A note from before (the recording that just ended) stays in view.
                    const QString note = std::exchange(noteAfterConnect_, QString());
                    setStatus(
                        tr("Connected to %1: %2 actuators, ready").arg(name).arg(actuators.size()) +
                            (note.isEmpty() ? QString() : QStringLiteral(". ") + note),
                        false);
                    emit connectedChanged(true);
                    updateButtons();
                },
                Qt::QueuedConnection);
        },
        false);
}

void RobotPanel::disconnectRobot() {
    stopRequested_ = true;
    connected_ = false;
    updateButtons();
    runJob(
        tr("Disconnect"),
        [this](Live& live) {
            live.drop();
            QMetaObject::invokeMethod(
                this,
                [this] {
                    setStatus(tr("Disconnected"), false);
                    emit connectedChanged(false);
                },
                Qt::QueuedConnection);
        },
        false);
}

void RobotPanel::record() {
    const int node = robotNode();
    if (node == 0 || window_.runner()->isRunning() || recording_) {
        return;
    }
    recording_ = true;
    progress_->setValue(0);
    setStatus(tr("Recording through the Robot face node\u2026"), false);
    updateButtons();
    // The node opens the device itself: the panel lets go of it first, then the run starts.
    reconnectAfterRecording_ = connected_;
    if (!connected_) {
        startRecordingRun();
        return;
    }
    auto once = std::make_shared<QMetaObject::Connection>();
    *once = connect(this, &RobotPanel::connectedChanged, this, [this, once](bool on) {
        if (!on) {
            QObject::disconnect(*once);
            startRecordingRun();
        }
    });
    disconnectRobot();
}

void RobotPanel::startRecordingRun() {
    window_.runTo(robotNode());
    if (!window_.runner()->isRunning()) {
        recording_ = false;  // the run did not start (the window said why)
        updateButtons();
    }
}

void RobotPanel::cancelRecording() {
    if (recording_) {
        window_.cancelRun();
    }
}

void RobotPanel::onRunFinished(bool ok) {
    if (!recording_) {
        updateButtons();
        return;
    }
    recording_ = false;
    const int node = robotNode();
    const pipeline::Evaluator& evaluator = window_.runner()->evaluator();
    if (ok && node != 0 && evaluator.status(node).state == pipeline::NodeState::UpToDate) {
        const auto face = evaluator.output(node, 0);
        const auto expressions = evaluator.output(node, 1);
        if (face && expressions) {
            const FaceModel& model = pipeline::faceModelOf(*face);
            const QString recorded = tr("Recorded %1 measured expressions of %2 (%3 markers); "
                                        "the pipeline continues from this recording")
                                         .arg(expressions->as<ExpressionSet>().size())
                                         .arg(QString::fromStdString(model.name))
                                         .arg(model.vertexCount());
            setStatus(recorded, false);
            window_.appendLog(tr("Robot: %1").arg(recorded));
            noteAfterConnect_ = reconnectAfterRecording_ ? recorded : QString();
        }
    } else if (evaluator.status(node).state != pipeline::NodeState::Failed) {
        setStatus(tr("Recording cancelled"), false);
    }
    updateButtons();
    if (reconnectAfterRecording_) {
        reconnectAfterRecording_ = false;
        connectRobot();
    }
}

void RobotPanel::setExpressions(std::vector<RobotExpression> rows) {
    if (rows.empty()) {
        mappingTable_.reset();  // no rows, no table to retarget clips with
    }
    rows_ = std::move(rows);
    list_->clear();
    for (const RobotExpression& row : rows_) {
        QStringList values;
        for (const auto& [name, value] : row.values) {
            values << QStringLiteral("%1=%2").arg(QString::fromStdString(name), valueText(value));
        }
        auto* item = new QListWidgetItem(
            QStringLiteral("%1 \u2192 %2")
                .arg(QString::fromStdString(row.label),
                     values.isEmpty() ? tr("neutral (not mapped)") : values.join(", ")),
            list_);
        item->setToolTip(item->text());
    }
    updateButtons();
}

void RobotPanel::refreshExpressions() {
    // The reviewed table when there is one, else the mapped one.
    const pipeline::Evaluator& evaluator = window_.runner()->evaluator();
    const fec::MappingTable* table = nullptr;
    for (const pipeline::PortType wanted :
         {pipeline::PortType::Review, pipeline::PortType::Mapping}) {
        for (int id : window_.graph().nodeIds()) {
            const auto& outputs = window_.graph().kindOf(id).outputs;
            for (int port = 0; port < static_cast<int>(outputs.size()) && table == nullptr;
                 ++port) {
                if (outputs[static_cast<std::size_t>(port)].type != wanted) {
                    continue;
                }
                if (const auto value = evaluator.output(id, port)) {
                    table = &value->as<pipeline::MappingResult>().table;
                }
            }
        }
        if (table != nullptr) {
            break;
        }
    }
    // Without a table (a setting changed since the run) the last table's rows stay playable.
    if (table != nullptr) {
        mappingTable_ = std::make_shared<const fec::MappingTable>(*table);
        // The faces' ranges, for clips: the first face node is the source, the second the target.
        std::vector<std::vector<retarget::ParameterRange>> ranges;
        for (int id : window_.graph().nodeIds()) {
            const std::string& kind = window_.graph().node(id)->kind;
            if (kind == pipeline::loadFaceKindId || kind == pipeline::robotFaceKindId) {
                const auto face = evaluator.output(id, 0);
                ranges.push_back(face ? retarget::rangesOf(pipeline::faceModelOf(*face))
                                      : std::vector<retarget::ParameterRange>{});
            }
        }
        sourceRanges_ = ranges.size() > 0 ? ranges[0] : std::vector<retarget::ParameterRange>{};
        targetRanges_ = ranges.size() > 1 ? ranges[1] : std::vector<retarget::ParameterRange>{};
        std::vector<RobotExpression> rows;
        for (const fec::CombinedMapping& entry : table->combined) {
            rows.push_back({entry.source.label, entry.target});
        }
        setExpressions(std::move(rows));
    }
    updateButtons();
}

void RobotPanel::playSelected() {
    std::vector<int> rows;
    for (int row = 0; row < list_->count(); ++row) {
        if (list_->item(row)->isSelected()) {
            rows.push_back(row);
        }
    }
    if (rows.empty()) {
        setStatus(tr("Select one or more expressions to play"), true);
        return;
    }
    play(rows);
}

void RobotPanel::play(const std::vector<int>& rows) {
    if (!connected_) {
        setStatus(tr("Connect to the robot first"), true);
        return;
    }
    std::vector<RobotExpression> steps;
    for (int row : rows) {
        if (row >= 0 && row < static_cast<int>(rows_.size())) {
            steps.push_back(rows_[static_cast<std::size_t>(row)]);
        }
    }
    const double hold = hold_->value();
    stopRequested_ = false;
    runJob(
        tr("Playback"),
        [this, steps, hold](Live& live) {
            robot::SafeRobot& safe = *live.safe;
            std::vector<SentTarget> sent;
            auto lastShown = std::chrono::steady_clock::now();
            const auto post = [this](const Eigen::VectorXd& commanded,
                                     const Eigen::VectorXd& measured) {
                QMetaObject::invokeMethod(
                    this, [this, commanded, measured] { showValues(commanded, measured); },
                    Qt::QueuedConnection);
            };
            safe.onTarget = [&](double time, const Eigen::VectorXd& target) {
                sent.emplace_back(time, target);
                const auto now = std::chrono::steady_clock::now();
                if (now - lastShown > std::chrono::milliseconds(40)) {
                    lastShown = now;
                    post(target, Eigen::VectorXd());
                }
            };
            const ScopeExit deliver([&] {
                safe.onTarget = nullptr;
                QMetaObject::invokeMethod(
                    this, [this, sent] { sent_ = sent; }, Qt::QueuedConnection);
            });
            const ProgressCallback keepGoing = [this](double, std::string_view) {
                return !stopRequested_.load();
            };
            for (std::size_t i = 0; i < steps.size(); ++i) {
                const RobotExpression& step = steps[i];
                const Eigen::VectorXd pose = robot::poseFromValues(safe, step.values, step.label);
                const Eigen::VectorXd commanded = safe.clamp(pose);
                QStringList clamped;
                for (std::size_t a = 0; a < safe.actuators().size(); ++a) {
                    const auto k = static_cast<Eigen::Index>(a);
                    if (commanded[k] != pose[k]) {
                        clamped << QString::fromStdString(safe.actuators()[a].name);
                    }
                }
                const QString label = QString::fromStdString(step.label);
                const QString count = QStringLiteral("%1/%2").arg(i + 1).arg(steps.size());
                QMetaObject::invokeMethod(
                    this,
                    [this, label, count] {
                        setStatus(tr("Playing %1 (%2)").arg(label, count), false);
                    },
                    Qt::QueuedConnection);
                safe.moveTo(pose, keepGoing);
                for (double held = 0.0; held < hold;) {
                    if (stopRequested_) {
                        throw Cancelled{};
                    }
                    const double slice = std::min(0.05, hold - held);
                    safe.clock().sleepFor(slice);
                    held += slice;
                }
                const Eigen::VectorXd reached = safe.positions();
                post(commanded, reached);
                QMetaObject::invokeMethod(
                    this,
                    [this, label, count, clamped, reached] {
                        measured_ = reached;
                        emit poseReached(reached);
                        setStatus(clamped.isEmpty()
                                      ? tr("Played %1 (%2)").arg(label, count)
                                      : tr("Played %1 (%2); clamped to the limits: %3")
                                            .arg(label, count, clamped.join(", ")),
                                  false);
                    },
                    Qt::QueuedConnection);
            }
        },
        true);
}

void RobotPanel::chooseClip() {
    const QString folder =
        QString::fromStdString((PluginManager::resourceDirectory() / "clips").string());
    const QString path = QFileDialog::getOpenFileName(this, tr("Clip of the source face"), folder,
                                                      tr("Clips (*.csv *.gltf *.glb)"));
    if (!path.isEmpty()) {
        playClip(path);
    }
}

bool RobotPanel::playClip(const QString& path) {
    if (!connected_) {
        setStatus(tr("Connect to the robot first"), true);
        return false;
    }
    if (mappingTable_ == nullptr) {
        setStatus(tr("Run the pipeline first: a clip is retargeted through its lookup table"),
                  true);
        return false;
    }
    // Retargeted here (it is quick); only the driver calls go to the worker.
    struct Frame {
        double time;
        std::vector<std::pair<std::string, double>> values;
    };
    std::vector<Frame> frames;
    const QString name = QFileInfo(path).fileName();
    try {
        const retarget::Clip clip = retarget::readClip(path.toStdString());
        const retarget::Retargeter retargeter(
            *mappingTable_, sourceRanges_.empty() ? std::nullopt : std::optional(sourceRanges_),
            targetRanges_.empty() ? std::nullopt : std::optional(targetRanges_));
        std::vector<std::string> unmatched;
        const Eigen::MatrixXd values = retarget::channelsFor(
            clip, retargeter.sourceParameters(), retargeter.sourceNeutral(), &unmatched);
        if (unmatched.size() == clip.channels.size()) {
            throw Error::inFile(path.toStdString(),
                                "no channel of the clip is a parameter of the source face '" +
                                    mappingTable_->sourceFace + "'");
        }
        const std::vector<std::string>& targets = retargeter.targetParameters();
        for (int f = 0; f < clip.frameCount(); ++f) {
            const Eigen::VectorXd pose = retargeter.apply(values.row(f).transpose());
            Frame frame{clip.times[static_cast<std::size_t>(f)], {}};
            for (std::size_t t = 0; t < targets.size(); ++t) {
                frame.values.emplace_back(targets[t], pose[static_cast<Eigen::Index>(t)]);
            }
            frames.push_back(std::move(frame));
        }
    } catch (const std::exception& error) {
        setStatus(tr("Cannot play %1: %2").arg(name, QString::fromUtf8(error.what())), true);
        return false;
    }
    if (frames.empty()) {
        setStatus(tr("%1 has no frames").arg(name), true);
        return false;
    }
    stopRequested_ = false;
    runJob(
        tr("Clip"),
        [this, frames, name](Live& live) {
            robot::SafeRobot& safe = *live.safe;
            std::vector<SentTarget> sent;
            auto lastShown = std::chrono::steady_clock::now();
            safe.onTarget = [&](double time, const Eigen::VectorXd& target) {
                sent.emplace_back(time, target);
                const auto now = std::chrono::steady_clock::now();
                if (now - lastShown > std::chrono::milliseconds(40)) {
                    lastShown = now;
                    QMetaObject::invokeMethod(
                        this, [this, target] { showValues(target, Eigen::VectorXd()); },
                        Qt::QueuedConnection);
                }
            };
            const ScopeExit deliver([&] {
                safe.onTarget = nullptr;
                QMetaObject::invokeMethod(
                    this, [this, sent] { sent_ = sent; }, Qt::QueuedConnection);
            });
            // Each frame's pose is the goal until the next frame's time; the safety layer
            // limits every step, so a clip faster than the robot is followed as fast as allowed.
            constexpr double kTick = 0.02;
            const double start = safe.clock().now();
            for (const Frame& frame : frames) {
                const Eigen::VectorXd pose =
                    robot::poseFromValues(safe, frame.values, name.toStdString());
                while (safe.clock().now() - start < frame.time) {
                    if (stopRequested_) {
                        throw Cancelled{};
                    }
                    safe.clock().sleepFor(kTick);
                    (void)safe.command(pose);
                }
            }
            const Eigen::VectorXd last =
                robot::poseFromValues(safe, frames.back().values, name.toStdString());
            safe.moveTo(last, [this](double, std::string_view) { return !stopRequested_.load(); });
            const Eigen::VectorXd commanded = safe.lastTarget();
            const Eigen::VectorXd reached = safe.positions();
            const double seconds = frames.back().time;
            const auto count = static_cast<int>(frames.size());
            QMetaObject::invokeMethod(
                this,
                [this, commanded, reached, name, seconds, count] {
                    measured_ = reached;
                    emit poseReached(reached);
                    showValues(commanded, reached);
                    setStatus(tr("Played clip %1 (%2 frames, %3 s)")
                                  .arg(name)
                                  .arg(count)
                                  .arg(seconds, 0, 'f', 2),
                              false);
                },
                Qt::QueuedConnection);
        },
        true);
    setStatus(tr("Playing clip %1 (%2 frames)").arg(name).arg(frames.size()), false);
    return true;
}

void RobotPanel::stop() {
    stopRequested_ = true;  // a playing job stops at its next tick, then this one runs
    if (!connected_) {
        return;
    }
    runJob(
        tr("Back to neutral"),
        [this](Live& live) {
            stopRequested_ = false;
            robot::SafeRobot& safe = *live.safe;
            std::vector<SentTarget> sent;
            safe.onTarget = [&](double time, const Eigen::VectorXd& target) {
                sent.emplace_back(time, target);
            };
            const ScopeExit deliver([&] {
                safe.onTarget = nullptr;
                QMetaObject::invokeMethod(
                    this, [this, sent] { sent_ = sent; }, Qt::QueuedConnection);
            });
            // A robot that does not answer is tried again, once a second for ten seconds of
            // its time: once it answers, the safety layer takes it to neutral first.
            constexpr int kAttempts = 10;
            for (int attempt = 1;; ++attempt) {
                try {
                    safe.moveTo(safe.neutral());
                    break;
                } catch (const Error& error) {
                    if (attempt == kAttempts) {
                        throw;
                    }
                    const QString text = QString::fromStdString(error.message());
                    QMetaObject::invokeMethod(
                        this,
                        [this, text, attempt] {
                            setStatus(tr("Not answering (try %1 of %2): %3")
                                          .arg(attempt)
                                          .arg(kAttempts)
                                          .arg(text),
                                      true);
                        },
                        Qt::QueuedConnection);
                    safe.clock().sleepFor(1.0);
                }
            }
            const Eigen::VectorXd neutral = safe.neutral();
            const Eigen::VectorXd reached = safe.positions();
            QMetaObject::invokeMethod(
                this,
                [this, neutral, reached] {
                    measured_ = reached;
                    emit poseReached(reached);
                    showValues(neutral, reached);
                    setStatus(tr("At neutral"), false);
                },
                Qt::QueuedConnection);
        },
        true);
}

RobotPanel* attachRobotDock(MainWindow& window, std::shared_ptr<const PluginManager> plugins) {
    auto* panel = new RobotPanel(window, plugins, &window);
    panel->setObjectName(QStringLiteral("robotPanel"));
    auto* dock = new QDockWidget(RobotPanel::tr("Robot"), &window);
    dock->setObjectName(QStringLiteral("robotDock"));
    dock->setWidget(panel);
    window.addDockWidget(Qt::BottomDockWidgetArea, dock);
    if (auto* training = window.findChild<QDockWidget*>(QStringLiteral("trainingDock"))) {
        window.tabifyDockWidget(training, dock);
        training->raise();  // the robot tab is one click away; training stays in view
    }
    QObject::connect(&window.model(), &NodeEditorModel::nodeSettingsChanged, panel,
                     [panel] { panel->refreshExpressions(); });
    // A project with a Robot face node opens with the Robot tab in front.
    QObject::connect(&window.model(), &NodeEditorModel::reset, panel, [panel, dock] {
        panel->setExpressions({});  // another project: the old table is not its table
        if (panel->robotNode() != 0) {
            dock->show();
            dock->raise();
        }
    });
    // The recorded face follows the robot: after each pose its sliders take the positions the
    // robot reported, so the target viewport shows the measured face as the robot holds it.
    QObject::connect(
        panel, &RobotPanel::poseReached, &window,
        [&window, panel](const Eigen::VectorXd& positions) {
            const auto recorded = window.runner()->evaluator().output(panel->robotNode(), 0);
            if (!recorded || positions.size() != std::ssize(panel->actuators())) {
                return;  // not recorded yet (or a setting changed since)
            }
            const FaceModel& model = pipeline::faceModelOf(*recorded);
            FaceParametersPanel* sliders = window.parametersPanel();
            for (int f = 0; f < sliders->faceCount(); ++f) {
                if (sliders->face(f).model != &model) {
                    continue;
                }
                sliders->setCurrentFace(f);
                const auto& actuators = panel->actuators();
                for (std::size_t a = 0; a < actuators.size(); ++a) {
                    for (int p = 0; p < model.parameterCount(); ++p) {
                        if (model.parameters[static_cast<std::size_t>(p)].name ==
                            actuators[a].name) {
                            sliders->setValue(p, positions[static_cast<Eigen::Index>(a)]);
                        }
                    }
                }
            }
        });
    // The driver drop-down: the loaded robot-driver plugins with their own settings.
    window.properties()->setOptionSource(pipeline::robotDriverOptions, [plugins] {
        std::vector<SettingOption> options;
        if (!plugins) {
            return options;
        }
        for (const PluginInfo& info : plugins->robotDrivers()) {
            SettingOption option{info.id, info.name, info.description, {}};
            if (const RobotDriverPlugin* driver = plugins->robotDriverPlugin(info.id)) {
                for (const DriverSetting& setting : driver->settings()) {
                    option.settings.push_back({setting.key, setting.defaultValue, setting.help});
                }
            }
            options.push_back(std::move(option));
        }
        return options;
    });
    return panel;
}

}  // namespace fm::ui
