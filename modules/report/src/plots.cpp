#include "facemap/report/plots.hpp"

#include <qcustomplot.h>
#include <QApplication>
#include <QFont>
#include <QPen>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>

#include "facemap/core/error.hpp"

namespace fm::report {

namespace {

// Colour-blind-safe palette (Okabe and Ito).
constexpr std::array<QRgb, 8> kPalette{0xff0072b2, 0xffd55e00, 0xff009e73, 0xffcc79a7,
                                       0xffe69f00, 0xff56b4e9, 0xff000000, 0xfff0e442};

QColor paletteColour(int index) {
    return QColor::fromRgba(kPalette[static_cast<std::size_t>(index) % kPalette.size()]);
}

void ensureApplication() {
    if (QCoreApplication::instance() != nullptr) {
        if (qobject_cast<QApplication*>(QCoreApplication::instance()) == nullptr) {
            throw Error("plots need a QApplication, but this process runs another Qt application");
        }
        return;
    }
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) {
        qputenv("QT_QPA_PLATFORM", "offscreen");
    }
    static int argc = 1;
    static char name[] = "facemap";
    static char* argv[] = {name, nullptr};
    static QApplication application(argc, argv);
}

QString text(const std::string& value) {
    return QString::fromStdString(value);
}

void setRange(QCPAxis* axis, std::optional<double> low, std::optional<double> high) {
    QCPRange range = axis->range();
    if (low) {
        range.lower = *low;
    }
    if (high) {
        range.upper = *high;
    }
    axis->setRange(range);
}

void drawPanel(QCustomPlot& plot, QCPAxisRect* rect, const Panel& panel) {
    QCPAxis* xAxis = rect->axis(QCPAxis::atBottom);
    QCPAxis* yAxis = rect->axis(QCPAxis::atLeft);
    xAxis->setLabel(text(panel.xLabel));
    yAxis->setLabel(text(panel.yLabel));
    for (auto [axis, log] : {std::pair{xAxis, panel.logX}, std::pair{yAxis, panel.logY}}) {
        if (log) {
            axis->setScaleType(QCPAxis::stLogarithmic);
            axis->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
        }
    }
    auto* legend = new QCPLegend;
    rect->insetLayout()->addElement(legend, Qt::AlignTop | Qt::AlignRight);
    legend->setLayer(QStringLiteral("legend"));
    legend->setFont(QFont(QStringLiteral("Sans"), 8));
    legend->setBrush(QColor(255, 255, 255, 220));
    bool anyLegend = false;
    bool anyData = false;
    std::vector<QCPAbstractPlottable*> plottables;
    std::vector<QCPItemText*> labels;

    for (std::size_t i = 0; i < panel.bars.size(); ++i) {
        const Bars& bars = panel.bars[i];
        auto* plottable = new QCPBars(xAxis, yAxis);
        const QColor colour = paletteColour(bars.colour >= 0 ? bars.colour : static_cast<int>(i));
        plottable->setPen(QPen(colour.darker(130)));
        QColor fill = colour;
        fill.setAlpha(panel.bars.size() > 1 ? 120 : 200);
        plottable->setBrush(fill);
        plottable->setWidth(bars.width);
        plottable->setData(QVector<double>(bars.centres.begin(), bars.centres.end()),
                           QVector<double>(bars.heights.begin(), bars.heights.end()));
        plottable->setName(text(bars.name));
        plottables.push_back(plottable);
        if (!bars.name.empty()) {
            legend->addItem(new QCPPlottableLegendItem(legend, plottable));
            anyLegend = true;
        }
        anyData = anyData || !bars.centres.empty();
    }
    for (std::size_t i = 0; i < panel.series.size(); ++i) {
        const Series& series = panel.series[i];
        QCPGraph* graph = plot.addGraph(xAxis, yAxis);
        QColor colour = paletteColour(series.colour >= 0 ? series.colour : static_cast<int>(i));
        if (series.thin) {
            colour.setAlpha(130);
        }
        graph->setPen(QPen(colour, series.thin ? 1.0 : 2.0));
        switch (series.style) {
            case SeriesStyle::Line:
                graph->setLineStyle(QCPGraph::lsLine);
                break;
            case SeriesStyle::Steps:
                graph->setLineStyle(QCPGraph::lsStepLeft);
                break;
            case SeriesStyle::Points:
                graph->setLineStyle(QCPGraph::lsNone);
                graph->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, colour, 4));
                break;
        }
        if (series.x.size() == 1 && series.style != SeriesStyle::Points) {
            // A line of one point draws nothing; a dot shows where it is.
            graph->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, colour, 7));
        }
        graph->setData(QVector<double>(series.x.begin(), series.x.end()),
                       QVector<double>(series.y.begin(), series.y.end()));
        graph->setName(text(series.name));
        plottables.push_back(graph);
        if (!series.name.empty()) {
            legend->addItem(new QCPPlottableLegendItem(legend, graph));
            anyLegend = true;
        }
        anyData = anyData || !series.x.empty();
    }
    legend->setVisible(anyLegend);

    // Fit the data first, then widen for reference lines and apply fixed limits.
    for (std::size_t i = 0; i < plottables.size(); ++i) {
        plottables[i]->rescaleAxes(i > 0);
    }
    for (const ReferenceLine& reference : panel.references) {
        auto* line = new QCPItemStraightLine(&plot);
        line->setClipAxisRect(rect);
        line->point1->setAxes(xAxis, yAxis);
        line->point2->setAxes(xAxis, yAxis);
        line->point1->setCoords(0.0, reference.y);
        line->point2->setCoords(1.0, reference.y);
        line->setPen(QPen(QColor(0, 0, 0, 160), 1.5, Qt::DashLine));
        auto* label = new QCPItemText(&plot);
        label->setClipAxisRect(rect);
        label->position->setAxes(xAxis, yAxis);
        label->position->setType(QCPItemPosition::ptPlotCoords);
        label->setPositionAlignment(Qt::AlignLeft | Qt::AlignBottom);
        label->setText(text(reference.name));
        label->setFont(QFont(QStringLiteral("Sans"), 8));
        labels.push_back(label);
        label->position->setCoords(xAxis->range().lower, reference.y);
        QCPRange range = yAxis->range();
        if (!anyData) {
            range = QCPRange(reference.y - 1.0, reference.y + 1.0);
        }
        range.expand(reference.y);
        yAxis->setRange(range);
    }
    if (anyData || !panel.references.empty()) {
        // A little air above and below the data, as a person would draw it.
        if (panel.logY) {
            const QCPRange range = yAxis->range();
            yAxis->setRange(range.lower / 1.25, range.upper * 1.25);
        } else {
            yAxis->scaleRange(1.08, yAxis->range().center());
        }
        const bool points =
            std::any_of(panel.series.begin(), panel.series.end(),
                        [](const Series& s) { return s.style == SeriesStyle::Points; });
        if (points && !panel.logX) {
            xAxis->scaleRange(1.08, xAxis->range().center());  // whole dots at the edges
        }
    }
    if (!panel.bars.empty() && !panel.logY && !panel.yMin) {
        setRange(yAxis, 0.0, std::nullopt);  // counts start at zero
        // Counts: whole-number ticks only.
        QSharedPointer<QCPAxisTickerFixed> ticker(new QCPAxisTickerFixed);
        ticker->setTickStep(1.0);
        ticker->setScaleStrategy(QCPAxisTickerFixed::ssMultiples);
        yAxis->setTicker(ticker);
    }
    if (!panel.bars.empty() && !panel.logX) {
        // Whole bars, with a little air, rather than the centres' range.
        double low = std::numeric_limits<double>::infinity();
        double high = -low;
        for (const Bars& bars : panel.bars) {
            for (double centre : bars.centres) {
                low = std::min(low, centre - 0.5 * bars.width);
                high = std::max(high, centre + 0.5 * bars.width);
            }
        }
        if (low < high) {
            const double air = 0.03 * (high - low);
            xAxis->setRange(low - air, high + air);
        }
    }
    if (panel.integerX && !panel.logX) {
        QSharedPointer<QCPAxisTickerFixed> ticker(new QCPAxisTickerFixed);
        ticker->setTickStep(1.0);
        ticker->setScaleStrategy(QCPAxisTickerFixed::ssMultiples);
        xAxis->setTicker(ticker);
    }
    setRange(xAxis, panel.xMin, panel.xMax);
    setRange(yAxis, panel.yMin, panel.yMax);
    for (QCPItemText* label : labels) {
        label->position->setCoords(xAxis->range().lower, label->position->coords().y());
    }
}

}  // namespace

