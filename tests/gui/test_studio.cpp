// facemap-studio PROJECT --run --screenshot FILE: opens the project, runs it with the real
// node kinds (load-face, extract on the shipped CANDIDE-3 face), writes a picture of the
// main window and exits 0; a failing run or a bad project exits 1. Both shipped examples run
// to the end this way, and their output goes under the user's data folder, not the resources.

#include <QImage>
#include <QProcess>
#include <QSet>
#include <QTemporaryDir>
#include <QtTest>

#include "facemap/io/json_document.hpp"
#include "files_under.hpp"

namespace {

void writeProject(const QString& path, const nlohmann::json& body) {
    fm::io::writeJsonDocument(path.toStdString(), {"facemap.project", 1}, body);
}

// Source and target faces, each into an expression extraction.
nlohmann::json candideProject() {
    return nlohmann::json::parse(R"({
      "nodes": [
        {"id": 1, "kind": "load-face", "title": "Source face", "position": [0, 0],
         "settings": {"face": "candide3"}},
        {"id": 2, "kind": "load-face", "title": "Target face", "position": [0, 170],
         "settings": {"face": "candide3"}},
        {"id": 3, "kind": "extract", "title": "Source expressions", "position": [280, 0],
         "settings": {"intensities": [0.5, 1.0]}},
        {"id": 4, "kind": "extract", "title": "Target expressions", "position": [280, 170],
         "settings": {"intensities": [1.0]}}],
      "connections": [{"from": [1, 0], "to": [3, 0]}, {"from": [2, 0], "to": [4, 0]}]})");
}

int runStudio(const QStringList& arguments, QString* errors = nullptr,
              const QString& dataHome = {}) {
    QProcess studio;
    studio.setProcessChannelMode(QProcess::SeparateChannels);
    if (!dataHome.isEmpty()) {
        QProcessEnvironment environment = QProcessEnvironment::systemEnvironment();
        environment.insert("XDG_DATA_HOME", dataHome);
        studio.setProcessEnvironment(environment);
    }
    studio.start(FACEMAP_STUDIO, arguments);
    if (!studio.waitForFinished(240000)) {
        studio.kill();
        return -1;
    }
    if (errors != nullptr) {
        *errors = QString::fromUtf8(studio.readAllStandardError());
    }
    return studio.exitStatus() == QProcess::NormalExit ? studio.exitCode() : -2;
}

using fm::test::filesUnder;

// Pixels exactly of the failed badge's red.
int failedRed(const QImage& image) {
    int red = 0;
    for (int y = 0; y < image.height(); ++y) {
        for (int x = 0; x < image.width(); ++x) {
            const QColor c = image.pixelColor(x, y);
            red += (c.red() == 0xd0 && c.green() == 0x34 && c.blue() == 0x2c) ? 1 : 0;
        }
    }
    return red;
}

}  // namespace

class TestStudio : public QObject {
    Q_OBJECT
    QTemporaryDir folder_;

  private slots:
    void runsTheProjectAndWritesAScreenshot();
    void aFailingRunExitsWithOneAndStillShowsTheWindow();
    void aBadProjectExitsWithOneNamingTheField();
    void shippedExamplesRunWithoutWritingIntoTheResources_data();
    void shippedExamplesRunWithoutWritingIntoTheResources();
};

