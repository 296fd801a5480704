#include "facemap/ui/review_widget.hpp"

#include <QComboBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QImage>
#include <QLabel>
#include <QListWidget>
#include <QPointer>
#include <QPushButton>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

#include "facemap/core/error.hpp"
#include "facemap/fec/mapping_table_io.hpp"
#include "facemap/render/face_scene.hpp"
#include "facemap/render/offscreen.hpp"
#include "facemap/review/report_images.hpp"
#include "facemap/ui/face_viewport.hpp"

namespace fm::ui {
namespace {

QImage toQImage(const render::Image& image) {
    return QImage(image.rgb.data(), image.width, image.height, image.width * 3,
                  QImage::Format_RGB888)
        .copy();
}

QString text(const std::string& s) {
    return QString::fromStdString(s);
}

bool isOverride(const fec::CombinedMapping& row) {
    return row.regions.size() == 1 && row.regions[0] == "override";
}

QString valuesText(const std::vector<std::pair<std::string, double>>& values) {
    QStringList items;
    for (const auto& [name, value] : values) {
        items << QStringLiteral("%1=%2").arg(text(name)).arg(value, 0, 'g', 4);
    }
    return items.join(QStringLiteral(", "));
}

}  // namespace

ReviewWidget::ReviewWidget(QWidget* parent) : QWidget(parent) {
    pool_.setMaxThreadCount(1);  // one offscreen context, jobs in order

    auto* top = new QHBoxLayout;
    top->addWidget(new QLabel(tr("Region"), this));
    regionBox_ = new QComboBox(this);
    regionBox_->setObjectName(QStringLiteral("reviewRegion"));
    top->addWidget(regionBox_, 1);
    auto* exportButton = new QPushButton(tr("Export all…"), this);
    exportButton->setToolTip(
        tr("Mapping table JSON and CSV, every pair as PNG, charts, report.html"));
    top->addWidget(exportButton);
    connect(exportButton, &QPushButton::clicked, this, [this] {
        const QString folder = QFileDialog::getExistingDirectory(this, tr("Export into"));
        if (!folder.isEmpty()) {
            exportTo(folder);
        }
    });

    tabs_ = new QTabWidget(this);
    // Pairs: the grid and the failures.
    auto* pairsPage = new QSplitter(Qt::Vertical, this);
    pairGrid_ = new QListWidget(pairsPage);
    pairGrid_->setObjectName(QStringLiteral("pairGrid"));
    pairGrid_->setViewMode(QListView::IconMode);
    pairGrid_->setIconSize(QSize(130, 230));
    pairGrid_->setGridSize(QSize(170, 310));
    pairGrid_->setResizeMode(QListView::Adjust);
    pairGrid_->setMovement(QListView::Static);
    pairGrid_->setWordWrap(true);
    pairsPage->addWidget(pairGrid_);
    auto* failedBox = new QWidget(pairsPage);
    auto* failedLayout = new QVBoxLayout(failedBox);
    failedLayout->setContentsMargins(0, 0, 0, 0);
    failedLayout->addWidget(new QLabel(tr("Failed mappings"), failedBox));
    failedList_ = new QListWidget(failedBox);
    failedList_->setObjectName(QStringLiteral("failedList"));
    failedLayout->addWidget(failedList_);
    pairsPage->addWidget(failedBox);
    pairsPage->setStretchFactor(0, 4);
    pairsPage->setStretchFactor(1, 1);
    tabs_->addTab(pairsPage, tr("Pairs"));

    // Per-vertex error on the source face.
    auto* errorPage = new QWidget(this);
    auto* errorLayout = new QVBoxLayout(errorPage);
    errorViewport_ = new FaceViewport(errorPage);
    errorViewport_->setObjectName(QStringLiteral("errorViewport"));
    errorViewport_->setMinimumSize(300, 300);
    errorLegend_ = new QLabel(errorPage);
    errorLegend_->setWordWrap(true);
    errorLayout->addWidget(errorViewport_, 1);
    errorLayout->addWidget(errorLegend_);
    tabs_->addTab(errorPage, tr("Error"));

    // The combined lookup table.
    auto* tablePage = new QWidget(this);
    auto* tableLayout = new QVBoxLayout(tablePage);
    lookupTable_ = new QTableWidget(tablePage);
    lookupTable_->setObjectName(QStringLiteral("lookupTable"));
    lookupTable_->setColumnCount(3);
    lookupTable_->setHorizontalHeaderLabels(
        {tr("Source expression"), tr("Target parameters (edit to override)"), tr("Regions")});
    lookupTable_->horizontalHeader()->setSectionResizeMode(1, QHeaderView::Stretch);
    connect(lookupTable_, &QTableWidget::cellChanged, this, [this](int row, int column) {
        if (!filling_ && column == 1) {
            editCombinedRow(row, lookupTable_->item(row, 1)->text());
        }
    });
    auto* clear = new QPushButton(tr("Clear override of the selected row"), tablePage);
    connect(clear, &QPushButton::clicked, this,
            [this] { clearOverride(lookupTable_->currentRow()); });
    tableLayout->addWidget(lookupTable_, 1);
    tableLayout->addWidget(clear);
    tabs_->addTab(tablePage, tr("Lookup table"));

    // Two runs side by side.
    auto* comparePage = new QWidget(this);
    auto* compareLayout = new QVBoxLayout(comparePage);
    auto* load = new QPushButton(tr("Compare with a mapping table…"), comparePage);
    connect(load, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, tr("Mapping table"), QString(),
                                                          tr("Mapping tables (*.json)"));
        if (!path.isEmpty()) {
            loadComparison(path);
        }
    });
    auto* loadFolder = new QPushButton(tr("…or a run's output folder…"), comparePage);
    connect(loadFolder, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getExistingDirectory(this, tr("Run output folder"));
        if (!path.isEmpty()) {
            loadComparison(path);
        }
    });
    auto* loadRow = new QHBoxLayout;
    loadRow->addWidget(load);
    loadRow->addWidget(loadFolder);
    loadRow->addStretch();
    comparison_ = new QTableWidget(comparePage);
    comparison_->setObjectName(QStringLiteral("comparisonTable"));
    comparison_->setMaximumHeight(150);
    compareGrid_ = new QTableWidget(comparePage);
    compareGrid_->setObjectName(QStringLiteral("compareGrid"));
    compareGrid_->setIconSize(QSize(120, 120));
    compareGrid_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    compareGrid_->setWordWrap(true);
    compareGrid_->verticalHeader()->setDefaultSectionSize(168);
    compareGrid_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    compareLegend_ = new QLabel(comparePage);
    compareLegend_->setWordWrap(true);
    compareLayout->addLayout(loadRow);
    compareLayout->addWidget(comparison_);
    compareLayout->addWidget(compareLegend_);
    compareLayout->addWidget(compareGrid_, 1);
    tabs_->addTab(comparePage, tr("Compare runs"));

    status_ = new QLabel(this);
    status_->setWordWrap(true);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->addLayout(top);
    layout->addWidget(tabs_, 1);
    layout->addWidget(status_);
    connect(regionBox_, &QComboBox::currentTextChanged, this, [this] {
        fillRegion();
        fillCompareGrid();
    });
    setMessage(tr("Run a pipeline with a Review node to review its mapping."));
}

