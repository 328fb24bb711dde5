// PNG line plots, drawn by gnuplot (Debian package gnuplot-nox, terminal pngcairo) run as a
// child process. Rendering "out/trim.png" writes, next to it, "out/trim.dat" (the data, one
// block per series) and "out/trim.gp" (the script, which can be edited and re-run by hand:
// `gnuplot out/trim.gp`).
//
//   Figure fig;
//   fig.title = "Deck landing";
//   Subplot& u = fig.AddSubplot("forward speed", "time [s]", "u [m/s]");
//   u.AddSeries(t, u_sim, "simulation");
//   u.AddTarget(t, u_cmd, "command");            // dashed
//   u.SetBand(t, u_lo, u_hi, "tolerance");       // shaded
//   u.AddBand(t, u_lo2, u_hi2, "adequate", "#ff7f0e");  // another band, drawn after
//   RenderPng(fig, "out/landing.png");
//
// Subplots are stacked one per row (cols = 1) or laid out on a rows x cols grid, filled row by
// row. Text is shown literally (no gnuplot "enhanced" markup, so u_m_per_s stays u_m_per_s).
// Non-finite values are left out of the line (gap).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace common {

struct PlotSeries {
  std::vector<double> x;
  std::vector<double> y;
  std::string label;
  bool dashed = false;  ///< For targets and references.
};

/// A shaded region between y_low and y_high over x, e.g. a tolerance band.
struct PlotBand {
  std::vector<double> x;
  std::vector<double> y_low;
  std::vector<double> y_high;
  std::string label;
  std::string color = "#7f7f7f";  ///< gnuplot rgb colour; filled 25 % opaque.
};

struct Subplot {
  std::string title;
  std::string x_label;  ///< With its unit, e.g. "time [s]".
  std::string y_label;  ///< With its unit, e.g. "theta [deg]".
  std::vector<PlotSeries> series;
  std::vector<PlotBand> bands;  ///< Drawn in order, under the series.

  Subplot& AddSeries(std::vector<double> x, std::vector<double> y, std::string label);
  /// A dashed series.
  Subplot& AddTarget(std::vector<double> x, std::vector<double> y, std::string label);
  /// Replaces the bands by this one (grey).
  Subplot& SetBand(std::vector<double> x, std::vector<double> y_low, std::vector<double> y_high,
                   std::string label);
  /// Adds a band, drawn over the bands added before (overlaps look darker).
  Subplot& AddBand(std::vector<double> x, std::vector<double> y_low, std::vector<double> y_high,
                   std::string label, std::string color = "#7f7f7f");
};

struct Figure {
  std::string title;
  int cols = 1;        ///< Subplots per row; rows follow from the number of subplots.
  int width_px = 1000;
  int height_px = 0;   ///< 0: 320 pixels per row of subplots.
  std::vector<Subplot> subplots;

  /// Appends a subplot; the reference is valid until the next AddSubplot.
  Subplot& AddSubplot(std::string title, std::string x_label, std::string y_label);
};

/// True if `gnuplot` (a name looked up in PATH, or a path) is an executable file.
bool IsGnuplotAvailable(const std::string& gnuplot = "gnuplot");

/// Writes the .dat and .gp files next to `png_path` (which must end in ".png") and runs
/// gnuplot on them. Throws std::invalid_argument for an empty figure, a subplot without
/// series, or vectors of different sizes (naming subplot and series); std::runtime_error if
/// gnuplot is missing ("install the Debian package gnuplot-nox"), fails (exit status and
/// gnuplot's messages), or leaves no PNG; InputError if the files cannot be written.
void RenderPng(const Figure& figure, const std::string& png_path,
               const std::string& gnuplot = "gnuplot");

}  // namespace common
