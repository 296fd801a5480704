// The studio's robot side (issue 7) with the real plugins and the candide3 -> sim-robot
// project: the Robot face node's driver is a drop-down of the loaded robot-driver plugins
// with each driver's own settings as typed editors; a missing plugin is named, not a crash;
// Record in the Robot dock runs the node and the target viewport shows the measured face
// (its sliders move it); playback stays within the limits and speeds; a robot that stops
// answering gives the time-out in words and Stop takes it back to neutral once it answers.

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QSignalSpy>
#include <QSlider>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTableWidget>
#include <QUndoStack>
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
#include "facemap/ui/node_editor_model.hpp"
#include "facemap/ui/pipeline_runner.hpp"
#include "facemap/ui/properties_panel.hpp"
#include "facemap/ui/robot_panel.hpp"

using fm::pipeline::NodeState;
using fm::ui::MainWindow;
using fm::ui::RobotPanel;

namespace {

const QString kProject =
    QStringLiteral(FACEMAP_RESOURCES "/pipelines/candide3-to-sim-robot.fmproj");

nlohmann::json configOf(MainWindow& window, int node) {
    return nlohmann::json::parse(window.graph().node(node)->settings["config"].get<std::string>());
}

void setConfig(MainWindow& window, int node, const nlohmann::json& config) {
    QString reason;
    QVERIFY2(window.model().setSetting(node, "config", config.dump(), &reason), qPrintable(reason));
}

int actuatorIndex(const RobotPanel& panel, const std::string& name) {
    for (std::size_t i = 0; i < panel.actuators().size(); ++i) {
        if (panel.actuators()[i].name == name) {
            return static_cast<int>(i);
        }
    }
    return -1;
}

}  // namespace

class TestRobotPanel : public QObject {
    Q_OBJECT
    std::shared_ptr<fm::PluginManager> plugins_;
    std::unique_ptr<fm::pipeline::NodeRegistry> registry_;

    struct Studio {
        std::unique_ptr<MainWindow> window;
        RobotPanel* panel = nullptr;
        int robotNode = 0;
    };
    Studio open();

  private slots:
    void initTestCase();
    void driverDropDownListsThePluginsAndTheirSettings();
    void aMissingPluginIsNamedNotACrash();
    void recordingFromThePanelShowsTheMeasuredFace();
    void playbackStaysWithinTheLimitsAndSpeeds();
    void aSilentRobotGivesTheTimeOutAndStopReturnsToNeutral();
    void theRunsLookupTableRowsPlayWithinTheLimits();
};

void TestRobotPanel::initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName("FaceMapTests");
    QCoreApplication::setApplicationName("FaceMap Studio robot test");
    plugins_ = std::make_shared<fm::PluginManager>();
    plugins_->loadDefaults();
    QVERIFY(plugins_->robotDriverPlugin("sim-robot") != nullptr);
    registry_ =
        std::make_unique<fm::pipeline::NodeRegistry>(fm::pipeline::standardNodeRegistry(plugins_));
}

TestRobotPanel::Studio TestRobotPanel::open() {
    Studio studio;
    studio.window = std::make_unique<MainWindow>(*registry_);
    studio.window->setInteractive(false);
    // A shipped example's run writes under the application's data folder, not the resources.
    studio.window->setResourceDirectory(FACEMAP_RESOURCES);
    studio.panel = fm::ui::attachRobotDock(*studio.window, plugins_);
    studio.window->show();
    if (!studio.window->openProject(kProject)) {
        return studio;
    }
    studio.robotNode = studio.panel->robotNode();
    return studio;
}

