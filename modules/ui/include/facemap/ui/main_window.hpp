#pragma once
// The studio's main window: the node editor in the centre; docks for the palette, the
// selected node's properties, the source and target faces, the training plot and the log.
// Project files (.fmproj) with new/open/save/recent, a prompt before unsaved changes are
// lost, autosave to a recovery file and an offer to recover after a crash, window state and
// recent files kept in QSettings, run and cancel.

#include <QMainWindow>
#include <QStringList>
#include <QVector>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "facemap/pipeline/graph.hpp"

class QAction;
class QComboBox;
class QLabel;
class QMenu;
class QPlainTextEdit;
class QPushButton;
class QTimer;

namespace fm::ui {

class FaceParametersPanel;
class FaceViewport;
class FitnessPlot;
class NodeEditorModel;
class NodeEditorScene;
class NodeEditorView;
class NodePalette;
class PipelineRunner;
class PropertiesPanel;

class MainWindow : public QMainWindow {
    Q_OBJECT
  public:
    explicit MainWindow(const pipeline::NodeRegistry& registry, QWidget* parent = nullptr);
    ~MainWindow() override;

    // Off: no dialogs (errors go to the status bar, the log and stderr), no prompts, no
    // recovery offer, no settings written. For tests and `--screenshot`.
    void setInteractive(bool interactive);
    [[nodiscard]] bool isInteractive() const { return interactive_; }
    // Where the shipped faces and their NOTICE files are (About shows their provenance).
    void setResourceDirectory(const std::filesystem::path& directory);
    void appendLog(const QString& line);
    // Window geometry and dock layout from the last session (not for tests or screenshots).
    void restoreSettings();

    // Each returns false on failure after telling the user (naming the file and field).
    bool openProject(const QString& path);
    bool saveProject();  // asks for a name if the project has none
    bool saveProjectAs(const QString& path);
    void newProject();  // asks first if there are unsaved changes
    [[nodiscard]] bool isModified() const;
    [[nodiscard]] QString currentFile() const { return currentFile_; }
    [[nodiscard]] QStringList recentFiles() const;

    [[nodiscard]] pipeline::Graph& graph() { return *graph_; }
    [[nodiscard]] NodeEditorModel& model() const { return *model_; }
    [[nodiscard]] NodeEditorScene* scene() const { return scene_; }
    [[nodiscard]] NodeEditorView* view() const { return view_; }
    [[nodiscard]] PropertiesPanel* properties() const { return properties_; }
    [[nodiscard]] FitnessPlot* fitnessPlot() const { return fitnessPlot_; }
    [[nodiscard]] PipelineRunner* runner() const { return runner_; }
    [[nodiscard]] FaceViewport* sourceViewport() const { return sourceViewport_; }
    [[nodiscard]] FaceViewport* targetViewport() const { return targetViewport_; }
    [[nodiscard]] FaceParametersPanel* parametersPanel() const { return parametersPanel_; }
    // Where a run writes: next to the project when that folder is writable and not among the
    // shipped resources, else under the application's data folder (see the .cpp).
    [[nodiscard]] QString outputDirectory() const;
    [[nodiscard]] QAction* runAction() const { return run_; }
    // The training runs seen (one per trained region) and the one the plot shows.
    [[nodiscard]] QStringList trainingSeries() const;
    [[nodiscard]] QString shownTrainingSeries() const { return shownSeries_; }
    void showTrainingSeries(const QString& series);
    [[nodiscard]] QAction* cancelAction() const { return cancel_; }

    // Autosave: the interval, the file this window writes, a write now (what the timer does).
    void setAutosaveInterval(int seconds);
    [[nodiscard]] QString recoveryFile() const;
    void autosave();
    // Recovery files left by studio processes that are no longer running.
    [[nodiscard]] static QStringList orphanedRecoveryFiles();
    // Offers each orphaned recovery file (interactive only); true if one was recovered.
    bool offerRecovery();
    // Loads a recovery file as unsaved changes to the project it was made from.
    bool recoverFrom(const QString& recoveryPath);

  public slots:
    void runPipeline();
    void runTo(int node);
    void cancelRun();
    void fitToView();
    void showAbout();

  signals:
    void runFinished(bool ok);

  protected:
    void closeEvent(QCloseEvent* event) override;

  private:
    void createActions();
    void createMenus();
    void createDocks();
    void writeSettings() const;
    void updateTitle();
    void updateRunActions();
    void rebuildRecentMenu();
    void addRecentFile(const QString& path);
    bool maybeSave();  // true when it is fine to lose the current graph
    void reportError(const QString& title, const QString& message);
    void setCurrentFile(const QString& path);
    void startRun(const std::vector<pipeline::NodeId>& targets);
    void onRunFinished(bool ok);
    void showFaces();
    void clearFaces();
    void onNodeEvent(int node, const QString& topic, const nlohmann::json& data);
    void clearTraining();
    [[nodiscard]] QString provenanceHtml() const;
    bool eventFilter(QObject* watched, QEvent* event) override;

    std::unique_ptr<pipeline::Graph> graph_;
    NodeEditorModel* model_ = nullptr;
    NodeEditorScene* scene_ = nullptr;
    NodeEditorView* view_ = nullptr;
    NodePalette* palette_ = nullptr;
    PropertiesPanel* properties_ = nullptr;
    FitnessPlot* fitnessPlot_ = nullptr;
    PipelineRunner* runner_ = nullptr;
    FaceViewport* sourceViewport_ = nullptr;
    FaceViewport* targetViewport_ = nullptr;
    FaceParametersPanel* parametersPanel_ = nullptr;
    // The Load face outputs shown (source, target): a face is set again only when it changed.
    std::shared_ptr<const void> shownFaces_[2];
    std::vector<FaceViewport*> sliderViewports_;  // per face of the parameter panel
    QLabel* sourceCaption_ = nullptr;
    QLabel* targetCaption_ = nullptr;
    QPlainTextEdit* log_ = nullptr;
    QLabel* runState_ = nullptr;
    QPushButton* pauseButton_ = nullptr;
    QPushButton* resumeButton_ = nullptr;
    QPushButton* stopButton_ = nullptr;
    QComboBox* seriesBox_ = nullptr;
    QMenu* recentMenu_ = nullptr;
    QMenu* viewMenu_ = nullptr;
    QTimer* autosaveTimer_ = nullptr;

    QAction* new_ = nullptr;
    QAction* open_ = nullptr;
    QAction* save_ = nullptr;
    QAction* saveAs_ = nullptr;
    QAction* quit_ = nullptr;
    QAction* undo_ = nullptr;
    QAction* redo_ = nullptr;
    QAction* run_ = nullptr;
    QAction* runSelected_ = nullptr;
    QAction* cancel_ = nullptr;
    QAction* pause_ = nullptr;
    QAction* zoomIn_ = nullptr;
    QAction* zoomOut_ = nullptr;
    QAction* about_ = nullptr;

    // Every training iteration received, per series ("region" or "node: region").
    struct TrainingIteration {
        int iteration = 0;
        QVector<double> swarmBest;
        double median = 0.0;
    };
    std::map<QString, std::vector<TrainingIteration>> training_;
    QString shownSeries_;
    bool followLiveSeries_ = true;

    QString currentFile_;
    bool interactive_ = true;
    bool recoveredChanges_ = false;  // unsaved changes that came from a recovery file
    int failedNodes_ = 0;
    std::filesystem::path resources_;
};

}  // namespace fm::ui
