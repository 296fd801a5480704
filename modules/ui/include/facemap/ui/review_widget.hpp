#pragma once
// The supervisor's review of a mapping (thesis Figs. 33-34, Appendix 2): per region a grid of
// the mapping pairs (source above, target below, parameters and intensities in the captions),
// rendered offscreen on a worker thread; the failed mappings; the per-vertex reconstruction
// error as colour on the source face; the combined lookup table, editable (an edit becomes an
// override of the Review node, marked in the table, used by Export); two runs side by side;
// and the whole export (tables, pair images, charts, report.html) in one go.

#include <QString>
#include <QStringList>
#include <QThreadPool>
#include <QWidget>
#include <map>
#include <optional>

#include "facemap/fec/mapping_table.hpp"
#include "facemap/review/review_data.hpp"

class QComboBox;
class QLabel;
class QListWidget;
class QPushButton;
class QTableWidget;
class QTabWidget;

namespace fm::ui {

class FaceViewport;

class ReviewWidget : public QWidget {
    Q_OBJECT
  public:
    explicit ReviewWidget(QWidget* parent = nullptr);
    ~ReviewWidget() override;  // waits for a thumbnail job

    // A Review node's result and what it was made from (collectReviewSources). An empty
    // `sources` clears the views.
    void setSources(review::ReviewSources sources);
    [[nodiscard]] const review::ReviewSources& sources() const { return sources_; }
    void setTrainingCurves(review::TrainingCurves curves) { curves_ = std::move(curves); }

    // The second run of the side-by-side comparison: a mapping table, e.g. another training's.
    void setComparison(const fec::MappingTable& other, const QString& caption);
    // A facemap.mapping-table file, or a run's output folder holding one.
    bool loadComparison(const QString& path);
    // The shown region's pairs of both runs, row by row (source | this run | other run);
    // rows that differ have a red background and Qt::UserRole + 1 true on every cell.
    [[nodiscard]] QTableWidget* compareGrid() const { return compareGrid_; }
    // True once the shown region's comparison images are in the grid.
    [[nodiscard]] bool comparisonImagesReady() const;

    void showRegion(const QString& region);
    [[nodiscard]] QString shownRegion() const;
    // True once the shown region's thumbnails are in the grid.
    [[nodiscard]] bool thumbnailsReady() const;

    // A combined row's target as the user would type it in the table ("p=0.5, q=0.2");
    // emits overridesEdited with the Review node's new override lines. False on bad text.
    bool editCombinedRow(int row, const QString& text);
    bool clearOverride(int row);

    // Writes the export into `folder` (writeReviewExport). False with the error shown.
    bool exportTo(const QString& folder);

    [[nodiscard]] QComboBox* regionBox() const { return regionBox_; }
    [[nodiscard]] QListWidget* pairGrid() const { return pairGrid_; }
    [[nodiscard]] QListWidget* failedList() const { return failedList_; }
    [[nodiscard]] QTableWidget* lookupTable() const { return lookupTable_; }
    [[nodiscard]] QTableWidget* comparisonTable() const { return comparison_; }
    [[nodiscard]] FaceViewport* errorViewport() const { return errorViewport_; }
    [[nodiscard]] QTabWidget* tabs() const { return tabs_; }
    [[nodiscard]] QString message() const;

  signals:
    void overridesEdited(int reviewNode, const QStringList& lines);
    void thumbnailsRendered(const QString& region, int count);
    void comparisonRendered(const QString& region, int rows);
    void exported(const QString& report);

  private:
    void fillRegion();
    void fillLookupTable();
    void fillComparison();
    void fillCompareGrid();
    void startComparisonImages(const QString& region);
    void onComparisonImages(unsigned generation, const QString& region, const QList<QImage>& images,
                            const QString& error);
    void fillError();
    void startThumbnails(const QString& region);
    void onThumbnails(unsigned generation, const QString& region, const QList<QImage>& images,
                      const QString& error);
    void setMessage(const QString& text);

    review::ReviewSources sources_;
    review::TrainingCurves curves_;
    std::vector<review::RegionPairs> pairs_;
    std::map<QString, QList<QImage>> thumbnails_;
    std::optional<fec::MappingTable> other_;
    std::vector<review::RegionPairComparison> pairComparison_;
    std::map<QString, QList<QImage>> comparisonImages_;  // 3 per row
    QString otherCaption_;
    unsigned generation_ = 0;
    QThreadPool pool_;
    bool filling_ = false;

    QTabWidget* tabs_ = nullptr;
    QComboBox* regionBox_ = nullptr;
    QListWidget* pairGrid_ = nullptr;
    QListWidget* failedList_ = nullptr;
    QTableWidget* lookupTable_ = nullptr;
    QTableWidget* comparison_ = nullptr;
    QTableWidget* compareGrid_ = nullptr;
    QLabel* compareLegend_ = nullptr;
    FaceViewport* errorViewport_ = nullptr;
    QLabel* errorLegend_ = nullptr;
    QLabel* status_ = nullptr;
};

}  // namespace fm::ui