ReviewWidget::~ReviewWidget() {
    ++generation_;
    pool_.waitForDone();
}

void ReviewWidget::setMessage(const QString& message) {
    status_->setText(message);
}
QString ReviewWidget::message() const {
    return status_->text();
}

void ReviewWidget::setSources(review::ReviewSources sources) {
    sources_ = std::move(sources);
    ++generation_;
    thumbnails_.clear();
    comparisonImages_.clear();
    pairs_.clear();
    const QString shown = regionBox_->currentText();
    {
        const QSignalBlocker blocker(regionBox_);
        regionBox_->clear();
        if (sources_.ready()) {
            pairs_ = review::regionPairs(sources_.mapping().table);
            for (const review::RegionPairs& pairs : pairs_) {
                regionBox_->addItem(text(pairs.region));
            }
            const int again = regionBox_->findText(shown);
            regionBox_->setCurrentIndex(again >= 0 ? again : 0);
        }
    }
    if (sources_.ready()) {
        const fec::MappingTable& table = sources_.mapping().table;
        setMessage(tr("%1 -> %2: %3 regions, %4 combined rows, %5 override(s)")
                       .arg(text(table.sourceFace), text(table.targetFace))
                       .arg(table.regions.size())
                       .arg(table.combined.size())
                       .arg(sources_.mapping().overrides.size()));
    }
    fillRegion();
    fillLookupTable();
    fillError();
    fillComparison();
}

