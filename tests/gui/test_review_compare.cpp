// Issue 6's second half under Xvfb: two training runs' pair grids side by side (rows matched
// by source expression, the differing rows marked, images rendered off the GUI thread);
// labelling as soon as the face is loaded, without running the mapping; the brush circle that
// follows the mouse and Ctrl+wheel; the Labelling dock at about 420 px in a 1280 x 800 window.

#include <QDockWidget>
#include <QSignalSpy>
#include <QSlider>
#include <QTabWidget>
#include <QTableWidget>
#include <QWheelEvent>
#include <QtTest>
#include <filesystem>
#include <map>

#include "facemap/pipeline/evaluator.hpp"
#include "facemap/pipeline/node_kinds.hpp"
#include "facemap/pipeline/project.hpp"
#include "facemap/plugin/plugin_manager.hpp"
#include "facemap/review/review_data.hpp"
#include "facemap/ui/face_viewport.hpp"
#include "facemap/ui/labelling_widget.hpp"
#include "facemap/ui/main_window.hpp"
#include "facemap/ui/pipeline_runner.hpp"
#include "facemap/ui/review_docks.hpp"
#include "facemap/ui/review_widget.hpp"
#include "shared_plugins.hpp"

namespace {

namespace fs = std::filesystem;

// Source label -> target label ("" failed) of one region's forward pairs.
std::map<std::string, std::string> targets(const fm::fec::MappingTable& table,
                                           const std::string& region) {
    std::map<std::string, std::string> result;
    for (const fm::fec::RegionMapping& mapping : table.regions) {
        if (mapping.region == region) {
            for (const fm::fec::MappingPair& pair : mapping.forward) {
                result[pair.source.label] = pair.target ? pair.target->label : std::string();
            }
        }
    }
    return result;
}

fs::path out(const std::string& name) {
    return fs::path(FACEMAP_BINARY_DIR) / "tests" / name;
}

}  // namespace

class TestReviewCompare : public QObject {
    Q_OBJECT

  public:
    static void initMain() { fm::ui::setDefaultSurfaceFormat(); }

  private slots:
    void twoTrainingRunsSideBySide() {
        const fm::pipeline::NodeRegistry registry =
            fm::pipeline::standardNodeRegistry(fm::test::sharedPlugins());
        fm::pipeline::Graph graph(registry);
        fm::pipeline::loadProject(fs::path(FACEMAP_TEST_DATA) / "pipelines/small-report.fmproj",
                                  graph);
        const fm::pipeline::NodeId review = fm::review::findNodeOfKind(graph, "review");
        const fm::pipeline::NodeId pso = fm::review::findNodeOfKind(graph, "pso-training");
        fm::pipeline::Evaluator evaluator(graph);
        QVERIFY(evaluator.run({review}));
        const fm::fec::MappingTable seed1 =
            fm::review::collectReviewSources(graph, evaluator, review).mapping().table;
        graph.setSetting(pso, "seed", 2);
        QVERIFY(evaluator.run({review}));

        fm::ui::ReviewWidget widget;
        widget.resize(900, 900);
        widget.show();
        QVERIFY(QTest::qWaitForWindowExposed(&widget));
        widget.setSources(fm::review::collectReviewSources(graph, evaluator, review));
        const fm::fec::MappingTable seed2 = widget.sources().mapping().table;
        QSignalSpy rendered(&widget, &fm::ui::ReviewWidget::comparisonRendered);
        widget.setComparison(seed1, QStringLiteral("seed 1"));
        QCOMPARE(widget.tabs()->currentIndex(), 3);

        int differingRegions = 0;
        for (const QString& region : {QStringLiteral("jaw"), QStringLiteral("left_eyebrow")}) {
            widget.showRegion(region);
            QTRY_VERIFY_WITH_TIMEOUT(widget.comparisonImagesReady(), 60000);
            // Expected, from the two tables directly: this run's order, its targets beside
            // the other run's, a row differing where the target labels do.
            const auto mine = targets(seed2, region.toStdString());
            const auto other = targets(seed1, region.toStdString());
            const fm::fec::RegionMapping& mapping =
                *std::find_if(seed2.regions.begin(), seed2.regions.end(),
                              [&](const auto& m) { return m.region == region.toStdString(); });
            QTableWidget* grid = widget.compareGrid();
            QCOMPARE(grid->columnCount(), 3);
            QCOMPARE(grid->rowCount(), static_cast<int>(mapping.forward.size()));
            int differing = 0;
            for (int row = 0; row < grid->rowCount(); ++row) {
                const std::string source =
                    mapping.forward[static_cast<std::size_t>(row)].source.label;
                QCOMPARE(grid->item(row, 0)->data(Qt::UserRole).toString().toStdString(), source);
                const bool differs = mine.at(source) != other.at(source);
                QCOMPARE(grid->item(row, 1)->data(Qt::UserRole + 1).toBool(), differs);
                QCOMPARE(grid->item(row, 2)->data(Qt::UserRole + 1).toBool(), differs);
                QCOMPARE(grid->item(row, 1)->text() == QStringLiteral("failed"),
                         mine.at(source).empty());
                QCOMPARE(grid->item(row, 2)->text() == QStringLiteral("failed"),
                         other.at(source).empty());
                for (int column = 0; column < 3; ++column) {
                    QVERIFY(!grid->item(row, column)->icon().isNull());
                }
                differing += differs ? 1 : 0;
            }
            differingRegions += differing > 0 ? 1 : 0;
            for (int row = 0; row < grid->rowCount(); ++row) {  // show a differing row
                if (grid->item(row, 1)->data(Qt::UserRole + 1).toBool()) {
                    grid->scrollToItem(grid->item(row, 0), QAbstractItemView::PositionAtTop);
                    break;
                }
            }
            QTest::qWait(100);
            widget.grab().save(QString::fromStdString(
                out("review-compare-" + region.toStdString() + ".png").string()));
        }
        QVERIFY(rendered.count() >= 2);
        // Two seeds of 4 particles x 4 iterations do not agree everywhere.
        QVERIFY(differingRegions > 0);

        // A run against itself: nothing to highlight.
        widget.setComparison(seed2, QStringLiteral("itself"));
        widget.showRegion(QStringLiteral("jaw"));
        for (int row = 0; row < widget.compareGrid()->rowCount(); ++row) {
            QVERIFY(!widget.compareGrid()->item(row, 1)->data(Qt::UserRole + 1).toBool());
        }
    }

