// Labelling and review widgets under a real X server (Xvfb): scripted clicks, a box drag and a
// brush stroke on a flat grid whose vertex positions are known; picking on a deformed
// CANDIDE-3; labels save/load and undo; the review of the shipped example run (its grid holds
// the pairs the mapping table lists) and an override that survives a project save and reload.

#include <QComboBox>
#include <QListWidget>
#include <QSignalSpy>
#include <QSlider>
#include <QTableWidget>
#include <QUndoStack>
#include <QtTest>
#include <filesystem>

#include "facemap/core/face_model.hpp"
#include "facemap/fec/mapping_table_io.hpp"
#include "facemap/io/documents.hpp"
#include "facemap/pipeline/node_kinds.hpp"
#include "facemap/pipeline/project.hpp"
#include "facemap/plugin/plugin_manager.hpp"
#include "facemap/review/review_data.hpp"
#include "facemap/ui/face_viewport.hpp"
#include "facemap/ui/labelling_widget.hpp"
#include "facemap/ui/main_window.hpp"
#include "facemap/ui/node_editor_model.hpp"
#include "facemap/ui/review_widget.hpp"
#include "grid_mesh.hpp"
#include "shared_plugins.hpp"

namespace {

namespace fs = std::filesystem;

// A flat (n+1) x (n+1) grid over [-1, 1]^2 as a face with no parameters.
std::shared_ptr<fm::FaceModel> gridFace(int n) {
    auto face = std::make_shared<fm::FaceModel>();
    face->name = "grid";
    face->neutral = fm::test::gridMesh(n);
    return face;
}

fm::RegionSet oneRegion(const std::string& name) {
    fm::RegionSet set;
    fm::Region region;
    region.name = name;
    region.colour = {230, 60, 60};
    set.regions.push_back(region);
    return set;
}

QPoint at(const fm::ui::LabellingWidget& widget, int vertex) {
    return widget.viewport()->vertexPosition(vertex).toPoint();
}

}  // namespace

class TestLabellingReview : public QObject {
    Q_OBJECT

  public:
    static void initMain() { fm::ui::setDefaultSurfaceFormat(); }

  private:
    void showGrid(fm::ui::LabellingWidget& widget, const std::shared_ptr<fm::FaceModel>& face) {
        widget.resize(900, 600);
        widget.setFace(face.get(), face, oneRegion("mouth"));
        widget.show();
        QVERIFY(QTest::qWaitForWindowExposed(&widget));
        QTest::qWait(50);
    }

  private slots:
    void aScriptedClickPicksTheVertexUnderIt() {
        const auto face = gridFace(8);
        fm::ui::LabellingWidget widget;
        showGrid(widget, face);
        // Vertex 40 is the centre of the 9 x 9 grid; 41 its right neighbour.
        const QPoint centre = at(widget, 40);
        const QPoint right = at(widget, 41);
        QVERIFY(right.x() - centre.x() > 10);
        QTest::mouseClick(widget.viewport(), Qt::LeftButton, Qt::NoModifier, centre);
        QCOMPARE(widget.lastPickedVertex(), 40);
        QCOMPARE(widget.labels().find("mouth")->vertices, std::vector<int>{40});
        // Slightly off the vertex, still nearer to it than to any other corner.
        QTest::mouseClick(widget.viewport(), Qt::LeftButton, Qt::NoModifier, right + QPoint(-3, 2));
        QCOMPARE(widget.lastPickedVertex(), 41);
        QCOMPARE(widget.labels().find("mouth")->vertices, (std::vector<int>{40, 41}));
        // Shift+click removes; the status names the vertex and the counts.
        QTest::mouseClick(widget.viewport(), Qt::LeftButton, Qt::ShiftModifier, centre);
        QCOMPARE(widget.labels().find("mouth")->vertices, std::vector<int>{41});
        QVERIFY2(widget.statusText().contains(QStringLiteral("vertex 40 in no region")),
                 qPrintable(widget.statusText()));
        QVERIFY(widget.statusText().contains(QStringLiteral("81 vertices")));
        QVERIFY(widget.statusText().contains(QStringLiteral("mouth (1 vertices)")));
        // Undo, redo.
        widget.undoStack()->undo();
        QCOMPARE(widget.labels().find("mouth")->vertices, (std::vector<int>{40, 41}));
        widget.undoStack()->undo();
        QCOMPARE(widget.labels().find("mouth")->vertices, std::vector<int>{40});
        widget.undoStack()->redo();
        QCOMPARE(widget.labels().find("mouth")->vertices, (std::vector<int>{40, 41}));
    }

