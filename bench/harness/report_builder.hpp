// What an experiment's report section may emit: headings, text, tables and gnuplot figures. The
// report (harness/report.cpp) renders them into one self-contained HTML file and a Markdown
// summary.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "harness/json_util.hpp"

namespace whirlbench::harness {

struct Plot {
  std::string name;     // unique file stem within the report
  std::string caption;  // plain text under the figure
  // gnuplot commands after the terminal is set; data comes from the datablocks below, referenced
  // as $name in the script.
  std::string script;
  std::vector<std::pair<std::string, std::string>> data;  // datablock name -> whitespace rows
  int width = 760, height = 460;                          // pixels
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

}  // namespace whirlbench::harness
