// The main window: project save/load round trip, errors that name the file and field,
// the unsaved-changes state, recent files, autosave and recovery after a crash, runs with
// node badges updated from the worker thread, pause/resume/stop, the About text.

#include <QAction>
#include <QDialog>
#include <QDir>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QProcess>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTextBrowser>
#include <QUndoStack>
#include <QtTest>
#include <fstream>

#include "facemap/io/json_document.hpp"
#include "facemap/ui/fitness_plot.hpp"
#include "facemap/ui/main_window.hpp"
#include "facemap/ui/node_editor_model.hpp"
#include "facemap/ui/node_editor_scene.hpp"
#include "facemap/ui/pipeline_runner.hpp"
#include "facemap/ui/properties_panel.hpp"
#include "toy_kinds.hpp"

using fm::pipeline::NodeState;
using fm::ui::MainWindow;

class TestMainWindow : public QObject {
    Q_OBJECT
    const fm::pipeline::NodeRegistry registry_ = toy::makeRegistry();
    QTemporaryDir folder_;

    // Two numbers (2.5 and 4) into an add node titled "Total": nodes 1, 2, 3.
    static void buildSum(MainWindow& window) {
        auto& model = window.model();
        const int a = model.addNode("number", {0, 0});
        const int b = model.addNode("number", {0, 200});
        const int sum = model.addNode("add", {300, 80});
        model.setSetting(a, "value", 2.5);
        model.setSetting(b, "value", 4.0);
        model.setSetting(b, "names", nlohmann::json::array({"jaw", "brow"}));
        model.connectPorts({a, 0, sum, 0});
        model.connectPorts({b, 0, sum, 1});
        model.setTitle(sum, "Total");
    }

    [[nodiscard]] QString path(const QString& name) const { return folder_.filePath(name); }

  private slots:
    void initTestCase();
    void saveAndLoadRoundTripIsIdentical();
    void openErrorsNameTheFileAndFieldAndKeepTheGraph();
    void editsMarkTheWindowModifiedAndSaveClearsIt();
    void recentFilesAreKept();
    void unsavedChangesAreNotLostWithoutAsking();
    void autosaveWritesARecoveryFileThatRecovers();
    void runUpdatesBadgesFromTheWorker();
    void failedNodeShowsItsMessage();
    void pauseHoldsTheRunAndStopCancelsIt();
    void trainingIterationsReachThePlotPerRegion();
    void refusedConnectionReasonReachesTheStatusBar();
    void selectingANodeShowsItsSettings();
    void aboutNamesTheVersionAndTheFacesProvenance();
};

void TestMainWindow::initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName("FaceMapTests");
    QCoreApplication::setApplicationName("FaceMap Studio GUI test");
    QSettings().clear();
    QDir(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation)).removeRecursively();
    QVERIFY(folder_.isValid());
}

void TestMainWindow::saveAndLoadRoundTripIsIdentical() {
    MainWindow window(registry_);
    window.setInteractive(false);
    buildSum(window);
    const nlohmann::json saved = window.graph().toJson();
    QVERIFY(window.saveProjectAs(path("sum")));  // the extension is added
    QCOMPARE(window.currentFile(), path("sum.fmproj"));

    // The file is a versioned project document whose body is the graph.
    const nlohmann::json document =
        fm::io::readJsonDocument(path("sum.fmproj").toStdString(), {"facemap.project", 1});
    QCOMPARE(document.at("format"), "facemap.project");
    QCOMPARE(document.at("version"), 1);
    QCOMPARE(document.at("nodes"), saved.at("nodes"));
    QCOMPARE(document.at("connections"), saved.at("connections"));

    MainWindow other(registry_);
    other.setInteractive(false);
    QVERIFY(other.openProject(path("sum.fmproj")));
    QCOMPARE(other.graph().toJson(), saved);
    QVERIFY(!other.isModified());
    QCOMPARE(other.model().undoStack()->count(), 0);
    // And saving the loaded project writes the same bytes.
    QVERIFY(other.saveProjectAs(path("again.fmproj")));
    std::ifstream first(path("sum.fmproj").toStdString());
    std::ifstream second(path("again.fmproj").toStdString());
    const std::string a((std::istreambuf_iterator<char>(first)), {});
    const std::string b((std::istreambuf_iterator<char>(second)), {});
    QCOMPARE(a, b);
}

