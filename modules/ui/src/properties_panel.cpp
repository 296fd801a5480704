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

PropertiesPanel::Field PropertiesPanel::makeField(const SettingSpec& spec) {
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