    void boxSelectionSelectsTheVerticesInside() {
        const auto face = gridFace(8);
        fm::ui::LabellingWidget widget;
        showGrid(widget, face);
        widget.setTool(fm::ui::LabellingWidget::Tool::Box);
        // From just outside vertex 10 (column 1, row 1) to just outside vertex 34 (column 7,
        // row 3): columns 1..7 x rows 1..3 = 21 vertices.
        const QPoint from = at(widget, 10) + QPoint(-4, 4);
        const QPoint to = at(widget, 34) + QPoint(4, -4);
        QTest::mousePress(widget.viewport(), Qt::LeftButton, Qt::NoModifier, from);
        QTest::mouseMove(widget.viewport(), (from + to) / 2);
        QTest::mouseMove(widget.viewport(), to);
        QTest::mouseRelease(widget.viewport(), Qt::LeftButton, Qt::NoModifier, to);
        const std::vector<int>& chosen = widget.labels().find("mouth")->vertices;
        QCOMPARE(chosen.size(), std::size_t{21});
        QCOMPARE(chosen.front(), 10);
        QCOMPARE(chosen.back(), 34);
        QCOMPARE(widget.undoStack()->count(), 1);  // one gesture, one undo step

        // The brush with a radius below the grid spacing: a stroke along row 6.
        widget.setTool(fm::ui::LabellingWidget::Tool::Brush);
        const int spacing = at(widget, 41).x() - at(widget, 40).x();
        widget.setBrushRadius(spacing / 3);
        const QPoint start = at(widget, 56);  // row 6, column 2
        const QPoint end = at(widget, 58);    // row 6, column 4
        QTest::mousePress(widget.viewport(), Qt::LeftButton, Qt::NoModifier, start);
        for (int step = 1; step <= 8; ++step) {
            QTest::mouseMove(widget.viewport(), start + (end - start) * step / 8);
        }
        QTest::mouseRelease(widget.viewport(), Qt::LeftButton, Qt::NoModifier, end);
        const std::vector<int>& after = widget.labels().find("mouth")->vertices;
        QCOMPARE(after.size(), std::size_t{24});
        QVERIFY(std::binary_search(after.begin(), after.end(), 57));
    }

    void boxSelectionLeavesOutHiddenVertices() {
        // Two 9 x 9 grids, the second 0.5 behind the first: seen from the front, perspective
        // draws it smaller, inside the first, so every one of its vertices is hidden.
        auto face = gridFace(8);
        fm::Mesh& mesh = face->neutral;
        const int front = static_cast<int>(mesh.vertices.rows());
        fm::Positions both(2 * front, 3);
        both << mesh.vertices, mesh.vertices;
        both.bottomRows(front).col(2).array() -= 0.5;
        const std::size_t triangles = mesh.triangles.size();
        for (std::size_t t = 0; t < triangles; ++t) {
            fm::Triangle back = mesh.triangles[t];
            for (int& corner : back) {
                corner += front;
            }
            mesh.triangles.push_back(back);
        }
        mesh.vertices = both;
        fm::ui::LabellingWidget widget;
        showGrid(widget, face);
        const QRect all(QPoint(0, 0), widget.viewport()->size());
        QVERIFY(widget.frontOnly());
        const std::vector<int> seen = widget.verticesInBox(all);
        QCOMPARE(seen.size(), std::size_t(front));
        QCOMPARE(seen.back(), front - 1);
        widget.setFrontOnly(false);
        QCOMPARE(widget.verticesInBox(all).size(), std::size_t(2 * front));
    }

