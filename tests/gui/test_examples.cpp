// The shipped examples in the studio with the real node kinds and faces: the CANDIDE-3 to
// Waters project runs to completion through the studio's runner (every node up to date, a
// review with mappings, output outside the resources); the viewports show the Load face
// outputs, the parameter sliders deform them live; the ARKit head is framed without its
// shoulders; slider events on the big ARKit face are coalesced.

#include <QCheckBox>
#include <QDockWidget>
#include <QLayout>
#include <QPushButton>
#include <QSignalSpy>
#include <QSlider>
#include <QStandardPaths>
#include <QStatusBar>
#include <QtTest>
#include <memory>

#include "facemap/core/face_model.hpp"
#include "facemap/pipeline/mapping_values.hpp"
#include "facemap/pipeline/node_kinds.hpp"
#include "facemap/plugin/plugin_manager.hpp"
#include "facemap/render/face_scene.hpp"
#include "facemap/ui/face_parameters_panel.hpp"
#include "facemap/ui/face_viewport.hpp"
#include "facemap/ui/main_window.hpp"
#include "facemap/ui/node_editor_scene.hpp"
#include "facemap/ui/pipeline_runner.hpp"
#include "files_under.hpp"

using fm::pipeline::NodeState;
using fm::pipeline::PortType;
using fm::ui::FaceParametersPanel;
using fm::ui::MainWindow;

namespace {

using fm::test::filesUnder;

double largestDifference(const fm::Positions& a, const fm::Positions& b) {
    return (a - b).cwiseAbs().maxCoeff();
}

// The first parameter of the face that moves some vertex when set to its maximum.
int movingParameter(const fm::FaceModel& model) {
    for (int p = 0; p < model.parameterCount(); ++p) {
        Eigen::VectorXd values = model.neutralValues();
        values[p] = model.parameters[static_cast<std::size_t>(p)].maximum;
        if (largestDifference(model.deform(values), model.neutral.vertices) > 1e-6) {
            return p;
        }
    }
    return -1;
}

}  // namespace

class TestExamples : public QObject {
    Q_OBJECT
    std::shared_ptr<fm::PluginManager> plugins_;
    std::unique_ptr<fm::pipeline::NodeRegistry> registry_;

  private slots:
    void initTestCase();
    void theWindowFitsASmallScreen();
    void candideToWatersRunsToAReviewWithMappings();
    void arkitHeadIsFramedWithoutItsShoulders();
    void sliderEventsOnTheArkitHeadAreCoalesced();
};

void TestExamples::initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName("FaceMapTests");
    QCoreApplication::setApplicationName("FaceMap Studio examples test");
    QDir(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation)).removeRecursively();
    plugins_ = std::make_shared<fm::PluginManager>();
    plugins_->loadDefaults();
    registry_ =
        std::make_unique<fm::pipeline::NodeRegistry>(fm::pipeline::standardNodeRegistry(plugins_));
}

void TestExamples::theWindowFitsASmallScreen() {
    MainWindow window(*registry_);
    window.setInteractive(false);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QString sizes;
    for (QDockWidget* dock : window.findChildren<QDockWidget*>()) {
        sizes += QString("%1 %2x%3 min %4x%5 visible %6\n")
                     .arg(dock->objectName())
                     .arg(dock->width())
                     .arg(dock->height())
                     .arg(dock->minimumSizeHint().width())
                     .arg(dock->minimumSizeHint().height())
                     .arg(dock->isVisible());
    }
    sizes += QString("window %1x%2 min %3x%4")
                 .arg(window.width())
                 .arg(window.height())
                 .arg(window.minimumSizeHint().width())
                 .arg(window.minimumSizeHint().height());
    // It opens at 1280 x 800 and could be smaller: every dock keeps a usable width.
    QVERIFY2(window.width() == 1280 && window.height() == 800, qPrintable(sizes));
    QVERIFY2(window.minimumSizeHint().width() <= 1280 && window.minimumSizeHint().height() <= 800,
             qPrintable(sizes));
    for (const char* name :
         {"paletteDock", "propertiesDock", "facesDock", "parametersDock", "trainingDock"}) {
        QVERIFY2(window.findChild<QDockWidget*>(name)->width() >= 180, name);
    }
}