void TestMainWindow::openErrorsNameTheFileAndFieldAndKeepTheGraph() {
    MainWindow window(registry_);
    window.setInteractive(false);
    buildSum(window);
    const nlohmann::json before = window.graph().toJson();
    fm::io::writeJsonDocument(path("bad.fmproj").toStdString(), {"facemap.project", 1},
                              nlohmann::json::parse(R"({"nodes": [
                                  {"id": 1, "kind": "number"},
                                  {"id": 2, "kind": "warp-drive"}]})"));
    QVERIFY(!window.openProject(path("bad.fmproj")));
    const QString message = window.statusBar()->currentMessage();
    QVERIFY2(message.contains(path("bad.fmproj")), qPrintable(message));
    QVERIFY2(message.contains("/nodes/1/kind"), qPrintable(message));
    QCOMPARE(window.graph().toJson(), before);

    // A newer version than this build knows is refused, also naming the file.
    fm::io::writeJsonDocument(path("future.fmproj").toStdString(), {"facemap.project", 99},
                              nlohmann::json::parse(R"({"nodes": []})"));
    QVERIFY(!window.openProject(path("future.fmproj")));
    QVERIFY(window.statusBar()->currentMessage().contains("future.fmproj"));
    QVERIFY(!window.openProject(path("missing.fmproj")));
    QVERIFY(window.statusBar()->currentMessage().contains("missing.fmproj"));
    QCOMPARE(window.graph().toJson(), before);
}

void TestMainWindow::editsMarkTheWindowModifiedAndSaveClearsIt() {
    MainWindow window(registry_);
    window.setInteractive(false);
    QVERIFY(!window.isModified());
    window.model().addNode("number", {0, 0});
    QVERIFY(window.isModified());
    QVERIFY(window.isWindowModified());
    QVERIFY(window.windowTitle().startsWith("Untitled[*]"));
    QVERIFY(!window.saveProject());  // no name and no one to ask
    QVERIFY(window.saveProjectAs(path("one.fmproj")));
    QVERIFY(!window.isModified());
    QVERIFY(window.windowTitle().startsWith("one.fmproj"));
    window.model().undoStack()->undo();
    QVERIFY(window.isModified());  // undoing past the save point is a change too
    window.model().undoStack()->redo();
    QVERIFY(!window.isModified());
    window.newProject();
    QVERIFY(window.graph().nodeIds().empty());
    QVERIFY(window.currentFile().isEmpty());
}

void TestMainWindow::unsavedChangesAreNotLostWithoutAsking() {
    MainWindow window(registry_);  // interactive: it asks
    buildSum(window);
    const nlohmann::json before = window.graph().toJson();
    const auto answer = [this](QMessageBox::StandardButton choice, QString* text) {
        QTimer::singleShot(200, this, [choice, text] {
            if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
                *text = box->text();
                box->button(choice)->click();
            }
        });
    };
    QString question;
    answer(QMessageBox::Cancel, &question);
    window.newProject();
    QVERIFY2(question.contains("unsaved changes"), qPrintable(question));
    QCOMPARE(window.graph().toJson(), before);  // cancelled: nothing lost
    QVERIFY(window.isModified());
    // Closing asks too; cancelling keeps the window.
    window.show();
    question.clear();
    answer(QMessageBox::Cancel, &question);
    QVERIFY(!window.close());
    QVERIFY(!question.isEmpty());
    question.clear();
    answer(QMessageBox::Discard, &question);
    window.newProject();
    QVERIFY(!question.isEmpty());
    QVERIFY(window.graph().nodeIds().empty());
    // Nothing to lose: no question.
    question.clear();
    window.newProject();
    QTest::qWait(300);
    QVERIFY(question.isEmpty());
}

