#pragma once
// The selected node's name and settings, one editor per SettingSpec (text, path, number,
// whole number, check box, choice, lists). Every change goes through the undo stack; a
// value the node refuses shows its reason under the field and changes nothing.

#include <QWidget>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "facemap/pipeline/graph.hpp"

class QFormLayout;
class QLabel;
class QLineEdit;

namespace fm::ui {

class NodeEditorModel;

// One value a setting with SettingSpec::optionsFrom may take, as the app knows it (e.g. a
// loaded robot-driver plugin), with the option's own settings (e.g. the driver's port,
// limits, noise) that are edited as typed fields.
struct SettingOption {
    struct Setting {
        std::string key;
        nlohmann::json defaultValue;  // its JSON type picks the editor
        std::string help;
    };
    std::string id;
    std::string name;
    std::string description;
    std::vector<Setting> settings;
};
using SettingOptionSource = std::function<std::vector<SettingOption>()>;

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
    // Where settings with SettingSpec::optionsFrom == name get their choices; without a
    // source such a setting is edited as plain text.
    void setOptionSource(const std::string& name, SettingOptionSource source);
    // The typed editor of the chosen option's own setting, e.g. ("driver", "noise").
    [[nodiscard]] QWidget* optionEditor(const QString& key, const QString& optionKey) const;

  public slots:
    void setNode(int node);  // 0 shows nothing

  private:
    struct Field {
        pipeline::SettingSpec spec;
        QWidget* editor = nullptr;
        QLabel* error = nullptr;
        std::function<void(const nlohmann::json&)> show;  // puts a value into the editor
        // Settings with app-supplied options: the option shown and its own settings' editors.
        std::vector<SettingOption> options;
        QWidget* optionBox = nullptr;
        std::string shownOption;
        QLabel* optionAbout = nullptr;
        struct OptionEditor {
            std::string key;
            QWidget* widget = nullptr;
            std::function<void(const nlohmann::json&)> show;
        };
        std::vector<OptionEditor> optionEditors;
    };
    [[nodiscard]] Field* fieldFor(const std::string& key);
    Field makeOptionField(const pipeline::SettingSpec& spec, const SettingOptionSource& source);
    void showOptionSettings(Field& field, const std::string& option, const nlohmann::json& node);
    void commitOption(const Field& field, const std::string& option);
    void commitOptionSetting(const Field& field, const std::string& key,
                             const nlohmann::json& value);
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
    std::map<std::string, SettingOptionSource> optionSources_;
};

}  // namespace fm::ui