void TestExamples::candideToWatersRunsToAReviewWithMappings() {
    const QString resources = QStringLiteral(FACEMAP_RESOURCES);
    const QStringList before = filesUnder(resources);
    MainWindow window(*registry_);
    window.setInteractive(false);
    window.setResourceDirectory(resources.toStdString());
    window.show();
    QVERIFY(window.openProject(resources + "/pipelines/candide3-to-waters.fmproj"));

    // A shipped example writes under the application's data folder, never among the resources.
    const QString output = window.outputDirectory();
    QVERIFY2(output.startsWith(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation)),
             qPrintable(output));
    QVERIFY(output.endsWith("/candide3-to-waters-output"));

    QSignalSpy finished(&window, &MainWindow::runFinished);
    window.runPipeline();
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 150000);
    QVERIFY(finished.first().at(0).toBool());
    QVERIFY2(window.statusBar()->currentMessage().contains(output),
             qPrintable(window.statusBar()->currentMessage()));

    auto& evaluator = window.runner()->evaluator();
    int review = 0;
    int analysis = 0;
    for (int id : window.graph().nodeIds()) {
        const QString title = QString::fromStdString(window.graph().node(id)->title);
        QVERIFY2(evaluator.status(id).state == NodeState::UpToDate, qPrintable(title));
        QVERIFY2(window.scene()->nodeStatus(id).state == NodeState::UpToDate, qPrintable(title));
        const auto& outputs = window.graph().kindOf(id).outputs;
        for (const auto& port : outputs) {
            review = port.type == PortType::Review ? id : review;
            analysis = port.type == PortType::Analysis ? id : analysis;
        }
    }
    QVERIFY(review != 0 && analysis != 0);
    const auto& problems = evaluator.output(analysis, 0)->as<fm::pipeline::Analysis>().problems;
    const auto& table = evaluator.output(review, 0)->as<fm::pipeline::MappingResult>().table;
    // A mapping for every analysed region, each with a pair per source expression, some of
    // them mapped; and the combined whole-face table.
    QCOMPARE(table.regions.size(), problems.size());
    QVERIFY(!table.regions.empty());
    for (std::size_t r = 0; r < table.regions.size(); ++r) {
        const auto& region = table.regions[r];
        QCOMPARE(region.forward.size(), problems[r].source().expressions.size());
        const auto mapped = std::count_if(region.forward.begin(), region.forward.end(),
                                          [](const auto& pair) { return pair.target.has_value(); });
        QVERIFY2(mapped > 0, region.region.c_str());
    }
    QVERIFY(!table.combined.empty());
    QVERIFY(QFile::exists(output + "/mapping.json"));
    QCOMPARE(filesUnder(resources), before);

    // The viewports show the Load face outputs: CANDIDE-3 and Waters' face, in region colours.
    const auto& sourceFace =
        fm::pipeline::faceModelOf(*evaluator.output(window.graph().nodeIds().front(), 0));
    QCOMPARE(sourceFace.name, std::string("candide3"));
    QCOMPARE(window.sourceViewport()->scene().vertexCount(), sourceFace.vertexCount());
    QVERIFY(window.targetViewport()->scene().vertexCount() > 0);
    QVERIFY(window.targetViewport()->scene().vertexCount() != sourceFace.vertexCount());
    const auto& colours = window.sourceViewport()->scene().vertexColours();
    QVERIFY(std::adjacent_find(colours.begin(), colours.end(), std::not_equal_to<>()) !=
            colours.end());

    // The sliders: the source face's parameters; moving one deforms the viewport's mesh.
    FaceParametersPanel* panel = window.parametersPanel();
    QCOMPARE(panel->faceCount(), 2);
    panel->setCurrentFace(0);
    const int parameter = movingParameter(sourceFace);
    QVERIFY(parameter >= 0);
    QSlider* slider = panel->slider(parameter);
    QVERIFY(slider != nullptr);
    QCOMPARE(slider->maximum(), FaceParametersPanel::kSliderSteps);
    const int deformations = panel->deformationCount();
    slider->setValue(FaceParametersPanel::kSliderSteps);  // as a drag to the end would
    QTRY_VERIFY(panel->deformationCount() > deformations && !panel->isDeforming());
    Eigen::VectorXd expected = sourceFace.neutralValues();
    expected[parameter] = sourceFace.parameters[static_cast<std::size_t>(parameter)].maximum;
    QCOMPARE(panel->values(0), expected);
    const fm::Positions& shown = window.sourceViewport()->scene().positions();
    QVERIFY(largestDifference(shown, sourceFace.deform(expected)) < 1e-12);
    QVERIFY(largestDifference(shown, sourceFace.neutral.vertices) > 1e-6);
    // The target keeps its own (neutral) values; Neutral puts the source back.
    QCOMPARE(panel->values(1), fm::pipeline::faceModelOf(*evaluator.output(2, 0)).neutralValues());
    auto* reset = panel->findChild<QPushButton*>("resetToNeutral");
    QVERIFY(reset != nullptr);
    reset->click();
    QTRY_VERIFY(!panel->isDeforming() &&
                largestDifference(window.sourceViewport()->scene().positions(),
                                  sourceFace.neutral.vertices) < 1e-12);
    QCOMPARE(slider->value(),
             static_cast<int>(
                 std::lround((sourceFace.parameters[static_cast<std::size_t>(parameter)].neutral -
                              sourceFace.parameters[static_cast<std::size_t>(parameter)].minimum) /
                             (sourceFace.parameters[static_cast<std::size_t>(parameter)].maximum -
                              sourceFace.parameters[static_cast<std::size_t>(parameter)].minimum) *
                             FaceParametersPanel::kSliderSteps)));

    // The wireframe toggle reaches both viewports.
    auto* wireframe = window.findChild<QCheckBox*>("wireframe");
    QVERIFY(wireframe != nullptr);
    wireframe->setChecked(true);
    QVERIFY(window.sourceViewport()->wireframe() && window.targetViewport()->wireframe());
}

