#include "facemap/ui/review_docks.hpp"

#include <QCoreApplication>
#include <QDockWidget>
#include <QFileDialog>
#include <QMenu>
#include <QMenuBar>
#include <QThread>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <utility>

#include "facemap/pipeline/node_kinds.hpp"
#include "facemap/ui/labelling_widget.hpp"
#include "facemap/ui/main_window.hpp"
#include "facemap/ui/node_editor_model.hpp"
#include "facemap/ui/pipeline_runner.hpp"
#include "facemap/ui/review_widget.hpp"

namespace fm::ui {

ReviewDocks::ReviewDocks(MainWindow& window) : QObject(&window), window_(window) {
    labelling_ = new LabellingWidget(&window);
    labelling_->setObjectName(QStringLiteral("labelling"));
    review_ = new ReviewWidget(&window);
    review_->setObjectName(QStringLiteral("review"));
    labellingDock_ = new QDockWidget(tr("Labelling"), &window);
    labellingDock_->setObjectName(QStringLiteral("labellingDock"));
    labellingDock_->setWidget(labelling_);
    reviewDock_ = new QDockWidget(tr("Review"), &window);
    reviewDock_->setObjectName(QStringLiteral("reviewDock"));
    reviewDock_->setWidget(review_);
    window.addDockWidget(Qt::RightDockWidgetArea, labellingDock_);
    window.addDockWidget(Qt::RightDockWidgetArea, reviewDock_);
    window.tabifyDockWidget(labellingDock_, reviewDock_);
    // Tabs beside the face parameters, not a third row under them: the column then still
    // fits an 800 px screen when labelling.
    if (auto* parameters = window.findChild<QDockWidget*>(QStringLiteral("parametersDock"))) {
        window.tabifyDockWidget(parameters, labellingDock_);
        window.tabifyDockWidget(parameters, reviewDock_);
    }
    labellingDock_->hide();  // shown on demand: the faces dock stays in view
    reviewDock_->hide();

    QMenu* menu = window.menuBar()->addMenu(tr("Re&view"));
    menu->addAction(tr("Label &Source Face"), this, [this] { labelFace(0); });
    menu->addAction(tr("Label &Target Face"), this, [this] { labelFace(1); });
    menu->addAction(tr("Show &Review"), this, [this] {
        refreshReview();
        reviewDock_->show();
        reviewDock_->raise();
    });
    menu->addAction(tr("&Export Review…"), this, [this] {
        const QString folder = QFileDialog::getExistingDirectory(&window_, tr("Export into"));
        if (!folder.isEmpty()) {
            review_->exportTo(folder);
        }
    });
    menu->addSeparator();
    menu->addAction(labellingDock_->toggleViewAction());
    menu->addAction(reviewDock_->toggleViewAction());

    PipelineRunner* runner = window.runner();
    connect(runner, &PipelineRunner::started, this, [this] { curves_.clear(); });
    connect(runner, &PipelineRunner::nodeEvent, this,
            [this](int, const QString& topic, const nlohmann::json& data) {
                if (topic == QStringLiteral("training")) {
                    try {
                        review::addTrainingEvent(curves_, data);
                    } catch (const std::exception&) {
                        // A malformed event only costs its point on the chart.
                    }
                }
            });
    connect(runner, &PipelineRunner::finished, this, [this] {
        refreshReview();
        if (pendingLabelIndex_ >= 0) {
            const int index = std::exchange(pendingLabelIndex_, -1);
            labelFace(index);
        }
    });
    // Export nodes of this window's runs write report.html and the pair images too.
    review::installExportReport(guiThreadRunner());
    connect(review_, &ReviewWidget::overridesEdited, this,
            [this](int node, const QStringList& lines) {
                nlohmann::json list = nlohmann::json::array();
                for (const QString& line : lines) {
                    list.push_back(line.toStdString());
                }
                if (window_.model().setSetting(node, "overrides", list)) {
                    window_.runTo(node);
                }
            });
    connect(labelling_, &LabellingWidget::labelsSaved, this, [this](const QString& path) {
        if (labelNode_ != 0 && window_.graph().node(labelNode_) != nullptr) {
            window_.model().setSetting(labelNode_, "labels", path.toStdString());
        }
    });
}

void ReviewDocks::refreshReview() {
    const pipeline::Graph& graph = window_.graph();
    const pipeline::NodeId node = review::findNodeOfKind(graph, "review");
    if (node == 0 || window_.runner()->isRunning()) {
        return;
    }
    review_->setTrainingCurves(curves_);
    review_->setSources(review::collectReviewSources(graph, window_.runner()->evaluator(), node));
}

bool ReviewDocks::labelFace(int labelNodeIndex) {
    const pipeline::Graph& graph = window_.graph();
    int seen = 0;
    for (pipeline::NodeId id : graph.topologicalOrder()) {
        if (graph.node(id)->kind != "label-regions" || seen++ != labelNodeIndex) {
            continue;
        }
        const pipeline::Evaluator& evaluator = window_.runner()->evaluator();
        const auto input = graph.inputConnection(id, 0);
        const auto face = input ? evaluator.output(input->fromNode, input->fromPort) : std::nullopt;
        if (!face || face->type != pipeline::PortType::Face) {
            if (!input) {
                window_.appendLog(tr("Labelling: connect a face to the Label regions node"));
                return false;
            }
            if (pendingLabelIndex_ >= 0) {
                return true;  // already loading
            }
            // Only what loads the face runs: labelling needs no mapping.
            pendingLabelIndex_ = labelNodeIndex;
            window_.appendLog(tr("Labelling: loading the face first"));
            if (!window_.runner()->isRunning()) {
                window_.runTo(input->fromNode);
            }
            return true;
        }
        RegionSet labels;
        if (const auto own = evaluator.output(id, 0)) {
            labels = own->as<RegionSet>();
        } else if (const RegionSet* shipped = pipeline::faceRegionsOf(*face)) {
            labels = *shipped;
        }
        labelNode_ = id;
        labelling_->setFace(&pipeline::faceModelOf(*face), face->data, labels);
        labellingDock_->show();
        labellingDock_->raise();
        return true;
    }
    return false;
}

review::WidgetThreadRunner guiThreadRunner() {
    return [](const std::function<void()>& job, const ProgressCallback& progress) {
        QCoreApplication* application = QCoreApplication::instance();
        if (application == nullptr || QThread::currentThread() == application->thread()) {
            job();
            return;
        }
        // The job refers to the worker's stack: it runs under the lock, and once the worker
        // has given up (`abandoned`) it never runs.
        struct State {
            std::mutex mutex;
            std::condition_variable done;
            bool finished = false;
            bool abandoned = false;
            std::function<void()> job;
        };
        auto state = std::make_shared<State>();
        state->job = job;
        QMetaObject::invokeMethod(
            application,
            [state] {
                std::lock_guard lock(state->mutex);
                if (!state->abandoned) {
                    state->job();
                }
                state->finished = true;
                state->done.notify_all();
            },
            Qt::QueuedConnection);
        std::unique_lock lock(state->mutex);
        while (!state->done.wait_for(lock, std::chrono::milliseconds(50),
                                     [&] { return state->finished; })) {
            lock.unlock();
            const bool goOn = !progress || progress(0.0, "charts");
            lock.lock();
            if (!goOn && !state->finished) {
                state->abandoned = true;
                throw Cancelled{};
            }
        }
    };
}

ReviewDocks* attachReviewDocks(MainWindow& window) {
    return new ReviewDocks(window);
}

}  // namespace fm::ui
