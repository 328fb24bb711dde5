#include "common/plot.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "common/error.h"
#include "common/file_io.h"
#include "common/process.h"
#include "common/text.h"

namespace common {

namespace {

/// A gnuplot single-quoted string: only '' needs escaping.
std::string GnuplotQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "''";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out + "'";
}

std::string DataNumber(double x) { return std::isfinite(x) ? FormatDouble(x) : "NaN"; }

void CheckSizes(std::size_t n, std::size_t m, const std::string& what) {
  if (n != m)
    throw std::invalid_argument("RenderPng: " + what + ": sizes differ (" + std::to_string(n) +
                                " x values, " + std::to_string(m) + " y values)");
}

std::string Describe(std::size_t i, const Subplot& s) {
  return "subplot " + std::to_string(i + 1) + (s.title.empty() ? "" : " '" + s.title + "'");
}

}  // namespace

Subplot& Subplot::AddSeries(std::vector<double> x, std::vector<double> y, std::string label) {
  series.push_back({std::move(x), std::move(y), std::move(label), false});
  return *this;
}

Subplot& Subplot::AddTarget(std::vector<double> x, std::vector<double> y, std::string label) {
  series.push_back({std::move(x), std::move(y), std::move(label), true});
  return *this;
}

Subplot& Subplot::SetBand(std::vector<double> x, std::vector<double> y_low,
                          std::vector<double> y_high, std::string label) {
  bands.clear();
  return AddBand(std::move(x), std::move(y_low), std::move(y_high), std::move(label));
}

Subplot& Subplot::AddBand(std::vector<double> x, std::vector<double> y_low,
                          std::vector<double> y_high, std::string label, std::string color) {
  bands.push_back(
      {std::move(x), std::move(y_low), std::move(y_high), std::move(label), std::move(color)});
  return *this;
}

Subplot& Figure::AddSubplot(std::string title, std::string x_label, std::string y_label) {
  subplots.push_back({std::move(title), std::move(x_label), std::move(y_label), {}, {}});
  return subplots.back();
}

bool IsGnuplotAvailable(const std::string& gnuplot) {
  if (gnuplot.find('/') != std::string::npos) return ::access(gnuplot.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
  std::size_t begin = 0;
  while (begin <= dirs.size()) {
    std::size_t end = dirs.find(':', begin);
    if (end == std::string::npos) end = dirs.size();
    const std::string dir = end > begin ? dirs.substr(begin, end - begin) : std::string(".");
    const std::string candidate = dir + "/" + gnuplot;
    struct stat st{};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
        ::access(candidate.c_str(), X_OK) == 0)
      return true;
    begin = end + 1;
  }
  return false;
}