void TestExamples::arkitHeadIsFramedWithoutItsShoulders() {
    const fm::LoadedFace face = plugins_->loadFace("arkit52");
    QVERIFY(face.regions.has_value());
    const fm::Mesh& mesh = face.model->neutral;
    fm::ui::FaceViewport viewport;
    viewport.resize(360, 420);
    viewport.show();
    QVERIFY(QTest::qWaitForWindowExposed(&viewport));
    viewport.setMesh(mesh);
    viewport.setRegionColours(*face.regions);
    const Eigen::AlignedBox3d head = fm::ui::headFraming(mesh, &*face.regions);
    QVERIFY(!head.isEmpty());
    viewport.setFraming(head);
    const QRectF inside(0, 0, viewport.width(), viewport.height());
    // Every labelled vertex is in view...
    for (const fm::Region& region : face.regions->regions) {
        for (int vertex : region.vertices) {
            QVERIFY2(inside.contains(viewport.vertexPosition(vertex)),
                     qPrintable(QString("%1 vertex %2").arg(region.name.c_str()).arg(vertex)));
        }
    }
    // ... and the labelled part fills a good share of the height, while the lowest vertex
    // (a shoulder) is below the view: the head is framed, not the bust.
    double top = 1e9;
    double bottom = -1e9;
    for (const fm::Region& region : face.regions->regions) {
        for (int vertex : region.vertices) {
            top = std::min(top, viewport.vertexPosition(vertex).y());
            bottom = std::max(bottom, viewport.vertexPosition(vertex).y());
        }
    }
    QVERIFY2(bottom - top > 0.35 * viewport.height(), qPrintable(QString::number(bottom - top)));
    Eigen::Index lowest = 0;
    mesh.vertices.col(1).minCoeff(&lowest);
    QVERIFY(viewport.vertexPosition(static_cast<int>(lowest)).y() > viewport.height());

    // A face that is only a face (CANDIDE-3) is framed whole.
    const fm::LoadedFace candide = plugins_->loadFace("candide3");
    const Eigen::AlignedBox3d whole =
        fm::ui::headFraming(candide.model->neutral, candide.regions ? &*candide.regions : nullptr);
    fm::render::FaceScene scene;
    scene.setMesh(candide.model->neutral);
    QVERIFY(whole.isApprox(scene.bounds(), 1e-9));
}

void TestExamples::sliderEventsOnTheArkitHeadAreCoalesced() {
    // The panel's face owner: a shared pointer, as the pipeline's port values are.
    const std::shared_ptr<const fm::FaceModel> shared(plugins_->loadFace("arkit52").model);
    const fm::FaceModel& model = *shared;
    FaceParametersPanel panel;
    panel.show();
    panel.setFaces({{"Target: ARKit head", shared, &model}});
    const int parameter = model.parameterIndex("jawOpen");
    QVERIFY(parameter >= 0);
    std::vector<fm::Positions> received;
    connect(&panel, &FaceParametersPanel::deformed, this,
            [&received](int, const fm::Positions& positions) { received.push_back(positions); });
    // A hundred slider moves before the event loop runs again (a fast drag on a busy GUI):
    // the first starts a deformation, the other 99 become one more, with the last value.
    QSlider* slider = panel.slider(parameter);
    for (int step = 1; step <= 100; ++step) {
        slider->setValue(step * 10);
    }
    QVERIFY(panel.isDeforming());
    QTRY_VERIFY(!panel.isDeforming());
    QCOMPARE(panel.deformationCount(), 2);
    QCOMPARE(received.size(), std::size_t{2});
    Eigen::VectorXd values = model.neutralValues();
    const fm::Parameter& jaw = model.parameters[static_cast<std::size_t>(parameter)];
    values[parameter] = jaw.maximum;  // step 100 of 100
    QCOMPARE(panel.values(0), values);
    QVERIFY(largestDifference(received.back(), model.deform(values)) < 1e-12);
}

QTEST_MAIN(TestExamples)
#include "test_examples.moc"
