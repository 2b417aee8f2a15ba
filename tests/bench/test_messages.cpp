// Purpose: the messages a user meets for these inputs say what is wrong, exactly: each once read
// as a neighbouring fault ("parameter 'x' = -nan" for a too-large --Omega0, "valid range [0, inf)"
// refusing 1e308, help saying (0, 1) where the limit is [1e-14, 1), "A subcommand is required"
// for an unknown one, "missing key 'mass'" for a directory, a hang on /dev/zero, an all-null
// output without a note).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include "cli_support.hpp"

using namespace wbtest;

namespace {

const std::string kSim = "reference simulate --mu .2 --eta .1 --xi .1 --omega-bar 2 --kappa 1e4";

void expect_refused(const Result& r, const std::string& message) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "whirlbench: " + message + "\n");
}

}  // namespace

TEST(Messages, Omega0BeyondTheGap) {
  const auto d = fresh_dir("msg_omega0");
  expect_refused(run_wb(kSim + " --Omega0 1e300", d),
                 "parameter '--Omega0' = 1e+300 is invalid: valid range 1 < |Omega0| <= sqrt(4 + "
                 "2 kappa) = 141.435 (contact needs Omega_bar^2 > 1, eq 16; the static penetration "
                 "at most the gap R - r), finite");
  // The end of the range is accepted (the penetration equals the gap).
  EXPECT_EQ(run_wb(kSim + " --Omega0 141.43 --tau-max 0.01", d).status, 0);
}

TEST(Messages, MuOutOfItsStatedRange) {
  const auto d = fresh_dir("msg_mu");
  expect_refused(run_wb("reference simulate --mu 1e308 --eta .1 --xi .1 --omega-bar 2 --kappa 1e4 "
                        "--Omega0 1.5",
                        d),
                 "parameter '--mu' = 1e308 is invalid: valid range [0, 100], finite");
}

TEST(Messages, HelpStatesTheRangeTheCheckUses) {
  const auto d = fresh_dir("msg_rtol");
  const auto help = run_wb("reference simulate --help", d);
  EXPECT_NE(help.out.find("relative tolerance of the contact phases [[1e-14, 1), finite]"),
            std::string::npos)
      << help.out;
  expect_refused(run_wb(kSim + " --Omega0 1.5 --rtol 1e-15", d),
                 "parameter '--rtol' = 1e-15 is invalid: valid range [1e-14, 1), finite");
  // The help's lower end is accepted.
  EXPECT_EQ(run_wb(kSim + " --Omega0 1.5 --rtol 1e-14 --tau-max 0.01", d).status, 0);
}

TEST(Messages, UnknownCommandIsNamed) {
  const auto d = fresh_dir("msg_bogus");
  expect_refused(
      run_wb("reference bogus", d),
      "unknown command 'whirlbench reference bogus' (valid: restitution, impact, flight, "
      "sequence, precession-limit, precession-rate, simulate)");
  expect_refused(
      run_wb("bogus", d),
      "unknown command 'whirlbench bogus' (valid: reference, list, engines, run, report, "
      "merge, compare, recipe)");
}

TEST(Messages, SceneMustBeARegularFileOfBoundedSize) {
  const auto d = fresh_dir("msg_scene");
  expect_refused(run_wb("reference restitution --eta .1 --scene " + quote(d), d),
                 "scene file '" + d.string() + "' is a directory, not a regular file");
  // /dev/zero once hung the reader (it never ends).
  expect_refused(run_wb("reference restitution --scene /dev/zero", d),
                 "scene file '/dev/zero' is a character device, not a regular file");
  const auto big = d / "big.toml";
  std::ofstream(big) << std::string((1u << 20) + 1, '#');
  expect_refused(run_wb("reference restitution --scene " + quote(big), d),
                 "scene file '" + big.string() +
                     "' is 1048577 bytes; at most 1048576 bytes are "
                     "read");
  expect_refused(run_wb("reference restitution --scene " + quote(d / "none.toml"), d),
                 "scene file '" + (d / "none.toml").string() + "' does not exist");
}

TEST(Messages, SubnormalMuExplainsTheMissingLimit) {
  const auto d = fresh_dir("msg_subnormal");
  const auto r = run_wb("reference precession-limit --mu 1e-310 --xi .1", d);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_TRUE(j.at("omega_bar_lim").is_null());
  EXPECT_EQ(j.at("note"),
            "mu = 1e-310 is so small that xi / mu = 0.1 / 1e-310 overflows a double (it exceeds "
            "1.8e308): eq 20's limit is beyond any finite spin, as for mu = 0");
  EXPECT_FALSE(j.contains("alpha"));
}

TEST(Messages, SceneFileGivenToConfigSaysWhatToWrite) {
  const auto d = fresh_dir("msg_config_scene");
  const auto scene = d / "my-scene.toml";
  std::ofstream(scene) << "mass = 1.0\ndisk_radius = 0.5\nbore_radius = 0.6\n"
                          "contact_stiffness = 1e6\ncontact_damping = 0.1\nfriction = 0.2\n"
                          "spin = -4.0\nbending_frequency = 10.0\nbending_damping = 0.1\n";
  expect_refused(
      run_wb("run --config " + quote(scene) + " --out " + quote(d / "o"), d),
      "parameter '--config' = " + scene.string() +
          " is invalid: valid range a run configuration: tables [scene] and [EXPERIMENT] "
          "(`whirlbench run --help`), not a scene file; for this scene write [scene] mass = 1, "
          "gap = 0.1, bending_frequency = 10, radius_ratio = 5, kappa = 10000 (friction, damping "
          "and spin are each experiment's parameters: --set restitution.eta=..., see `whirlbench "
          "list`), or give the file to `whirlbench reference ... --scene`");
  EXPECT_FALSE(fs::exists(d / "o"));
  expect_refused(run_wb("run --config /dev/zero", d),
                 "--config file '/dev/zero' is a character device, not a regular file");
}

// An output file is written to a temporary file renamed over the destination: an existing pipe
// (or device: /dev/full once became a regular file this way when run as root) is refused, and
// stays what it was.
TEST(Messages, OutputMustBeARegularFile) {
  const auto d = fresh_dir("msg_output_fifo");
  const auto pipe = d / "pipe";
  ASSERT_EQ(::mkfifo(pipe.c_str(), 0644), 0);
  expect_refused(run_wb("reference simulate --mu 0 --eta 0 --xi 0 --omega-bar 2 --kappa 1e4 "
                        "--Omega0 1.5 --tau-max 1 --trajectory " +
                            quote(pipe),
                        d),
                 "output file '" + pipe.string() +
                     "' is a pipe, not a regular file (outputs are written whole: a temporary "
                     "file renamed over the destination)");
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(pipe)));
}
