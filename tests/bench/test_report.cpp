// Purpose: the report as a user sees it. A small quick run's report.html must be one
// self-contained file (every image inlined, nothing fetched), hold a figure of every kind the
// experiments promise, say it is the quick suite, and come with summary.md. Rendered by headless
// Chromium, the page's own script must find every plot decoded and drawn (each <img> complete
// with a natural width, and drawn onto a canvas showing at least three colours with pixels off
// the background), the page must log no script error, and the screenshot must not be blank. A
// missing gnuplot must be said in the report, not fail it. Skips loudly without Chromium.
#include <gtest/gtest.h>

#include <vector>

#include "cli_support.hpp"
#include "harness/json_util.hpp"
#include "harness/png.hpp"

using namespace wbtest;

namespace {

constexpr const char* kChromium = "/usr/bin/chromium";

// Values of name="..." in order (a plain scan: std::regex recurses per character and overflows
// the stack on megabytes of base64).
std::vector<std::string> attributes(const std::string& html, const std::string& name) {
  std::vector<std::string> out;
  const std::string key = " " + name + "=\"";
  for (auto p = html.find(key); p != std::string::npos; p = html.find(key, p + 1)) {
    const auto start = p + key.size();
    const auto end = html.find('"', start);
    if (end == std::string::npos) break;
    out.push_back(html.substr(start, end - start));
  }
  return out;
}

std::string attribute(const std::string& html, const std::string& name) {
  const auto v = attributes(html, name);
  return v.empty() ? std::string("<absent>") : v.front();
}

class Report : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fresh_path("report");
    // Every experiment (both onset starts), the reference engine, tiny grids; the report is
    // written at the end of the run.
    status_ =
        sh(wb_command() +
           " run --engines reference --quick "
           "--set restitution.eta=0.1,0.4 --set restitution.h_over_T=0.05 "
           "--set sticking.points=3 --set onset.iterations=2 --set onset.reference_iterations=3 "
           "--set transients.Omega_bar_0=2.0,1.4 --set evolution.vary_mu=0.2 "
           "--set evolution.vary_eta=0.005 --set evolution.vary_omegaB_over_omega=1.15,4 "
           "--set evolution.vary_xi=0.1 --set evolution.map_u0=0.5 "
           "--set evolution.map_v0=0.0,1.0 --set evolution.tau_max=40 "
           "--set convergence.h_over_T=0.1,0.05 --set convergence.timing_simulated_s=0.01 "
           "--out '" +
           dir_.string() + "' 2> '" + dir_.string() + ".log'");
    html_ = slurp(dir_ / "report.html");
  }
  // Headless Chromium with a fresh profile and no network services; returns its exit status.
  static int chromium(const std::string& what, const fs::path& out, const fs::path& log) {
    const fs::path profile = dir_.string() + "_profile_" + out.filename().string();
    fs::remove_all(profile);
    return sh(std::string("timeout 60 ") + kChromium +
              " --headless --no-sandbox --disable-gpu --disable-background-networking"
              " --disable-component-update --disable-sync --no-first-run --hide-scrollbars"
              " --enable-logging=stderr --v=0 --virtual-time-budget=10000 --user-data-dir='" +
              profile.string() + "' " + what + " 'file://" + (dir_ / "report.html").string() +
              "' > '" + out.string() + "' 2> '" + log.string() + "'");
  }
  static fs::path dir_;
  static int status_;
  static std::string html_;
};
fs::path Report::dir_;
int Report::status_ = -1;
std::string Report::html_;

}  // namespace