void TestRobotPanel::driverDropDownListsThePluginsAndTheirSettings() {
    Studio studio = open();
    QVERIFY(studio.robotNode != 0);
    MainWindow& window = *studio.window;
    fm::ui::PropertiesPanel* properties = window.properties();
    properties->setNode(studio.robotNode);
    auto* combo = properties->findChild<QComboBox*>("driverChoice");
    QVERIFY(combo != nullptr);
    QStringList ids;
    for (int i = 0; i < combo->count(); ++i) {
        ids << combo->itemData(i).toString();
    }
    QVERIFY2(ids.contains("sim-robot") && ids.contains("serial-servo"), qPrintable(ids.join(",")));
    QCOMPARE(combo->currentData().toString(), QString("sim-robot"));
    QCOMPARE(combo->currentText(), QString("Simulated robot face"));
    // The description comes from the plugin's info.json.
    auto* about = properties->findChild<QLabel*>("driverAbout");
    QVERIFY(about != nullptr && about->text().contains("302 markers"));

    // sim-robot's own settings, typed; the project's config {"noise": 0.05, "seed": 1}.
    auto* noise = qobject_cast<QDoubleSpinBox*>(properties->optionEditor("driver", "noise"));
    auto* seed = qobject_cast<QSpinBox*>(properties->optionEditor("driver", "seed"));
    auto* realTime = qobject_cast<QCheckBox*>(properties->optionEditor("driver", "real_time"));
    auto* limits = qobject_cast<QLineEdit*>(properties->optionEditor("driver", "limits"));
    QVERIFY(noise && seed && realTime && limits);
    QCOMPARE(noise->value(), 0.05);
    QCOMPARE(seed->value(), 1);
    QVERIFY(!realTime->isChecked());
    QVERIFY(properties->optionEditor("driver", "silent_for") != nullptr);
    QVERIFY(properties->optionEditor("driver", "port") == nullptr);

    noise->setValue(0.2);
    QCOMPARE(configOf(window, studio.robotNode)["noise"].get<double>(), 0.2);
    limits->setText(R"({"jaw_open": [0, 12]})");
    emit limits->editingFinished();
    QCOMPARE(configOf(window, studio.robotNode)["limits"]["jaw_open"][1].get<double>(), 12.0);

    // Choosing serial-servo: its settings replace sim-robot's; the keys it does not know go.
    const int serial = combo->findData("serial-servo");
    combo->setCurrentIndex(serial);
    emit combo->activated(serial);
    QCOMPARE(window.graph().node(studio.robotNode)->settings["driver"].get<std::string>(),
             std::string("serial-servo"));
    QCOMPARE(configOf(window, studio.robotNode), nlohmann::json::object());
    auto* port = qobject_cast<QLineEdit*>(properties->optionEditor("driver", "port"));
    QVERIFY(port != nullptr);
    QCOMPARE(port->text(), QString("/dev/ttyACM0"));
    QVERIFY(qobject_cast<QSpinBox*>(properties->optionEditor("driver", "baud")) != nullptr);
    QVERIFY(properties->optionEditor("driver", "noise") == nullptr);

    // One undo step brings back the driver and its config.
    window.model().undoStack()->undo();
    QCOMPARE(window.graph().node(studio.robotNode)->settings["driver"].get<std::string>(),
             std::string("sim-robot"));
    QCOMPARE(configOf(window, studio.robotNode)["noise"].get<double>(), 0.2);
    QTRY_VERIFY(properties->optionEditor("driver", "noise") != nullptr);
}

void TestRobotPanel::aMissingPluginIsNamedNotACrash() {
    Studio studio = open();
    MainWindow& window = *studio.window;
    QString reason;
    QVERIFY(window.model().setSetting(studio.robotNode, "driver", "no-such-robot", &reason));
    window.properties()->setNode(studio.robotNode);
    auto* combo = window.properties()->findChild<QComboBox*>("driverChoice");
    QVERIFY(combo->currentText().contains("no-such-robot (not loaded)"));
    auto* about = window.properties()->findChild<QLabel*>("driverAbout");
    QVERIFY2(about->text().contains("No loaded plugin is called 'no-such-robot'"),
             qPrintable(about->text()));

    // Running the node fails with the reason in its status; the panel says the same.
    QSignalSpy finished(&window, &MainWindow::runFinished);
    window.runTo(studio.robotNode);
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 30000);
    const auto status = window.runner()->evaluator().status(studio.robotNode);
    QVERIFY(status.state == NodeState::Failed);
    QVERIFY2(
        QString::fromStdString(status.message).contains("no robot-driver plugin 'no-such-robot'"),
        status.message.c_str());
    studio.panel->connectRobot();
    QVERIFY(!studio.panel->isConnected());
    QVERIFY2(studio.panel->statusText().contains("No robot-driver plugin 'no-such-robot'"),
             qPrintable(studio.panel->statusText()));
}

