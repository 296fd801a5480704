#include "facemap/ui/node_palette.hpp"

#include <QHeaderView>
#include <QLineEdit>
#include <QMimeData>
#include <QPainter>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <map>

#include "facemap/ui/node_editor_scene.hpp"
#include "facemap/ui/node_editor_view.hpp"

namespace fm::ui {
namespace {

constexpr int kindRole = Qt::UserRole + 1;

// Offers kinds as drag data the editor understands.
class PaletteTree : public QTreeWidget {
  public:
    using QTreeWidget::QTreeWidget;

  protected:
    [[nodiscard]] QStringList mimeTypes() const override { return {NodeEditorView::kindMimeType}; }
    [[nodiscard]] QMimeData* mimeData(const QList<QTreeWidgetItem*>& items) const override {
        if (items.isEmpty() || items.front()->data(0, kindRole).toString().isEmpty()) {
            return nullptr;
        }
        auto* data = new QMimeData;
        data->setData(NodeEditorView::kindMimeType,
                      items.front()->data(0, kindRole).toString().toUtf8());
        return data;
    }
};

// A small swatch of the colour of what the node makes.
QIcon swatch(const QColor& color) {
    QPixmap pixmap(14, 14);
    pixmap.fill(Qt::transparent);
    QPainter painter(&pixmap);
    painter.setRenderHint(QPainter::Antialiasing);
    painter.setPen(QPen(color.darker(140), 1));
    painter.setBrush(color);
    painter.drawEllipse(QRectF(1.5, 1.5, 11, 11));
    return QIcon(pixmap);
}

}  // namespace

NodePalette::NodePalette(const pipeline::NodeRegistry& registry, QWidget* parent)
    : QWidget(parent), filter_(new QLineEdit(this)), tree_(new PaletteTree(this)) {
    filter_->setPlaceholderText(tr("Filter nodes"));
    filter_->setClearButtonEnabled(true);
    tree_->setHeaderHidden(true);
    tree_->setDragEnabled(true);
    tree_->setDragDropMode(QAbstractItemView::DragOnly);
    tree_->setRootIsDecorated(true);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);
    layout->addWidget(filter_);
    layout->addWidget(tree_);

    std::map<QString, QTreeWidgetItem*> categories;
    for (const pipeline::NodeKind& kind : registry.kinds()) {
        const QString category =
            kind.category.empty() ? tr("Other") : QString::fromStdString(kind.category);
        QTreeWidgetItem*& group = categories[category];
        if (group == nullptr) {
            group = new QTreeWidgetItem(tree_, {category});
            group->setFlags(Qt::ItemIsEnabled);
            QFont font = group->font(0);
            font.setBold(true);
            group->setFont(0, font);
        }
        auto* item = new QTreeWidgetItem(group, {QString::fromStdString(kind.title)});
        item->setData(0, kindRole, QString::fromStdString(kind.id));
        item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemIsDragEnabled);
        QString tip = QString::fromStdString(kind.description);
        const auto ports = [](const std::vector<pipeline::PortSpec>& specs) {
            QStringList names;
            for (const auto& spec : specs) {
                names << QString::fromStdString(spec.name + " (" + toString(spec.type) + ")");
            }
            return names.join(", ");
        };
        if (!kind.inputs.empty()) {
            tip += "\n" + tr("Inputs: %1").arg(ports(kind.inputs));
        }
        if (!kind.outputs.empty()) {
            tip += "\n" + tr("Outputs: %1").arg(ports(kind.outputs));
        }
        item->setToolTip(0, tip.trimmed());
        item->setStatusTip(0, QString::fromStdString(kind.description));
        const pipeline::PortType type = !kind.outputs.empty()  ? kind.outputs.front().type
                                        : !kind.inputs.empty() ? kind.inputs.front().type
                                                               : pipeline::PortType::Face;
        item->setIcon(0, swatch(portColor(type)));
    }
    tree_->expandAll();

    connect(filter_, &QLineEdit::textChanged, this, &NodePalette::setFilter);
    const auto request = [this](QTreeWidgetItem* item) {
        if (item != nullptr && !item->data(0, kindRole).toString().isEmpty()) {
            emit addRequested(item->data(0, kindRole).toString());
        }
    };
    connect(tree_, &QTreeWidget::itemActivated, this,
            [request](QTreeWidgetItem* item, int) { request(item); });
}

void NodePalette::setFilter(const QString& text) {
    for (int g = 0; g < tree_->topLevelItemCount(); ++g) {
        QTreeWidgetItem* group = tree_->topLevelItem(g);
        bool any = false;
        for (int k = 0; k < group->childCount(); ++k) {
            QTreeWidgetItem* item = group->child(k);
            const bool match =
                text.isEmpty() || item->text(0).contains(text, Qt::CaseInsensitive) ||
                group->text(0).contains(text, Qt::CaseInsensitive) ||
                item->data(0, kindRole).toString().contains(text, Qt::CaseInsensitive) ||
                item->toolTip(0).contains(text, Qt::CaseInsensitive);
            item->setHidden(!match);
            any = any || match;
        }
        group->setHidden(!any);
    }
}

}  // namespace fm::ui
