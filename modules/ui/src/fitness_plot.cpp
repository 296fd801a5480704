#include "facemap/ui/fitness_plot.hpp"

#include <qcustomplot.h>
#include <QTimer>
#include <QVBoxLayout>
#include <cmath>

namespace fm::ui {

FitnessPlot::FitnessPlot(QWidget* parent)
    : QWidget(parent), plot_(new QCustomPlot(this)), replotTimer_(new QTimer(this)) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(plot_);
    plot_->setMinimumSize(240, 140);
    plot_->xAxis->setLabel(tr("iteration"));
    plot_->yAxis->setLabel(tr("best fitness"));
    // The legend is a row above the axes, so it never hides the latest iterations.
    plot_->legend->setVisible(true);
    plot_->legend->setFont(QFont(font().family(), 8));
    plot_->legend->setBorderPen(Qt::NoPen);
    plot_->legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
    plot_->legend->setWrap(7);
    plot_->axisRect()->insetLayout()->take(plot_->legend);
    plot_->axisRect()->insetLayout()->simplify();
    plot_->plotLayout()->insertRow(0);
    plot_->plotLayout()->addElement(0, 0, plot_->legend);
    plot_->plotLayout()->setRowStretchFactor(0, 0.001);
    plot_->plotLayout()->setRowSpacing(0);
    plot_->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
    plot_->setNoAntialiasingOnDrag(true);
    // The median sits on its own layer above the swarm curves, however many come later.
    plot_->addLayer(QStringLiteral("median"), plot_->layer(QStringLiteral("main")),
                    QCustomPlot::limAbove);
    median_ = plot_->addGraph();
    median_->setLayer(QStringLiteral("median"));
    median_->setName(tr("median"));
    median_->setPen(QPen(QColor(0x20, 0x24, 0x2a), 3.2));
    plot_->xAxis->setRange(0, 10);
    plot_->yAxis->setRange(0, 1);

    // Points arrive from the training thread; the queued connection hands them over.
    connect(this, &FitnessPlot::iterationPosted, this, &FitnessPlot::appendIteration,
            Qt::QueuedConnection);
    replotTimer_->setInterval(100);
    connect(replotTimer_, &QTimer::timeout, this, [this] {
        if (dirty_) {
            replotNow();
        } else {
            replotTimer_->stop();  // idle: no timer while nothing arrives
        }
    });
}

FitnessPlot::~FitnessPlot() = default;

void FitnessPlot::post(int iteration, const std::vector<double>& swarmBest, double median) {
    emit iterationPosted(iteration, QVector<double>(swarmBest.begin(), swarmBest.end()), median);
}

void FitnessPlot::setReplotInterval(int milliseconds) {
    replotTimer_->setInterval(milliseconds);
}

int FitnessPlot::pointCount() const {
    return median_->dataCount();
}

double FitnessPlot::lastMedian() const {
    return lastMedian_;
}

void FitnessPlot::ensureSwarms(int count) {
    while (static_cast<int>(swarms_.size()) < count) {
        const int index = static_cast<int>(swarms_.size());
        QCPGraph* graph = plot_->addGraph();
        // Evenly spread hues, light enough that the median stays on top visually.
        graph->setPen(
            QPen(QColor::fromHsv((index * 360 / std::max(count, 1) + 200) % 360, 150, 215), 1.3));
        graph->setName(tr("swarm %1").arg(index + 1));
        swarms_.push_back(graph);
    }
    plot_->legend->setVisible(count <= 12);
}

void FitnessPlot::appendIteration(int iteration, const QVector<double>& swarmBest, double median) {
    ensureSwarms(static_cast<int>(swarmBest.size()));
    for (int s = 0; s < swarmBest.size(); ++s) {
        if (std::isfinite(swarmBest[s])) {
            swarms_[static_cast<std::size_t>(s)]->addData(iteration, swarmBest[s]);
        }
    }
    if (std::isfinite(median)) {
        median_->addData(iteration, median);
        lastMedian_ = median;
    }
    dirty_ = true;
    if (!replotTimer_->isActive()) {
        replotTimer_->start();
    }
}

void FitnessPlot::replotNow() {
    dirty_ = false;
    if (pointCount() > 0) {
        bool found = false;
        const QCPRange keys = median_->getKeyRange(found);
        plot_->xAxis->setRange(std::min(0.0, keys.lower), std::max(keys.upper, 1.0));
        QCPRange values;
        bool any = false;
        for (QCPGraph* graph : swarms_) {
            bool ok = false;
            const QCPRange range = graph->getValueRange(ok, QCP::sdBoth);
            if (ok) {
                values = any ? QCPRange(std::min(values.lower, range.lower),
                                        std::max(values.upper, range.upper))
                             : range;
                any = true;
            }
        }
        bool ok = false;
        const QCPRange medianRange = median_->getValueRange(ok);
        if (ok) {
            values = any ? QCPRange(std::min(values.lower, medianRange.lower),
                                    std::max(values.upper, medianRange.upper))
                         : medianRange;
            any = true;
        }
        if (any) {
            if (logarithmic_) {
                plot_->yAxis->setRange(std::max(values.lower, 1e-12) / 1.5,
                                       std::max(values.upper, 1e-12) * 1.5);
            } else {
                const double pad = std::max((values.upper - values.lower) * 0.06, 1e-9);
                plot_->yAxis->setRange(values.lower - pad, values.upper + pad);
            }
        }
    }
    ++replots_;
    plot_->replot(QCustomPlot::rpQueuedReplot);
}

void FitnessPlot::clear() {
    for (QCPGraph* graph : swarms_) {
        plot_->removeGraph(graph);
    }
    swarms_.clear();
    median_->data()->clear();
    lastMedian_ = 0.0;
    plot_->xAxis->setRange(0, 10);
    plot_->yAxis->setRange(0, 1);
    dirty_ = false;
    plot_->replot();
}

void FitnessPlot::setLogarithmic(bool logarithmic) {
    logarithmic_ = logarithmic;
    plot_->yAxis->setScaleType(logarithmic ? QCPAxis::stLogarithmic : QCPAxis::stLinear);
    if (logarithmic) {
        plot_->yAxis->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
    } else {
        plot_->yAxis->setTicker(QSharedPointer<QCPAxisTicker>(new QCPAxisTicker));
    }
    replotNow();
}

}  // namespace fm::ui
