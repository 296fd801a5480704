#pragma once
// Runs a graph on the evaluator's worker thread and hands everything it reports to the GUI
// thread through queued calls: node states (coalesced, so a node reporting progress a
// thousand times a second costs one update per event-loop turn), published data such as
// training iterations, log lines, the end.
// Pause holds the worker at its next progress report; stop cancels.

#include <QObject>
#include <QString>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <vector>

#include "facemap/pipeline/evaluator.hpp"

namespace fm::ui {

class PipelineRunner : public QObject {
    Q_OBJECT
  public:
    explicit PipelineRunner(pipeline::Graph& graph, QObject* parent = nullptr);
    ~PipelineRunner() override;

    [[nodiscard]] pipeline::Evaluator& evaluator() { return *evaluator_; }
    [[nodiscard]] bool isRunning() const { return running_; }
    [[nodiscard]] bool isPaused() const;

    // Runs what `targets` need (everything when empty). False if a run is going on.
    bool start(const std::vector<pipeline::NodeId>& targets = {},
               const QString& outputDirectory = {});
    void cancel();
    void setPaused(bool paused);
    // Blocks until the worker is done and the queued reports are delivered (tests, exit).
    void waitForFinished();

  signals:
    void nodeStatusChanged(int node, const fm::pipeline::NodeStatus& status);
    void logMessage(const QString& message);
    // What a node published while running (topic "training": one PSO iteration).
    void nodeEvent(int node, const QString& topic, const nlohmann::json& data);
    void started();
    void pausedChanged(bool paused);
    void finished(bool ok);

  private:
    void report(pipeline::NodeId node, const pipeline::NodeStatus& status);  // any thread
    void deliver();                                                          // GUI thread
    void holdWhilePaused();                                                  // worker

    std::unique_ptr<pipeline::Evaluator> evaluator_;
    bool running_ = false;
    mutable std::mutex mutex_;
    std::map<pipeline::NodeId, pipeline::NodeStatus> pending_;
    bool deliveryQueued_ = false;
    std::condition_variable resume_;
    bool paused_ = false;
    bool stopping_ = false;
};

}  // namespace fm::ui

Q_DECLARE_METATYPE(fm::pipeline::NodeStatus)
Q_DECLARE_METATYPE(nlohmann::json)