void TestMainWindow::recentFilesAreKept() {
    QSettings().remove("recentFiles");
    {
        MainWindow window(registry_);
        buildSum(window);
        QVERIFY(window.saveProjectAs(path("r1.fmproj")));
        QVERIFY(window.saveProjectAs(path("r2.fmproj")));
        QVERIFY(window.openProject(path("r1.fmproj")));
    }
    MainWindow later(registry_);
    QCOMPARE(later.recentFiles(), (QStringList{path("r1.fmproj"), path("r2.fmproj")}));
    QCOMPARE(QSettings().value("lastFolder").toString(), QDir(folder_.path()).absolutePath());
}

void TestMainWindow::autosaveWritesARecoveryFileThatRecovers() {
    QString recovery;
    nlohmann::json unsaved;
    {
        MainWindow window(registry_);
        window.setInteractive(false);
        buildSum(window);
        QVERIFY(window.saveProjectAs(path("crash.fmproj")));
        window.autosave();
        QVERIFY(!QFile::exists(window.recoveryFile()));  // nothing unsaved: nothing written
        window.model().addNode("number", {500, 500});
        window.autosave();
        QVERIFY(QFile::exists(window.recoveryFile()));
        unsaved = window.graph().toJson();
        // A crash: the file outlives its process. Give it the id of a process that ended.
        QProcess ended;
        ended.start("sleep", {"0.1"});
        QVERIFY(ended.waitForStarted());
        const qint64 deadPid = ended.processId();
        QVERIFY(ended.waitForFinished());
        recovery = QFileInfo(window.recoveryFile())
                       .dir()
                       .filePath(QString("recovery-%1.fmproj").arg(deadPid));
        QVERIFY(QFile::copy(window.recoveryFile(), recovery));
    }
    // The window's own file is removed when it closes normally; the orphan stays.
    // The next start offers it; the user answers Recover.
    MainWindow next(registry_);
    QVERIFY(!QFile::exists(next.recoveryFile()));
    QVERIFY2(MainWindow::orphanedRecoveryFiles().contains(recovery),
             qPrintable(MainWindow::orphanedRecoveryFiles().join(", ")));
    QString question;
    QTimer::singleShot(300, this, [&] {
        auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
        if (box == nullptr) {
            return;
        }
        question = box->text();
        for (QAbstractButton* button : box->buttons()) {
            if (button->text() == "&Recover") {
                button->click();
            }
        }
    });
    QVERIFY(next.offerRecovery());
    QVERIFY2(question.contains("crash.fmproj"), qPrintable(question));
    next.setInteractive(false);
    QCOMPARE(next.graph().toJson(), unsaved);
    QVERIFY(next.isModified());
    QCOMPARE(next.currentFile(), path("crash.fmproj"));
    QVERIFY(!QFile::exists(recovery));
    QVERIFY(QFile::exists(next.recoveryFile()));  // still unsaved: this window keeps a copy
    QVERIFY(next.saveProject());
    QVERIFY(!next.isModified());
    QVERIFY(!QFile::exists(next.recoveryFile()));
}

void TestMainWindow::runUpdatesBadgesFromTheWorker() {
    MainWindow window(registry_);
    window.setInteractive(false);
    window.show();
    buildSum(window);
    const int slow = window.model().addNode("slow", {600, 80});
    window.model().connectPorts({3, 0, slow, 0});
    QSignalSpy finished(&window, &MainWindow::runFinished);
    QSignalSpy statuses(window.runner(), &fm::ui::PipelineRunner::nodeStatusChanged);
    window.runAction()->trigger();
    QVERIFY(window.runner()->isRunning());
    QVERIFY(!window.runAction()->isEnabled());
    QVERIFY(window.cancelAction()->isEnabled());
    // While it runs, the slow node's badge shows progress (delivered on the GUI thread).
    QTRY_VERIFY_WITH_TIMEOUT(window.scene()->nodeStatus(slow).state == NodeState::Running &&
                                 window.scene()->nodeStatus(slow).progress > 0.0,
                             5000);
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 20000);
    QCOMPARE(finished.first().at(0).toBool(), true);
    for (int id : window.graph().nodeIds()) {
        QCOMPARE(int(window.scene()->nodeStatus(id).state), int(NodeState::UpToDate));
    }
    QCOMPARE(window.runner()->evaluator().output(slow, 0)->as<double>(), 6.5);
    QVERIFY(window.runAction()->isEnabled());
    // Coalesced: thousands of progress reports, far fewer deliveries.
    QVERIFY2(statuses.count() < 2000, qPrintable(QString::number(statuses.count())));
    // Editing a setting marks what depends on it as needing a run.
    window.model().setSetting(2, "value", 1.0);
    QTRY_COMPARE(int(window.scene()->nodeStatus(slow).state), int(NodeState::NeedsRunning));
    QCOMPARE(int(window.scene()->nodeStatus(1).state), int(NodeState::UpToDate));
}