void TestRobotPanel::recordingFromThePanelShowsTheMeasuredFace() {
    Studio studio = open();
    MainWindow& window = *studio.window;
    RobotPanel& panel = *studio.panel;
    // Connected first: Record lets go of the robot, records, then connects again.
    QSignalSpy jobs(&panel, &RobotPanel::jobFinished);
    panel.connectRobot();
    QTRY_COMPARE_WITH_TIMEOUT(jobs.count(), 1, 10000);
    QVERIFY(panel.isConnected());
    QSignalSpy finished(&window, &MainWindow::runFinished);
    QVERIFY(panel.recordButton()->isEnabled());
    panel.recordButton()->click();
    QVERIFY(panel.isRecording());
    QVERIFY(!panel.isConnected());
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 60000);
    QTRY_VERIFY_WITH_TIMEOUT(panel.isConnected(), 10000);
    QVERIFY(finished.first().at(0).toBool());
    QVERIFY(!panel.isRecording());
    QVERIFY2(panel.statusText().startsWith("Connected to sim-robot: 9 actuators, ready. "
                                           "Recorded 36 measured expressions of sim-robot (302 "
                                           "markers)"),
             qPrintable(panel.statusText()));

    // The node's output is the recording; the target viewport shows it, marker for marker.
    const auto& evaluator = window.runner()->evaluator();
    QVERIFY(evaluator.status(studio.robotNode).state == NodeState::UpToDate);
    const fm::FaceModel& face = fm::pipeline::faceModelOf(*evaluator.output(studio.robotNode, 0));
    const auto robot = plugins_->robotDriverPlugin("sim-robot")->create(nlohmann::json::object());
    const int markers = robot->markerMesh().vertexCount();
    QCOMPARE(markers, 302);
    QCOMPARE(face.vertexCount(), markers);
    QCOMPARE(window.targetViewport()->scene().vertexCount(), markers);

    // Its sliders move the measured face: jaw_open at its maximum = the measured deformer's.
    fm::ui::FaceParametersPanel* sliders = window.parametersPanel();
    QCOMPARE(sliders->faceCount(), 1);  // the source has not run: only the robot
    sliders->setCurrentFace(0);
    int jaw = -1;
    for (int p = 0; p < face.parameterCount(); ++p) {
        jaw = face.parameters[static_cast<std::size_t>(p)].name == "jaw_open" ? p : jaw;
    }
    QVERIFY(jaw >= 0);
    const int deformations = sliders->deformationCount();
    sliders->slider(jaw)->setValue(fm::ui::FaceParametersPanel::kSliderSteps);
    QTRY_VERIFY(sliders->deformationCount() > deformations && !sliders->isDeforming());
    Eigen::VectorXd values = face.neutralValues();
    values[jaw] = face.parameters[static_cast<std::size_t>(jaw)].maximum;
    const fm::Positions expected = face.deform(values);
    QVERIFY((expected - face.neutral.vertices).cwiseAbs().maxCoeff() > 1.0);  // it opens
    QTRY_VERIFY((window.targetViewport()->scene().positions() - expected).cwiseAbs().maxCoeff() <
                1e-5);

    // Playing a pose: the recorded face follows what the robot reports.
    panel.setExpressions({{"half jaw, smile", {{"jaw_open", 10.0}, {"lip_corner_left", 15.0}}}});
    QTRY_VERIFY(!panel.isBusy());
    const int jobsBefore = static_cast<int>(jobs.count());
    panel.play({0});
    QTRY_COMPARE_WITH_TIMEOUT(static_cast<int>(jobs.count()), jobsBefore + 1, 30000);
    QVERIFY2(jobs.last().at(0).toBool(), qPrintable(panel.statusText()));
    const int jawActuator = actuatorIndex(panel, "jaw_open");
    const int cornerActuator = actuatorIndex(panel, "lip_corner_left");
    QVERIFY(std::abs(panel.lastMeasured()[jawActuator] - 10.0) < 0.05);
    int corner = -1;
    for (int p = 0; p < face.parameterCount(); ++p) {
        corner =
            face.parameters[static_cast<std::size_t>(p)].name == "lip_corner_left" ? p : corner;
    }
    QTRY_VERIFY(std::abs(sliders->values(0)[jaw] - panel.lastMeasured()[jawActuator]) < 1e-12 &&
                !sliders->isDeforming());
    QCOMPARE(sliders->values(0)[corner], panel.lastMeasured()[cornerActuator]);
    const fm::Positions held = face.deform(sliders->values(0));
    QTRY_VERIFY((window.targetViewport()->scene().positions() - held).cwiseAbs().maxCoeff() < 1e-5);
}

