// The Qt 6 <-> VTK viewport under a real X server (Xvfb): drawing, picking, interaction.

#include <QSignalSpy>
#include <QWheelEvent>
#include <QtTest>
#include <cmath>

#include "facemap/io/documents.hpp"
#include "facemap/io/wfm.hpp"
#include "facemap/render/face_scene.hpp"
#include "facemap/ui/face_viewport.hpp"
#include "grid_mesh.hpp"

namespace {

constexpr fm::render::Colour kMeshColour{200, 100, 50};
constexpr fm::render::Colour kBackground{10, 20, 30};

using fm::test::gridMesh;

QColor qcolour(fm::render::Colour c) {
    return QColor(c[0], c[1], c[2]);
}

double distance(QPointF a, QPointF b) {
    return std::hypot(a.x() - b.x(), a.y() - b.y());
}

void wheel(QWidget* widget, QPoint at, int delta) {
    QWheelEvent event(at, widget->mapToGlobal(at), QPoint(), QPoint(0, delta), Qt::NoButton,
                      Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(widget, &event);
}

}  // namespace

class TestFaceViewport : public QObject {
    Q_OBJECT

  public:
    // QTEST_MAIN calls this before it constructs the QApplication.
    static void initMain() { fm::ui::setDefaultSurfaceFormat(); }

  private:
    // A shown viewport with the grid in one flat colour.
    void showGrid(fm::ui::FaceViewport& viewport, int n = 8) {
        viewport.resize(400, 300);
        viewport.setMesh(gridMesh(n));
        fm::render::SurfaceStyle flat;
        flat.lit = false;
        viewport.scene().setSurfaceStyle(flat);
        viewport.scene().setBackground(kBackground);
        viewport.setVertexColours(std::vector<fm::render::Colour>((n + 1) * (n + 1), kMeshColour));
        viewport.show();
        QVERIFY(QTest::qWaitForWindowExposed(&viewport));
    }

  private slots:
    void drawsTheMeshInTheMiddleOnTheBackground() {
        fm::ui::FaceViewport viewport;
        showGrid(viewport);
        const QImage image = viewport.grabFramebuffer();
        const qreal ratio = viewport.devicePixelRatioF();
        QCOMPARE(image.width(), qRound(400 * ratio));
        QCOMPARE(image.height(), qRound(300 * ratio));
        QCOMPARE(image.pixelColor(image.width() / 2, image.height() / 2), qcolour(kMeshColour));
        QCOMPARE(image.pixelColor(2, 2), qcolour(kBackground));
        QCOMPARE(image.pixelColor(image.width() - 3, image.height() - 3), qcolour(kBackground));
        // Opaque: the alpha channel was cleared to 1 after the blit.
        QCOMPARE(image.pixelColor(2, 2).alpha(), 255);
        image.save(QStringLiteral(FACEMAP_BINARY_DIR "/tests/face_viewport_grid.png"));
    }

    void aClickPicksTheVertexUnderTheCursor() {
        fm::ui::FaceViewport viewport;
        showGrid(viewport);
        (void)viewport.grabFramebuffer();
        QSignalSpy picked(&viewport, &fm::ui::FaceViewport::vertexPicked);
        for (int vertex : {0, 12, 40, 59, 80}) {
            const QPointF at = viewport.vertexPosition(vertex);
            QVERIFY2(viewport.rect().contains(at.toPoint()), qPrintable(QString::number(vertex)));
            QTest::mouseClick(&viewport, Qt::LeftButton, Qt::NoModifier, at.toPoint());
            QCOMPARE(picked.count(), 1);
            QCOMPARE(picked.takeFirst().at(0).toInt(), vertex);
        }
        // The background picks nothing.
        QTest::mouseClick(&viewport, Qt::LeftButton, Qt::NoModifier, QPoint(3, 3));
        QCOMPARE(picked.count(), 0);
        viewport.setPickingEnabled(false);
        QTest::mouseClick(&viewport, Qt::LeftButton, Qt::NoModifier,
                          viewport.vertexPosition(40).toPoint());
        QCOMPARE(picked.count(), 0);
    }

    void dragOrbitsWheelZoomsAndResetRestores() {
        fm::ui::FaceViewport viewport;
        showGrid(viewport);
        (void)viewport.grabFramebuffer();
        const QPointF corner = viewport.vertexPosition(0);
        const QPointF centre = viewport.vertexPosition(40);
        QSignalSpy picked(&viewport, &fm::ui::FaceViewport::vertexPicked);

        // Left drag orbits: the corner moves on screen, and a drag is not a click.
        QTest::mousePress(&viewport, Qt::LeftButton, Qt::NoModifier, QPoint(200, 150));
        for (int step = 1; step <= 8; ++step) {
            QTest::mouseMove(&viewport, QPoint(200 + 8 * step, 150));
        }
        QTest::mouseRelease(&viewport, Qt::LeftButton, Qt::NoModifier, QPoint(264, 150));
        QCOMPARE(picked.count(), 0);
        QVERIFY2(distance(viewport.vertexPosition(0), corner) > 5.0, "the drag did not orbit");
        (void)viewport.grabFramebuffer();

        viewport.resetView();
        QVERIFY(distance(viewport.vertexPosition(0), corner) < 0.01);

        // Wheel forward zooms in: the corner moves away from the centre.
        const double before = distance(corner, centre);
        wheel(&viewport, QPoint(200, 150), 120);
        const double after = distance(viewport.vertexPosition(0), viewport.vertexPosition(40));
        QVERIFY2(after > before * 1.05, qPrintable(QString("%1 -> %2").arg(before).arg(after)));

        // R resets the view from the keyboard too.
        QTest::keyClick(&viewport, Qt::Key_R);
        QVERIFY(distance(viewport.vertexPosition(0), corner) < 0.01);
    }

