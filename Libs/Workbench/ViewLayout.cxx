#include "ViewLayout.h"

#include "Views.h"

#include <QGridLayout>
#include <QList>

namespace tubular::workbench
{

ViewLayout::ViewLayout(ThreeDView* threeD, FlatView* flat, std::array<SliceView*, 3> slices,
                       QWidget* parent)
    : QWidget(parent), threeD_(threeD), flat_(flat), slices_(slices)
{
  setObjectName("ViewArea");
  auto* grid = new QGridLayout(this);
  grid->setContentsMargins(0, 0, 0, 0);
}

QStringList ViewLayout::names()
{
  return {QStringLiteral("3D only"),      QStringLiteral("3D + flat"),
          QStringLiteral("Flat only"),    QStringLiteral("Four-Up"),
          QStringLiteral("Conventional"), QStringLiteral("3D + flat + slices")};
}

QString ViewLayout::apply(const QString& name)
{
  beforeMaximized_.clear();
  auto* grid = static_cast<QGridLayout*>(layout());
  QList<RenderView*> all = {threeD_, flat_, slices_[0], slices_[1], slices_[2]};
  for (RenderView* v : all)
  {
    grid->removeWidget(v);
    v->hide();
  }
  for (int r = 0; r < 3; ++r)
  {
    grid->setRowStretch(r, 0);
  }
  for (int c = 0; c < 3; ++c)
  {
    grid->setColumnStretch(c, 0);
  }
  const auto put = [&](RenderView* v, int row, int column, int rowSpan = 1, int columnSpan = 1)
  {
    grid->addWidget(v, row, column, rowSpan, columnSpan);
    v->show();
  };
  if (name == "3D + flat")
  {
    put(threeD_, 0, 0);
    put(flat_, 0, 1);
    grid->setColumnStretch(0, 1);
    grid->setColumnStretch(1, 1);
  }
  else if (name == "Flat only")
  {
    put(flat_, 0, 0);
  }
  else if (name == "Four-Up")
  {
    put(slices_[0], 0, 0);
    put(threeD_, 0, 1);
    put(slices_[2], 1, 0);
    put(slices_[1], 1, 1);
    grid->setColumnStretch(0, 1);
    grid->setColumnStretch(1, 1);
    grid->setRowStretch(0, 1);
    grid->setRowStretch(1, 1);
  }
  else if (name == "Conventional")
  {
    put(threeD_, 0, 0, 1, 3);
    put(slices_[0], 1, 0);
    put(slices_[2], 1, 1);
    put(slices_[1], 1, 2);
    grid->setRowStretch(0, 3);
    grid->setRowStretch(1, 2);
    for (int c = 0; c < 3; ++c)
    {
      grid->setColumnStretch(c, 1);
    }
  }
  else if (name == "3D + flat + slices")
  {
    put(threeD_, 0, 0, 1, 2);
    put(flat_, 0, 2, 1, 1);
    put(slices_[0], 1, 0);
    put(slices_[2], 1, 1);
    put(slices_[1], 1, 2);
    grid->setRowStretch(0, 3);
    grid->setRowStretch(1, 2);
    for (int c = 0; c < 3; ++c)
    {
      grid->setColumnStretch(c, 1);
    }
  }
  else
  {
    put(threeD_, 0, 0);
  }
  current_ = names().contains(name) ? name : QStringLiteral("3D only");
  // The views' new sizes now, without processing events (a run may be ending).
  grid->activate();
  return current_;
}

bool ViewLayout::toggleMaximized(RenderView* view)
{
  auto* grid = static_cast<QGridLayout*>(layout());
  if (!beforeMaximized_.empty())
  {
    // Back to the layout as it was, each view where it stood (cameras untouched).
    grid->removeWidget(view);
    for (const GridPlace& place : beforeMaximized_)
    {
      grid->addWidget(place.view, place.row, place.column, place.rowSpan, place.columnSpan);
      place.view->show();
    }
    beforeMaximized_.clear();
  }
  else
  {
    int shown = 0;
    for (int i = 0; i < grid->count(); ++i)
    {
      shown += grid->itemAt(i)->widget() && grid->itemAt(i)->widget()->isVisible();
    }
    if (shown < 2)
    {
      return false; // alone already
    }
    for (int i = grid->count() - 1; i >= 0; --i)
    {
      auto* v = qobject_cast<RenderView*>(grid->itemAt(i)->widget());
      if (!v || !v->isVisible())
      {
        continue;
      }
      GridPlace place{v, 0, 0, 1, 1};
      grid->getItemPosition(i, &place.row, &place.column, &place.rowSpan, &place.columnSpan);
      beforeMaximized_.push_back(place);
      grid->removeWidget(v);
      v->hide();
    }
    grid->addWidget(view, 0, 0, grid->rowCount(), grid->columnCount());
    view->show();
  }
  grid->activate();
  return true;
}

} // namespace tubular::workbench
