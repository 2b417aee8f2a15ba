#include "harness/report.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <thread>
#include <utility>

#include "harness/experiment.hpp"
#include "harness/png.hpp"
#include "harness/report_builder.hpp"
#include "harness/results.hpp"
#include "harness/stats.hpp"
#include "harness/summary.hpp"

extern char** environ;

namespace whirlbench::harness {
namespace fs = std::filesystem;

std::string data_row(const std::vector<double>& values) {
  std::string s;
  char buf[40];
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (std::isfinite(values[i])) {
      std::snprintf(buf, sizeof buf, "%.17g", values[i]);
    } else {
      std::snprintf(buf, sizeof buf, "NaN");
    }
    if (i) s += ' ';
    s += buf;
  }
  return s + "\n";
}

std::string gp_quote(const std::string& s) {
  // Single-quoted (a quote is doubled); the characters gnuplot's enhanced text mode would read
  // as markup (subscript _, superscript ^, ...) are escaped so labels print as written.
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += '\'';
    if (c == '_' || c == '^' || c == '@' || c == '&' || c == '~' || c == '{' || c == '}') q += '\\';
    q += c;
  }
  return q + "'";
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::string series_colour(int i) {
  static const char* palette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                                  "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#000080", "#808000"};
  const int n = static_cast<int>(sizeof palette / sizeof palette[0]);
  return std::string("rgb '") + palette[((i % n) + n) % n] + "'";
}

namespace {

// engine_colour's fixed table: distinct colours, none black or grey but the reference engine's.
const std::vector<std::pair<std::string, std::string>>& fixed_engine_colours() {
  static const std::vector<std::pair<std::string, std::string>> t = {
      {"reference", "#7f7f7f"}, {"bullet", "#1f77b4"},  {"bullet-float32", "#17becf"},
      {"ode", "#ff7f0e"},       {"mujoco", "#2ca02c"},  {"dart", "#d62728"},
      {"simbody", "#9467bd"},   {"siconos", "#8c564b"}, {"box2d", "#e377c2"},
      {"chrono", "#bcbd22"},    {"physx", "#000080"},   {"drake", "#808000"}};
  return t;
}

}  // namespace

const std::vector<std::string>& engines_with_fixed_colours() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [name, colour] : fixed_engine_colours()) n.push_back(name);
    return n;
  }();
  return names;
}

std::string engine_colour(const std::string& label) {
  const std::string name = label.substr(0, label.find_first_of(": "));
  for (const auto& [known, colour] : fixed_engine_colours()) {
    if (known == name) return "rgb '" + colour + "'";
  }
  // Any other engine: a stable hash of its name into colours the table does not use.
  static const char* rest[] = {"#800000", "#4363d8", "#f032e6", "#469990",
                               "#9a6324", "#911eb4", "#008080", "#e6194b"};
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a of the name: the same in every run
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ull;
  return std::string("rgb '") + rest[h % (sizeof rest / sizeof rest[0])] + "'";
}

int setting_point_type(const std::string& mapping, const std::string& bore) {
  const bool textbook = mapping == "textbook", faceted = bore == "faceted";
  return faceted ? (textbook ? 13 : 5) : (textbook ? 9 : 7);
}

namespace {

// Finite points of a series: rows of its block whose x and y columns are both numbers.
int finite_points(const std::string& rows, int x, int y) {
  int n = 0;
  std::istringstream in(rows);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::vector<std::string> cols;
    std::string c;
    while (ls >> c) cols.push_back(c);
    auto finite = [&](int k) {
      if (k < 1 || k > static_cast<int>(cols.size())) return false;
      char* end = nullptr;
      const double v = std::strtod(cols[k - 1].c_str(), &end);
      return end && *end == '\0' && std::isfinite(v);
    };
    n += finite(x) && finite(y);
  }
  return n;
}

}  // namespace

std::string sweep_of(const json& record, const std::vector<std::string>& swept) {
  const json& c = record.at("case");
  json settings = c.at("settings");
  settings.erase("time_step");
  json params = c.at("params");
  for (const auto& k : swept) params.erase(k);
  return canonical(json{{"engine", c.at("engine")},
                        {"variant", c.at("variant")},
                        {"settings", settings},
                        {"params", params}});
}