TEST_F(Report, IsOneSelfContainedFileWithEveryFigure) {
  ASSERT_EQ(status_, 0) << slurp(dir_.string() + ".log");
  ASSERT_FALSE(html_.empty());
  // Nothing to fetch: every src is a data URI, every href an anchor within the page.
  for (const auto& v : attributes(html_, "src")) {
    EXPECT_EQ(v.rfind("data:image/png;base64,", 0), 0u) << v.substr(0, 80);
  }
  for (const auto& v : attributes(html_, "href")) EXPECT_EQ(v.rfind("#", 0), 0u) << v;
  EXPECT_EQ(html_.find("<link"), std::string::npos);
  EXPECT_EQ(html_.find("http://"), std::string::npos);
  EXPECT_EQ(html_.find("https://"), std::string::npos);
  // A figure of every promised kind.
  for (const std::string fig :
       {"restitution_vs_eta", "restitution_error_vs_h", "sticking_tangential_map", "onset_rolling",
        "onset_sliding", "transients_Omega_bar", "evolution_orbits_mu", "evolution_outcome_map",
        "evolution_trends", "convergence_impact", "work_precision_impact"}) {
    EXPECT_NE(html_.find("alt=\"" + fig + "\""), std::string::npos) << fig;
  }
  EXPECT_EQ(html_.find("class=\"warn\""), std::string::npos) << "a figure failed to draw";
  EXPECT_NE(html_.find("QUICK suite"), std::string::npos);
  EXPECT_NE(html_.find("id=\"claims\""), std::string::npos);
  const std::string md = slurp(dir_ / "summary.md");
  EXPECT_NE(md.find("| engine |"), std::string::npos) << md;
  EXPECT_NE(md.find("Paper claims"), std::string::npos);
}

// One Chromium launch renders the page, writes the screenshot and dumps the DOM after the
// page's script has run.
TEST_F(Report, RendersInChromiumWithEveryPlotDrawnAndNoErrors) {
  if (!fs::exists(kChromium)) {
    GTEST_SKIP() << "Chromium is not installed at " << kChromium << ": the report was NOT rendered";
  }
  ASSERT_EQ(status_, 0) << slurp(dir_.string() + ".log");
  const fs::path dom = dir_.string() + "_dom.html", log = dir_.string() + "_chromium.log",
                 shot = dir_.string() + "_shot.png";
  ASSERT_EQ(
      chromium("--window-size=1280,2400 --screenshot='" + shot.string() + "' --dump-dom", dom, log),
      0)
      << slurp(log);
  const std::string page = slurp(dom);
  int figures = 0;
  for (auto p = html_.find("<img class=\"plot\""); p != std::string::npos;
       p = html_.find("<img class=\"plot\"", p + 1)) {
    ++figures;
  }
  ASSERT_GT(figures, 10);
  EXPECT_EQ(attribute(page, "data-report-checked"), "yes") << "the page's check did not run";
  EXPECT_EQ(attribute(page, "data-plots-total"), std::to_string(figures));
  EXPECT_EQ(attribute(page, "data-plots-drawn"), std::to_string(figures));
  EXPECT_EQ(attribute(page, "data-plots-blank"), "0");
  EXPECT_EQ(attribute(page, "data-plots-broken"), "0");
  EXPECT_EQ(attribute(page, "data-errors"), "<absent>");
  // Console messages reach Chromium's log as "CONSOLE(line)"; script errors say "Uncaught".
  const std::string l = slurp(log);
  EXPECT_EQ(l.find("Uncaught"), std::string::npos) << l;
  EXPECT_EQ(l.find(":CONSOLE("), std::string::npos) << l;

  if (!whirlbench::harness::png_support()) {
    GTEST_SKIP() << "built without libpng: the screenshot was written but NOT decoded";
  }
  const auto st = whirlbench::harness::png_stats(slurp(shot));
  ASSERT_TRUE(st.decoded) << st.error;
  EXPECT_EQ(st.width, 1280);
  EXPECT_EQ(st.height, 2400);
  // A blank or failed page has one or two colours; tables, antialiased text and the first
  // figures give hundreds. 64 colours and 5 % of the pixels off the page's background are far
  // below what the page shows and far above a blank one.
  EXPECT_GE(st.distinct_colours, 64);
  EXPECT_GT(st.non_background_fraction, 0.05);
}

TEST_F(Report, MissingGnuplotIsSaidNotFatal) {
  ASSERT_EQ(status_, 0);
  const fs::path copy = dir_.string() + "_nognuplot";
  fs::remove_all(copy);
  fs::create_directories(copy);
  fs::copy_file(dir_ / "results.json", copy / "results.json");
  const int rc = sh("PATH=/nonexistent '" + std::string(WHIRLBENCH_EXE) + "' report '" +
                    copy.string() + "' 2>/dev/null");
  EXPECT_EQ(rc, 0);
  const std::string h = slurp(copy / "report.html");
  EXPECT_NE(h.find("gnuplot was not found"), std::string::npos);
  EXPECT_EQ(h.find("<img class=\"plot\""), std::string::npos);
}
