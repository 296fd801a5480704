// The training plot: points posted from another thread arrive in order, one curve per swarm
// plus a thick median, and redraws are batched (far fewer replots than points).

#include <qcustomplot.h>
#include <QSignalSpy>
#include <QtTest>
#include <cmath>
#include <thread>

#include "facemap/ui/fitness_plot.hpp"

class TestFitnessPlot : public QObject {
    Q_OBJECT
  private slots:
    void receivesPointsFromAnotherThread();
    void medianCurveIsThickAndOnTop();
    void clearStartsAFreshPlot();
    void logarithmicScaleKeepsTheData();
};

namespace {

// Swarm s at iteration i: a decreasing curve, distinct per swarm.
double best(int swarm, int iteration) {
    return (swarm + 1) * 10.0 / (1.0 + iteration);
}

}  // namespace

void TestFitnessPlot::receivesPointsFromAnotherThread() {
    fm::ui::FitnessPlot plot;
    plot.resize(600, 300);
    plot.show();
    QVERIFY(QTest::qWaitForWindowExposed(&plot));
    constexpr int iterations = 400;
    constexpr int swarms = 4;
    const Qt::HANDLE guiThread = QThread::currentThreadId();
    std::atomic<bool> postedFromOtherThread{false};
    std::thread trainer([&] {
        postedFromOtherThread = QThread::currentThreadId() != guiThread;
        for (int i = 1; i <= iterations; ++i) {
            std::vector<double> bests;
            for (int s = 0; s < swarms; ++s) {
                bests.push_back(best(s, i));
            }
            plot.post(i, bests, best(1, i) / 2 + best(2, i) / 2);
            if (i % 50 == 0) {
                std::this_thread::sleep_for(std::chrono::milliseconds(20));
            }
        }
    });
    // The GUI thread stays free while points arrive: the event loop keeps turning.
    QTRY_COMPARE_WITH_TIMEOUT(plot.pointCount(), iterations, 10000);
    trainer.join();
    QVERIFY(postedFromOtherThread);
    QCOMPARE(plot.swarmCount(), swarms);
    QCOMPARE(plot.lastMedian(), best(1, iterations) / 2 + best(2, iterations) / 2);
    // Curves: graph 0 is the median, 1.. are the swarms, every point in iteration order.
    QCustomPlot* custom = plot.plot();
    QCOMPARE(custom->graphCount(), swarms + 1);
    for (int s = 0; s < swarms; ++s) {
        const auto data = custom->graph(s + 1)->data();
        QCOMPARE(data->size(), iterations);
        QCOMPARE(data->at(49)->key, 50.0);
        QCOMPARE(data->at(49)->value, best(s, 50));
    }
    // Batched: the replot timer drew a handful of times, not once per point.
    QTRY_VERIFY(plot.replotCount() > 0);
    QVERIFY2(plot.replotCount() < iterations / 4, qPrintable(QString::number(plot.replotCount())));
    // The axes cover the data once the last batch is drawn.
    QTRY_VERIFY(custom->xAxis->range().upper >= iterations);
    QVERIFY(custom->yAxis->range().contains(best(swarms - 1, 1)));
    QVERIFY(custom->yAxis->range().contains(best(0, iterations)));
}

void TestFitnessPlot::medianCurveIsThickAndOnTop() {
    fm::ui::FitnessPlot plot;
    plot.appendIteration(1, {3.0, 2.0, 1.0}, 2.0);
    QCustomPlot* custom = plot.plot();
    QCPGraph* median = custom->graph(0);
    QCOMPARE(median->name(), QString("median"));
    for (int s = 1; s <= 3; ++s) {
        QVERIFY(median->pen().widthF() >= 2 * custom->graph(s)->pen().widthF());
        QVERIFY(median->layer()->index() > custom->graph(s)->layer()->index());
    }
}

void TestFitnessPlot::clearStartsAFreshPlot() {
    fm::ui::FitnessPlot plot;
    plot.appendIteration(1, {3.0, 2.0}, 2.5);
    plot.appendIteration(2, {2.0, 1.0}, 1.5);
    QCOMPARE(plot.pointCount(), 2);
    plot.clear();
    QCOMPARE(plot.pointCount(), 0);
    QCOMPARE(plot.swarmCount(), 0);
    plot.appendIteration(1, {5.0}, 5.0);
    QCOMPARE(plot.swarmCount(), 1);
    QCOMPARE(plot.plot()->graphCount(), 2);
}

void TestFitnessPlot::logarithmicScaleKeepsTheData() {
    fm::ui::FitnessPlot plot;
    for (int i = 1; i <= 10; ++i) {
        plot.appendIteration(i, {std::pow(10.0, -i), std::pow(10.0, 1 - i)}, std::pow(10.0, -i));
    }
    plot.setLogarithmic(true);
    QCOMPARE(plot.plot()->yAxis->scaleType(), QCPAxis::stLogarithmic);
    QCOMPARE(plot.pointCount(), 10);
    QVERIFY(plot.plot()->yAxis->range().lower <= 1e-10);
    QVERIFY(plot.plot()->yAxis->range().upper >= 1.0);
}

QTEST_MAIN(TestFitnessPlot)
#include "test_fitness_plot.moc"
