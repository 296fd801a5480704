#pragma once
// Every edit of a pipeline graph, undoable. The graph (fm::pipeline::Graph) stays the model:
// each edit is a QUndoCommand that calls the graph; views follow through the signals here,
// relayed from the graph's observers (and reset() when a project replaces the graph).

#include <QObject>
#include <QPointF>
#include <QString>
#include <map>
#include <nlohmann/json.hpp>
#include <vector>

#include "facemap/pipeline/graph.hpp"

class QUndoStack;

namespace fm::ui {

class NodeEditorModel : public QObject {
    Q_OBJECT
  public:
    using NodeId = pipeline::NodeId;
    using Connection = pipeline::Connection;

    explicit NodeEditorModel(pipeline::Graph& graph, QObject* parent = nullptr);
    ~NodeEditorModel() override;

    [[nodiscard]] pipeline::Graph& graph() { return graph_; }
    [[nodiscard]] const pipeline::Graph& graph() const { return graph_; }
    [[nodiscard]] const pipeline::NodeRegistry& registry() const { return graph_.registry(); }
    [[nodiscard]] QUndoStack* undoStack() const { return undoStack_; }

    // Each returns false (and says why through `reason` and statusMessage) when refused;
    // a refused edit leaves the graph and the undo stack as they were.
    NodeId addNode(const std::string& kind, QPointF position, QString* reason = nullptr);
    bool connectPorts(const Connection& connection, QString* reason = nullptr);
    void disconnectPorts(const Connection& connection);
    // Removes the nodes (with their connections) and the listed connections, as one step.
    void remove(const std::vector<NodeId>& nodes, const std::vector<Connection>& connections);
    // One step for a drag of several nodes: id -> new position.
    void moveNodes(const std::map<NodeId, QPointF>& positions);
    bool setSetting(NodeId id, const std::string& key, const nlohmann::json& value,
                    QString* reason = nullptr);
    void setTitle(NodeId id, const std::string& title);

    // The nodes with their settings and the connections among them ("facemap.clipboard").
    [[nodiscard]] nlohmann::json copy(const std::vector<NodeId>& nodes) const;
    // Adds a copy at `offset` from the copied positions, as one step; returns the new ids.
    std::vector<NodeId> paste(const nlohmann::json& clipboard, QPointF offset,
                              QString* reason = nullptr);

    // Replaces the whole graph (a project was opened). Throws fm::Error naming `origin`
    // and the field; on error the graph is unchanged. Clears the undo history.
    void load(const nlohmann::json& project, const std::string& origin);
    // The same from a project file, through fm::pipeline::loadProject; returns the
    // annotations saved with it.
    nlohmann::json loadFile(const std::string& path);
    void clear();

  signals:
    void nodeAdded(int id);
    void nodeRemoved(int id);
    void nodeSettingsChanged(int id);
    void nodeMoved(int id);
    void nodeRenamed(int id);
    void connected(int fromNode, int fromPort, int toNode, int toPort);
    void disconnected(int fromNode, int fromPort, int toNode, int toPort);
    // The graph was replaced wholesale: views rebuild.
    void reset();
    void statusMessage(const QString& message);

  private:
    pipeline::Graph& graph_;
    QUndoStack* undoStack_;
    int observerHandle_ = 0;
    bool loading_ = false;  // no per-node signals while a project replaces the graph
};

}  // namespace fm::ui
