#include "Rendering/ChartRenderer.h"

#include "Core/Errors.h"
#include "Rendering/RenderingSupport.h"

#include <vtkAxis.h>
#include <vtkBrush.h>
#include <vtkChartLegend.h>
#include <vtkChartMatrix.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkVector.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace tubular
{

Colour paletteColour(int index)
{
  // Distinct colours that stay apart for the common kinds of colour blindness first.
  static const Colour palette[] = {{0, 114, 178},   {230, 159, 0}, {0, 158, 115},  {204, 121, 167},
                                   {86, 180, 233},  {213, 94, 0},  {240, 228, 66}, {0, 0, 0},
                                   {128, 128, 128}, {153, 51, 0}};
  constexpr int n = sizeof(palette) / sizeof(palette[0]);
  return palette[((index % n) + n) % n];
}

namespace
{

vtkSmartPointer<vtkTable> twoColumns(const std::vector<double>& x, const std::vector<double>& y,
                                     const std::string& xName, const std::string& yName)
{
  auto table = vtkSmartPointer<vtkTable>::New();
  vtkNew<vtkDoubleArray> xs, ys;
  xs->SetName(xName.c_str());
  ys->SetName(yName.c_str());
  table->AddColumn(xs);
  table->AddColumn(ys);
  table->SetNumberOfRows(static_cast<vtkIdType>(x.size()));
  for (size_t i = 0; i < x.size(); ++i)
  {
    table->SetValue(static_cast<vtkIdType>(i), 0, x[i]);
    table->SetValue(static_cast<vtkIdType>(i), 1, y[i]);
  }
  return table;
}

void styleAxes(vtkChartXY* chart, const std::string& xTitle, const std::string& yTitle,
               int fontSize)
{
  chart->GetAxis(vtkAxis::BOTTOM)->SetTitle(xTitle);
  chart->GetAxis(vtkAxis::LEFT)->SetTitle(yTitle);
  for (int a : {vtkAxis::BOTTOM, vtkAxis::LEFT})
  {
    chart->GetAxis(a)->GetTitleProperties()->SetFontSize(fontSize);
    chart->GetAxis(a)->GetLabelProperties()->SetFontSize(fontSize - 2);
  }
}

void render(vtkContextView* view, vtkRenderWindow* window, const std::string& path)
{
  view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  detail::writeWindowPng(window, path);
}

} // namespace

void renderLineChart(const std::vector<LineSeries>& series, const std::string& title,
                     const std::string& xTitle, const std::string& yTitle, int width, int height,
                     const std::string& path)
{
  for (const LineSeries& s : series)
  {
    if (s.x.size() != s.y.size())
    {
      throw InvalidInputError("line chart '" + title + "': series '" + s.name + "' has " +
                              std::to_string(s.x.size()) + " x and " + std::to_string(s.y.size()) +
                              " y values");
    }
  }
  vtkSmartPointer<vtkRenderWindow> window = detail::newOffscreenWindow(width, height);
  vtkNew<vtkContextView> view;
  view->SetRenderWindow(window);
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  chart->SetTitle(title);
  chart->GetTitleProperties()->SetFontSize(18);
  styleAxes(chart, xTitle, yTitle, 16);
  chart->SetShowLegend(true);
  chart->GetLegend()->GetLabelProperties()->SetFontSize(14);
  std::vector<vtkSmartPointer<vtkTable>> tables;
  for (const LineSeries& s : series)
  {
    tables.push_back(twoColumns(s.x, s.y, xTitle, s.name));
    vtkPlot* line = chart->AddPlot(vtkChart::LINE);
    line->SetInputData(tables.back(), 0, 1);
    line->SetColor(s.colour[0], s.colour[1], s.colour[2], 255);
    line->SetWidth(2.5);
    line->SetLabel(s.name);
    if (s.dashed)
    {
      line->GetPen()->SetLineType(vtkPen::DASH_LINE);
    }
    if (s.markers)
    {
      if (auto* points = vtkPlotPoints::SafeDownCast(line))
      {
        points->SetMarkerStyle(vtkPlotPoints::CIRCLE);
        points->SetMarkerSize(7.0);
      }
    }
  }
  // The y axis from 0 (or the lowest value) to a little above the highest, so that no curve
  // runs along the frame.
  double yLow = 0.0, yHigh = -std::numeric_limits<double>::infinity();
  for (const LineSeries& s : series)
  {
    for (double y : s.y)
    {
      yLow = std::min(yLow, y);
      yHigh = std::max(yHigh, y);
    }
  }
  if (std::isfinite(yHigh))
  {
    vtkAxis* axis = chart->GetAxis(vtkAxis::LEFT);
    axis->SetBehavior(vtkAxis::FIXED);
    axis->SetRange(yLow, yHigh > yLow ? yHigh + 0.08 * (yHigh - yLow) : yLow + 1.0);
  }
  // Whole-number x values (counts) get whole-number ticks.
  std::vector<double> xs;
  for (const LineSeries& s : series)
  {
    xs.insert(xs.end(), s.x.begin(), s.x.end());
  }
  if (!xs.empty() && std::all_of(xs.begin(), xs.end(), [](double x) { return x == std::round(x); }))
  {
    const double low = *std::min_element(xs.begin(), xs.end()),
                 high = *std::max_element(xs.begin(), xs.end());
    const double step = std::max(1.0, std::ceil((high - low) / 12.0));
    vtkNew<vtkDoubleArray> ticks;
    for (double x = low; x <= high + 1e-9; x += step)
    {
      ticks->InsertNextValue(x);
    }
    vtkAxis* axis = chart->GetAxis(vtkAxis::BOTTOM);
    axis->SetCustomTickPositions(ticks);
    axis->SetBehavior(vtkAxis::FIXED);
    axis->SetRange(low - 0.3, high + 0.3);
  }
  render(view, window, path);
}

void renderPairPlots(const std::vector<PointGroup>& groups, const std::vector<std::string>& axes,
                     const std::string& title, int width, int height, const std::string& path)
{
  const int n = static_cast<int>(axes.size());
  if (n < 2)
  {
    throw InvalidInputError("pair plots '" + title + "' need at least two axes");
  }
  for (const PointGroup& g : groups)
  {
    for (const auto& p : g.points)
    {
      if (static_cast<int>(p.size()) != n)
      {
        throw InvalidInputError("pair plots '" + title + "': a point of group '" + g.name +
                                "' has " + std::to_string(p.size()) + " values for " +
                                std::to_string(n) + " axes");
      }
    }
  }
  vtkSmartPointer<vtkRenderWindow> window = detail::newOffscreenWindow(width, height);
  vtkNew<vtkContextView> view;
  view->SetRenderWindow(window);
  vtkNew<vtkChartMatrix> matrix;
  view->GetScene()->AddItem(matrix);
  // Rows from the top: row r (0-based from the top) plots axis r + 1 against axes 0 .. r.
  matrix->SetSize(vtkVector2i(n - 1, n - 1));
  matrix->SetGutter(vtkVector2f(12.0f, 12.0f));
  matrix->SetBorders(60, 50, 20, 50);
  std::vector<vtkSmartPointer<vtkTable>> tables;
  for (int r = 0; r < n - 1; ++r)
  {
    for (int c = 0; c < n - 1; ++c)
    {
      // vtkChartMatrix counts rows from the bottom.
      vtkChart* base = matrix->GetChart(vtkVector2i(c, n - 2 - r));
      auto* chart = vtkChartXY::SafeDownCast(base);
      if (!chart)
      {
        continue;
      }
      const int yAxis = r + 1, xAxis = c;
      if (xAxis >= yAxis)
      {
        chart->SetVisible(false);
        continue;
      }
      styleAxes(chart, r == n - 2 ? axes[xAxis] : "", c == 0 ? axes[yAxis] : "", 13);
      for (const PointGroup& g : groups)
      {
        std::vector<double> xs, ys;
        for (const auto& p : g.points)
        {
          xs.push_back(p[xAxis]);
          ys.push_back(p[yAxis]);
        }
        tables.push_back(twoColumns(xs, ys, axes[xAxis], g.name));
        vtkPlot* points = chart->AddPlot(vtkChart::POINTS);
        points->SetInputData(tables.back(), 0, 1);
        points->SetColor(g.colour[0], g.colour[1], g.colour[2], 255);
        points->SetLabel(g.name);
        if (auto* marks = vtkPlotPoints::SafeDownCast(points))
        {
          marks->SetMarkerStyle(vtkPlotPoints::CIRCLE);
          marks->SetMarkerSize(6.0);
        }
      }
      // Ranges with a margin, so that no point sits on a frame.
      for (const auto& [axisIndex, chartAxis] :
           {std::pair<int, int>{xAxis, vtkAxis::BOTTOM}, std::pair<int, int>{yAxis, vtkAxis::LEFT}})
      {
        double low = std::numeric_limits<double>::infinity(), high = -low;
        for (const PointGroup& g : groups)
        {
          for (const auto& p : g.points)
          {
            low = std::min(low, p[axisIndex]);
            high = std::max(high, p[axisIndex]);
          }
        }
        if (std::isfinite(low))
        {
          const double margin = std::max(0.08 * (high - low), 1e-3);
          chart->GetAxis(chartAxis)->SetBehavior(vtkAxis::FIXED);
          chart->GetAxis(chartAxis)->SetRange(low - margin, high + margin);
        }
      }
      // The legend once, in the top-left chart.
      chart->SetShowLegend(r == 0 && c == 0);
      if (r == 0 && c == 0)
      {
        chart->SetTitle(title);
        chart->GetTitleProperties()->SetFontSize(16);
      }
    }
  }
  render(view, window, path);
}

} // namespace tubular
