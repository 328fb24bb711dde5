#include "common/plot.h"

#include <unistd.h>

#include <catch2/catch.hpp>

#include "support/temp_dir.h"

#include <cmath>
#include <filesystem>

#include "common/file_io.h"

using common::Figure;
using common::RenderPng;
using Catch::Matchers::Contains;

namespace {

using hfm::testing::TempDir;

Figure MakeFigure() {
  std::vector<double> t, u, u_cmd, lo, hi, theta;
  for (int i = 0; i <= 200; ++i) {
    const double time = 0.05 * i;
    t.push_back(time);
    u.push_back(10.0 + std::sin(time));
    u_cmd.push_back(10.0);
    lo.push_back(9.5);
    hi.push_back(10.5);
    theta.push_back(i == 100 ? std::nan("") : -3.0 + 0.2 * std::cos(2.0 * time));
  }
  Figure fig;
  fig.title = "Deck landing (pilot's view)";
  fig.AddSubplot("forward speed", "time [s]", "u_m_per_s [m/s]")
      .AddSeries(t, u, "simulation")
      .AddTarget(t, u_cmd, "command")
      .SetBand(t, lo, hi, "tolerance +-0.5 m/s");
  std::vector<double> lo2 = lo, hi2 = hi;
  for (auto& v : lo2) v = -4.0;
  for (auto& v : hi2) v = -2.0;
  fig.AddSubplot("pitch attitude", "time [s]", "theta [deg]")
      .AddSeries(t, theta, "theta_deg")
      .AddBand(t, lo2, hi2, "adequate +-1 deg", "#ff7f0e")
      .AddBand(t, lo, hi, "desired", "#2ca02c");
  return fig;
}

}  // namespace

TEST_CASE("plot: renders a PNG with stacked subplots, band and dashed target", "[plot]") {
  if (!common::IsGnuplotAvailable()) {
    WARN("gnuplot is not installed (Debian package gnuplot-nox): skipping the PNG check");
    return;
  }
  TempDir dir("hfm_io_plot");
  const std::string png = (dir.path / "landing.png").string();
  Figure fig = MakeFigure();
  RenderPng(fig, png);
  const std::string bytes = common::ReadTextFile(png);
  REQUIRE(bytes.size() > 8);
  CHECK(bytes.substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
  CHECK(std::filesystem::exists(dir.path / "landing.dat"));
  CHECK(std::filesystem::exists(dir.path / "landing.gp"));
  CHECK_THAT(common::ReadTextFile((dir.path / "landing.gp").string()),
             Contains("noenhanced") && Contains("dashtype 2") && Contains("filledcurves"));
  // Three bands (one grey, then two coloured ones in the order added), each its own block.
  const std::string gp = common::ReadTextFile((dir.path / "landing.gp").string());
  CHECK_THAT(gp, Contains("index 0 using 1:2:3 with filledcurves") &&
                     Contains("linecolor rgb '#7f7f7f' title 'tolerance +-0.5 m/s'") &&
                     Contains("linecolor rgb '#ff7f0e' title 'adequate +-1 deg'") &&
                     Contains("linecolor rgb '#2ca02c' title 'desired'"));
  CHECK(gp.find("'adequate +-1 deg'") < gp.find("'desired'"));

  fig.cols = 2;  // grid layout
  const std::string grid_png = (dir.path / "grid.png").string();
  RenderPng(fig, grid_png);
  CHECK(common::ReadTextFile(grid_png).substr(0, 4) == "\x89PNG");
}

TEST_CASE("plot: misuse and a missing gnuplot give clear errors", "[plot]") {
  TempDir dir("hfm_io_plot_errors");
  const std::string png = (dir.path / "x.png").string();
  Figure empty;
  CHECK_THROWS_AS(RenderPng(empty, png), std::invalid_argument);
  Figure bad;
  bad.AddSubplot("speed", "t [s]", "u [m/s]").AddSeries({0, 1, 2}, {0, 1}, "u");
  CHECK_THROWS_WITH(RenderPng(bad, png),
                    Contains("subplot 1 'speed' series 'u': sizes differ (3 x values, 2 y values)"));
  CHECK_THROWS_AS(RenderPng(MakeFigure(), (dir.path / "x.jpg").string()), std::invalid_argument);
  CHECK_THROWS_WITH(RenderPng(MakeFigure(), png, "gnuplot-not-installed-here"),
                    Contains("gnuplot-nox"));
  CHECK_FALSE(common::IsGnuplotAvailable("gnuplot-not-installed-here"));
}