    // Review > Label Source Face on a fresh project: only the Load face node runs.
    void labellingNeedsOnlyTheLoadedFace() {
        const fm::pipeline::NodeRegistry registry =
            fm::pipeline::standardNodeRegistry(fm::test::sharedPlugins());
        fm::ui::MainWindow window(registry);
        window.setInteractive(false);
        window.resize(1280, 800);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QVERIFY(window.openProject(QString::fromStdString(
            (fs::path(FACEMAP_RESOURCES) / "pipelines/candide3-to-waters.fmproj").string())));
        auto* docks = window.findChild<fm::ui::ReviewDocks*>();
        QVERIFY(docks != nullptr);
        fm::ui::LabellingWidget* labelling = docks->labelling();
        QVERIFY(labelling->face() == nullptr);
        QVERIFY(docks->labelFace(0));
        QTRY_VERIFY_WITH_TIMEOUT(labelling->face() != nullptr, 30000);
        QCOMPARE(labelling->face()->vertexCount(), 113);  // CANDIDE-3
        QVERIFY(!labelling->labels().regions.empty());    // its shipped labels
        const fm::pipeline::Evaluator& evaluator = window.runner()->evaluator();
        for (const char* kind : {"extract", "static-analysis", "pso-training", "export"}) {
            const fm::pipeline::NodeId node = fm::review::findNodeOfKind(window.graph(), kind);
            QCOMPARE(evaluator.computeCount(node), 0);
        }
        QVERIFY(docks->labellingDock()->isVisible());

        // It labels: a click on a front vertex adds it to the current region.
        QTest::qWait(200);
        int vertex = -1;
        for (int v = 0; v < labelling->face()->vertexCount() && vertex < 0; ++v) {
            const QPoint at = labelling->viewport()->vertexPosition(v).toPoint();
            if (labelling->viewport()->rect().contains(at) &&
                labelling->viewport()->vertexAt(at) == v) {
                vertex = v;
            }
        }
        QVERIFY(vertex >= 0);
        QVERIFY(labelling->createRegion(QStringLiteral("test_region")));
        QTest::mouseClick(labelling->viewport(), Qt::LeftButton, Qt::NoModifier,
                          labelling->viewport()->vertexPosition(vertex).toPoint());
        QCOMPARE(labelling->lastPickedVertex(), vertex);
        QCOMPARE(labelling->labels().find("test_region")->vertices, std::vector<int>{vertex});

        // The brush circle follows the mouse; Ctrl+wheel and the slider change its radius.
        labelling->setTool(fm::ui::LabellingWidget::Tool::Brush);
        const QPoint hover = labelling->viewport()->rect().center() + QPoint(30, -20);
        QTest::mouseMove(labelling->viewport(), hover);
        QTRY_VERIFY(labelling->brushCursorVisible());
        QCOMPARE(labelling->brushCursorCentre(), hover);
        QCOMPARE(labelling->brushCursorRadius(), labelling->brushRadius());
        const int before = labelling->brushRadius();
        QWheelEvent wheel(QPointF(hover), labelling->viewport()->mapToGlobal(QPointF(hover)),
                          QPoint(), QPoint(0, 120), Qt::NoButton, Qt::ControlModifier,
                          Qt::NoScrollPhase, false);
        QApplication::sendEvent(labelling->viewport(), &wheel);
        QCOMPARE(labelling->brushRadius(), before + 2);
        labelling->brushSlider()->setValue(40);
        QCOMPARE(labelling->brushRadius(), 40);
        QCOMPARE(labelling->brushCursorRadius(), 40);
        labelling->setTool(fm::ui::LabellingWidget::Tool::Pick);
        QVERIFY(!labelling->brushCursorVisible());
        labelling->setTool(fm::ui::LabellingWidget::Tool::Brush);
        QTest::mouseMove(labelling->viewport(), hover);
        QTRY_VERIFY(labelling->brushCursorVisible());

        // The dock at 420 px of a 1280 x 800 window: everything fits.
        window.resizeDocks({docks->labellingDock()}, {420}, Qt::Horizontal);
        QTest::qWait(300);
        QVERIFY2(labelling->minimumSizeHint().width() <= 420,
                 qPrintable(QString::number(labelling->minimumSizeHint().width())));
        QVERIFY(labelling->width() <= 440);
        // The Labelling dock beside the faces and parameters still fits an 800 px screen.
        QVERIFY2(window.minimumSizeHint().height() <= 800,
                 qPrintable(QString::number(window.minimumSizeHint().height())));
        window.resize(1280, 800);
        QTest::qWait(200);
        QCOMPARE(window.height(), 800);
        window.grab().save(QString::fromStdString(out("labelling-dock-420.png").string()));
        labelling->grab().save(QString::fromStdString(out("labelling-brush.png").string()));
    }
};

QTEST_MAIN(TestReviewCompare)
#include "test_review_compare.moc"