    void regionsAreCreatedRenamedDeletedAndLabelsRoundTrip() {
        const auto face = gridFace(4);
        fm::ui::LabellingWidget widget;
        showGrid(widget, face);
        QVERIFY(widget.createRegion(QStringLiteral("jaw")));
        QVERIFY(!widget.createRegion(QStringLiteral("jaw")));  // duplicate: refused
        QCOMPARE(widget.currentRegion(), QStringLiteral("jaw"));
        QVERIFY(widget.applyToCurrentRegion({0, 1, 2, 24}, false));
        QVERIFY(widget.renameRegion(QStringLiteral("jaw"), QStringLiteral("chin")));
        QVERIFY(widget.createRegion(QStringLiteral("spare")));
        QVERIFY(widget.deleteRegion(QStringLiteral("spare")));
        QCOMPARE(widget.regionList()->count(), 2);
        QVERIFY(
            widget.regionList()->item(1)->text().startsWith(QStringLiteral("chin  (4 vertices)")));
        QVERIFY(!widget.applyToCurrentRegion({25}, false));  // the grid has 25 vertices

        const QString path = QString::fromStdString(
            (fs::path(FACEMAP_BINARY_DIR) / "tests/labelling-round-trip.json").string());
        QVERIFY(widget.saveLabels(path));
        fm::ui::LabellingWidget other;
        other.setFace(face.get(), face, {});
        QVERIFY(other.loadLabels(path));
        QCOMPARE(other.labels().regions.size(), std::size_t{2});
        for (std::size_t r = 0; r < 2; ++r) {
            QCOMPARE(other.labels().regions[r].name, widget.labels().regions[r].name);
            QCOMPARE(other.labels().regions[r].colour, widget.labels().regions[r].colour);
            QCOMPARE(other.labels().regions[r].vertices, widget.labels().regions[r].vertices);
        }
        QCOMPARE(other.labels().find("chin")->vertices, (std::vector<int>{0, 1, 2, 24}));
        QCOMPARE(fm::io::loadRegions(path.toStdString()).vertexCount, 25);
        other.undoStack()->undo();  // loading is a step too
        QVERIFY(other.labels().regions.empty());
    }

    void pickingFollowsADeformedFace() {
        const fm::LoadedFace loaded = fm::test::sharedPlugins()->loadFace("candide3");
        std::shared_ptr<fm::FaceModel> face(loaded.model.get(), [](fm::FaceModel*) {});
        fm::ui::LabellingWidget widget;
        widget.resize(900, 700);
        widget.setFace(face.get(), face, *loaded.regions);
        widget.show();
        QVERIFY(QTest::qWaitForWindowExposed(&widget));
        const int jaw = face->parameterIndex("AUV11_jaw_drop");
        QVERIFY2(jaw >= 0, "CANDIDE-3 has a jaw drop");
        // The chin vertex that moves most when the jaw drops.
        const fm::Positions neutral = face->neutral.vertices;
        Eigen::VectorXd values = face->neutralValues();
        values[jaw] = face->parameters[static_cast<std::size_t>(jaw)].maximum;
        const fm::Positions dropped = face->deform(values);
        int moved = 0;
        for (int v = 1; v < face->vertexCount(); ++v) {
            if ((dropped.row(v) - neutral.row(v)).norm() >
                (dropped.row(moved) - neutral.row(moved)).norm()) {
                moved = v;
            }
        }
        const QPoint before = at(widget, moved);
        widget.setParameter(jaw, values[jaw]);
        QCOMPARE(widget.parameterSlider(jaw)->value(), widget.parameterSlider(jaw)->maximum());
        const QPoint after = at(widget, moved);
        QVERIFY2((after - before).manhattanLength() > 15,
                 "the jaw drop moves the vertex on screen");
        QVERIFY(widget.setCurrentRegion(QStringLiteral("jaw")));
        QTest::mouseClick(widget.viewport(), Qt::LeftButton, Qt::NoModifier, after);
        QCOMPARE(widget.lastPickedVertex(), moved);
        QVERIFY(widget.viewport()->vertexAt(before) != moved);
        widget.grab().save(QString::fromStdString(
            (fs::path(FACEMAP_BINARY_DIR) / "tests/labelling-widget.png").string()));
    }

