#include "widgets/robot_wizard/robot_wizard.h"

#include "widgets/robot_wizard/layout_editor_widget.h"
#include "widgets/robot_wizard/robot_wizard_pages.h"

#include "protocol/layout_loader.h"

#include <QFontMetrics>
#include <QLabel>

#include <algorithm>

namespace cairn::widgets {

RobotWizard::RobotWizard(const RobotDefinition &initial, const TeamRoster &roster, const QStringList &knownLinks, QWidget *parent)
    : QWizard(parent), initial_(initial), roster_(roster) {
  setObjectName(QStringLiteral("robotWizard"));
  setWindowTitle(editing() ? tr("Edit robot %1").arg(initial.networkId) : tr("Add robot"));
  setWizardStyle(QWizard::ClassicStyle);  // the same look on every platform, and in the screenshots
  setOption(QWizard::NoBackButtonOnStartPage);
  originalLayout_ = initial.layoutJson.isEmpty() ? layoutToJson(*builtinRobotLayout()) : initial.layoutJson;
  pages_ = {new IdentityPage(this), new PhysicalPage(this),         new SensorsPage(this), new LayoutPage(this),
            new ModelPage(this),    new LinkPage(this, knownLinks), new SummaryPage(this)};
  for (int i = 0; i < int(pages_.size()); ++i) setPage(i, pages_[i]);
  // Load everything first, then check: a page's check reads the other pages too.
  for (RobotWizardPage *page : pages_) page->load(initial_);
  for (RobotWizardPage *page : pages_) page->refresh();
  // The steps down the side, the current one marked: seven pages are a long way without.
  steps_ = new QLabel(this);
  steps_->setObjectName(QStringLiteral("wizardSteps"));
  steps_->setTextFormat(Qt::RichText);
  steps_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  steps_->setContentsMargins(8, 8, 12, 8);
  int widest = 0;
  QFont bold = steps_->font();
  bold.setBold(true);
  for (const RobotWizardPage *page : pages_)
    widest = std::max(widest, QFontMetrics(bold).horizontalAdvance(QStringLiteral("▶ 7. ") + page->title()));
  steps_->setMinimumWidth(widest + 32);
  setSideWidget(steps_);
  connect(this, &QWizard::currentIdChanged, this, &RobotWizard::showSteps);
  showSteps(startId());
  resize(1100, 660);
}

QString RobotWizard::stepText() const { return steps_->text(); }

void RobotWizard::showSteps(int current) {
  QString html = tr("<p><b>Step %1 of %2</b></p>").arg(current + 1).arg(pages_.size());
  for (int i = 0; i < int(pages_.size()); ++i) {
    const QString title = pages_[i]->title().isEmpty() ? tr("Step %1").arg(i + 1) : pages_[i]->title();
    html += i == current ? QStringLiteral("<p style=\"color:#0a58ca\"><b>&#9654; %1. %2</b></p>").arg(i + 1).arg(title.toHtmlEscaped())
                         : QStringLiteral("<p style=\"color:%3\">&nbsp;&nbsp;&nbsp;%1. %2</p>")
                               .arg(i + 1)
                               .arg(title.toHtmlEscaped(), i < current ? QStringLiteral("#444") : QStringLiteral("#888"));
  }
  steps_->setText(html);
}

RobotDefinition RobotWizard::definition() const {
  RobotDefinition r = initial_;
  for (const RobotWizardPage *page : pages_) page->store(r);
  return r;
}

QString RobotWizard::problem(PageId page) const { return pages_.value(page) ? pages_[page]->problem() : QString(); }

LayoutEditorWidget *RobotWizard::layoutEditor() const { return static_cast<LayoutPage *>(pages_[LayoutStep])->editor(); }

void RobotWizard::accept() {
  const RobotDefinition robot = definition();
  // Finish is only enabled on complete pages, but the team may have changed meanwhile.
  QStringList problems = robot_checks::all(robot, roster_);
  for (const RobotWizardPage *page : pages_)
    if (const QString p = page->problem(); !p.isEmpty() && !problems.contains(p)) problems << p;
  QString error = problems.join(QLatin1Char('\n'));
  if (error.isEmpty() && commit_) error = commit_(robot, roster_.editing);
  if (!error.isEmpty()) {
    static_cast<SummaryPage *>(pages_[SummaryStep])->showCommitProblem(tr("Not stored — %1").arg(error));
    return;
  }
  emit robotCommitted(robot);
  QWizard::accept();
}

}  // namespace cairn::widgets
