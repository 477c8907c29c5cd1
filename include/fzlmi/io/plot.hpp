#pragma once
/// @file
/// PNG plots through gnuplot (a Debian package of the stack): figures of one or more panels
/// (subplots), each with a title, axis labels (with units) and several series, in one house
/// style (pngcairo, white background, grid, a fixed colour cycle). gnuplot runs as a child
/// process on a temporary data file; nothing is left behind but the PNG.

#include <filesystem>
#include <string>
#include <vector>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::io {

struct PlotSeries {
  std::string label;       ///< legend entry ("" for none)
  std::vector<double> x;   ///< abscissae
  std::vector<double> y;   ///< ordinates (same length as x)
  /// "lines" (default), "points", "linespoints", "steps".
  std::string style = "lines";
  bool dashed = false;     ///< dashed line (references, estimates)
  int color = -1;          ///< index into the house colour cycle; -1 = next in the panel
  double width = 1.5;      ///< line width
};

struct PlotPanel {
  std::string title;
  std::string xlabel;  ///< with units, e.g. "time t (s)"
  std::string ylabel;  ///< with units, e.g. "q_1 (rad)"
  std::vector<PlotSeries> series;
  bool log_y = false;
  /// Optional fixed y range (ignored when ymin >= ymax).
  double ymin = 0.0, ymax = 0.0;
  /// Legend position in gnuplot's words ("top right", "bottom left", ...).
  std::string legend = "top right";
};

struct PlotFigure {
  std::string title;             ///< figure title above all panels ("" for none)
  std::vector<PlotPanel> panels;
  int columns = 1;               ///< panels per row (rows follow)
  int width = 1000;              ///< pixels
  int panel_height = 320;        ///< pixels per row of panels
  /// gnuplot's enhanced text: "q_1" is q with subscript 1, "{/Symbol q}" is theta. Turn it
  /// off to print labels literally.
  bool enhanced = true;
};

/// True when a gnuplot with the pngcairo terminal can be run.
bool GnuplotAvailable();

/// Writes `figure` to `png`. Throws NumericalError when gnuplot is missing or fails, and
/// InputError when a series has x and y of different lengths.
void WritePng(const PlotFigure& figure, const std::filesystem::path& png);

namespace internal {
/// The gnuplot script that WritePng runs (exposed for tests); data blocks are inline.
std::string GnuplotScript(const PlotFigure& figure, const std::filesystem::path& png);
}  // namespace internal

}  // namespace fzlmi::io

FZLMI_PUBLIC_END
