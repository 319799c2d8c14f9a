#pragma once

// The view area of TubularWorkbench: the arrangement of the 3D, flat and slice views by layout
// name, and one view maximized for a while (Slicer's layout manager). It places the views the
// main window made; cameras and data are not its business.

#include <QString>
#include <QStringList>
#include <QWidget>

#include <array>
#include <vector>

namespace tubular::workbench
{

class FlatView;
class RenderView;
class SliceView;
class ThreeDView;

class ViewLayout : public QWidget
{
  Q_OBJECT
public:
  ViewLayout(ThreeDView* threeD, FlatView* flat, std::array<SliceView*, 3> slices,
             QWidget* parent = nullptr);
  /// The layouts, in the order the menu shows them.
  static QStringList names();
  QString current() const { return current_; }
  /// Arranges the views for `name` (an unknown name: "3D only") and lays them out at once,
  /// without processing events; returns the layout applied.
  QString apply(const QString& name);
  /// Shows `view` alone in the area, or the layout as it was when a view is alone already
  /// (each view where it stood). False when nothing changed (the view was the only one shown).
  bool toggleMaximized(RenderView* view);

private:
  struct GridPlace
  {
    RenderView* view;
    int row, column, rowSpan, columnSpan;
  };
  ThreeDView* threeD_;
  FlatView* flat_;
  std::array<SliceView*, 3> slices_;
  QString current_;
  std::vector<GridPlace> beforeMaximized_;
};

} // namespace tubular::workbench
