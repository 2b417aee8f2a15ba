// What an experiment's report section may emit: headings, text, tables and gnuplot figures. The
// report (harness/report.cpp) renders them into one self-contained HTML file and a Markdown
// summary.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "harness/json_util.hpp"

namespace whirlbench::harness {

// One curve or point set of a structured figure (Plot::series).
struct PlotSeries {
  std::string block;   // the datablock (Plot::data) holding its rows
  int x = 1, y = 2;    // its columns in the block (1-based)
  std::string title;   // legend entry ("" = none); a series without finite points is not drawn
  std::string engine;  // engine label ("ode:step"): drawn in the engine's colour (engine_colour)
  std::string colour;  // gnuplot colour for a yardstick series (engine ""), e.g. "rgb 'black'"
  std::string style;   // gnuplot "with" clause without colour or title: "lp pt 7 dt 1", "l lw 2"
  // The sweeps its points come from (e.g. "reference exact h=T/50"): a line must join one only.
  std::vector<std::string> sweeps;
  // Further columns after x:y, e.g. {3, 4} for yerrorbars' low and high (1-based).
  std::vector<int> more_columns = {};
};

// One panel of a multi-panel structured figure (Plot::panels): its own title, axis labels (with
// units), settings (after the figure's `script`) and series.
struct PlotPanel {
  std::string title;
  std::string xlabel, ylabel;
  std::string script;
  std::vector<PlotSeries> series;
};

struct Plot {
  std::string name;     // unique file stem within the report
  std::string caption;  // plain text under the figure
  // gnuplot commands after the terminal is set; data comes from the datablocks below, referenced
  // as $name in the script. With `series` set, the builder writes the plot command itself (after
  // `script`, which then holds only settings such as logscale or arrows), sets the axis labels,
  // puts the legend outside the data, fits the ranges to the data and writes plots/<name>.json
  // describing every series (title, engine, colour, points, sweeps) for the report's tests.
  std::string script;
  std::vector<std::pair<std::string, std::string>> data;  // datablock name -> whitespace rows
  int width = 760, height = 460;                          // pixels
  std::string xlabel, ylabel;                             // with units: "v^- (r |omega|)"
  std::vector<PlotSeries> series;
  // A multi-panel structured figure (series empty): `columns` panels a row, each drawn as a
  // structured figure of its own; the figure's `script` applies to every panel.
  std::vector<PlotPanel> panels;
  int columns = 2;
  // Where the legend goes, outside the data: a gnuplot key position beginning with "outside".
  std::string key = "outside right top";
};

class ReportBuilder {
 public:
  virtual ~ReportBuilder() = default;
  virtual void heading(const std::string& text) = 0;  // a sub-heading inside the section
  virtual void text(const std::string& plain) = 0;    // a paragraph, escaped
  virtual void html(const std::string& raw) = 0;      // trusted markup
  virtual void table(const std::vector<std::string>& header,
                     const std::vector<std::vector<std::string>>& rows) = 0;
  virtual void plot(const Plot& p) = 0;
  virtual void markdown(const std::string& line) = 0;  // one line of summary.md
};

// Rows of a gnuplot datablock: numbers in full precision, NaN written as NaN (gnuplot skips it).
std::string data_row(const std::vector<double>& values);
// A gnuplot string literal (single-quoted, quotes doubled, enhanced-text markup escaped).
std::string gp_quote(const std::string& s);
std::string html_escape(const std::string& s);
// A distinct colour for the i-th series (a fixed palette of 12, then repeating), as "rgb '#...'".
std::string series_colour(int i);
// The colour of an engine in every figure, from its name alone (the label's part before ':' or
// ' '), never from its position in a run: a fixed table of distinct colours for the engines
// whirlbench knows (reference, bullet, bullet-float32, ode, mujoco, dart, simbody, siconos, box2d,
// chrono, physx, drake), and for any other name a stable hash (FNV-1a) into a second set of
// colours. Black and greys are kept for the yardsticks. As "rgb '#...'".
std::string engine_colour(const std::string& engine_label);
// The engines engine_colour's fixed table names, in its order.
const std::vector<std::string>& engines_with_fixed_colours();
// gnuplot point type of a mapping/bore setting (matched/exact filled circle, textbook/exact
// filled triangle, matched/faceted filled square, textbook/faceted filled diamond).
int setting_point_type(const std::string& mapping, const std::string& bore);
// The sweep a record's point belongs to when the params named in `swept` vary along a series:
// the canonical text of its engine, variant, settings (but the time step, which follows h) and
// every other param. Two records of one series must give the same text (PlotSeries::sweeps).
std::string sweep_of(const json& record, const std::vector<std::string>& swept);
// The gnuplot commands of a structured figure (Plot::series or Plot::panels set) after its
// terminal and output, and its description for plots/<name>.json: {name, key, xlabel, ylabel,
// series: [{title, engine, colour, points, sweeps, style}], dropped: [the series without finite
// points, not drawn]}; for a multi-panel figure {name, key, panels: [{title, xlabel, ylabel,
// series, dropped}]}.
std::pair<std::string, json> structured_plot_script(const Plot& p);

}  // namespace whirlbench::harness