    void theReviewGridHoldsTheExamplePairsAndAnOverrideSurvivesSaveAndReload() {
        const fm::pipeline::NodeRegistry registry =
            fm::pipeline::standardNodeRegistry(fm::test::sharedPlugins());
        fm::pipeline::Graph graph(registry);
        fm::pipeline::loadProject(
            fs::path(FACEMAP_RESOURCES) / "pipelines/candide3-to-waters.fmproj", graph);
        const fm::pipeline::NodeId review = fm::review::findNodeOfKind(graph, "review");
        fm::pipeline::Evaluator evaluator(graph);
        QVERIFY(evaluator.run({review}));
        fm::ui::ReviewWidget widget;
        widget.resize(1100, 800);
        widget.show();
        QVERIFY(QTest::qWaitForWindowExposed(&widget));
        QSignalSpy rendered(&widget, &fm::ui::ReviewWidget::thumbnailsRendered);
        widget.setSources(fm::review::collectReviewSources(graph, evaluator, review));
        const fm::fec::MappingTable table =
            widget.sources().mapping().table;  // a copy: outlives the sources
        QCOMPARE(widget.regionBox()->count(), 4);
        QCOMPARE(widget.shownRegion(), QStringLiteral("mouth"));
        QVERIFY(rendered.wait(60000));
        QVERIFY(widget.thumbnailsReady());
        const fm::fec::RegionMapping& mouth = table.regions.front();
        QCOMPARE(widget.pairGrid()->count(), mouth.parts.m1 - mouth.parts.failedForward);
        QCOMPARE(widget.failedList()->count(),
                 mouth.parts.failedForward + mouth.parts.failedBackward);
        int k = 0;
        for (const fm::fec::MappingPair& pair : mouth.forward) {
            if (pair.target) {
                QListWidgetItem* item = widget.pairGrid()->item(k++);
                QCOMPARE(item->data(Qt::UserRole).toString(),
                         QString::fromStdString(pair.source.label));
                QCOMPARE(item->data(Qt::UserRole + 1).toString(),
                         QString::fromStdString(pair.target->label));
                QVERIFY(!item->icon().isNull());
            }
        }
        widget.grab().save(QString::fromStdString(
            (fs::path(FACEMAP_BINARY_DIR) / "tests/review-widget.png").string()));

        // Edit the first combined row as a supervisor would, in the table cell.
        QSignalSpy edited(&widget, &fm::ui::ReviewWidget::overridesEdited);
        const std::string label = table.combined.front().source.label;
        const std::string parameter = table.targetParameters.at(2);
        widget.lookupTable()->item(0, 1)->setText(QString::fromStdString(parameter + "=0.625"));
        QCOMPARE(edited.count(), 1);
        const QStringList lines = edited.at(0).at(1).toStringList();
        QCOMPARE(lines.size(), 1);
        nlohmann::json json = nlohmann::json::array();
        for (const QString& line : lines) {
            json.push_back(line.toStdString());
        }
        graph.setSetting(review, "overrides", json);
        const fs::path project = fs::path(FACEMAP_BINARY_DIR) / "tests/review-gui-override.fmproj";
        fm::pipeline::saveProject(project, graph);

        fm::pipeline::Graph reloaded(registry);
        fm::pipeline::loadProject(project, reloaded);
        fm::pipeline::Evaluator again(reloaded);
        QVERIFY(again.run({review}));
        widget.setSources(fm::review::collectReviewSources(reloaded, again, review));
        QCOMPARE(widget.lookupTable()->item(0, 0)->text(), QString::fromStdString(label));
        QCOMPARE(widget.lookupTable()->item(0, 1)->text(),
                 QString::fromStdString(parameter + "=0.625"));
        QCOMPARE(widget.lookupTable()->item(0, 2)->text(), QStringLiteral("override"));
        int marked = 0;
        for (int row = 0; row < widget.lookupTable()->rowCount(); ++row) {
            marked += widget.lookupTable()->item(row, 2)->text() == QStringLiteral("override");
        }
        QCOMPARE(marked, 1);
        for (int tab : {1, 2}) {  // the error colours and the lookup table, to look at
            widget.tabs()->setCurrentIndex(tab);
            QTest::qWait(100);
            widget.grab().save(QString::fromStdString(
                (fs::path(FACEMAP_BINARY_DIR) / ("tests/review-tab" + std::to_string(tab) + ".png"))
                    .string()));
        }

        // Two runs side by side: the reloaded run against the table of the first.
        widget.setComparison(table, QStringLiteral("first run"));
        QCOMPARE(widget.comparisonTable()->rowCount(), 4);
        QCOMPARE(
            widget.comparisonTable()->item(0, 1)->text(),
            QString::number(widget.sources().mapping().table.regions[0].parts.fitness, 'f', 3));
    }
    // The studio: after a run the Review dock shows the example; a table edit becomes the
    // Review node's override, re-runs it, and the next full run's Export writes it.
    void theStudioReviewsTheRunAndExportsTheOverride() {
        const fm::pipeline::NodeRegistry registry =
            fm::pipeline::standardNodeRegistry(fm::test::sharedPlugins());
        fm::ui::MainWindow window(registry);
        window.setInteractive(false);
        window.resize(1500, 950);
        window.show();
        QVERIFY(window.openProject(QString::fromStdString(
            (fs::path(FACEMAP_RESOURCES) / "pipelines/candide3-to-waters.fmproj").string())));
        const fm::pipeline::NodeId exportNode =
            fm::review::findNodeOfKind(window.graph(), "export");
        const fs::path out = fs::path(FACEMAP_BINARY_DIR) / "tests/review-studio-export";
        fs::remove_all(out);
        QVERIFY(window.model().setSetting(exportNode, "folder", out.string()));
        QSignalSpy finished(&window, &fm::ui::MainWindow::runFinished);
        window.runPipeline();
        QVERIFY(finished.wait(120000));
        QCOMPARE(finished.takeFirst().at(0).toBool(), true);
        auto* review = window.findChild<fm::ui::ReviewWidget*>(QStringLiteral("review"));
        QVERIFY(review != nullptr);
        QCOMPARE(review->regionBox()->count(), 4);
        const std::string label = review->sources().mapping().table.combined.at(1).source.label;
        const std::string parameter = review->sources().mapping().table.targetParameters.at(0);

        review->lookupTable()->item(1, 1)->setText(QString::fromStdString(parameter + "=0.25"));
        QVERIFY(finished.wait(60000));  // the studio re-ran the Review node
        QCOMPARE(review->lookupTable()->item(1, 2)->text(), QStringLiteral("override"));
        window.runPipeline();
        QVERIFY(finished.wait(120000));
        const fm::fec::MappingTable exported = fm::fec::loadMappingTable(out / "mapping.json");
        // The Export node of the studio's run wrote the report and its images too.
        QVERIFY(fs::exists(out / "report.html"));
        QVERIFY(fs::exists(out / "training.png"));
        QVERIFY(!QImage(QString::fromStdString((out / "pairs/mouth-001.png").string())).isNull());
        QCOMPARE(exported.combined.at(1).source.label, label);
        QCOMPARE(exported.combined.at(1).target.size(), std::size_t{1});
        QCOMPARE(exported.combined.at(1).target[0].second, 0.25);

        auto* labelling = window.findChild<fm::ui::LabellingWidget*>(QStringLiteral("labelling"));
        QVERIFY(labelling != nullptr);
        QVERIFY(labelling->face() == nullptr);
    }
};

QTEST_MAIN(TestLabellingReview)
#include "test_labelling_review.moc"
