#include "facemap/ui/review_docks.hpp"

#include <QDockWidget>
#include <QFileDialog>
#include <QMenu>
#include <QMenuBar>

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
    connect(runner, &PipelineRunner::finished, this, [this] { refreshReview(); });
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
            window_.appendLog(tr("Labelling: run the pipeline first, so the face is loaded"));
            return false;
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

ReviewDocks* attachReviewDocks(MainWindow& window) {
    return new ReviewDocks(window);
}

}  // namespace fm::ui
