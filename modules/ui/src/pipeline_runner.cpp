#include "facemap/ui/pipeline_runner.hpp"

#include <QCoreApplication>
#include <QThread>

namespace fm::ui {

PipelineRunner::PipelineRunner(pipeline::Graph& graph, QObject* parent)
    : QObject(parent), evaluator_(std::make_unique<pipeline::Evaluator>(graph)) {
    qRegisterMetaType<pipeline::NodeStatus>();
    evaluator_->setStatusObserver(
        [this](pipeline::NodeId node, const pipeline::NodeStatus& status) {
            report(node, status);
        });
}

PipelineRunner::~PipelineRunner() {
    cancel();
    evaluator_->wait();
}

bool PipelineRunner::isPaused() const {
    std::lock_guard lock(mutex_);
    return paused_;
}

void PipelineRunner::report(pipeline::NodeId node, const pipeline::NodeStatus& status) {
    bool queue = false;
    {
        std::lock_guard lock(mutex_);
        pending_[node] = status;
        queue = !deliveryQueued_;
        deliveryQueued_ = true;
    }
    if (queue) {
        QMetaObject::invokeMethod(this, &PipelineRunner::deliver, Qt::QueuedConnection);
    }
    // The evaluator reports from its worker on every progress step: the place to pause.
    // Reports from edits on the GUI thread must never block.
    if (QThread::currentThread() != thread()) {
        holdWhilePaused();
    }
}

void PipelineRunner::holdWhilePaused() {
    std::unique_lock lock(mutex_);
    resume_.wait(lock, [this] { return !paused_ || stopping_; });
}

void PipelineRunner::deliver() {
    std::map<pipeline::NodeId, pipeline::NodeStatus> statuses;
    {
        std::lock_guard lock(mutex_);
        statuses.swap(pending_);
        deliveryQueued_ = false;
    }
    for (const auto& [node, status] : statuses) {
        emit nodeStatusChanged(node, status);
    }
}

bool PipelineRunner::start(const std::vector<pipeline::NodeId>& targets,
                           const QString& outputDirectory) {
    if (running_) {
        return false;
    }
    {
        std::lock_guard lock(mutex_);
        paused_ = false;
        stopping_ = false;
    }
    pipeline::RunOptions options;
    options.outputDirectory = outputDirectory.toStdString();
    options.log = [this](const std::string& line) {
        const QString text = QString::fromStdString(line);
        QMetaObject::invokeMethod(
            this, [this, text] { emit logMessage(text); }, Qt::QueuedConnection);
    };
    options.onEvent = [this](pipeline::NodeId node, const std::string& topic,
                             const nlohmann::json& data) {
        QMetaObject::invokeMethod(
            this,
            [this, node, text = QString::fromStdString(topic), data] {
                emit nodeEvent(node, text, data);
            },
            Qt::QueuedConnection);
    };
    running_ = true;
    try {
        evaluator_->start(targets, options, [this](bool ok) {
            // Queued after every status report of the run, so listeners see the final
            // states before they hear of the end.
            QMetaObject::invokeMethod(
                this,
                [this, ok] {
                    deliver();
                    running_ = false;
                    emit finished(ok);
                },
                Qt::QueuedConnection);
        });
    } catch (const std::exception& error) {
        running_ = false;
        emit logMessage(QString::fromUtf8(error.what()));
        return false;
    }
    emit started();
    return true;
}

void PipelineRunner::cancel() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    resume_.notify_all();
    evaluator_->cancel();
}

void PipelineRunner::setPaused(bool paused) {
    {
        std::lock_guard lock(mutex_);
        if (paused_ == paused || (paused && !running_)) {
            return;
        }
        paused_ = paused;
    }
    resume_.notify_all();
    emit pausedChanged(paused);
}

void PipelineRunner::waitForFinished() {
    while (running_) {
        QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
        QThread::msleep(1);
    }
}

}  // namespace fm::ui
