#include "facemap/ui/properties_panel.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QScrollArea>
#include <QSpinBox>
#include <QToolButton>
#include <QUndoStack>
#include <QVBoxLayout>
#include <algorithm>
#include <limits>

#include "facemap/ui/node_editor_model.hpp"

namespace fm::ui {

using pipeline::SettingSpec;
using pipeline::SettingType;

namespace {

// A list of texts or numbers: edit items in place, add and remove them.
class ListEditor : public QWidget {
  public:
    ListEditor(bool numbers, QWidget* parent) : QWidget(parent), numbers_(numbers) {
        list_ = new QListWidget(this);
        list_->setMaximumHeight(84);
        list_->setEditTriggers(QAbstractItemView::DoubleClicked |
                               QAbstractItemView::EditKeyPressed |
                               QAbstractItemView::SelectedClicked);
        auto* add = new QToolButton(this);
        add->setText(QStringLiteral("+"));
        add->setToolTip(tr("Add an item"));
        auto* remove = new QToolButton(this);
        remove->setText(QStringLiteral("\u2212"));
        remove->setToolTip(tr("Remove the selected item"));
        auto* buttons = new QVBoxLayout;
        buttons->addWidget(add);
        buttons->addWidget(remove);
        buttons->addStretch();
        auto* layout = new QHBoxLayout(this);
        layout->setContentsMargins(0, 0, 0, 0);
        layout->addWidget(list_);
        layout->addLayout(buttons);
        connect(add, &QToolButton::clicked, this, [this] {
            auto* item = appendItem(numbers_ ? QStringLiteral("0") : QString());
            list_->setCurrentItem(item);
            list_->editItem(item);
            changed();
        });
        connect(remove, &QToolButton::clicked, this, [this] {
            delete list_->currentItem();
            changed();
        });
        connect(list_, &QListWidget::itemChanged, this, [this] { changed(); });
    }

    std::function<void()> onChange;

    void setValues(const nlohmann::json& values) {
        const QSignalBlocker blocker(list_);
        list_->clear();
        for (const auto& value : values) {
            appendItem(value.is_string() ? QString::fromStdString(value.get<std::string>())
                                         : QString::number(value.get<double>(), 'g', 12));
        }
    }

    // The values, or an error naming the first item that is not a number.
    [[nodiscard]] std::pair<nlohmann::json, QString> values() const {
        nlohmann::json values = nlohmann::json::array();
        for (int i = 0; i < list_->count(); ++i) {
            const QString text = list_->item(i)->text().trimmed();
            if (!numbers_) {
                values.push_back(text.toStdString());
                continue;
            }
            bool ok = false;
            const double number = text.toDouble(&ok);
            if (!ok) {
                return {nullptr, tr("item %1 ('%2') is not a number").arg(i + 1).arg(text)};
            }
            values.push_back(number);
        }
        return {values, {}};
    }

    [[nodiscard]] QListWidget* list() const { return list_; }

  private:
    QListWidgetItem* appendItem(const QString& text) {
        auto* item = new QListWidgetItem(text, list_);
        item->setFlags(item->flags() | Qt::ItemIsEditable);
        return item;
    }
    void changed() {
        if (onChange) {
            onChange();
        }
    }

    bool numbers_;
    QListWidget* list_;
};

// Shows 4 as "4" and 0.25 as "0.25" instead of a fixed count of decimals.
class CompactDoubleSpinBox : public QDoubleSpinBox {
  public:
    using QDoubleSpinBox::QDoubleSpinBox;