void ReviewWidget::showRegion(const QString& region) {
    regionBox_->setCurrentText(region);
}
QString ReviewWidget::shownRegion() const {
    return regionBox_->currentText();
}

bool ReviewWidget::thumbnailsReady() const {
    const auto found = thumbnails_.find(shownRegion());
    return found != thumbnails_.end() &&
           pairGrid_->count() == static_cast<int>(found->second.size());
}

void ReviewWidget::fillRegion() {
    pairGrid_->clear();
    failedList_->clear();
    const QString region = shownRegion();
    const auto pairs =
        std::find_if(pairs_.begin(), pairs_.end(),
                     [&](const review::RegionPairs& p) { return text(p.region) == region; });
    if (pairs == pairs_.end()) {
        return;
    }
    for (const fec::ExpressionRef& failed : pairs->failed) {
        failedList_->addItem(tr("%1 -> (failed: no target)").arg(text(failed.label)));
    }
    for (const fec::ExpressionRef& failed : pairs->failedBackward) {
        failedList_->addItem(tr("(backward) %1 -> no source expression").arg(text(failed.label)));
    }
    const auto cached = thumbnails_.find(region);
    if (cached == thumbnails_.end()) {
        startThumbnails(region);
    }
    for (std::size_t k = 0; k < pairs->mapped.size(); ++k) {
        const fec::MappingPair& pair = pairs->mapped[k];
        auto* item =
            new QListWidgetItem(tr("%1\n-> %2%3")
                                    .arg(text(review::describeExpression(pair.source)),
                                         text(review::describeExpression(*pair.target)),
                                         pairs->restored[k] ? tr("\n(restored)") : QString()),
                                pairGrid_);
        item->setData(Qt::UserRole, text(pair.source.label));
        item->setData(Qt::UserRole + 1, text(pair.target->label));
        if (cached != thumbnails_.end() && static_cast<int>(k) < cached->second.size()) {
            item->setIcon(QIcon(QPixmap::fromImage(cached->second[static_cast<int>(k)])));
        }
    }
}

void ReviewWidget::startThumbnails(const QString& region) {
    if (!sources_.sourceModel() || !sources_.targetModel() || !sources_.sourceExpressions() ||
        !sources_.targetExpressions()) {
        return;
    }
    const auto pairs =
        std::find_if(pairs_.begin(), pairs_.end(),
                     [&](const review::RegionPairs& p) { return text(p.region) == region; });
    if (pairs == pairs_.end()) {
        return;
    }
    // The job owns copies: port values are shared, read-only data.
    const unsigned generation = generation_;
    QPointer<ReviewWidget> self(this);
    pool_.start([self, generation, region, sources = sources_, pairs = *pairs] {
        QList<QImage> images;
        QString error;
        try {
            render::OffscreenRenderer renderer;
            for (std::size_t k = 0; k < pairs.mapped.size(); ++k) {
                images.push_back(toQImage(
                    review::renderPair(renderer, sources, pairs.mapped[k], pairs.restored[k])));
            }
        } catch (const std::exception& e) {
            error = QString::fromUtf8(e.what());
        }
        if (self) {
            QMetaObject::invokeMethod(
                self.data(),
                [self, generation, region, images, error] {
                    if (self) {
                        self->onThumbnails(generation, region, images, error);
                    }
                },
                Qt::QueuedConnection);
        }
    });
}

void ReviewWidget::onThumbnails(unsigned generation, const QString& region,
                                const QList<QImage>& images, const QString& error) {
    if (generation != generation_) {
        return;  // made for sources that have been replaced
    }
    if (!error.isEmpty()) {
        setMessage(tr("thumbnails of %1: %2").arg(region, error));
        return;
    }
    thumbnails_[region] = images;
    if (region == shownRegion()) {
        for (int k = 0; k < pairGrid_->count() && k < images.size(); ++k) {
            pairGrid_->item(k)->setIcon(QIcon(QPixmap::fromImage(images[k])));
        }
    }
    emit thumbnailsRendered(region, static_cast<int>(images.size()));
}