void TestRobotPanel::playbackStaysWithinTheLimitsAndSpeeds() {
    Studio studio = open();
    MainWindow& window = *studio.window;
    RobotPanel& panel = *studio.panel;
    setConfig(window, studio.robotNode, {{"limits", {{"jaw_open", {0, 12}}}}});
    QSignalSpy jobs(&panel, &RobotPanel::jobFinished);
    panel.connectRobot();
    QTRY_COMPARE_WITH_TIMEOUT(jobs.count(), 1, 10000);
    QVERIFY2(jobs.takeFirst().at(0).toBool(), qPrintable(panel.statusText()));
    QVERIFY(panel.isConnected());
    QCOMPARE(static_cast<int>(panel.actuators().size()), 9);

    // A row asking for more than the limits allow: jaw_open 30 (limit 12), a lid far down.
    panel.setExpressions({{"too wide", {{"jaw_open", 30.0}, {"lid_left", -40.0}}},
                          {"smile", {{"lip_corner_left", 20.0}, {"lip_corner_right", 20.0}}}});
    QCOMPARE(panel.expressionList()->count(), 2);
    panel.expressionList()->item(0)->setSelected(true);
    panel.expressionList()->item(1)->setSelected(true);
    panel.playButton()->click();
    QTRY_COMPARE_WITH_TIMEOUT(jobs.count(), 1, 30000);
    QVERIFY2(jobs.takeFirst().at(0).toBool(), qPrintable(panel.statusText()));

    const auto& actuators = panel.actuators();
    const auto& sent = panel.sentTargets();
    QVERIFY(sent.size() > 10);
    for (std::size_t s = 0; s < sent.size(); ++s) {
        for (std::size_t a = 0; a < actuators.size(); ++a) {
            const auto k = static_cast<Eigen::Index>(a);
            const double value = sent[s].second[k];
            QVERIFY2(value >= actuators[a].minimum && value <= actuators[a].maximum,
                     actuators[a].name.c_str());
            if (s > 0) {
                // Never faster than the actuator's speed limit over the time between targets.
                const double step = std::abs(value - sent[s - 1].second[k]);
                const double elapsed = sent[s].first - sent[s - 1].first;
                QVERIFY(elapsed > 0.0);
                QVERIFY2(step <= actuators[a].maxSpeed * elapsed * (1 + 1e-9) + 1e-12,
                         actuators[a].name.c_str());
            }
        }
    }
    // The first row reached the limits, not the table's values; the second its own values.
    const int jawIndex = actuatorIndex(panel, "jaw_open");
    const int lid = actuatorIndex(panel, "lid_left");
    const int corner = actuatorIndex(panel, "lip_corner_left");
    QCOMPARE(actuators[static_cast<std::size_t>(jawIndex)].maximum, 12.0);
    const auto peak = [&](int k) {
        double best = 0.0;
        for (const auto& [time, target] : sent) {
            best = std::max(best, std::abs(target[k]));
        }
        return best;
    };
    QCOMPARE(peak(jawIndex), 12.0);
    QCOMPARE(peak(lid), 10.0);
    QCOMPARE(sent.back().second[corner], 20.0);
    QVERIFY(std::abs(panel.lastMeasured()[corner] - 20.0) < 0.1);
    // The table shows commanded against measured for the last pose.
    QCOMPARE(panel.actuatorTable()->rowCount(), 9);
    QCOMPARE(panel.actuatorTable()->item(corner, 2)->text(), QString("20.00"));

    QVERIFY(panel.statusText().contains("Played smile (2/2)"));
    panel.play({0});
    QTRY_COMPARE_WITH_TIMEOUT(jobs.count(), 1, 30000);
    QVERIFY2(panel.statusText().contains("clamped to the limits: lid_left, jaw_open"),
             qPrintable(panel.statusText()));
}