    void wKeyTogglesWireframe() {
        fm::ui::FaceViewport viewport;
        showGrid(viewport, 4);
        QSignalSpy changed(&viewport, &fm::ui::FaceViewport::wireframeChanged);
        QVERIFY(!viewport.wireframe());
        QTest::keyClick(&viewport, Qt::Key_W);
        QVERIFY(viewport.wireframe());
        QCOMPARE(changed.count(), 1);
        // Wireframe: the middle of a cell shows the background, the edges the mesh colour.
        const QImage image = viewport.grabFramebuffer();
        const QPointF a = viewport.vertexPosition(6);  // cell (1,1)..(2,2) of the 5 x 5 grid
        const QPointF b = viewport.vertexPosition(12);
        const qreal ratio = viewport.devicePixelRatioF();
        const QPointF mid = (a + b) / 2 + QPointF(0.15 * (b.x() - a.x()), 0);
        QCOMPARE(image.pixelColor(qRound(mid.x() * ratio), qRound(mid.y() * ratio)),
                 qcolour(kBackground));
        QTest::keyClick(&viewport, Qt::Key_W);
        QVERIFY(!viewport.wireframe());
        const QImage solid = viewport.grabFramebuffer();
        QCOMPARE(solid.pixelColor(qRound(mid.x() * ratio), qRound(mid.y() * ratio)),
                 qcolour(kMeshColour));
    }

    void livePositionsMoveTheSurfaceWithoutMovingTheCamera() {
        fm::ui::FaceViewport viewport;
        showGrid(viewport);
        const QImage before = viewport.grabFramebuffer();
        const qreal ratio = viewport.devicePixelRatioF();
        const QPoint probe(qRound(viewport.vertexPosition(36).x() * ratio) + 2,
                           before.height() / 2);  // just right of x = -0.5 on the middle row
        QCOMPARE(before.pixelColor(probe), qcolour(kMeshColour));
        fm::Positions narrow = gridMesh(8).vertices;
        narrow.col(0) *= 0.25;  // squeeze to [-0.25, 0.25]: x = -0.5 is background now
        viewport.setPositions(narrow);
        const QImage after = viewport.grabFramebuffer();
        QCOMPARE(after.pixelColor(probe), qcolour(kBackground));
        QCOMPARE(after.pixelColor(after.width() / 2, after.height() / 2), qcolour(kMeshColour));
    }

    void candide3WithItsRegions() {
        const fm::FaceModel face =
            fm::io::readWfm(FACEMAP_RESOURCES "/faces/candide3/candide3.wfm");
        const fm::RegionSet regions =
            fm::io::loadRegions(FACEMAP_RESOURCES "/faces/candide3/candide3.regions.json");
        fm::ui::FaceViewport viewport;
        viewport.resize(480, 560);
        viewport.setMesh(face.neutral);
        viewport.setRegionColours(regions);
        viewport.show();
        QVERIFY(QTest::qWaitForWindowExposed(&viewport));
        (void)viewport.grabFramebuffer();
        // Clicking a labelled vertex picks it: brow, mouth corner, chin tip.
        QSignalSpy picked(&viewport, &fm::ui::FaceViewport::vertexPicked);
        for (int vertex : {16, 31, 10, 64}) {
            QTest::mouseClick(&viewport, Qt::LeftButton, Qt::NoModifier,
                              viewport.vertexPosition(vertex).toPoint());
            QCOMPARE(picked.count(), 1);
            QCOMPARE(picked.takeFirst().at(0).toInt(), vertex);
        }
        viewport.setHighlightedVertices({16, 31, 10, 64});
        // The subject's left eye (+X) is on the viewer's right.
        QVERIFY(viewport.vertexPosition(21).x() > viewport.width() / 2);
        QVERIFY(viewport.vertexPosition(54).x() < viewport.width() / 2);
        const QImage shot = viewport.grab().toImage();
        QVERIFY(!shot.isNull());
        QVERIFY(shot.save(QStringLiteral(FACEMAP_BINARY_DIR "/tests/face_viewport_candide3.png")));
    }
};

QTEST_MAIN(TestFaceViewport)
#include "test_face_viewport.moc"