void RenderPng(const Figure& figure, const std::string& png_path, const std::string& gnuplot) {
  namespace fs = std::filesystem;
  const fs::path png = fs::absolute(png_path);
  if (png.extension() != ".png")
    throw std::invalid_argument("RenderPng: output '" + png_path + "' must end in .png");
  if (figure.subplots.empty()) throw std::invalid_argument("RenderPng: figure has no subplots");
  if (figure.cols < 1 || figure.width_px < 1 || figure.height_px < 0)
    throw std::invalid_argument("RenderPng: cols, width_px must be positive, height_px >= 0");

  // ---- data file: one block per band/series, blocks separated by two blank lines ----
  fs::path dat = png, script = png, log = png;
  dat.replace_extension(".dat");
  script.replace_extension(".gp");
  log.replace_extension(".log");
  std::string data;
  std::string plots;
  int block = 0;
  for (std::size_t i = 0; i < figure.subplots.size(); ++i) {
    const Subplot& s = figure.subplots[i];
    if (s.series.empty()) throw std::invalid_argument("RenderPng: " + Describe(i, s) + " has no series");
    std::string items;
    auto add_item = [&](const std::string& item) { items += (items.empty() ? "" : ", \\\n     ") + item; };
    for (const PlotBand& b : s.bands) {
      const std::string what = Describe(i, s) + " band '" + b.label + "'";
      CheckSizes(b.x.size(), b.y_low.size(), what);
      CheckSizes(b.x.size(), b.y_high.size(), what);
      if (b.x.empty()) throw std::invalid_argument("RenderPng: " + what + " is empty");
      data += "# " + what + ": x y_low y_high\n";
      for (std::size_t k = 0; k < b.x.size(); ++k)
        data += DataNumber(b.x[k]) + " " + DataNumber(b.y_low[k]) + " " + DataNumber(b.y_high[k]) + "\n";
      data += "\n\n";
      add_item(GnuplotQuote(dat.string()) + " index " + std::to_string(block++) +
               " using 1:2:3 with filledcurves fillstyle transparent solid 0.25 noborder "
               "linecolor rgb " + GnuplotQuote(b.color) + " title " + GnuplotQuote(b.label));
    }
    int line_number = 0;
    for (const PlotSeries& p : s.series) {
      const std::string what = Describe(i, s) + " series '" + p.label + "'";
      CheckSizes(p.x.size(), p.y.size(), what);
      if (p.x.empty()) throw std::invalid_argument("RenderPng: " + what + " is empty");
      data += "# " + what + ": x y\n";
      for (std::size_t k = 0; k < p.x.size(); ++k)
        data += DataNumber(p.x[k]) + " " + DataNumber(p.y[k]) + "\n";
      data += "\n\n";
      add_item(GnuplotQuote(dat.string()) + " index " + std::to_string(block++) +
               " using 1:2 with lines linewidth 2 linecolor " + std::to_string(++line_number) +
               " dashtype " + (p.dashed ? "2" : "1") + " title " + GnuplotQuote(p.label));
    }
    plots += "set title " + GnuplotQuote(s.title) + "\n";
    plots += "set xlabel " + GnuplotQuote(s.x_label) + "\n";
    plots += "set ylabel " + GnuplotQuote(s.y_label) + "\n";
    plots += "plot " + items + "\n";
  }

  const int n = static_cast<int>(figure.subplots.size());
  const int cols = std::min(figure.cols, n);
  const int rows = (n + cols - 1) / cols;
  const int height = figure.height_px > 0 ? figure.height_px : 320 * rows;
  std::string gp;
  gp += "# Written by RenderPng; run with: gnuplot " + GnuplotQuote(script.string()) + "\n";
  gp += "set terminal pngcairo size " + std::to_string(figure.width_px) + "," +
        std::to_string(height) + " noenhanced font 'sans,10'\n";
  gp += "set output " + GnuplotQuote(png.string()) + "\n";
  gp += "set datafile missing 'NaN'\n";
  gp += "set grid\n";
  gp += "set key top right\n";
  gp += "set multiplot layout " + std::to_string(rows) + "," + std::to_string(cols) +
        " rowsfirst title " + GnuplotQuote(figure.title) + "\n";
  gp += plots;
  gp += "unset multiplot\n";
  gp += "set output\n";

  WriteFileAtomically(dat.string(), data);
  WriteFileAtomically(script.string(), gp);

  // ---- run gnuplot ----
  if (!IsGnuplotAvailable(gnuplot))
    throw std::runtime_error("RenderPng: cannot run '" + gnuplot +
                             "': not found; install the Debian package gnuplot-nox "
                             "(apt-get install gnuplot-nox)");
  std::error_code ec;
  fs::remove(png, ec);  // so that a stale PNG cannot pass for a new one
  ProcessOptions run;
  run.argv = {gnuplot, script.string()};
  run.stdin_null = true;
  run.stdout_to = ProcessOutput::kFile;
  run.stdout_file = log.string();
  run.stderr_to = ProcessOutput::kStdout;
  std::optional<int> status;
  try {
    Process process(run);
    status = process.Wait(600.0);
    if (!status) {
      process.Kill();
      throw std::runtime_error("RenderPng: gnuplot did not finish script '" + script.string() +
                               "' within 600 s; killed");
    }
  } catch (const InputError& e) {
    throw std::runtime_error("RenderPng: " + std::string(e.what()) +
                             "; install the Debian package gnuplot-nox");
  }
  std::string messages;
  try {
    messages = ReadTextFile(log.string());
  } catch (const std::exception&) {
  }
  if (*status != 0) {
    const std::string how = *status < 128 ? "exit status " + std::to_string(*status)
                                          : "killed by signal " + std::to_string(*status - 128);
    if (messages.size() > 2000) messages = "..." + messages.substr(messages.size() - 2000);
    throw std::runtime_error("RenderPng: gnuplot failed (" + how + ") on script '" +
                             script.string() + "' (messages in '" + log.string() + "'):\n" +
                             messages);
  }
  if (!fs::exists(png, ec) || fs::file_size(png, ec) == 0)
    throw std::runtime_error("RenderPng: gnuplot ran on '" + script.string() +
                             "' but wrote no PNG '" + png.string() + "':\n" + messages);
  if (messages.empty()) fs::remove(log, ec);
}

}  // namespace common
