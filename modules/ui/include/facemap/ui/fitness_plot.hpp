#pragma once
// The live training plot: one curve per swarm (its best fitness per iteration) and a thick
// median curve. Points arrive through queued signals from whatever thread trains; they are
// appended at once and drawn together on a timer, so a fast PSO never floods the GUI.

#include <QVector>
#include <QWidget>
#include <vector>

class QCPGraph;
class QCustomPlot;
class QTimer;

namespace fm::ui {

class FitnessPlot : public QWidget {
    Q_OBJECT
  public:
    explicit FitnessPlot(QWidget* parent = nullptr);
    ~FitnessPlot() override;

    // Thread-safe: queues one iteration for the GUI thread.
    void post(int iteration, const std::vector<double>& swarmBest, double median);

    [[nodiscard]] int swarmCount() const { return static_cast<int>(swarms_.size()); }
    [[nodiscard]] int pointCount() const;  // iterations received
    [[nodiscard]] double lastMedian() const;
    [[nodiscard]] QCustomPlot* plot() const { return plot_; }
    // Milliseconds between redraws while points arrive.
    void setReplotInterval(int milliseconds);
    [[nodiscard]] int replotCount() const { return replots_; }

  public slots:
    // GUI thread: adds one iteration (best of every swarm, their median).
    void appendIteration(int iteration, const QVector<double>& swarmBest, double median);
    void clear();
    void setLogarithmic(bool logarithmic);
    void replotNow();

  signals:
    void iterationPosted(int iteration, const QVector<double>& swarmBest, double median);

  private:
    void ensureSwarms(int count);

    QCustomPlot* plot_;
    QTimer* replotTimer_;
    std::vector<QCPGraph*> swarms_;
    QCPGraph* median_ = nullptr;
    bool dirty_ = false;
    bool logarithmic_ = false;
    int replots_ = 0;
    double lastMedian_ = 0.0;
};

}  // namespace fm::ui
