// facemap-studio [PROJECT] [--run] [--screenshot FILE]
//   --run              runs the project once it is open
//   --screenshot FILE  saves a grab of the main window (after the run, with --run) and exits:
//                      0 when the run succeeded and the image was written, else 1
//   --robot-play ROWS  with --run: afterwards the Robot dock connects and plays these rows of
//                      the lookup table (1-based, comma-separated) before the screenshot

#include <QApplication>
#include <QCommandLineParser>
#include <QTimer>
#include <iostream>
#include <memory>
#include <vector>

#include "facemap/pipeline/node_kinds.hpp"
#include "facemap/plugin/plugin_manager.hpp"
#include "facemap/ui/face_viewport.hpp"
#include "facemap/ui/main_window.hpp"
#include "facemap/ui/node_editor_scene.hpp"
#include "facemap/ui/robot_panel.hpp"

int main(int argc, char** argv) {
    // VTK's OpenGL backend needs its surface format before any widget exists.
    fm::ui::setDefaultSurfaceFormat();
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("FaceMap"));
    QApplication::setApplicationName(QStringLiteral("FaceMap Studio"));
    QApplication::setApplicationVersion(QStringLiteral(FACEMAP_VERSION));
    QApplication::setDesktopFileName(QStringLiteral("org.facemap.Studio"));

    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("FaceMap Studio: facial expression cloning as an editable pipeline"));
    parser.addHelpOption();
    parser.addVersionOption();
    parser.addPositionalArgument(QStringLiteral("project"),
                                 QStringLiteral("A pipeline project (.fmproj) to open"),
                                 QStringLiteral("[PROJECT]"));
    const QCommandLineOption runOption(QStringLiteral("run"),
                                       QStringLiteral("Run the project once it is open"));
    const QCommandLineOption screenshotOption(
        QStringLiteral("screenshot"),
        QStringLiteral("Save a picture of the main window (after the run with --run) and exit"),
        QStringLiteral("FILE"));
    const QCommandLineOption robotPlayOption(
        QStringLiteral("robot-play"),
        QStringLiteral("After the run, connect the Robot dock and play these lookup-table rows "
                       "(1-based, comma-separated)"),
        QStringLiteral("ROWS"));
    parser.addOption(runOption);
    parser.addOption(screenshotOption);
    parser.addOption(robotPlayOption);
    parser.process(app);
    const QStringList positional = parser.positionalArguments();
    if (positional.size() > 1) {
        std::cerr << "facemap-studio: at most one project, got " << positional.size() << "\n";
        return 2;
    }
    const QString project = positional.value(0);
    const bool run = parser.isSet(runOption);
    const QString screenshot = parser.value(screenshotOption);
    const bool batch = !screenshot.isEmpty();
    if (run && project.isEmpty()) {
        std::cerr << "facemap-studio: --run needs a PROJECT\n";
        return 2;
    }

    auto plugins = std::make_shared<fm::PluginManager>();
    plugins->loadDefaults();
    const fm::pipeline::NodeRegistry registry = fm::pipeline::standardNodeRegistry(plugins);

    fm::ui::MainWindow window(registry);
    window.setResourceDirectory(fm::PluginManager::resourceDirectory());
    window.setInteractive(!batch);
    // Before restoreSettings: the dock has a saved state.
    fm::ui::RobotPanel* robotPanel = fm::ui::attachRobotDock(window, plugins);
    std::vector<int> robotRows;
    for (const QString& row : parser.value(robotPlayOption).split(',', Qt::SkipEmptyParts)) {
        bool ok = false;
        const int number = row.trimmed().toInt(&ok);
        if (!ok || number < 1) {
            std::cerr << "facemap-studio: --robot-play wants row numbers from 1, got '"
                      << row.toStdString() << "'\n";
            return 2;
        }
        robotRows.push_back(number - 1);
    }
    for (const fm::PluginRefusal& refusal : plugins->refusals()) {
        const QString line = QStringLiteral("plugin %1 refused: %2")
                                 .arg(QString::fromStdString(refusal.file.string()),
                                      QString::fromStdString(refusal.reason));
        window.appendLog(line);
        std::cerr << line.toStdString() << "\n";
    }
    if (!batch) {
        window.restoreSettings();
    }
    window.show();

    if (!project.isEmpty() && !window.openProject(project) && batch) {
        return 1;
    }

    const auto grabAndExit = [&window, screenshot](bool ok) {
        // A moment for the last badges and the viewports to paint.
        QTimer::singleShot(500, &window, [&window, screenshot, ok] {
            window.fitToView();
            QApplication::processEvents();
            const bool saved = window.grab().save(screenshot);
            if (!saved) {
                std::cerr << "facemap-studio: cannot write " << screenshot.toStdString() << "\n";
            }
            QApplication::exit(ok && saved ? 0 : 1);
        });
    };
    if (run) {
        if (batch && robotRows.empty()) {
            QObject::connect(&window, &fm::ui::MainWindow::runFinished, &window, grabAndExit);
        }
        if (!robotRows.empty()) {
            // Connect, then play: the second finished job is the playback.
            auto jobs = std::make_shared<int>(0);
            QObject::connect(robotPanel, &fm::ui::RobotPanel::jobFinished, &window,
                             [robotPanel, robotRows, jobs, batch, grabAndExit](bool ok) {
                                 ++*jobs;
                                 if (*jobs == 1 && ok) {
                                     robotPanel->play(robotRows);
                                 } else if (*jobs <= 2 && batch) {
                                     grabAndExit(ok);
                                 }
                             });
            QObject::connect(&window, &fm::ui::MainWindow::runFinished, &window,
                             [&window, robotPanel, grabAndExit, batch](bool ok) {
                                 if (!ok) {
                                     if (batch) {
                                         grabAndExit(false);
                                     }
                                     return;
                                 }
                                 window.scene()->selectNodes({robotPanel->robotNode()});
                                 robotPanel->connectRobot();
                             });
        }
        QTimer::singleShot(0, &window, &fm::ui::MainWindow::runPipeline);
    } else if (batch) {
        grabAndExit(true);
    }
    if (!batch) {
        // After the window is up, so the question has a parent to sit on.
        QTimer::singleShot(0, &window, [&window] { window.offerRecovery(); });
    }
    return QApplication::exec();
}