void ReviewWidget::fillLookupTable() {
    filling_ = true;
    lookupTable_->setRowCount(0);
    if (sources_.ready()) {
        const auto& combined = sources_.mapping().table.combined;
        lookupTable_->setRowCount(static_cast<int>(combined.size()));
        for (std::size_t r = 0; r < combined.size(); ++r) {
            const fec::CombinedMapping& row = combined[r];
            QStringList regions;
            for (const std::string& region : row.regions) {
                regions << text(region);
            }
            auto* label = new QTableWidgetItem(text(row.source.label));
            label->setFlags(label->flags() & ~Qt::ItemIsEditable);
            auto* target = new QTableWidgetItem(valuesText(row.target));
            auto* by = new QTableWidgetItem(regions.isEmpty() ? tr("(failed in every region)")
                                                              : regions.join(QStringLiteral(", ")));
            by->setFlags(by->flags() & ~Qt::ItemIsEditable);
            if (isOverride(row)) {
                for (QTableWidgetItem* item : {label, target, by}) {
                    item->setBackground(QColor(255, 236, 150));
                    item->setForeground(QColor(40, 30, 0));
                }
                by->setText(tr("override"));
                QFont bold = label->font();
                bold.setBold(true);
                label->setFont(bold);
            }
            lookupTable_->setItem(static_cast<int>(r), 0, label);
            lookupTable_->setItem(static_cast<int>(r), 1, target);
            lookupTable_->setItem(static_cast<int>(r), 2, by);
        }
        lookupTable_->resizeColumnToContents(0);
    }
    filling_ = false;
}

bool ReviewWidget::editCombinedRow(int row, const QString& values) {
    if (!sources_.ready() || row < 0 ||
        row >= static_cast<int>(sources_.mapping().table.combined.size())) {
        return false;
    }
    const fec::MappingTable& table = sources_.mapping().table;
    review::Override entry;
    try {
        entry = review::parseOverrideValues(
            table.combined[static_cast<std::size_t>(row)].source.label, values.toStdString());
        for (const auto& [name, value] : entry.values) {
            if (std::find(table.targetParameters.begin(), table.targetParameters.end(), name) ==
                table.targetParameters.end()) {
                throw Error::atField("review", "overrides/" + entry.label,
                                     "'" + name + "' is not a parameter of " + table.targetFace);
            }
        }
    } catch (const Error& error) {
        setMessage(QString::fromUtf8(error.what()));
        fillLookupTable();  // back to what the Review node says
        return false;
    }
    const auto lines = review::withOverride(sources_.mapping().overrides, entry);
    QStringList list;
    for (const std::string& line : lines) {
        list << text(line);
    }
    setMessage(tr("override of %1: %2 (re-run Review to apply)")
                   .arg(text(entry.label), text(review::formatOverride(entry))));
    emit overridesEdited(sources_.reviewNode, list);
    return true;
}

bool ReviewWidget::clearOverride(int row) {
    if (!sources_.ready() || row < 0 ||
        row >= static_cast<int>(sources_.mapping().table.combined.size())) {
        return false;
    }
    const std::string label =
        sources_.mapping().table.combined[static_cast<std::size_t>(row)].source.label;
    const auto lines = review::withoutOverride(sources_.mapping().overrides, label);
    if (lines.size() == sources_.mapping().overrides.size()) {
        return false;
    }
    QStringList list;
    for (const std::string& line : lines) {
        list << text(line);
    }
    emit overridesEdited(sources_.reviewNode, list);
    return true;
}

void ReviewWidget::fillError() {
    const FaceModel* face = sources_.sourceModel();
    const pipeline::Analysis* analysis = sources_.analysisValue();
    if (!sources_.ready() || face == nullptr || analysis == nullptr) {
        errorLegend_->setText(tr("No mapping to show."));
        return;
    }
    const Eigen::VectorXd errors =
        review::sourceVertexErrors(*analysis, sources_.mapping().table, face->vertexCount());
    double maximum = 0.0;
    int used = 0;
    for (int v = 0; v < errors.size(); ++v) {
        if (!std::isnan(errors[v])) {
            maximum = std::max(maximum, errors[v]);
            ++used;
        }
    }
    errorViewport_->setMesh(face->neutral);
    errorViewport_->scene().setScalars(errors, 0.0, maximum > 0 ? maximum : 1.0);
    errorViewport_->scene().setVertexPointsVisible(true, 5.0, std::nullopt);
    errorViewport_->requestRender();
    errorLegend_->setText(tr("Reconstruction error per vertex of %1 (fit_map's term), %2 vertices "
                             "in mapped regions: dark blue 0 -> red %3. Grey: in no mapped region.")
                              .arg(text(face->name))
                              .arg(used)
                              .arg(maximum, 0, 'g', 3));
}