  protected:
    [[nodiscard]] QString textFromValue(double value) const override {
        return locale().toString(value, 'g', QLocale::FloatingPointShortest);
    }
};

double boundFor(double value, double fallback) {
    // Specs say +-1e300 for "no limit"; spin boxes want a range they can display.
    return std::clamp(value, -fallback, fallback);
}

}  // namespace

PropertiesPanel::PropertiesPanel(NodeEditorModel& model, QWidget* parent)
    : QWidget(parent), model_(model) {
    auto* scroll = new QScrollArea(this);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    content_ = new QWidget(scroll);
    scroll->setWidget(content_);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(scroll);

    connect(&model_, &NodeEditorModel::nodeSettingsChanged, this, [this](int id) {
        if (id == node_) {
            refresh();
        }
    });
    connect(&model_, &NodeEditorModel::nodeRenamed, this, [this](int id) {
        if (id == node_) {
            refresh();
        }
    });
    connect(&model_, &NodeEditorModel::nodeRemoved, this, [this](int id) {
        if (id == node_) {
            setNode(0);
        }
    });
    connect(&model_, &NodeEditorModel::reset, this, [this] { setNode(0); });
    rebuild();
}

QWidget* PropertiesPanel::editor(const QString& key) const {
    for (const Field& field : fields_) {
        if (field.spec.key == key.toStdString()) {
            return field.editor;
        }
    }
    return nullptr;
}

QString PropertiesPanel::error(const QString& key) const {
    for (const Field& field : fields_) {
        if (field.spec.key == key.toStdString()) {
            return field.error->isHidden() ? QString() : field.error->text();
        }
    }
    return {};
}

void PropertiesPanel::setNode(int node) {
    if (node != 0 && model_.graph().node(node) == nullptr) {
        node = 0;
    }
    node_ = node;
    rebuild();
}

void PropertiesPanel::rebuild() {
    fields_.clear();
    title_ = nullptr;
    delete content_->layout();
    for (QWidget* child : content_->findChildren<QWidget*>(Qt::FindDirectChildrenOnly)) {
        delete child;
    }
    auto* outer = new QVBoxLayout(content_);
    if (node_ == 0) {
        auto* hint = new QLabel(tr("Select a node to edit its settings."), content_);
        hint->setWordWrap(true);
        hint->setEnabled(false);
        outer->addWidget(hint);
        outer->addStretch();
        return;
    }
    const pipeline::NodeKind& kind = model_.graph().kindOf(node_);
    heading_ = new QLabel(QString::fromStdString(kind.title), content_);
    QFont bold = heading_->font();
    bold.setBold(true);
    bold.setPointSizeF(bold.pointSizeF() * 1.15);
    heading_->setFont(bold);
    outer->addWidget(heading_);
    description_ = new QLabel(QString::fromStdString(kind.description), content_);
    description_->setWordWrap(true);
    description_->setForegroundRole(QPalette::PlaceholderText);
    description_->setVisible(!kind.description.empty());
    outer->addWidget(description_);

    form_ = new QFormLayout;
    form_->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
    form_->setRowWrapPolicy(QFormLayout::WrapLongRows);  // a narrow dock puts fields below
    outer->addLayout(form_);
    title_ = new QLineEdit(content_);
    title_->setObjectName(QStringLiteral("title"));
    form_->addRow(tr("Name"), title_);
    connect(title_, &QLineEdit::editingFinished, this, [this] {
        if (!updating_ && node_ != 0 && !title_->text().trimmed().isEmpty()) {
            model_.setTitle(node_, title_->text().trimmed().toStdString());
        }
    });
    for (const SettingSpec& spec : kind.settings) {
        Field field = makeField(spec);
        auto* cell = new QWidget(content_);
        auto* cellLayout = new QVBoxLayout(cell);
        cellLayout->setContentsMargins(0, 0, 0, 0);
        cellLayout->setSpacing(2);
        field.editor->setParent(cell);
        field.editor->setObjectName(QString::fromStdString(spec.key));
        field.editor->setToolTip(QString::fromStdString(spec.help));
        cellLayout->addWidget(field.editor);
        field.error = new QLabel(cell);
        field.error->setWordWrap(true);
        field.error->setStyleSheet(QStringLiteral("color: #c62828;"));
        field.error->hide();
        cellLayout->addWidget(field.error);
        auto* label = new QLabel(QString::fromStdString(spec.label.empty() ? spec.key : spec.label),
                                 content_);
        label->setToolTip(QString::fromStdString(spec.help));
        form_->addRow(label, cell);
        fields_.push_back(std::move(field));
    }
    outer->addStretch();
    refresh();
}

void PropertiesPanel::refresh() {
    const pipeline::Node* node = model_.graph().node(node_);
    if (node == nullptr || title_ == nullptr) {
        return;
    }
    updating_ = true;
    {
        const QSignalBlocker blocker(title_);
        title_->setText(QString::fromStdString(node->title));
    }
    for (Field& field : fields_) {
        const QSignalBlocker blocker(field.editor);
        if (node->settings.contains(field.spec.key)) {
            field.show(node->settings[field.spec.key]);
            if (field.optionBox != nullptr && node->settings[field.spec.key].is_string()) {
                showOptionSettings(field, node->settings[field.spec.key].get<std::string>(),
                                   node->settings);
            }
        }
        field.error->clear();
        field.error->hide();
    }
    updating_ = false;
}

void PropertiesPanel::commit(const std::string& key, const nlohmann::json& value) {
    if (updating_ || node_ == 0) {
        return;
    }
    QString reason;
    if (model_.setSetting(node_, key, value, &reason)) {
        showError(key, {});
    } else {
        showError(key, reason);
    }
}

void PropertiesPanel::showError(const std::string& key, const QString& message) {
    for (Field& field : fields_) {
        if (field.spec.key == key) {
            field.error->setText(message);
            field.error->setVisible(!message.isEmpty());
        }
    }
}

void PropertiesPanel::setOptionSource(const std::string& name, SettingOptionSource source) {
    optionSources_[name] = std::move(source);
    rebuild();
}

QWidget* PropertiesPanel::optionEditor(const QString& key, const QString& optionKey) const {
    for (const Field& field : fields_) {
        if (field.spec.key != key.toStdString()) {
            continue;
        }
        for (const Field::OptionEditor& editor : field.optionEditors) {
            if (editor.key == optionKey.toStdString()) {
                return editor.widget;
            }
        }
    }
    return nullptr;
}

PropertiesPanel::Field* PropertiesPanel::fieldFor(const std::string& key) {
    for (Field& field : fields_) {
        if (field.spec.key == key) {
            return &field;
        }
    }
    return nullptr;
}

namespace {

nlohmann::json parseObject(const nlohmann::json& text) {
    if (!text.is_string()) {
        return nlohmann::json::object();
    }
    try {
        nlohmann::json value = nlohmann::json::parse(text.get<std::string>());
        return value.is_object() ? value : nlohmann::json::object();
    } catch (const nlohmann::json::exception&) {
        return nlohmann::json::object();  // the raw text field shows what is wrong with it
    }
}

}  // namespace

PropertiesPanel::Field PropertiesPanel::makeOptionField(const SettingSpec& spec,
                                                        const SettingOptionSource& source) {
    Field field;
    field.spec = spec;
    field.options = source();
    const std::string key = spec.key;
    const QString name = QString::fromStdString(key);
    auto* box = new QWidget;
    auto* layout = new QVBoxLayout(box);
    layout->setContentsMargins(0, 0, 0, 0);
    auto* combo = new QComboBox(box);
    combo->setObjectName(name + QStringLiteral("Choice"));
    // Long plugin names must not widen the dock: the list pops up as wide as it needs.
    combo->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    combo->setMinimumContentsLength(12);
    for (const SettingOption& option : field.options) {
        combo->addItem(QString::fromStdString(option.name), QString::fromStdString(option.id));
        combo->setItemData(combo->count() - 1, QString::fromStdString(option.description),
                           Qt::ToolTipRole);
    }
    layout->addWidget(combo);
    field.optionAbout = new QLabel(box);
    field.optionAbout->setObjectName(name + QStringLiteral("About"));
    field.optionAbout->setWordWrap(true);
    layout->addWidget(field.optionAbout);
    field.optionBox = new QWidget(box);
    field.optionBox->setObjectName(name + QStringLiteral("Settings"));
    auto* optionLayout = new QVBoxLayout(field.optionBox);
    optionLayout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(field.optionBox);
    connect(combo, &QComboBox::activated, this, [this, key, combo](int index) {
        if (Field* chosen = fieldFor(key)) {
            commitOption(*chosen, combo->itemData(index).toString().toStdString());
        }
    });
    field.editor = box;
    field.show = [combo](const nlohmann::json& v) {
        const QString id = v.is_string() ? QString::fromStdString(v.get<std::string>()) : "";
        // A name the project gives that no loaded plugin has stays visible, marked missing.
        for (int i = combo->count() - 1; i >= 0; --i) {
            if (combo->itemData(i, Qt::UserRole + 1).toBool()) {
                combo->removeItem(i);
            }
        }
        int index = combo->findData(id);
        if (index < 0) {
            combo->addItem(tr("%1 (not loaded)").arg(id), id);
            index = combo->count() - 1;
            combo->setItemData(index, true, Qt::UserRole + 1);
        }
        combo->setCurrentIndex(index);
    };
    return field;
}

void PropertiesPanel::showOptionSettings(Field& field, const std::string& option,
                                         const nlohmann::json& node) {
    const auto found = std::find_if(field.options.begin(), field.options.end(),
                                    [&](const SettingOption& o) { return o.id == option; });
    if (found == field.options.end()) {
        QString known;
        for (const SettingOption& o : field.options) {
            known += (known.isEmpty() ? "" : ", ") + QString::fromStdString(o.id);
        }
        field.optionAbout->setStyleSheet(QStringLiteral("color: #c62828;"));
        field.optionAbout->setText(
            tr("No loaded plugin is called '%1' (loaded: %2). The node fails until you choose "
               "one of the list.")
                .arg(QString::fromStdString(option), known.isEmpty() ? tr("none") : known));
    } else {
        field.optionAbout->setStyleSheet({});
        field.optionAbout->setText(QString::fromStdString(found->description));
    }
    const nlohmann::json config =
        field.spec.optionSettingsKey.empty() || !node.contains(field.spec.optionSettingsKey)
            ? nlohmann::json::object()
            : parseObject(node[field.spec.optionSettingsKey]);
    if (option != field.shownOption || field.optionEditors.empty()) {
        // New editors in a new page; the old page may hold the widget whose signal got here.
        for (QWidget* page :
             field.optionBox->findChildren<QWidget*>(QString(), Qt::FindDirectChildrenOnly)) {
            page->hide();
            page->deleteLater();
        }
        field.optionEditors.clear();
        field.shownOption = option;
        auto* page = new QWidget(field.optionBox);
        field.optionBox->layout()->addWidget(page);
        auto* form = new QFormLayout(page);
        form->setContentsMargins(0, 0, 0, 0);
        form->setRowWrapPolicy(QFormLayout::WrapLongRows);
        form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
        if (found != field.options.end()) {
            const std::string fieldKey = field.spec.key;
            for (const SettingOption::Setting& setting : found->settings) {
                const std::string key = setting.key;
                const auto send = [this, fieldKey, key](const nlohmann::json& value) {
                    if (Field* owner = fieldFor(fieldKey)) {
                        commitOptionSetting(*owner, key, value);
                    }
                };
                Field::OptionEditor editor;
                editor.key = key;
                const nlohmann::json& type = setting.defaultValue;
                if (type.is_boolean()) {
                    auto* check = new QCheckBox(page);
                    connect(check, &QCheckBox::toggled, this, [send](bool on) { send(on); });
                    editor.widget = check;
                    editor.show = [check](const nlohmann::json& v) {
                        check->setChecked(v.is_boolean() && v.get<bool>());
                    };
                } else if (type.is_number_integer()) {
                    auto* spin = new QSpinBox(page);
                    spin->setRange(type.is_number_unsigned() ? 0 : -std::numeric_limits<int>::max(),
                                   std::numeric_limits<int>::max());
                    spin->setKeyboardTracking(false);
                    connect(spin, &QSpinBox::valueChanged, this, [send](int v) { send(v); });
                    editor.widget = spin;
                    editor.show = [spin](const nlohmann::json& v) {
                        if (v.is_number()) {
                            spin->setValue(v.get<int>());
                        }
                    };
                } else if (type.is_number()) {
                    auto* spin = new CompactDoubleSpinBox(page);
                    spin->setDecimals(9);
                    spin->setRange(-1e12, 1e12);
                    spin->setStepType(QAbstractSpinBox::AdaptiveDecimalStepType);
                    spin->setKeyboardTracking(false);
                    connect(spin, &QDoubleSpinBox::valueChanged, this,
                            [send](double v) { send(v); });
                    editor.widget = spin;
                    editor.show = [spin](const nlohmann::json& v) {
                        if (v.is_number()) {
                            spin->setValue(v.get<double>());
                        }
                    };
                } else if (type.is_string()) {
                    auto* edit = new QLineEdit(page);
                    connect(edit, &QLineEdit::editingFinished, this,
                            [send, edit] { send(edit->text().toStdString()); });
                    editor.widget = edit;
                    editor.show = [edit](const nlohmann::json& v) {
                        edit->setText(v.is_string() ? QString::fromStdString(v.get<std::string>())
                                                    : QString());
                    };
                } else {
                    // Objects and lists (per-actuator limits, speeds): edited as JSON text.
                    auto* edit = new QLineEdit(page);
                    edit->setPlaceholderText(QString::fromStdString(type.dump()));
                    connect(
                        edit, &QLineEdit::editingFinished, this, [this, send, edit, fieldKey, key] {
                            try {
                                const QString text = edit->text().trimmed();
                                send(text.isEmpty() ? nlohmann::json::object()
                                                    : nlohmann::json::parse(text.toStdString()));
                            } catch (const nlohmann::json::exception& error) {
                                showError(fieldKey, tr("%1 is not JSON: %2")
                                                        .arg(QString::fromStdString(key),
                                                             QString::fromUtf8(error.what())));
                            }
                        });
                    editor.widget = edit;
                    editor.show = [edit](const nlohmann::json& v) {
                        edit->setText(QString::fromStdString(v.dump()));
                    };
                }
                editor.widget->setObjectName(QString::fromStdString(key));
                editor.widget->setToolTip(QString::fromStdString(setting.help));
                auto* label = new QLabel(QString::fromStdString(key), page);
                label->setToolTip(QString::fromStdString(setting.help));
                form->addRow(label, editor.widget);
                field.optionEditors.push_back(std::move(editor));
            }
        }
    }
    if (found == field.options.end()) {
        return;
    }
    for (std::size_t i = 0; i < field.optionEditors.size(); ++i) {
        const Field::OptionEditor& editor = field.optionEditors[i];
        const QSignalBlocker blocker(editor.widget);
        editor.show(config.contains(editor.key) ? config[editor.key]
                                                : found->settings[i].defaultValue);
    }
}

void PropertiesPanel::commitOption(const Field& field, const std::string& option) {
    const pipeline::Node* node = model_.graph().node(node_);
    if (updating_ || node == nullptr) {
        return;
    }
    const std::string configKey = field.spec.optionSettingsKey;
    const auto found = std::find_if(field.options.begin(), field.options.end(),
                                    [&](const SettingOption& o) { return o.id == option; });
    // Settings the new option does not know would make it refuse the config: keep the rest.
    nlohmann::json kept = nlohmann::json::object();
    nlohmann::json config = nlohmann::json::object();
    if (!configKey.empty() && node->settings.contains(configKey)) {
        config = parseObject(node->settings[configKey]);
    }
    if (found != field.options.end()) {
        for (const auto& [key, value] : config.items()) {
            if (std::any_of(found->settings.begin(), found->settings.end(),
                            [&](const SettingOption::Setting& s) { return s.key == key; })) {
                kept[key] = value;
            }
        }
    }
    const std::string key = field.spec.key;
    model_.undoStack()->beginMacro(tr("Choose %1").arg(QString::fromStdString(option)));
    commit(key, option);
    if (!configKey.empty() && kept != config) {
        commit(configKey, kept.dump());
    }
    model_.undoStack()->endMacro();
}

void PropertiesPanel::commitOptionSetting(const Field& field, const std::string& key,
                                          const nlohmann::json& value) {
    const pipeline::Node* node = model_.graph().node(node_);
    const std::string configKey = field.spec.optionSettingsKey;
    if (updating_ || node == nullptr || configKey.empty()) {
        return;
    }
    nlohmann::json config =
        node->settings.contains(configKey) ? parseObject(node->settings[configKey]) : nullptr;
    if (!config.is_object()) {
        config = nlohmann::json::object();
    }
    const auto option =
        std::find_if(field.options.begin(), field.options.end(),
                     [&](const SettingOption& o) { return o.id == field.shownOption; });
    nlohmann::json defaultValue;
    if (option != field.options.end()) {
        for (const SettingOption::Setting& setting : option->settings) {
            if (setting.key == key) {
                defaultValue = setting.defaultValue;
            }
        }
    }
    // A default is left out, so the project keeps only what was changed.
    if (value == defaultValue) {
        config.erase(key);
    } else {
        config[key] = value;
    }
    commit(configKey, config.dump());
}

PropertiesPanel::Field PropertiesPanel::makeField(const SettingSpec& spec) {
    if (spec.type == SettingType::String && !spec.optionsFrom.empty()) {
        const auto source = optionSources_.find(spec.optionsFrom);
        if (source != optionSources_.end() && source->second) {
            return makeOptionField(spec, source->second);
        }
    }
    Field field;
    field.spec = spec;
    const std::string key = spec.key;
    switch (spec.type) {
        case SettingType::String: {
            auto* edit = new QLineEdit;
            connect(edit, &QLineEdit::editingFinished, this,
                    [this, key, edit] { commit(key, edit->text().toStdString()); });
            field.editor = edit;
            field.show = [edit](const nlohmann::json& v) {
                edit->setText(v.is_string() ? QString::fromStdString(v.get<std::string>()) : "");
            };
            break;
        }
        case SettingType::Path: {
            auto* box = new QWidget;
            auto* edit = new QLineEdit(box);
            auto* browse = new QToolButton(box);
            browse->setText(QStringLiteral("\u2026"));
            browse->setToolTip(tr("Choose a file"));
            auto* layout = new QHBoxLayout(box);
            layout->setContentsMargins(0, 0, 0, 0);
            layout->addWidget(edit);
            layout->addWidget(browse);
            connect(edit, &QLineEdit::editingFinished, this,
                    [this, key, edit] { commit(key, edit->text().toStdString()); });
            const QString caption = QString::fromStdString(spec.label);
            connect(browse, &QToolButton::clicked, this, [this, key, edit, caption] {
                const QString path = QFileDialog::getOpenFileName(this, caption, edit->text());
                if (!path.isEmpty()) {
                    edit->setText(path);
                    commit(key, path.toStdString());
                }
            });
            field.editor = box;
            field.show = [edit](const nlohmann::json& v) {
                const QSignalBlocker blocker(edit);
                edit->setText(v.is_string() ? QString::fromStdString(v.get<std::string>()) : "");
            };
            break;
        }
        case SettingType::Number: {
            auto* spin = new CompactDoubleSpinBox;
            spin->setDecimals(9);
            spin->setRange(boundFor(spec.minimum, 1e12), boundFor(spec.maximum, 1e12));
            spin->setStepType(QAbstractSpinBox::AdaptiveDecimalStepType);
            spin->setKeyboardTracking(false);
            connect(spin, &QDoubleSpinBox::valueChanged, this,
                    [this, key](double value) { commit(key, value); });
            field.editor = spin;
            field.show = [spin](const nlohmann::json& v) {
                if (v.is_number()) {
                    spin->setValue(v.get<double>());
                }
            };
            break;
        }
        case SettingType::Integer: {
            auto* spin = new QSpinBox;
            const double limit = std::numeric_limits<int>::max();
            spin->setRange(static_cast<int>(boundFor(spec.minimum, limit)),
                           static_cast<int>(boundFor(spec.maximum, limit)));
            spin->setKeyboardTracking(false);
            connect(spin, &QSpinBox::valueChanged, this,
                    [this, key](int value) { commit(key, value); });
            field.editor = spin;
            field.show = [spin](const nlohmann::json& v) {
                if (v.is_number()) {
                    spin->setValue(v.get<int>());
                }
            };
            break;
        }
        case SettingType::Boolean: {
            auto* check = new QCheckBox;
            connect(check, &QCheckBox::toggled, this,
                    [this, key](bool value) { commit(key, value); });
            field.editor = check;
            field.show = [check](const nlohmann::json& v) {
                check->setChecked(v.is_boolean() && v.get<bool>());
            };
            break;
        }
        case SettingType::Choice: {
            auto* combo = new QComboBox;
            for (const std::string& choice : spec.choices) {
                combo->addItem(QString::fromStdString(choice));
            }
            connect(combo, &QComboBox::currentTextChanged, this,
                    [this, key](const QString& text) { commit(key, text.toStdString()); });
            field.editor = combo;
            field.show = [combo](const nlohmann::json& v) {
                if (v.is_string()) {
                    combo->setCurrentText(QString::fromStdString(v.get<std::string>()));
                }
            };
            break;
        }
        case SettingType::StringList:
        case SettingType::NumberList: {
            auto* list = new ListEditor(spec.type == SettingType::NumberList, nullptr);
            list->onChange = [this, key, list] {
                const auto [values, problem] = list->values();
                if (!problem.isEmpty()) {
                    showError(key, problem);
                    return;
                }
                commit(key, values);
            };
            field.editor = list;
            field.show = [list](const nlohmann::json& v) {
                if (v.is_array()) {
                    list->setValues(v);
                }
            };
            break;
        }
    }
    return field;
}

}  // namespace fm::ui