void TestRobotPanel::aSilentRobotGivesTheTimeOutAndStopReturnsToNeutral() {
    Studio studio = open();
    MainWindow& window = *studio.window;
    RobotPanel& panel = *studio.panel;
    // It answers at first, goes quiet 0.2 s into the move, answers again at 2.2 s.
    setConfig(window, studio.robotNode, {{"silent_from", 0.2}, {"silent_for", 2.0}});
    QSignalSpy jobs(&panel, &RobotPanel::jobFinished);
    panel.connectRobot();
    QTRY_COMPARE_WITH_TIMEOUT(jobs.count(), 1, 10000);
    QVERIFY(jobs.takeFirst().at(0).toBool());

    panel.setExpressions({{"jaw", {{"jaw_open", 20.0}}}});
    panel.play({0});
    QTRY_COMPARE_WITH_TIMEOUT(jobs.count(), 1, 30000);
    QVERIFY(!jobs.takeFirst().at(0).toBool());
    QVERIFY2(panel.statusText().contains("Playback failed: robot 'sim-robot' did not answer"),
             qPrintable(panel.statusText()));
    QVERIFY2(panel.statusText().contains("within 500 ms"), qPrintable(panel.statusText()));
    const int jaw = actuatorIndex(panel, "jaw_open");
    const double reachedBeforeSilence = panel.sentTargets().back().second[jaw];
    QVERIFY(reachedBeforeSilence > 0.0 && reachedBeforeSilence < 20.0);

    panel.stopButton()->click();
    QTRY_COMPARE_WITH_TIMEOUT(jobs.count(), 1, 30000);
    QVERIFY2(jobs.takeFirst().at(0).toBool(), qPrintable(panel.statusText()));
    QCOMPARE(panel.statusText(), QString("At neutral"));
    // Recovery sent the face back to neutral, at speed, from where it was.
    const auto& sent = panel.sentTargets();
    QVERIFY(!sent.empty());
    QCOMPARE(sent.back().second[jaw], 0.0);
    QVERIFY(sent.front().second[jaw] < reachedBeforeSilence);
    QVERIFY(std::abs(panel.lastMeasured()[jaw]) < 0.05);
}