void ReviewWidget::setComparison(const fec::MappingTable& other, const QString& caption) {
    other_ = other;
    otherCaption_ = caption;
    ++generation_;  // comparison images of the previous other run are stale
    comparisonImages_.clear();
    fillComparison();
    tabs_->setCurrentIndex(3);
}

bool ReviewWidget::loadComparison(const QString& path) {
    try {
        const std::filesystem::path file = review::comparisonTableFile(path.toStdString());
        setComparison(fec::loadMappingTable(file), QString::fromStdString(file.string()));
    } catch (const Error& error) {
        setMessage(QString::fromUtf8(error.what()));
        return false;
    }
    return true;
}

void ReviewWidget::fillComparison() {
    comparison_->clear();
    comparison_->setRowCount(0);
    pairComparison_.clear();
    if (!sources_.ready() || !other_) {
        comparison_->setColumnCount(0);
        fillCompareGrid();
        return;
    }
    pairComparison_ = review::comparePairs(sources_.mapping().table, *other_);
    const auto rows = review::compareRuns(sources_.mapping().table, *other_);
    const QStringList headers{
        tr("Region"),          tr("Fitness (this run)"), tr("Fitness (other)"),
        tr("Restored (this)"), tr("Restored (other)"),   tr("Unique (this)"),
        tr("Unique (other)"),  tr("Failed (this)"),      tr("Failed (other)")};
    comparison_->setColumnCount(static_cast<int>(headers.size()));
    comparison_->setHorizontalHeaderLabels(headers);
    comparison_->setRowCount(static_cast<int>(rows.size()));
    const auto cell = [](const std::optional<fec::FitnessParts>& parts, int what) {
        if (!parts) {
            return QStringLiteral("-");
        }
        switch (what) {
            case 0:
                return QString::number(parts->fitness, 'f', 3);
            case 1:
                return QStringLiteral("%1 of %2").arg(parts->nRestored).arg(parts->m1);
            case 2:
                return QStringLiteral("%1 of %2").arg(parts->m2).arg(parts->nEb);
            default:
                return QString::number(parts->failedForward);
        }
    };
    for (std::size_t r = 0; r < rows.size(); ++r) {
        const int row = static_cast<int>(r);
        comparison_->setItem(row, 0, new QTableWidgetItem(text(rows[r].region)));
        for (int what = 0; what < 4; ++what) {
            comparison_->setItem(row, 1 + 2 * what,
                                 new QTableWidgetItem(cell(rows[r].first, what)));
            comparison_->setItem(row, 2 + 2 * what,
                                 new QTableWidgetItem(cell(rows[r].second, what)));
        }
        if (rows[r].first && rows[r].second && rows[r].first->fitness != rows[r].second->fitness) {
            const bool better = rows[r].first->fitness < rows[r].second->fitness;
            comparison_->item(row, better ? 1 : 2)->setBackground(QColor(170, 230, 170));
        }
    }
    comparison_->resizeColumnsToContents();
    setMessage(tr("compared with %1 (green: the lower fitness)").arg(otherCaption_));
    fillCompareGrid();
}

void ReviewWidget::fillCompareGrid() {
    compareGrid_->clear();
    compareGrid_->setRowCount(0);
    const QString region = shownRegion();
    const auto found = std::find_if(
        pairComparison_.begin(), pairComparison_.end(),
        [&](const review::RegionPairComparison& r) { return text(r.region) == region; });
    if (found == pairComparison_.end()) {
        compareGrid_->setColumnCount(0);
        compareLegend_->setText(other_ ? tr("%1 is not mapped by either run").arg(region)
                                       : tr("Load a second run to see both pair grids."));
        return;
    }
    compareGrid_->setColumnCount(3);
    compareGrid_->setHorizontalHeaderLabels(
        {tr("Source"), tr("This run's target"), tr("Other run's target")});
    compareGrid_->setRowCount(static_cast<int>(found->rows.size()));
    const auto cached = comparisonImages_.find(region);
    const auto targetText = [this](bool listed, const std::optional<fec::ExpressionRef>& target) {
        if (!listed) {
            return tr("(not in this run)");
        }
        return target ? text(review::describeExpression(*target)) : tr("failed");
    };
    for (std::size_t k = 0; k < found->rows.size(); ++k) {
        const review::PairComparisonRow& row = found->rows[k];
        const int r = static_cast<int>(k);
        const QString cells[3] = {text(review::describeExpression(row.source)),
                                  targetText(row.inFirst, row.first),
                                  targetText(row.inSecond, row.second)};
        for (int column = 0; column < 3; ++column) {
            auto* item = new QTableWidgetItem(cells[column]);
            item->setData(Qt::UserRole, text(row.source.label));
            item->setData(Qt::UserRole + 1, row.differs);
            item->setTextAlignment(Qt::AlignHCenter | Qt::AlignBottom);
            if (row.differs) {
                item->setBackground(QColor(255, 200, 190));
                item->setForeground(QColor(60, 0, 0));
            }
            const int image = 3 * r + column;
            if (cached != comparisonImages_.end() && image < cached->second.size()) {
                item->setIcon(QIcon(QPixmap::fromImage(cached->second[image])));
            }
            compareGrid_->setItem(r, column, item);
        }
    }
    compareLegend_->setText(tr("%1: %2 of %3 rows differ (red) between this run and %4")
                                .arg(region)
                                .arg(found->differing())
                                .arg(found->rows.size())
                                .arg(otherCaption_));
    if (cached == comparisonImages_.end()) {
        startComparisonImages(region);
    }
}