void TestStudio::runsTheProjectAndWritesAScreenshot() {
    const QString project = folder_.filePath("candide.fmproj");
    writeProject(project, candideProject());
    // Kept in the build folder, so a person can look at it.
    const QString shot = QString(FACEMAP_BINARY_DIR) + "/tests/studio-screenshot.png";
    QFile::remove(shot);
    QString errors;
    QCOMPARE(runStudio({project, "--run", "--screenshot", shot}, &errors), 0);
    QImage image(shot);
    QVERIFY2(!image.isNull(), qPrintable(errors));
    QVERIFY(image.width() >= 1000 && image.height() >= 600);
    // A real picture: many colours (node headers, badges, two shaded faces), not a blank grab.
    QSet<QRgb> colours;
    for (int y = 0; y < image.height(); y += 3) {
        for (int x = 0; x < image.width(); x += 3) {
            colours.insert(image.pixel(x, y));
        }
    }
    QVERIFY2(colours.size() > 500, qPrintable(QString::number(colours.size())));
    // Every node finished: the up-to-date badge green is in the picture, the failed red is not.
    int green = 0;
    int red = 0;
    for (int y = 0; y < image.height(); ++y) {
        for (int x = 0; x < image.width(); ++x) {
            const QColor c = image.pixelColor(x, y);
            green += (c.red() == 0x3f && c.green() == 0xa3 && c.blue() == 0x4d) ? 1 : 0;
            red += (c.red() == 0xd0 && c.green() == 0x34 && c.blue() == 0x2c) ? 1 : 0;
        }
    }
    QVERIFY2(green > 20, qPrintable(QString::number(green)));
    QCOMPARE(red, 0);
}

void TestStudio::aFailingRunExitsWithOneAndStillShowsTheWindow() {
    nlohmann::json body = candideProject();
    body["nodes"][1]["settings"]["face"] = "no-such-face";
    const QString project = folder_.filePath("broken.fmproj");
    writeProject(project, body);
    const QString shot = folder_.filePath("broken.png");
    QCOMPARE(runStudio({project, "--run", "--screenshot", shot}), 1);
    QVERIFY(!QImage(shot).isNull());
}

void TestStudio::aBadProjectExitsWithOneNamingTheField() {
    nlohmann::json body = candideProject();
    body["nodes"][2]["kind"] = "warp-drive";
    const QString project = folder_.filePath("bad.fmproj");
    writeProject(project, body);
    const QString shot = folder_.filePath("bad.png");
    QString errors;
    QCOMPARE(runStudio({project, "--run", "--screenshot", shot}, &errors), 1);
    QVERIFY2(errors.contains("bad.fmproj") && errors.contains("/nodes/2/kind"), qPrintable(errors));
    QVERIFY(!QFile::exists(shot));
}

void TestStudio::shippedExamplesRunWithoutWritingIntoTheResources_data() {
    QTest::addColumn<QString>("example");
    QTest::newRow("candide3-to-waters") << "candide3-to-waters";
    QTest::newRow("candide3-to-arkit52") << "candide3-to-arkit52";
}

void TestStudio::shippedExamplesRunWithoutWritingIntoTheResources() {
    QFETCH(QString, example);
    const QString resources = QStringLiteral(FACEMAP_RESOURCES);
    const QStringList before = filesUnder(resources);
    const QString dataHome = folder_.filePath("data-" + example);
    // Kept in the build folder, so a person can look at it (the README's picture is one).
    const QString shot = QString(FACEMAP_BINARY_DIR) + "/tests/studio-" + example + ".png";
    QFile::remove(shot);
    QString errors;
    QCOMPARE(
        runStudio({resources + "/pipelines/" + example + ".fmproj", "--run", "--screenshot", shot},
                  &errors, dataHome),
        0);
    const QImage image(shot);
    QVERIFY2(!image.isNull(), qPrintable(errors));
    // Exit 0 means every node finished up to date; no badge says failed.
    QVERIFY(image.width() >= 1000 && image.height() >= 600);
    QCOMPARE(failedRed(image), 0);
    // The export went to the data folder; the resources are as they were.
    const QString output = dataHome + "/FaceMap/FaceMap Studio/output/" + example + "-output";
    QVERIFY2(QFile::exists(output + "/mapping.json"), qPrintable(filesUnder(dataHome).join(" ")));
    QCOMPARE(filesUnder(resources), before);
}

QTEST_MAIN(TestStudio)
#include "test_studio.moc"