void TestRobotPanel::theRunsLookupTableRowsPlayWithinTheLimits() {
    Studio studio = open();
    MainWindow& window = *studio.window;
    RobotPanel& panel = *studio.panel;
    QSignalSpy finished(&window, &MainWindow::runFinished);
    window.runPipeline();
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 120000);
    QVERIFY(finished.first().at(0).toBool());
    QVERIFY(!QDir(FACEMAP_RESOURCES "/pipelines/candide3-to-sim-robot-output").exists());

    // The list is the reviewed lookup table, row for row.
    int review = 0;
    for (int id : window.graph().nodeIds()) {
        review = window.graph().node(id)->kind == "review" ? id : review;
    }
    QVERIFY(review != 0);
    // Held here: changing a setting below drops the evaluator's copy.
    const auto reviewed = window.runner()->evaluator().output(review, 0);
    QVERIFY(reviewed.has_value());
    const auto& table = reviewed->as<fm::pipeline::MappingResult>().table;
    QCOMPARE(panel.expressions().size(), table.combined.size());
    QCOMPARE(panel.expressionList()->count(), static_cast<int>(table.combined.size()));
    int mapped = -1;
    for (std::size_t row = 0; row < table.combined.size() && mapped < 0; ++row) {
        QCOMPARE(panel.expressions()[row].label, table.combined[row].source.label);
        mapped = table.combined[row].target.empty() ? -1 : static_cast<int>(row);
    }
    QVERIFY(mapped >= 0);

    // Played on a robot with tighter limits than the one the table was made for.
    setConfig(window, studio.robotNode,
              {{"limits",
                {{"jaw_open", {0, 4}},
                 {"lip_corner_left", {-5, 5}},
                 {"lip_corner_right", {-5, 5}},
                 {"brow_raise_left", {-1, 1}},
                 {"brow_raise_right", {-1, 1}}}}});
    // The node needs running again, but the last table's rows stay playable.
    QVERIFY(!window.runner()->evaluator().output(review, 0).has_value());
    QCOMPARE(panel.expressionList()->count(), static_cast<int>(table.combined.size()));
    QSignalSpy jobs(&panel, &RobotPanel::jobFinished);
    panel.connectRobot();
    QTRY_COMPARE_WITH_TIMEOUT(jobs.count(), 1, 10000);
    QVERIFY(jobs.takeFirst().at(0).toBool());
    panel.expressionList()->item(mapped)->setSelected(true);
    panel.playSelected();
    QTRY_COMPARE_WITH_TIMEOUT(jobs.count(), 1, 30000);
    QVERIFY2(jobs.takeFirst().at(0).toBool(), qPrintable(panel.statusText()));
    QVERIFY(!panel.sentTargets().empty());
    const auto& actuators = panel.actuators();
    for (const auto& [time, target] : panel.sentTargets()) {
        for (std::size_t a = 0; a < actuators.size(); ++a) {
            const double value = target[static_cast<Eigen::Index>(a)];
            QVERIFY2(value >= actuators[a].minimum && value <= actuators[a].maximum,
                     actuators[a].name.c_str());
        }
    }
    // Each mapped value arrives, clamped.
    for (const auto& [name, value] : table.combined[static_cast<std::size_t>(mapped)].target) {
        const int k = actuatorIndex(panel, name);
        QVERIFY(k >= 0);
        const auto& a = actuators[static_cast<std::size_t>(k)];
        QCOMPARE(panel.sentTargets().back().second[k], std::clamp(value, a.minimum, a.maximum));
    }

    // A clip of the source face, retargeted through the table, streamed within the limits and
    // speeds; a clip of another face's parameters is refused with the reason.
    QVERIFY(panel.clipButton()->isEnabled());
    QVERIFY(panel.playClip(QStringLiteral(FACEMAP_RESOURCES "/clips/candide3-talk.csv")));
    QTRY_COMPARE_WITH_TIMEOUT(jobs.count(), 1, 30000);
    QVERIFY2(jobs.takeFirst().at(0).toBool(), qPrintable(panel.statusText()));
    QVERIFY2(panel.statusText().startsWith("Played clip candide3-talk.csv (91 frames"),
             qPrintable(panel.statusText()));
    const auto& streamed = panel.sentTargets();
    QVERIFY(streamed.size() > 50);
    double largestJaw = 0.0;
    const int jaw = actuatorIndex(panel, "jaw_open");
    for (std::size_t s = 0; s < streamed.size(); ++s) {
        for (std::size_t a = 0; a < actuators.size(); ++a) {
            const auto k = static_cast<Eigen::Index>(a);
            const double value = streamed[s].second[k];
            QVERIFY2(value >= actuators[a].minimum && value <= actuators[a].maximum,
                     actuators[a].name.c_str());
            if (s > 0) {
                const double elapsed = streamed[s].first - streamed[s - 1].first;
                QVERIFY(std::abs(value - streamed[s - 1].second[k]) <=
                        actuators[a].maxSpeed * elapsed * (1 + 1e-9) + 1e-12);
            }
        }
        largestJaw = std::max(largestJaw, streamed[s].second[jaw]);
    }
    QVERIFY(largestJaw > 0.5);  // the talking clip opens the jaw
    QVERIFY(!panel.playClip(QStringLiteral(FACEMAP_RESOURCES "/clips/livelinkface-blink.csv")));
    QVERIFY2(panel.statusText().contains("no channel of the clip is a parameter"),
             qPrintable(panel.statusText()));
}

QTEST_MAIN(TestRobotPanel)
#include "test_robot_panel.moc"