namespace {

// The plot command of one panel's series and their description: {series, dropped}.
std::pair<std::string, json> series_commands(
    const std::map<std::string, const std::string*>& blocks,
    const std::vector<PlotSeries>& series) {
  std::string cmd;
  json drawn = json::array(), dropped = json::array();
  for (const auto& s : series) {
    const auto it = blocks.find(s.block);
    const int n = it == blocks.end() ? 0 : finite_points(*it->second, s.x, s.y);
    const std::string colour = s.engine.empty() ? s.colour : engine_colour(s.engine);
    json d = json{{"title", s.title}, {"engine", s.engine}, {"colour", colour},
                  {"points", n},      {"sweeps", s.sweeps}, {"style", s.style}};
    if (n == 0) {
      dropped.push_back(d);  // no legend entry without data
      continue;
    }
    drawn.push_back(d);
    std::string cols = std::to_string(s.x) + ":" + std::to_string(s.y);
    for (int c : s.more_columns) {
      cols += ':';
      cols += std::to_string(c);
    }
    cmd += std::string(cmd.empty() ? "plot " : ", ") + "$" + s.block + " u " + cols + " w " +
           s.style + (colour.empty() ? std::string() : " lc " + colour) +
           (s.title.empty() ? std::string(" notitle") : " t " + gp_quote(s.title));
  }
  return {cmd.empty() ? std::string("plot NaN notitle") : cmd,
          json{{"series", drawn}, {"dropped", dropped}}};
}

// Labels, grid, the legend outside the data and ranges fitted to the data (a small margin
// inside the frame).
std::string axes_settings(const std::string& xlabel, const std::string& ylabel,
                          const std::string& key) {
  return "set xlabel " + gp_quote(xlabel) + "\nset ylabel " + gp_quote(ylabel) +
         "\nset grid\nset key " + key +
         " font ',9'\n"
         "set autoscale fix\nset offsets graph 0.02, graph 0.02, graph 0.04, graph 0.04\n";
}

}  // namespace

std::pair<std::string, json> structured_plot_script(const Plot& p) {
  std::map<std::string, const std::string*> blocks;
  for (const auto& [name, rows] : p.data) blocks[name] = &rows;
  json desc = json{{"name", p.name}, {"key", p.key}};
  if (p.panels.empty()) {
    const auto [cmd, d] = series_commands(blocks, p.series);
    desc["xlabel"] = p.xlabel;
    desc["ylabel"] = p.ylabel;
    desc["series"] = d.at("series");
    desc["dropped"] = d.at("dropped");
    return {axes_settings(p.xlabel, p.ylabel, p.key) + p.script + "\n" + cmd + "\n", desc};
  }
  const int cols = std::max(1, p.columns);
  const int rows = (static_cast<int>(p.panels.size()) + cols - 1) / cols;
  std::string script =
      "set multiplot layout " + std::to_string(rows) + "," + std::to_string(cols) + "\n";
  json panels = json::array();
  for (std::size_t i = 0; i < p.panels.size(); ++i) {
    const PlotPanel& q = p.panels[i];
    const auto [cmd, d] = series_commands(blocks, q.series);
    // Nothing of one panel's settings carries into the next (reset keeps terminal and output).
    if (i) script += "reset\n";
    script += axes_settings(q.xlabel, q.ylabel, p.key) + "set title " + gp_quote(q.title) + "\n" +
              p.script + "\n" + q.script + "\n" + cmd + "\n";
    panels.push_back(json{{"title", q.title},
                          {"xlabel", q.xlabel},
                          {"ylabel", q.ylabel},
                          {"series", d.at("series")},
                          {"dropped", d.at("dropped")}});
  }
  desc["panels"] = panels;
  return {script + "unset multiplot\n", desc};
}

