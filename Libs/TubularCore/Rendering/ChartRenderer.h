#pragma once

// Plots as PNG files through VTK's charts (offscreen; they need an X display like every
// renderer here, see DisplayCheck.h): line charts of curves and pair plots of coefficients.

#include <array>
#include <string>
#include <vector>

namespace tubular
{

using Colour = std::array<unsigned char, 3>;

/// A qualitative palette (distinct colours for clusters or groups), colour `index` of it.
Colour paletteColour(int index);

struct LineSeries
{
  std::string name; // in the legend
  std::vector<double> x, y;
  Colour colour{0, 0, 0};
  bool dashed = false;
  bool markers = true;
};

/// One chart with every series, axis titles, a title and a legend. Throws InvalidInputError
/// for series whose x and y differ in length or an unwritable file.
void renderLineChart(const std::vector<LineSeries>& series, const std::string& title,
                     const std::string& xTitle, const std::string& yTitle, int width, int height,
                     const std::string& path);

struct PointGroup
{
  std::string name;
  std::vector<std::vector<double>> points; // each point: one value per axis
  Colour colour{0, 0, 0};
};

/// The pair plots of the axes (every axis against every other, the lower triangle of the
/// matrix), the groups in their colours. Throws InvalidInputError for points with a wrong count
/// of values or fewer than two axes.
void renderPairPlots(const std::vector<PointGroup>& groups, const std::vector<std::string>& axes,
                     const std::string& title, int width, int height, const std::string& path);

} // namespace tubular
