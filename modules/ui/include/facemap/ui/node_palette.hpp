#pragma once
// The palette: every node kind of the registry, grouped by category. Double-click (or
// Enter) adds a node; dragging a kind onto the editor adds it where it is dropped.

#include <QWidget>

#include "facemap/pipeline/graph.hpp"

class QLineEdit;
class QTreeWidget;
class QTreeWidgetItem;

namespace fm::ui {

class NodePalette : public QWidget {
    Q_OBJECT
  public:
    explicit NodePalette(const pipeline::NodeRegistry& registry, QWidget* parent = nullptr);

    [[nodiscard]] QTreeWidget* tree() const { return tree_; }
    // Shows only kinds whose title, id, category or description contain `text`.
    void setFilter(const QString& text);

  signals:
    void addRequested(const QString& kind);

  private:
    QLineEdit* filter_;
    QTreeWidget* tree_;
};

}  // namespace fm::ui
