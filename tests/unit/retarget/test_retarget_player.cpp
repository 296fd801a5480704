// The retarget timeline player: CANDIDE-3's example clip on Waters, scrubbed and played.

#include <QApplication>
#include <QSignalSpy>
#include <QTest>
#include <filesystem>

#include "facemap/fec/region_problem.hpp"
#include "facemap/plugin/plugin_manager.hpp"
#include "facemap/retarget/retargeter.hpp"
#include "facemap/ui/face_viewport.hpp"
#include "facemap/ui/retarget_player.hpp"

class RetargetPlayerTest : public QObject {
    Q_OBJECT

  public:
    static void initMain() { fm::ui::setDefaultSurfaceFormat(); }

  private slots:
    void initTestCase() {
        manager_.loadDefaults();
        candide_ = manager_.loadFace("candide3");
        waters_ = manager_.loadFace("waters");
        const fm::ExpressionSet source = fm::extractExpressions(*candide_.model, {});
        const fm::ExpressionSet target = fm::extractExpressions(*waters_.model, {});
        table_.sourceFace = "candide3";
        table_.targetFace = "waters";
        table_.sourceParameters = source.parameterNames;
        table_.targetParameters = target.parameterNames;
        const auto parameters = fm::fec::MappingParameters::manualDefaults();
        for (const char* region : {"mouth", "jaw", "left_eyebrow", "right_eyebrow"}) {
            const fm::fec::RegionProblem problem(source, *candide_.regions->find(region), target,
                                                 *waters_.regions->find(region));
            table_.regions.push_back(fm::fec::describeRegion(
                problem, parameters, problem.evaluate(parameters.position())));
        }
        table_.combined = fm::fec::combineRegions(table_.regions, table_.targetParameters);
        clip_ =
            fm::retarget::readClipCsv(std::string(FACEMAP_RESOURCES) + "/clips/candide3-talk.csv");
    }

    void scrubsPlaysAndMatchesTheRetargeter() {
        fm::ui::RetargetPlayer player;
        player.resize(1000, 520);
        player.setAnimation(*candide_.model, *waters_.model, table_, clip_);
        player.show();
        QVERIFY(QTest::qWaitForWindowExposed(&player));
        QCOMPARE(player.frameCount(), 91);
        // The target clip is the retargeter's, frame by frame.
        const fm::retarget::Retargeter r(table_, fm::retarget::rangesOf(*candide_.model),
                                         fm::retarget::rangesOf(*waters_.model));
        const Eigen::MatrixXd source =
            fm::retarget::channelsFor(clip_, r.sourceParameters(), r.sourceNeutral());
        const int jaw = player.targetClip().channelIndex("jaw_rotation");
        QVERIFY(jaw >= 0);
        for (int f = 0; f < 91; f += 9) {
            QCOMPARE(player.targetClip().values(f, jaw), r.apply(source.row(f).transpose())[jaw]);
        }
        QSignalSpy shown(&player, &fm::ui::RetargetPlayer::frameShown);
        player.showFrame(15);  // the jaw at its widest
        QCOMPARE(player.currentFrame(), 15);
        QCOMPARE(shown.count(), 1);
        QTest::qWait(200);
        const auto png =
            std::filesystem::path(FACEMAP_BINARY_DIR) / "test-scratch" / "retarget-player.png";
        std::filesystem::create_directories(png.parent_path());
        QVERIFY(player.grab().save(QString::fromStdString(png.string())));
        player.play();
        QVERIFY(player.playing());
        QTRY_VERIFY_WITH_TIMEOUT(player.currentFrame() != 15, 3000);
        player.pause();
        QVERIFY(!player.playing());
    }

  private:
    fm::PluginManager manager_;
    fm::LoadedFace candide_;
    fm::LoadedFace waters_;
    fm::fec::MappingTable table_;
    fm::retarget::Clip clip_;
};

QTEST_MAIN(RetargetPlayerTest)
#include "test_retarget_player.moc"