bool ReviewWidget::comparisonImagesReady() const {
    const auto found = comparisonImages_.find(shownRegion());
    return found != comparisonImages_.end() && compareGrid_->rowCount() * 3 == found->second.size();
}

void ReviewWidget::startComparisonImages(const QString& region) {
    if (!sources_.sourceModel() || !sources_.targetModel() || !sources_.sourceExpressions() ||
        !sources_.targetExpressions()) {
        return;
    }
    const auto found = std::find_if(
        pairComparison_.begin(), pairComparison_.end(),
        [&](const review::RegionPairComparison& r) { return text(r.region) == region; });
    if (found == pairComparison_.end()) {
        return;
    }
    const unsigned generation = generation_;
    QPointer<ReviewWidget> self(this);
    pool_.start([self, generation, region, sources = sources_, rows = found->rows] {
        constexpr int cell = 150;
        QList<QImage> images;
        QString error;
        try {
            render::OffscreenRenderer renderer;
            for (const review::PairComparisonRow& row : rows) {
                const QImage strip = toQImage(review::renderComparisonRow(
                    renderer, sources, row, "other", cell, cell, false));
                for (int column = 0; column < 3; ++column) {
                    images.push_back(strip.copy(column * cell, 0, cell, strip.height()));
                }
            }
        } catch (const std::exception& e) {
            error = QString::fromUtf8(e.what());
        }
        if (self) {
            QMetaObject::invokeMethod(
                self.data(),
                [self, generation, region, images, error] {
                    if (self) {
                        self->onComparisonImages(generation, region, images, error);
                    }
                },
                Qt::QueuedConnection);
        }
    });
}

void ReviewWidget::onComparisonImages(unsigned generation, const QString& region,
                                      const QList<QImage>& images, const QString& error) {
    if (generation != generation_) {
        return;
    }
    if (!error.isEmpty()) {
        setMessage(tr("comparison images of %1: %2").arg(region, error));
        return;
    }
    comparisonImages_[region] = images;
    if (region == shownRegion()) {
        for (int r = 0; r < compareGrid_->rowCount(); ++r) {
            for (int column = 0; column < 3 && 3 * r + column < images.size(); ++column) {
                if (QTableWidgetItem* item = compareGrid_->item(r, column)) {
                    item->setIcon(QIcon(QPixmap::fromImage(images[3 * r + column])));
                }
            }
        }
    }
    emit comparisonRendered(region, compareGrid_->rowCount());
}

bool ReviewWidget::exportTo(const QString& folder) {
    if (!sources_.ready()) {
        setMessage(tr("nothing to export: run the Review node first"));
        return false;
    }
    try {
        const review::ExportSummary summary =
            review::writeReviewExport(sources_, curves_, folder.toStdString());
        setMessage(tr("wrote %1 (%2 pair images, %3 charts)")
                       .arg(QString::fromStdString(summary.report.string()))
                       .arg(summary.pairImages)
                       .arg(summary.charts));
        emit exported(QString::fromStdString(summary.report.string()));
    } catch (const std::exception& error) {
        setMessage(QString::fromUtf8(error.what()));
        return false;
    }
    return true;
}

}  // namespace fm::ui