void TestMainWindow::failedNodeShowsItsMessage() {
    MainWindow window(registry_);
    window.setInteractive(false);
    const int a = window.model().addNode("number", {0, 0});
    const int broken = window.model().addNode("fail", {300, 0});
    const int lonely = window.model().addNode("add", {300, 200});
    window.model().connectPorts({a, 0, broken, 0});
    QSignalSpy finished(&window, &MainWindow::runFinished);
    window.runPipeline();
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 10000);
    QCOMPARE(finished.first().at(0).toBool(), false);
    QCOMPARE(int(window.scene()->nodeStatus(broken).state), int(NodeState::Failed));
    QCOMPARE(window.scene()->nodeStatus(broken).message, std::string("the node broke on purpose"));
    QCOMPARE(int(window.scene()->nodeStatus(lonely).state), int(NodeState::Failed));
    QVERIFY(window.statusBar()->currentMessage().contains("2 node(s) failed"));
}

void TestMainWindow::pauseHoldsTheRunAndStopCancelsIt() {
    MainWindow window(registry_);
    window.setInteractive(false);
    const int a = window.model().addNode("number", {0, 0});
    const int slow = window.model().addNode("slow", {300, 0});
    window.model().connectPorts({a, 0, slow, 0});
    QSignalSpy finished(&window, &MainWindow::runFinished);
    window.runPipeline();
    QTRY_VERIFY(window.scene()->nodeStatus(slow).progress > 0.02);
    window.runner()->setPaused(true);
    QVERIFY(window.runner()->isPaused());
    QTest::qWait(150);  // let the last reports before the pause arrive
    const double held = window.runner()->evaluator().status(slow).progress;
    QTest::qWait(300);
    QCOMPARE(window.runner()->evaluator().status(slow).progress, held);
    window.runner()->setPaused(false);
    QTRY_VERIFY(window.runner()->evaluator().status(slow).progress > held);
    window.cancelAction()->trigger();
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 5000);
    QCOMPARE(finished.first().at(0).toBool(), false);
    QCOMPARE(window.scene()->nodeStatus(slow).message, std::string("cancelled"));
    QCOMPARE(int(window.scene()->nodeStatus(a).state), int(NodeState::UpToDate));

    // Stop while paused: the worker wakes up and ends.
    window.runPipeline();
    QTRY_VERIFY(window.scene()->nodeStatus(slow).state == NodeState::Running);
    window.runner()->setPaused(true);
    window.cancelRun();
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 2, 5000);
}

