// facemap-studio PROJECT --run --screenshot FILE: opens the project, runs it with the real
// node kinds (load-face, extract on the shipped CANDIDE-3 face), writes a picture of the
// main window and exits 0; a failing run or a bad project exits 1.

#include <QImage>
#include <QProcess>
#include <QSet>
#include <QTemporaryDir>
#include <QtTest>

#include "facemap/io/json_document.hpp"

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

int runStudio(const QStringList& arguments, QString* errors = nullptr) {
    QProcess studio;
    studio.setProcessChannelMode(QProcess::SeparateChannels);
    studio.start(FACEMAP_STUDIO, arguments);
    if (!studio.waitForFinished(120000)) {
        studio.kill();
        return -1;
    }
    if (errors != nullptr) {
        *errors = QString::fromUtf8(studio.readAllStandardError());
    }
    return studio.exitStatus() == QProcess::NormalExit ? studio.exitCode() : -2;
}

}  // namespace

class TestStudio : public QObject {
    Q_OBJECT
    QTemporaryDir folder_;

  private slots:
    void runsTheProjectAndWritesAScreenshot();
    void aFailingRunExitsWithOneAndStillShowsTheWindow();
    void aBadProjectExitsWithOneNamingTheField();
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

QTEST_MAIN(TestStudio)
#include "test_studio.moc"
