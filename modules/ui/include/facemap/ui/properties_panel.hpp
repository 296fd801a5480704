#pragma once
// The selected node's name and settings, one editor per SettingSpec (text, path, number,
// whole number, check box, choice, lists). Every change goes through the undo stack; a
// value the node refuses shows its reason under the field and changes nothing.

#include <QWidget>
#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include "facemap/pipeline/graph.hpp"

class QFormLayout;
class QLabel;
class QLineEdit;

namespace fm::ui {

class NodeEditorModel;

class PropertiesPanel : public QWidget {
    Q_OBJECT
  public:
    explicit PropertiesPanel(NodeEditorModel& model, QWidget* parent = nullptr);

    [[nodiscard]] int node() const { return node_; }
    // The editor widget of a setting (for tests and focus), null if none.
    [[nodiscard]] QWidget* editor(const QString& key) const;
    // The inline error shown under a setting, empty when its value was accepted.
    [[nodiscard]] QString error(const QString& key) const;
    [[nodiscard]] QLineEdit* titleEdit() const { return title_; }

  public slots:
    void setNode(int node);  // 0 shows nothing

  private:
    struct Field {
        pipeline::SettingSpec spec;
        QWidget* editor = nullptr;
        QLabel* error = nullptr;
        std::function<void(const nlohmann::json&)> show;  // puts a value into the editor
    };
    void rebuild();
    void refresh();
    void commit(const std::string& key, const nlohmann::json& value);
    void showError(const std::string& key, const QString& message);
    Field makeField(const pipeline::SettingSpec& spec);

    NodeEditorModel& model_;
    int node_ = 0;
    QWidget* content_ = nullptr;
    QFormLayout* form_ = nullptr;
    QLabel* heading_ = nullptr;
    QLabel* description_ = nullptr;
    QLineEdit* title_ = nullptr;
    std::vector<Field> fields_;
    bool updating_ = false;
};

}  // namespace fm::ui
