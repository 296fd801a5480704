#pragma once
// The studio's Robot dock (issue 7). It works with the project's Robot face node:
// - Connect / Disconnect: the node's driver with the node's config, through the safety layer;
// - Record: runs the Robot face node (off the GUI thread, with progress and Cancel), so the
//   rest of the pipeline continues from that recording and the target viewport shows it;
// - Play: mapped expressions (rows of the run's lookup table, one or several in order) go
//   to the robot through fm::robot::SafeRobot (clamped to the limits, at most at the speed
//   limits), with the commanded and measured value of every actuator;
// - Stop: back to neutral (retrying while the robot does not answer); errors in words.
// Every driver call runs on one worker thread that lives as long as the panel (a serial
// port must be used from the thread that opened it); the GUI thread only shows reports.

#include <Eigen/Core>
#include <QString>
#include <QWidget>
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "facemap/fec/mapping_table.hpp"
#include "facemap/retarget/retargeter.hpp"
#include "facemap/robot/robot_driver.hpp"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QProgressBar;
class QPushButton;
class QTableWidget;

namespace fm {
class PluginManager;
}

namespace fm::ui {

class MainWindow;

// A lookup-table row as played: the source expression and the target values it maps to.
struct RobotExpression {
    std::string label;
    std::vector<std::pair<std::string, double>> values;  // actuator name, value
};

class RobotPanel : public QWidget {
    Q_OBJECT
  public:
    RobotPanel(MainWindow& window, std::shared_ptr<const PluginManager> plugins,
               QWidget* parent = nullptr);
    ~RobotPanel() override;

    // The project's first Robot face node, 0 if none.
    [[nodiscard]] int robotNode() const;
    [[nodiscard]] bool isBusy() const { return busy_; }
    [[nodiscard]] bool isConnected() const { return connected_; }
    [[nodiscard]] bool isRecording() const { return recording_; }
    [[nodiscard]] QString statusText() const;
    [[nodiscard]] const std::vector<robot::Actuator>& actuators() const { return actuators_; }
    // What the last playback or Stop sent: every target with its time on the robot's clock,
    // and the positions last reported.
    using SentTarget = std::pair<double, Eigen::VectorXd>;
    [[nodiscard]] const std::vector<SentTarget>& sentTargets() const { return sent_; }
    [[nodiscard]] const Eigen::VectorXd& lastMeasured() const { return measured_; }
    [[nodiscard]] const std::vector<RobotExpression>& expressions() const { return rows_; }
    [[nodiscard]] QListWidget* expressionList() const { return list_; }
    [[nodiscard]] QTableWidget* actuatorTable() const { return table_; }
    [[nodiscard]] QPushButton* connectButton() const { return connect_; }
    [[nodiscard]] QPushButton* recordButton() const { return record_; }
    [[nodiscard]] QPushButton* playButton() const { return play_; }
    [[nodiscard]] QPushButton* stopButton() const { return stop_; }
    [[nodiscard]] QPushButton* clipButton() const { return clip_; }

    // The rows to offer (refreshExpressions() takes them from the run's lookup table).
    void setExpressions(std::vector<RobotExpression> rows);

  public slots:
    void connectRobot();
    void disconnectRobot();
    void record();
    void cancelRecording();
    // The selected rows, top to bottom, each held for the hold time.
    void playSelected();
    void play(const std::vector<int>& rows);
    // A clip of the source face (CSV or glTF, fm::retarget), retargeted through the run's
    // lookup table onto the robot and streamed at the clip's times. False (and the reason in
    // the status) when there is no table yet or the clip does not fit the source face.
    bool playClip(const QString& path);
    void chooseClip();  // asks for the file
    void stop();
    // The rows of the run's lookup table (the reviewed one if there is a Review node).
    void refreshExpressions();

  signals:
    void busyChanged(bool busy);
    void connectedChanged(bool connected);
    // A job on the robot ended (connect, play, stop); ok false when it failed.
    void jobFinished(bool ok);
    // The positions the robot reported once a pose was reached, one per actuator.
    void poseReached(const Eigen::VectorXd& positions);

  private:
    struct Live;
    class Worker;
    void runJob(const QString& what, std::function<void(Live&)> job, bool needsConnection);
    void setStatus(const QString& text, bool error);
    void showValues(const Eigen::VectorXd& commanded, const Eigen::VectorXd& measured);
    void updateButtons();
    void onRunFinished(bool ok);
    void startRecordingRun();

    MainWindow& window_;
    std::shared_ptr<const PluginManager> plugins_;
    std::unique_ptr<Worker> worker_;
    std::shared_ptr<Live> live_;  // touched only by jobs on the worker
    std::atomic<bool> stopRequested_{false};
    bool busy_ = false;
    bool connected_ = false;
    bool recording_ = false;
    bool reconnectAfterRecording_ = false;
    QString noteAfterConnect_;
    std::vector<robot::Actuator> actuators_;
    std::vector<RobotExpression> rows_;
    // From the last run, for clips: the table and the two faces' parameter ranges.
    std::shared_ptr<const fec::MappingTable> mappingTable_;
    std::vector<retarget::ParameterRange> sourceRanges_;
    std::vector<retarget::ParameterRange> targetRanges_;
    std::vector<SentTarget> sent_;
    Eigen::VectorXd measured_;

    QLabel* driverLabel_ = nullptr;
    QLabel* status_ = nullptr;
    QPushButton* connect_ = nullptr;
    QPushButton* record_ = nullptr;
    QPushButton* cancel_ = nullptr;
    QProgressBar* progress_ = nullptr;
    QListWidget* list_ = nullptr;
    QDoubleSpinBox* hold_ = nullptr;
    QPushButton* play_ = nullptr;
    QPushButton* stop_ = nullptr;
    QPushButton* clip_ = nullptr;
    QTableWidget* table_ = nullptr;
};

// What the studio calls once: the Robot dock (tabbed with the training plot) and the driver
// drop-down of the Properties panel (the loaded robot-driver plugins and their settings).
RobotPanel* attachRobotDock(MainWindow& window, std::shared_ptr<const PluginManager> plugins);

}  // namespace fm::ui