void TestMainWindow::trainingIterationsReachThePlotPerRegion() {
    MainWindow window(registry_);
    window.setInteractive(false);
    const int a = window.model().addNode("number", {0, 0});
    const int train = window.model().addNode("train", {300, 0});
    window.model().connectPorts({a, 0, train, 0});
    QSignalSpy finished(&window, &MainWindow::runFinished);
    // After each iteration the window handled (it listens first): what the plot shows.
    QStringList seen;
    connect(window.runner(), &fm::ui::PipelineRunner::nodeEvent, this, [&] {
        seen << QString("%1 %2")
                    .arg(window.shownTrainingSeries())
                    .arg(window.fitnessPlot()->pointCount());
    });
    window.runPipeline();
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 10000);
    // The curve grew one point per iteration, live, first for one region, then the next.
    QCOMPARE(seen.size(), 80);
    QCOMPARE(seen[0], QString("mouth 1"));
    QCOMPARE(seen[39], QString("mouth 40"));
    QCOMPARE(seen[40], QString("eyes 1"));
    QCOMPARE(seen[79], QString("eyes 40"));
    QCOMPARE(window.trainingSeries(), (QStringList{"mouth", "eyes"}));
    // The plot followed the run to the last region, with all its iterations and swarms.
    QCOMPARE(window.shownTrainingSeries(), QString("eyes"));
    QCOMPARE(window.fitnessPlot()->pointCount(), 40);
    QCOMPARE(window.fitnessPlot()->swarmCount(), 3);
    QCOMPARE(window.fitnessPlot()->lastMedian(), 2.0 / 40);
    // An earlier region can be looked at again.
    window.showTrainingSeries("mouth");
    QCOMPARE(window.fitnessPlot()->pointCount(), 40);
    // Running again with nothing changed keeps the curves (the node is cached).
    window.runPipeline();
    QTRY_COMPARE(finished.count(), 2);
    QCOMPARE(window.trainingSeries().size(), 2);
    // A change upstream retrains: a fresh plot.
    window.model().setSetting(train, "iterations", 10);
    window.runPipeline();
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 3, 10000);
    QCOMPARE(window.fitnessPlot()->pointCount(), 10);
}

void TestMainWindow::refusedConnectionReasonReachesTheStatusBar() {
    MainWindow window(registry_);
    window.setInteractive(false);
    const int a = window.model().addNode("number", {0, 0});
    const int sink = window.model().addNode("regions", {300, 0});
    QVERIFY(!window.model().connectPorts({a, 0, sink, 0}));
    QVERIFY2(window.statusBar()->currentMessage().contains("cannot connect face output"),
             qPrintable(window.statusBar()->currentMessage()));
}

void TestMainWindow::selectingANodeShowsItsSettings() {
    MainWindow window(registry_);
    window.setInteractive(false);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    buildSum(window);
    window.fitToView();
    QCOMPARE(window.properties()->node(), 0);
    window.scene()->selectNodes({2});
    QCOMPARE(window.properties()->node(), 2);
    auto* value = qobject_cast<QDoubleSpinBox*>(window.properties()->editor("value"));
    QVERIFY(value != nullptr);
    QCOMPARE(value->value(), 4.0);
    QCOMPARE(window.properties()->titleEdit()->text(), QString("Number"));
    // Two selected: no single node to edit.
    window.scene()->selectNodes({1, 2});
    QCOMPARE(window.properties()->node(), 0);
    window.scene()->selectNodes({2});
    // For a person to look at: the window with a node selected and its settings.
    QTest::qWait(100);
    QVERIFY(window.grab().save(QString(FACEMAP_BINARY_DIR) + "/tests/studio-properties.png"));
    // Deleting the shown node empties the panel.
    window.model().remove({2}, {});
    QCOMPARE(window.properties()->node(), 0);
}

void TestMainWindow::aboutNamesTheVersionAndTheFacesProvenance() {
    // The NOTICE files are read from the resources folder the studio is given.
    MainWindow window(registry_);
    window.setResourceDirectory(FACEMAP_RESOURCES);
    QCoreApplication::setApplicationVersion("9.8.7");
    bool checked = false;
    QTimer::singleShot(300, this, [&] {
        for (QWidget* top : QApplication::topLevelWidgets()) {
            auto* dialog = qobject_cast<QDialog*>(top);
            if (dialog == nullptr || !dialog->isVisible()) {
                continue;
            }
            const auto* text = dialog->findChild<QTextBrowser*>();
            const QString plain = text->toPlainText();
            checked = plain.contains("FaceMap Studio 9.8.7") && plain.contains("candide3");
            // The NOTICE text itself, not only the folder name.
            QFile notice(QString(FACEMAP_RESOURCES) + "/faces/candide3/NOTICE");
            QVERIFY(notice.open(QIODevice::ReadOnly));
            const QString firstLine = QString::fromUtf8(notice.readLine()).trimmed();
            checked = checked && plain.contains(firstLine);
            dialog->reject();
        }
    });
    window.showAbout();
    QVERIFY(checked);
}

QTEST_MAIN(TestMainWindow)
#include "test_main_window.moc"