namespace {

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) |
                       (static_cast<unsigned char>(in[i + 1]) << 8) |
                       static_cast<unsigned char>(in[i + 2]);
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += t[v & 63];
  }
  if (i < in.size()) {
    unsigned v = static_cast<unsigned char>(in[i]) << 16;
    if (i + 1 < in.size()) v |= static_cast<unsigned char>(in[i + 1]) << 8;
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += i + 1 < in.size() ? t[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// Starts a program found on PATH with stdout and stderr to a file; returns its pid (-1: could
// not start).
pid_t start_program(const std::vector<std::string>& argv, const fs::path& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0].c_str(), &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

// Waits for a started program; its exit status (-1: it did not exit normally).
int wait_program(pid_t pid) {
  if (pid < 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

const char* kCss = R"CSS(
body{font-family:system-ui,-apple-system,"DejaVu Sans",sans-serif;margin:0;color:#1d2330;background:#fff}
main{max-width:1100px;margin:0 auto;padding:1em 2em 4em}
h1{font-size:1.6em;margin-bottom:.2em} h2{border-bottom:2px solid #dde;padding-bottom:.2em;margin-top:2em}
h3{margin-top:1.5em} nav{background:#f3f4f8;padding:.6em 2em;position:sticky;top:0;border-bottom:1px solid #dde;font-size:.92em}
nav a{margin-right:1em;color:#2a4a9a;text-decoration:none}
table{border-collapse:collapse;margin:.6em 0 1.2em;font-size:.88em}
th,td{border:1px solid #d5d8e0;padding:.25em .55em;text-align:left;vertical-align:top}
th{background:#f3f4f8} td.num{text-align:right;font-variant-numeric:tabular-nums}
.passed{background:#e3f4e1}.failed{background:#fbe3e1}.unhealthy{background:#fff0c8}.skipped{background:#eceef2}.error{background:#f3d6f0}
.banner{background:#fff4d6;border:1px solid #e9c96b;padding:.6em 1em;margin:1em 0;font-weight:600}
.warn{background:#fbe3e1;border:1px solid #d99;padding:.5em 1em;margin:.6em 0}
figure{margin:1em 0 1.6em} figure img{max-width:100%;border:1px solid #e2e4ea}
figcaption{font-size:.88em;color:#445;max-width:760px}
code{background:#f3f4f8;padding:0 .25em;font-size:.9em} details{margin:.5em 0 1em}
.claim{border-left:4px solid #8aa0d6;padding:.1em 1em;margin:1em 0;background:#f8f9fc}
.small{font-size:.85em;color:#556}
)CSS";

// Checks, once the page has loaded, that every plot decoded and drew: each <img class=plot> must
// be complete with a natural width, and drawn onto a canvas it must show at least three colours
// with some pixels off the background. The result goes into data attributes of <body> and the
// title, where a headless browser (the report test) reads it back; script errors are recorded
// the same way.
const char* kScript = R"JS(
(function(){
  var errors = [];
  function note(msg){ errors.push(String(msg)); document.body.setAttribute('data-errors', JSON.stringify(errors)); }
  window.addEventListener('error', function(e){ note(e.message || 'error'); });
  function check(){
    var imgs = document.querySelectorAll('img.plot');
    var drawn = 0, blank = 0, broken = 0;
    for (var k = 0; k < imgs.length; k++) {
      var img = imgs[k];
      if (!img.complete || img.naturalWidth === 0) { broken++; img.setAttribute('data-drawn', 'broken'); continue; }
      var c = document.createElement('canvas');
      c.width = img.naturalWidth; c.height = img.naturalHeight;
      var g = c.getContext('2d');
      g.drawImage(img, 0, 0);
      var px = new Uint32Array(g.getImageData(0, 0, c.width, c.height).data.buffer);
      var n = px.length, need = Math.ceil(0.005 * n), bg = px[0], seen = new Set(), off = 0;
      // Stops as soon as the image has shown three colours and enough pixels off the background.
      for (var i = 0; i < n && (seen.size < 3 || off <= need); i++) {
        seen.add(px[i]);
        if (px[i] !== bg) off++;
      }
      var colours = seen.size;
      var ok = colours >= 3 && off > need;
      if (ok) drawn++; else blank++;
      img.setAttribute('data-drawn', ok ? 'yes' : 'blank');
      img.setAttribute('data-colours', colours);
    }
    var b = document.body;
    b.setAttribute('data-plots-total', imgs.length);
    b.setAttribute('data-plots-drawn', drawn);
    b.setAttribute('data-plots-blank', blank);
    b.setAttribute('data-plots-broken', broken);
    b.setAttribute('data-report-checked', 'yes');
    document.title = document.title + ' [plots drawn ' + drawn + '/' + imgs.length + ']';
  }
  window.addEventListener('load', function(){ try { check(); } catch (e) { note(e); } });
})();
)JS";

class HtmlBuilder final : public ReportBuilder {
 public:
  HtmlBuilder(const fs::path& plot_dir, bool gnuplot) : plot_dir_(plot_dir), gnuplot_(gnuplot) {}
  void heading(const std::string& t) override { html_ += "<h3>" + html_escape(t) + "</h3>\n"; }
  void text(const std::string& t) override { html_ += "<p>" + html_escape(t) + "</p>\n"; }
  void html(const std::string& raw) override { html_ += raw; }
  void table(const std::vector<std::string>& header,
             const std::vector<std::vector<std::string>>& rows) override {
    html_ += "<table><tr>";
    for (const auto& h : header) html_ += "<th>" + html_escape(h) + "</th>";
    html_ += "</tr>\n";
    for (const auto& r : rows) {
      html_ += "<tr>";
      for (const auto& c : r) {
        const std::string cls =
            c == "passed" || c == "failed" || c == "unhealthy" || c == "skipped" || c == "error"
                ? " class=\"" + c + "\""
                : "";
        html_ += "<td" + cls + ">" + html_escape(c) + "</td>";
      }
      html_ += "</tr>\n";
    }
    html_ += "</table>\n";
  }
  // Figures are drawn by gnuplot processes running concurrently (as many as there are cores);
  // the HTML holds a marker for each until finish() has collected them all.
  void plot(const Plot& p) override {
    ++plots_;
    if (!gnuplot_) {
      html_ += "<div class=\"warn\">Figure \"" + html_escape(p.caption) +
               "\" not drawn: gnuplot was not found on PATH (Debian: gnuplot-nox).</div>\n";
      ++failed_;
      return;
    }
    fs::create_directories(plot_dir_);
    Pending f;
    f.name = p.name;
    f.caption = p.caption;
    f.width = p.width;
    f.gp = plot_dir_ / (p.name + ".gp");
    f.png = plot_dir_ / (p.name + ".png");
    f.log = plot_dir_ / (p.name + ".log");
    std::string script = "set terminal pngcairo size " + std::to_string(p.width) + "," +
                         std::to_string(p.height) + " enhanced font 'DejaVu Sans,10'\n";
    // A file name is not text to typeset: quoted, not escaped.
    std::string file = "'";
    for (char c : f.png.string()) {
      if (c == '\'') file += '\'';
      file += c;
    }
    script += "set output " + file + "'\n";
    for (const auto& [name, rows] : p.data) {
      script +=
          "$" + name + " << EOD\n" + (rows.empty() ? std::string("NaN NaN\n") : rows) + "EOD\n";
    }
    if (p.series.empty() && p.panels.empty()) {
      script += p.script + "\nunset output\n";
    } else {
      const auto [body, desc] = structured_plot_script(p);
      script += body + "unset output\n";
      write_file_atomic(plot_dir_ / (p.name + ".json"), desc.dump(1) + "\n");
    }
    write_file_atomic(f.gp, script);
    std::error_code ec;
    fs::remove(f.png, ec);
    // Keep at most `cores` gnuplot processes running.
    std::size_t running = 0;
    for (const auto& q : pending_) running += !q.done;
    if (running >= slots_) collect_oldest();
    f.pid = start_program({"gnuplot", f.gp.string()}, f.log);
    f.marker = "\x01FIGURE" + std::to_string(pending_.size()) + "\x01";
    html_ += f.marker;
    pending_.push_back(std::move(f));
  }

  // Waits for every figure and puts each (or why it failed) in place of its marker.
  void finish(std::string& html) {
    for (auto& f : pending_) {
      if (!f.done) collect(f);
    }
    for (const auto& f : pending_) {
      const auto at = html.find(f.marker);
      if (at != std::string::npos) html.replace(at, f.marker.size(), f.html);
    }
    pending_.clear();
  }

  void markdown(const std::string& line) override { md_ += line + "\n"; }

  std::string take_html() { return std::exchange(html_, std::string()); }
  std::string take_markdown() { return std::exchange(md_, std::string()); }
  int plots() const { return plots_; }
  int failed() const { return failed_; }

 private:
  struct Pending {
    std::string name, caption, marker, html;
    int width = 0;
    fs::path gp, png, log;
    pid_t pid = -1;
    bool done = false;
  };

  void collect_oldest() {
    for (auto& f : pending_) {
      if (!f.done) {
        collect(f);
        return;
      }
    }
  }

  void collect(Pending& f) {
    const int rc = wait_program(f.pid);
    f.done = true;
    std::string bytes;
    if (rc == 0 && fs::exists(f.png)) bytes = read_text_file(f.png);
    std::string why;
    if (rc != 0 || bytes.empty()) {
      why = "gnuplot failed (" + std::to_string(rc) +
            "): " + (fs::exists(f.log) ? read_text_file(f.log).substr(0, 600) : std::string());
    } else if (png_support()) {
      const auto st = png_stats(bytes);
      if (!st.drawn()) {
        why = "the image is blank (" + std::to_string(st.distinct_colours) + " colours)";
      }
    }
    if (!why.empty()) {
      ++failed_;
      f.html = "<div class=\"warn\">Figure \"" + html_escape(f.name) +
               "\" could not be drawn: " + html_escape(why) + "</div>\n";
      return;
    }
    std::error_code ec;
    fs::remove(f.log, ec);
    f.html = "<figure><img class=\"plot\" alt=\"" + html_escape(f.name) + "\" width=\"" +
             std::to_string(f.width) + "\" src=\"data:image/png;base64," + base64(bytes) +
             "\"><figcaption>" + html_escape(f.caption) + " <span class=\"small\">(plots/" +
             html_escape(f.name) + ".gp)</span></figcaption></figure>\n";
  }

  std::vector<Pending> pending_;
  std::size_t slots_ = std::max(1u, std::thread::hardware_concurrency());
  fs::path plot_dir_;
  bool gnuplot_;
  std::string html_, md_;
  int plots_ = 0, failed_ = 0;
};

std::string td(const std::string& s, const std::string& cls = "") {
  return "<td" + (cls.empty() ? std::string() : " class=\"" + cls + "\"") + ">" + html_escape(s) +
         "</td>";
}

std::string status_counts(const json& c) {
  std::string s;
  for (const char* k : {"passed", "failed", "measured", "unhealthy", "skipped", "error"}) {
    const int n = c.value(k, 0);
    if (n) s += (s.empty() ? "" : ", ") + std::to_string(n) + " " + k;
  }
  return s.empty() ? "no cases" : s;
}

}  // namespace

bool gnuplot_available() {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (!dir.empty() && ::access((fs::path(dir) / "gnuplot").c_str(), X_OK) == 0) return true;
  }
  return false;
}

void write_report(const fs::path& dir, const json& doc) {
  const bool gp = gnuplot_available();
  HtmlBuilder b(dir / "plots", gp);
  const auto& run = doc.value("run", json::object());
  const bool quick = run.value("quick", false);
  const auto& prov = doc.at("provenance");
  const auto& cases = doc.at("cases");

  // Engines in order of first appearance.
  std::vector<std::string> engines;
  for (const auto& r : cases) {
    const std::string e = r.at("engine").get<std::string>();
    if (std::find(engines.begin(), engines.end(), e) == engines.end()) engines.push_back(e);
  }

  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      "<title>whirlbench validation report</title>\n<style>" +
      std::string(kCss) +
      "</style>\n</head><body>\n<nav><a href=\"#summary\">Summary</a>"
      "<a href=\"#claims\">Paper claims</a>";
  for (const auto& e : doc.at("experiments")) {
    const std::string n = e.at("name").get<std::string>();
    html += "<a href=\"#" + n + "\">" + n + "</a>";
  }
  html += "<a href=\"#provenance\">Provenance</a></nav>\n<main>\n";
  html += "<h1>whirlbench validation report</h1>\n<p class=\"small\">whirlbench " +
          html_escape(prov.value("whirlbench_version", std::string("?"))) + " (commit " +
          html_escape(prov.value("whirlbench_commit", std::string("?"))) + "), " +
          html_escape(run.value("date", prov.value("date", std::string()))) + ". Command: <code>" +
          html_escape(run.value("command", std::string())) + "</code></p>\n";
  if (quick) {
    html +=
        "<div class=\"banner\">This is the QUICK suite (--quick): the grids are shrunk so the "
        "whole suite runs in well under a minute. Run without --quick for the default grids."
        "</div>\n";
  }
  if (run.value("suite", std::string()) == "extended") {
    html +=
        "<div class=\"banner\">This is the EXTENDED suite (--suite extended): the sweeps an "
        "engine user tunes (solver iterations, shipped settings, the largest usable step, "
        "contact stiffness, facet counts, a dense start grid) on top of the default grids."
        "</div>\n";
  }
  if (run.contains("shard") && run.value("shard", std::string("1/1")) != "1/1") {
    html += "<div class=\"banner\">This is shard " +
            html_escape(run.at("shard").get<std::string>()) +
            " of a sharded run: join the shards with whirlbench merge.</div>\n";
  }
  if (!gp) {
    html +=
        "<div class=\"warn\">gnuplot was not found on PATH: the figures are missing from this "
        "report (install Debian's gnuplot-nox and run <code>whirlbench report DIR</code>).</div>\n";
  }

  // Summary: the cheapest setting that meets each tolerance, then pass counts (recommended and
  // stress settings apart), then every unhealthy case (harness/summary.hpp).
  const json sum = settings_summary(doc);
  std::string md = "# whirlbench validation summary\n\n";
  md += std::string("whirlbench ") + prov.value("whirlbench_version", std::string("?")) + " (" +
        prov.value("whirlbench_commit", std::string("?")) + "), " +
        run.value("date", std::string()) + (quick ? ", QUICK suite" : "") + ".\n\n";
  html += "<h2 id=\"summary\">Summary</h2>\n";
  // Engines found but not run by this suite (EngineInfo::suite_exclusion), with the reason.
  for (const auto& l : run.value("engines_left_out", json::array())) {
    const std::string line = "Not in this suite: " + l.value("engine", std::string()) + ", " +
                             l.value("reason", std::string()) +
                             " (run it with --suite extended or --engines " +
                             l.value("engine", std::string()) + ").";
    html += "<p class=\"note\">" + html_escape(line) + "</p>\n";
    md += line + "\n\n";
  }
  const std::string cheapest_intro =
      "Per engine and experiment, the cheapest setting that meets the experiment's tolerance "
      "(every case of that setting passed): the largest step h first, then the fewest solver "
      "iterations (recommended before stress settings, then by name). Its cost is the measured "
      "engine CPU time per simulated second over that setting's cases: a timing of this "
      "machine, outside the bit-identity of results. Stress settings: " +
      sum.at("stress_rule").get<std::string>() + ".";
  html += "<h3>Cheapest setting that meets the tolerance</h3>\n<p>" + html_escape(cheapest_intro) +
          "</p>\n<table><tr><th>engine</th><th>experiment</th><th>cheapest passing setting</th>"
          "<th>h</th><th>iterations</th><th>kind</th><th>cases</th>"
          "<th>CPU s per simulated s (timing)</th><th>settings passing / run</th></tr>\n";
  md += "## Cheapest setting that meets the tolerance\n\n" + cheapest_intro + "\n\n";
  md +=
      "| engine | experiment | cheapest passing setting | h | iterations | kind | cases | CPU s "
      "per simulated s (timing) | settings passing / run "
      "|\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : sum.at("cheapest")) {
    const json& best = c.at("best");
    const std::string frac = std::to_string(c.at("settings_passing").get<int>()) + " / " +
                             std::to_string(c.at("settings_tried").get<int>());
    std::vector<std::string> cells;
    if (best.is_null()) {
      cells = {c.at("engine").get<std::string>(),
               c.at("experiment").get<std::string>(),
               c.at("settings_tried").get<int>() ? "none meets the tolerance" : "no case ran",
               "",
               "",
               "",
               "",
               "",
               frac};
    } else {
      const double cost = number_at(best, "engine_cpu_s_per_simulated_s");
      const bool exact = best.value("exact_integrator", false);  // no solver iterations
      cells = {c.at("engine").get<std::string>(),
               c.at("experiment").get<std::string>(),
               best.at("label").get<std::string>(),
               step_label(number_at(best, "h_over_T")),
               exact ? std::string("-") : std::to_string(best.at("iterations").get<int>()),
               best.at("stress").get<bool>()
                   ? "stress (" + best.at("stress_reason").get<std::string>() + ")"
                   : std::string("recommended"),
               std::to_string(best.at("cases").get<int>()),
               std::isfinite(cost) ? fmt_g(cost, 3) : std::string("n/a"),
               frac};
    }
    const std::string cls = best.is_null() ? "failed" : "passed";
    html += "<tr>";
    for (std::size_t i = 0; i < cells.size(); ++i)
      html += td(cells[i], i == 2 ? cls : std::string());
    html += "</tr>\n";
    md += "|";
    for (const auto& x : cells) md += " " + x + " |";
    md += "\n";
  }
  html += "</table>\n";

  const std::string counts_intro =
      "Cases per engine and experiment, recommended and stress settings counted apart. A case "
      "passes when every gating check is within the tolerance its experiment states (listed with "
      "its reason in each section). Unhealthy: the run's numbers cannot be used (not finite, "
      "blow-up, tunnelling, energy gain, engine failure); skipped: the engine cannot do what the "
      "case asks. Informational experiments measure without a verdict: their cases are counted "
      "as measured, never as passed.";
  html += "<h3>Cases</h3>\n<p>" + html_escape(counts_intro) + "</p>\n<table><tr><th>engine</th>";
  md += "\n## Cases\n\n" + counts_intro + "\n\n| engine |";
  for (const auto& e : doc.at("experiments")) {
    html += "<th>" + html_escape(e.at("name").get<std::string>()) + "</th>";
    md += " " + e.at("name").get<std::string>() + " |";
  }
  html += "</tr>\n";
  md += "\n|---|";
  for (std::size_t i = 0; i < doc.at("experiments").size(); ++i) md += "---|";
  md += "\n";
  for (const auto& eng : engines) {
    html += "<tr><td>" + html_escape(eng) + "</td>";
    md += "| " + eng + " |";
    for (const auto& e : doc.at("experiments")) {
      const json* row = nullptr;
      for (const auto& c : sum.at("counts")) {
        if (c.at("engine") == eng && c.at("experiment") == e.at("name")) row = &c;
      }
      std::string text, cls = "skipped";
      if (!row) {
        text = "no cases";
      } else if (row->at("informational").get<bool>()) {
        const auto& m = row->at("measured");
        text = "informational: " + status_counts(m);
        cls = m.value("unhealthy", 0) ? "unhealthy" : "";
      } else {
        const auto& r = row->at("recommended");
        const auto& st = row->at("stress");
        if (!r.empty()) text += "recommended: " + status_counts(r);
        if (!st.empty())
          text += std::string(text.empty() ? "" : "; ") + "stress: " + status_counts(st);
        cls = r.value("unhealthy", 0) || st.value("unhealthy", 0) ? "unhealthy"
              : r.value("failed", 0)                              ? "failed"
              : r.value("passed", 0)                              ? "passed"
                                                                  : "skipped";
      }
      html += td(text, cls);
      md += " " + text + " |";
    }
    html += "</tr>\n";
    md += "\n";
  }
  html += "</table>\n";

  // The unhealthy runs (numerical failures), then the cases in error (faults of the harness or
  // of an engine's code): each with its reason and the command that reproduces it alone.
  auto case_list = [&](const json& bad, const std::string& title, const std::string& none,
                       const std::string& what) {
    html += "<h3>" + title + "</h3>\n";
    md += "\n## " + title + "\n\n";
    if (bad.empty()) {
      html += "<p>" + none + "</p>\n";
      md += none + "\n";
      return;
    }
    html += "<p>" + std::to_string(bad.size()) + " " + what +
            ", each with its reason and the command that reproduces it alone.</p>\n<table><tr>"
            "<th>engine</th><th>experiment</th><th>case</th><th>reason</th><th>reproduce</th>"
            "</tr>\n";
    md += "| engine | experiment | case | reason | reproduce |\n|---|---|---|---|---|\n";
    for (const auto& u : bad) {
      auto cell = [](std::string x) {
        for (auto& ch : x)
          if (ch == '|' || ch == '\n') ch = ' ';
        return x;
      };
      html += "<tr>" + td(u.at("engine").get<std::string>()) +
              td(u.at("experiment").get<std::string>()) + td(u.at("label").get<std::string>()) +
              td(u.at("reason").get<std::string>()) + "<td><code>" +
              html_escape(u.at("command").get<std::string>()) + "</code></td></tr>\n";
      md += "| " + u.at("engine").get<std::string>() + " | " +
            u.at("experiment").get<std::string>() + " | " + cell(u.at("label").get<std::string>()) +
            " | " + cell(u.at("reason").get<std::string>()) + " | `" +
            u.at("command").get<std::string>() + "` |\n";
    }
    html += "</table>\n";
  };
  case_list(sum.at("unhealthy"), "Unhealthy cases", "None: every run's numbers are usable.",
            "runs whose numbers cannot be used");
  case_list(sum.at("error"), "Cases in error", "None: every case ran to a verdict.",
            "cases without a verdict (an exception, a worker that died twice, an unreadable "
            "reply); <code>--resume</code> runs them again");
  // Engines and settings.
  html +=
      "<h3>Engines</h3>\n<table><tr><th>engine</th><th>version</th><th>precision</th>"
      "<th>variants (first: the default)</th><th>Coulomb friction</th><th>limitations</th></tr>\n";
  for (const auto& e : prov.value("engines", json::array())) {
    std::string vars, lims;
    std::string coulomb;
    for (const auto& v : e.value("variants", json::array())) {
      if (!v.is_object()) {  // documents written before capabilities were per variant
        vars += (vars.empty() ? "" : ", ") + v.get<std::string>();
        continue;
      }
      const std::string n = v.value("name", std::string());
      const std::string shown = n.empty() ? std::string("(one)") : n;
      vars += (vars.empty() ? "" : ", ") + shown + " (" + v.value("contact_law", std::string()) +
              (v.value("engine_defaults", false)
                   ? ", the engine's own contact defaults, measured beside the matched settings"
                   : "") +
              ")";
      coulomb += (coulomb.empty() ? "" : ", ") + (n.empty() ? std::string() : shown + ": ") +
                 (v.value("coulomb_friction", true) ? "yes" : "no");
    }
    if (coulomb.empty() && e.contains("coulomb_friction")) {
      coulomb = e.at("coulomb_friction").get<bool>() ? "yes" : "no";
    }
    for (const auto& v : e.value("limitations", json::array()))
      lims += (lims.empty() ? "" : "; ") + v.get<std::string>();
    html += "<tr>" + td(e.value("name", std::string())) + td(e.value("version", std::string())) +
            td(e.value("precision", std::string())) + td(vars) +
            td(coulomb.empty() ? std::string("not recorded") : coulomb) + "<td><details><summary>" +
            std::to_string(e.value("limitations", json::array()).size()) + " stated</summary>" +
            html_escape(lims) + "</details></td></tr>\n";
  }
  html += "</table>\n";

  // Paper claims.
  const json claims = paper_claims(doc);
  html +=
      "<h2 id=\"claims\">Paper claims</h2>\n<p>Computed from this run's results: each claim of "
      "the paper with what the rigid closed forms, the reference integrator at the same "
      "kappa, and each engine show. <em>reference engine</em> is the exact integrator run as an "
      "engine plugin through the same observer, bisection and grid as every engine (a check of "
      "the measurement chain); <em>reference integrator</em> is the same integrator called "
      "directly as the yardstick the engines are scored against (onset: a finer bisection). A "
      "finding from an engine that fails the claim's precondition (Coulomb friction) is shown as "
      "<em>not evidence</em>, with the reason.</p>\n";
  md += "\n## Paper claims (computed from the results)\n\n";
  for (const auto& c : claims) {
    html += "<div class=\"claim\"><h3>" + html_escape(c.at("claim").get<std::string>()) +
            "</h3>\n<p>" + html_escape(c.at("how").get<std::string>()) +
            "</p>\n<table><tr><th>source</th><th>verdict</th><th>why not evidence</th>"
            "<th>evidence</th></tr>\n";
    md += "### " + c.at("claim").get<std::string>() + "\n\n";
    for (const auto& f : c.at("findings")) {
      const std::string why = f.value("reason", std::string());
      html += "<tr>" + td(f.at("source").get<std::string>()) +
              td(f.at("verdict").get<std::string>()) + td(why) +
              td(f.at("evidence").get<std::string>()) + "</tr>\n";
      md += "- **" + f.at("source").get<std::string>() +
            "**: " + f.at("verdict").get<std::string>() +
            (why.empty() ? std::string() : " because " + why) + " (" +
            f.at("evidence").get<std::string>() + ")\n";
    }
    html += "</table></div>\n";
    md += "\n";
  }

  // Experiments.
  for (const auto& e : doc.at("experiments")) {
    const std::string name = e.at("name").get<std::string>();
    const Experiment* x = find_experiment(name);
    std::vector<json> recs;
    for (const auto& r : cases) {
      if (r.at("experiment") == name) recs.push_back(r);
    }
    html += "<h2 id=\"" + html_escape(name) + "\">" + html_escape(name) + "</h2>\n<p>" +
            html_escape(e.at("description").get<std::string>()) +
            "</p>\n<p>Cases: " + html_escape(status_counts(e.at("counts"))) + ".</p>\n";
    // Grid and tolerances.
    html += "<details open><summary>Grid" + std::string(quick ? " (quick suite)" : "") +
            " and tolerances</summary><table><tr><th>parameter</th><th>value</th></tr>\n";
    for (const auto& [k, v] : e.at("params").items())
      html += "<tr>" + td(k) + td(v.dump()) + "</tr>";
    html += "<tr>" + td("scene") + td(e.at("scene_params").dump()) + "</tr></table>\n";
    html += "<table><tr><th>tolerance</th><th>value</th><th>gating</th><th>reason</th></tr>\n";
    for (const auto& t : e.at("tolerances")) {
      html += "<tr>" + td(t.at("name").get<std::string>()) +
              td(fmt_g(t.at("value").get<double>()) + " " + t.at("unit").get<std::string>()) +
              td(t.at("gating").get<bool>() ? "yes" : "no (informational)") +
              td(t.at("reason").get<std::string>()) + "</tr>\n";
    }
    html += "</table></details>\n";
    if (x && !recs.empty()) {
      try {
        x->report(b, e, recs);
      } catch (const std::exception& ex) {
        b.html("<div class=\"warn\">This section could not be drawn: " + html_escape(ex.what()) +
               "</div>\n");
      }
      html += b.take_html();
      const std::string emd = b.take_markdown();
      if (!emd.empty()) md += "## " + name + "\n\n" + emd + "\n";
    }
    // Every case with its command.
    html += "<details><summary>All " + std::to_string(recs.size()) +
            " cases (status, headline error, command that reproduces each alone)</summary>"
            "<table><tr><th>engine</th><th>case</th><th>status</th><th>error</th><th>reason</th>"
            "<th>command</th></tr>\n";
    for (const auto& r : recs) {
      const auto st = r.at("status").get<std::string>();
      html += "<tr>" + td(r.at("engine").get<std::string>()) +
              td(r.at("label").get<std::string>()) + td(st, st) +
              td(fmt_g(number_at(r.at("errors"), "primary"), 3)) +
              td(r.at("reason").get<std::string>()) + "<td><code>" +
              html_escape(r.at("command").get<std::string>()) + "</code></td></tr>\n";
    }
    html += "</table></details>\n";
  }

  // Provenance.
  html += "<h2 id=\"provenance\">Provenance</h2>\n<table>";
  html += "<tr>" + td("whirlbench") +
          td(prov.value("whirlbench_version", std::string()) + " commit " +
             prov.value("whirlbench_commit", std::string())) +
          "</tr>";
  html += "<tr>" + td("compiler") + td(prov.value("compiler", std::string())) + "</tr>";
  const auto& m = prov.value("machine", json::object());
  html += "<tr>" + td("machine") +
          td(m.value("sysname", std::string()) + " " + m.value("release", std::string()) + " " +
             m.value("machine", std::string()) + ", " + m.value("cpu", std::string()) + " (" +
             m.value("nodename", std::string()) + ")") +
          "</tr>";
  html += "<tr>" + td("run") + td(run.dump()) + "</tr></table>\n";
  // Every engine setting used: per engine, each setting the engine reported (settings_used) with
  // the distinct values it took over this run's cases.
  {
    std::map<std::string, std::map<std::string, std::set<std::string>>> used;
    for (const auto& r : cases) {
      const json su = r.value("settings_used", json::object());
      for (const auto& [k, v] : su.items()) {
        used[r.at("engine").get<std::string>()][k].insert(v.is_string() ? v.get<std::string>()
                                                                        : v.dump());
      }
    }
    html +=
        "<h3>Engine settings used</h3>\n<p class=\"small\">Every setting each engine reported "
        "using (settings_used of each case in results.json), with the distinct values it took in "
        "this run.</p>\n<table><tr><th>engine</th><th>setting</th><th>values</th></tr>\n";
    for (const auto& [eng, settings] : used) {
      for (const auto& [k, values] : settings) {
        std::string v;
        int n = 0;
        for (const auto& x : values) {
          if (++n > 8) break;
          v += (v.empty() ? "" : ", ") + x;
        }
        if (values.size() > 8) v += ", ... (" + std::to_string(values.size()) + " distinct values)";
        html += "<tr>" + td(eng) + td(k) + td(v) + "</tr>\n";
      }
    }
    html += "</table>\n";
  }
  b.finish(html);  // every figure drawn (or its failure stated) before they are counted
  html +=
      "<p class=\"small\">Every case's settings as the engine used them are in results.json "
      "(settings_used). Figures: " +
      std::to_string(b.plots()) + " drawn by gnuplot" +
      (b.failed() ? ", " + std::to_string(b.failed()) + " FAILED" : std::string()) + ".</p>\n";
  html += "</main>\n<script>" + std::string(kScript) + "</script>\n</body></html>\n";
  write_file_atomic(dir / "report.html", html);
  md += "\nFull report: report.html. Results: results.json, csv/.\n";
  write_file_atomic(dir / "summary.md", md);
}

}  // namespace whirlbench::harness
