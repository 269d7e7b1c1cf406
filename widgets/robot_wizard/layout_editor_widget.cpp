#include "widgets/robot_wizard/layout_editor_widget.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>

namespace cairn::widgets {

namespace {
QString &cell(LayoutFieldRow &row, int column) {
  switch (column) {
    case LayoutEditorWidget::NameCol: return row.name;
    case LayoutEditorWidget::TypeCol: return row.type;
    case LayoutEditorWidget::ScaleCol: return row.scale;
    case LayoutEditorWidget::UnitCol: return row.unit;
    case LayoutEditorWidget::MinCol: return row.min;
    case LayoutEditorWidget::MaxCol: return row.max;
    case LayoutEditorWidget::CountCol: return row.count;
    case LayoutEditorWidget::EnumCol: return row.enumText;
    default: return row.description;
  }
}
QPushButton *button(const QString &text, const char *name, QWidget *parent) {
  auto *b = new QPushButton(text, parent);
  b->setObjectName(QLatin1String(name));
  return b;
}
}  // namespace

LayoutEditorWidget::LayoutEditorWidget(QWidget *parent) : QWidget(parent) {
  name_ = new QLineEdit(this);
  name_->setObjectName(QStringLiteral("layoutName"));
  version_ = new QSpinBox(this);
  version_->setObjectName(QStringLiteral("layoutVersion"));
  version_->setRange(0, 1 << 30);
  packets_ = new QTableWidget(0, 3, this);
  packets_->setObjectName(QStringLiteral("layoutPackets"));
  packets_->setHorizontalHeaderLabels({tr("Direction"), tr("Type"), tr("Packet")});
  packets_->setSelectionBehavior(QAbstractItemView::SelectRows);
  packets_->setSelectionMode(QAbstractItemView::SingleSelection);
  packets_->verticalHeader()->hide();
  packets_->horizontalHeader()->setStretchLastSection(true);
  fields_ = new QTableWidget(0, FieldColumnCount, this);
  fields_->setObjectName(QStringLiteral("layoutFields"));
  fields_->setHorizontalHeaderLabels({tr("Field"), tr("Type"), tr("Scale"), tr("Unit"), tr("Min"), tr("Max"), tr("Count"),
                                      tr("Enum (value=name; …)"), tr("Description")});
  fields_->horizontalHeader()->setStretchLastSection(true);
  fields_->setToolTip(
      tr("Types: u8 i8 u16 i16 u32 i32 f32, or group (its members are the rows named group.member). "
         "Count: a number, \"rest\" or the name of an earlier integer field."));
  problem_ = new QLabel(this);
  problem_->setObjectName(QStringLiteral("layoutProblem"));
  problem_->setWordWrap(true);
  problem_->setTextInteractionFlags(Qt::TextSelectableByMouse);

  auto *addField = button(tr("Add field"), "layoutAddField", this);
  auto *removeField = button(tr("Remove field"), "layoutRemoveField", this);
  auto *addPacket = button(tr("Add packet…"), "layoutAddPacket", this);
  auto *removePacket = button(tr("Remove packet"), "layoutRemovePacket", this);

  auto *head = new QHBoxLayout;
  head->addWidget(new QLabel(tr("Layout name"), this));
  head->addWidget(name_, 1);
  head->addWidget(new QLabel(tr("version"), this));
  head->addWidget(version_);
  auto *left = new QWidget(this);
  auto *ll = new QVBoxLayout(left);
  ll->setContentsMargins(0, 0, 0, 0);
  ll->addWidget(packets_);
  auto *lb = new QHBoxLayout;
  lb->addWidget(addPacket);
  lb->addWidget(removePacket);
  ll->addLayout(lb);
  auto *right = new QWidget(this);
  auto *rl = new QVBoxLayout(right);
  rl->setContentsMargins(0, 0, 0, 0);
  rl->addWidget(fields_);
  auto *rb = new QHBoxLayout;
  rb->addWidget(addField);
  rb->addWidget(removeField);
  rb->addStretch(1);
  rl->addLayout(rb);
  auto *split = new QSplitter(Qt::Horizontal, this);
  split->addWidget(left);
  split->addWidget(right);
  split->setStretchFactor(1, 3);
  split->setSizes({280, 720});
  auto *layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addLayout(head);
  layout->addWidget(split, 1);
  layout->addWidget(problem_);

  connect(name_, &QLineEdit::textChanged, this, [this](const QString &text) {
    if (filling_) return;
    table_.name = text;
    check();
  });
  connect(version_, &QSpinBox::valueChanged, this, [this](int v) {
    if (filling_) return;
    table_.version = v;
    check();
  });
  connect(packets_, &QTableWidget::currentCellChanged, this, [this](int row) {
    if (filling_) return;
    current_ = row;
    showFields();
  });
  connect(packets_, &QTableWidget::cellChanged, this, &LayoutEditorWidget::packetEdited);
  connect(fields_, &QTableWidget::cellChanged, this, &LayoutEditorWidget::fieldEdited);
  connect(addField, &QPushButton::clicked, this, [this] {
    if (current_ < 0) return;
    auto &rows = table_.packets[current_].fields;
    const int at = fields_->currentRow() < 0 ? int(rows.size()) : fields_->currentRow() + 1;
    rows.insert(at, LayoutFieldRow{QStringLiteral("new_field"), QStringLiteral("u8"), {}, {}, {}, {}, {}, {}, {}});
    showFields();
    fields_->setCurrentCell(at, NameCol);
    check();
  });
  connect(removeField, &QPushButton::clicked, this, [this] {
    const int row = fields_->currentRow();
    if (current_ < 0 || row < 0) return;
    table_.packets[current_].fields.removeAt(row);
    showFields();
    check();
  });
  connect(addPacket, &QPushButton::clicked, this, [this] {
    bool ok = false;
    const QString name =
        QInputDialog::getText(this, tr("Add packet"), tr("Packet name (e.g. LidarSweepData):"), QLineEdit::Normal, {}, &ok);
    if (!ok || name.trimmed().isEmpty()) return;
    current_ = table_.addPacket(name.trimmed(), QStringLiteral("report"), 0xA0);
    showPackets();
    check();
  });
  connect(removePacket, &QPushButton::clicked, this, [this] {
    if (current_ < 0 || table_.packets[current_].source != LayoutPacketEntry::Source::Packet) return;
    table_.packets.removeAt(current_);
    current_ = std::min<int>(current_, int(table_.packets.size()) - 1);
    showPackets();
    check();
  });
}

QString LayoutEditorWidget::setLayoutJson(const QByteArray &json) {
  QString error;
  auto parsed = LayoutTable::fromJson(json, &error);
  if (!parsed) return error;
  table_ = *parsed;
  filling_ = true;
  name_->setText(table_.name);
  version_->setValue(table_.version);
  filling_ = false;
  current_ = table_.packets.isEmpty() ? -1 : 0;
  showPackets();
  check();
  return {};
}

void LayoutEditorWidget::showPackets() {
  filling_ = true;
  packets_->setRowCount(int(table_.packets.size()));
  for (int i = 0; i < int(table_.packets.size()); ++i) {
    const LayoutPacketEntry &e = table_.packets[i];
    const bool editable = e.source == LayoutPacketEntry::Source::Packet;  // module packets follow the module's ID and name
    const QStringList texts{e.direction, e.typeText, e.name};
    for (int c = 0; c < 3; ++c) {
      auto *item = new QTableWidgetItem(texts[c]);
      if (!editable) item->setFlags(item->flags() & ~Qt::ItemIsEditable);
      item->setToolTip(e.description);
      packets_->setItem(i, c, item);
    }
  }
  packets_->resizeColumnsToContents();
  if (current_ >= 0) packets_->setCurrentCell(current_, 0);
  filling_ = false;
  showFields();
}

void LayoutEditorWidget::showFields() {
  filling_ = true;
  const QList<LayoutFieldRow> rows =
      current_ >= 0 && current_ < table_.packets.size() ? table_.packets[current_].fields : QList<LayoutFieldRow>{};
  fields_->setRowCount(int(rows.size()));
  for (int r = 0; r < int(rows.size()); ++r) {
    LayoutFieldRow row = rows[r];
    for (int c = 0; c < FieldColumnCount; ++c) fields_->setItem(r, c, new QTableWidgetItem(cell(row, c)));
  }
  fields_->resizeColumnsToContents();
  filling_ = false;
}

bool LayoutEditorWidget::selectPacket(const QString &name) {
  for (int i = 0; i < int(table_.packets.size()); ++i)
    if (table_.packets[i].name == name) {
      current_ = i;
      filling_ = true;
      packets_->setCurrentCell(i, 0);
      filling_ = false;
      showFields();
      return true;
    }
  return false;
}

void LayoutEditorWidget::fieldEdited(int row, int column) {
  if (filling_ || current_ < 0 || row >= table_.packets[current_].fields.size()) return;
  cell(table_.packets[current_].fields[row], column) = fields_->item(row, column)->text();
  check();
}

void LayoutEditorWidget::packetEdited(int row, int column) {
  if (filling_ || row < 0 || row >= table_.packets.size()) return;
  LayoutPacketEntry &e = table_.packets[row];
  const QString text = packets_->item(row, column)->text().trimmed();
  if (column == 0)
    e.direction = text;
  else if (column == 1)
    e.typeText = text;
  else
    e.name = text;
  check();
}

void LayoutEditorWidget::check() {
  result_ = table_.validate();
  // Only the good news here: the page that holds the editor shows the problem in words.
  problem_->setText(result_.ok() ? tr("The layout is valid: %1 packets.").arg(result_.layout->packets().size()) : QString());
  problem_->setStyleSheet(QStringLiteral("color: #207020;"));
  emit changed();
}

QString LayoutEditorWidget::problemText() const { return result_.ok() ? QString() : result_.error; }

}  // namespace cairn::widgets