Bars histogram(const std::vector<double>& values, int bins, std::string name) {
    Bars bars;
    bars.name = std::move(name);
    std::vector<double> finite;
    for (double value : values) {
        if (std::isfinite(value)) {
            finite.push_back(value);
        }
    }
    if (finite.empty() || bins < 1) {
        return bars;
    }
    const auto [low, high] = std::minmax_element(finite.begin(), finite.end());
    double width = (*high - *low) / bins;
    int count = bins;
    if (!(width > 0.0)) {
        width = 1.0;
        count = 1;
    }
    bars.width = width;
    bars.heights.assign(static_cast<std::size_t>(count), 0.0);
    for (int b = 0; b < count; ++b) {
        bars.centres.push_back(*low + (b + 0.5) * width);
    }
    for (double value : finite) {
        int bin = static_cast<int>((value - *low) / width);
        bin = std::clamp(bin, 0, count - 1);
        bars.heights[static_cast<std::size_t>(bin)] += 1.0;
    }
    return bars;
}

void savePng(const Figure& figure, const std::filesystem::path& path) {
    ensureApplication();
    QCustomPlot plot;
    plot.setNoAntialiasingOnDrag(false);
    plot.setAntialiasedElements(QCP::aeAll);
    plot.setAutoAddPlottableToLegend(false);  // every panel has its own legend
    plot.resize(figure.width, figure.height);
    QCPLayoutGrid* layout = plot.plotLayout();
    layout->clear();
    int row = 0;
    if (!figure.title.empty()) {
        auto* title = new QCPTextElement(&plot, text(figure.title),
                                         QFont(QStringLiteral("Sans"), 12, QFont::Bold));
        layout->addElement(0, 0, title);
        row = 1;
    }
    const int columns = std::max(1, figure.columns);
    auto* grid = new QCPLayoutGrid;
    layout->addElement(row, 0, grid);
    for (std::size_t i = 0; i < figure.panels.size(); ++i) {
        const Panel& panel = figure.panels[i];
        auto* cell = new QCPLayoutGrid;
        grid->addElement(static_cast<int>(i) / columns, static_cast<int>(i) % columns, cell);
        if (!panel.title.empty()) {
            cell->addElement(0, 0,
                             new QCPTextElement(&plot, text(panel.title),
                                                QFont(QStringLiteral("Sans"), 10, QFont::Bold)));
        }
        auto* rect = new QCPAxisRect(&plot);
        cell->addElement(panel.title.empty() ? 0 : 1, 0, rect);
        drawPanel(plot, rect, panel);
    }
    if (!figure.title.empty()) {
        layout->setRowStretchFactor(0, 0.01);
    }
    plot.replot(QCustomPlot::rpImmediateRefresh);
    if (!plot.savePng(QString::fromStdString(path.string()), figure.width, figure.height)) {
        throw Error::inFile(path.string(), "cannot write the PNG image");
    }
}

}  // namespace fm::report
