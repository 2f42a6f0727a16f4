// The rstep program end to end: runs the built binary (RSTEP_BINARY) through the shell and
// checks exit codes, stdout, stderr and the files written. No test needs gnuplot: the runs
// that write outputs hide it (PATH without it) unless they check the plots themselves.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "rstep/experiments/report.hpp"
#include "temp_dir.hpp"

namespace {

using namespace rstep::test;  // NOLINT(google-build-using-namespace): the helpers of cli_support
using rstep::test::rstep;     // hides the namespace rstep for unqualified calls

const std::string kPublishedFile = RSTEP_SHARED_DIR "/data/lipm_example/zmp_ref.csv";

// ---------------------------------------------------------------------------------------------
// The program

TEST(Cli, HelpListsTheCommands) {
  const Outcome r = rstep("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* command : {"gains", "lipm-example", "demo"}) {
    EXPECT_NE(r.out.find(command), std::string::npos) << command;
  }
}

TEST(Cli, WithoutACommandPrintsHelpAndExits2) {
  const Outcome r = rstep("");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("lipm-example"), std::string::npos);
}

TEST(Cli, PrintsItsVersion) {
  const Outcome r = rstep("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out.rfind("rstep ", 0), 0u) << r.out;
}

TEST(Cli, UnknownCommandExits2) {
  const Outcome r = rstep("no-such-command");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
}

// ---------------------------------------------------------------------------------------------
// rstep gains

TEST(CliGains, PrintsEveryGainAsJsonInFullPrecision) {
  const Outcome r = rstep("gains");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = parseJson(r.out);
  ASSERT_EQ(j.kind, Json::kObject);
  const std::vector<std::string> first_six(j.keys.begin(), j.keys.begin() + 6);
  EXPECT_EQ(first_six, (std::vector<std::string>{"Gi", "Gx", "Gd", "L", "Ge", "residual"}));

  // The reference gains of the paper's published example (section VI-A).
  EXPECT_NEAR(j["Gi"].number, -94.215686369793, 1e-9 * 94.215686369793);
  ASSERT_EQ(j["Gx"].items.size(), 3u);
  EXPECT_NEAR(j["Gx"].items[0].number, -3563.7824510997, 1e-9 * 3563.7824510997);
  ASSERT_EQ(j["Gd"].items.size(), 100u);
  EXPECT_NEAR(j["Gd"].items[99].number, 0.5327157772, 1e-8 * 0.5327157772);
  expectRowsOf(j["L"], 3, 2, "L");
  EXPECT_NEAR(j["L"].items[0].items[0].number, 0.631164332, 1e-8);
  expectRowsOf(j["Ge"], 100, 3, "Ge");  // t0 = 2..101
  EXPECT_NEAR(j["Ge"].items[0].items[0].number, 1.0968973877, 1e-9 * 1.0968973877);
  EXPECT_NEAR(j["Ge"].items[99].items[0].number, 6689.8383786, 1e-9 * 6689.8383786);
  EXPECT_LT(j["residual"].number, 1e-12);

  // Full precision: 17 significant digits, so the text reads back as the same double.
  EXPECT_NE(r.out.find("\"Gi\": -94.2156863697"), std::string::npos);
}

TEST(CliGains, EveryParameterIsAFlag) {
  const Outcome r = rstep("gains --preview 50 --g 9.81 --zc 0.3 --dt 0.005 --qe 1 --qx 0 --r 1e-6");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = parseJson(r.out);
  EXPECT_EQ(j["Gd"].items.size(), 50u);
  expectRowsOf(j["Ge"], 50, 3, "Ge");
  const Json& p = j["parameters"];
  EXPECT_EQ(p["preview"].number, 50);
  EXPECT_EQ(p["g"].number, 9.81);
  EXPECT_EQ(p["zc"].number, 0.3);
  EXPECT_EQ(p["dt"].number, 0.005);
  EXPECT_EQ(p["qe"].number, 1);
  EXPECT_EQ(p["qx"].number, 0);
  EXPECT_EQ(p["r"].number, 1e-6);
}

TEST(CliGains, InvalidValuesExit2NamingTheParameter) {
  const std::pair<const char*, const char*> cases[] = {
      {"--zc -1", "preview.zc"}, {"--zc=-1", "preview.zc"},     {"--preview 1", "preview.preview"},
      {"--r 0", "preview.r"},    {"--qe nan", "preview.qe"},    {"--dt inf", "preview.dt"},
      {"--g 0", "preview.g"},    {"--qx -1e-10", "preview.qx"},
  };
  for (const auto& [flags, parameter] : cases) {
    const Outcome r = rstep(std::string("gains ") + flags);
    EXPECT_EQ(r.exit_code, 2) << flags;
    EXPECT_TRUE(r.out.empty()) << flags;
    EXPECT_NE(r.err.find(parameter), std::string::npos) << flags << ": " << r.err;
    EXPECT_NE(r.err.find("must be"), std::string::npos) << flags << ": " << r.err;
    EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
  }
}

TEST(CliGains, BadFlagsExit2WithOneLine) {
  const std::pair<const char*, const char*> cases[] = {
      {"--foo 1", "--foo"}, {"--zc abc", "--zc"}, {"--preview 1.5", "--preview"},
      {"--zc", "--zc"},     {"stray", "stray"},
  };
  for (const auto& [flags, named] : cases) {
    const Outcome r = rstep(std::string("gains ") + flags);
    EXPECT_EQ(r.exit_code, 2) << flags;
    EXPECT_NE(r.err.find(named), std::string::npos) << flags << ": " << r.err;
    EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
  }
}

TEST(CliGains, HelpExits0AndListsTheFlags) {
  const Outcome r = rstep("gains --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* flag : {"--g", "--zc", "--dt", "--preview", "--qe", "--qx", "--r"}) {
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  }
}

// ---------------------------------------------------------------------------------------------
// rstep config

TEST(CliConfig, DefaultsAreTheShippedDefaultFile) {
  const Outcome r = rstep("config --defaults");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, readFile(RSTEP_SOURCE_DIR "/data/engine/default.yaml"));
}

TEST(CliConfig, ChecksAFileAndPrintsItsEffectiveParameters) {
  const std::string shipped = RSTEP_SOURCE_DIR "/data/engine/mujoco.yaml";
  const Outcome ok = rstep("config --check " + shipped);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(ok.out, shipped + ": ok\n");
  const Outcome printed = rstep("config --print " + shipped);
  EXPECT_EQ(printed.exit_code, 0) << printed.err;
  EXPECT_NE(printed.out.find("dead_band: 0.01"), std::string::npos) << printed.out;

  TempDir dir;
  const std::string bad = (dir.path() / "bad.yaml").string();
  std::ofstream(bad) << "preview:\n  zc: 0.26\nsensors:\n  delay_frames: 40\n";
  const Outcome refused = rstep("config --check " + bad);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_EQ(refused.out, "");
  EXPECT_EQ(refused.err, "rstep config: sensors.delay_frames = 40 (" + bad +
                             " line 4): must be an integer in 0..32 (frames)\n");
  EXPECT_EQ(rstep("config").exit_code, 2);
  EXPECT_EQ(rstep("config --defaults --markdown").exit_code, 2);
}

TEST(CliConfig, ChecksAndPrintsARobotDescription) {
  const std::string shipped = RSTEP_SOURCE_DIR "/data/robots/nao_v5.yaml";
  const Outcome ok = rstep("config --check-robot " + shipped);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(ok.out, shipped + ": ok\n");

  TempDir dir;
  const std::string printed = (dir.path() / "printed.yaml").string();
  const Outcome print = rstep("config --print-robot " + shipped);
  EXPECT_EQ(print.exit_code, 0) << print.err;
  EXPECT_NE(print.out.find("      max_torque: 3.023"), std::string::npos) << print.out;
  std::ofstream(printed) << print.out;
  const Outcome again = rstep("config --print-robot " + printed);  // the printed file reads back
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out, print.out);

  const std::string bad = (dir.path() / "bad.yaml").string();
  std::string text = readFile(shipped);
  text.replace(text.find("control_period: 0.01"), 20, "control_period: 0");
  std::ofstream(bad) << text;
  const Outcome refused = rstep("config --check-robot " + bad);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_EQ(refused.out, "");
  EXPECT_EQ(refused.err,
            "rstep config: control_period = 0 (" + bad + " line 10): must be finite and > 0 (s)\n");
  EXPECT_EQ(rstep("config --check-robot " + shipped + " --print-robot " + shipped).exit_code, 2);
}

// ---------------------------------------------------------------------------------------------
// rstep lipm-example

TEST(CliLipmExample, WritesTheCsvAndTheSummaryAndWarnsWithoutGnuplot) {
  TempDir dir;
  const fs::path out = dir / "out";
  const Outcome r = rstep("lipm-example --out " + quote(out.string()), kNoGnuplot);
  ASSERT_EQ(r.exit_code, 0) << r.err;

  const std::vector<std::string> csv = lines(readFile(out / "lipm_example.csv"));
  ASSERT_EQ(csv.size(), 401u);  // header + frames 1..400
  EXPECT_EQ(csv[0],
            "frame,undisturbed_p_ref,undisturbed_c,undisturbed_cd,undisturbed_p,disturbed_p_ref,"
            "disturbed_c,disturbed_cd,disturbed_p,reactive_p_ref,reactive_c,reactive_cd,"
            "reactive_p");
  for (const std::string& line : csv) {
    ASSERT_EQ(std::count(line.begin(), line.end(), ','), 12) << line;
  }
  EXPECT_EQ(csv[1].rfind("1,", 0), 0u);
  EXPECT_EQ(csv[400].rfind("400,", 0), 0u);

  const Json summary = parseJson(readFile(out / "summary.json"));
  EXPECT_EQ(summary["zmp_ref_source"].string, "built-in");
  const Json& figures = summary["figures"];
  for (const char* key :
       {"disturbed_max_zmp_error", "reactive_max_zmp_error", "undisturbed_max_zmp_error",
        "modification_at_195", "modification_at_230"}) {
    ASSERT_TRUE(figures.find(key)) << key;
    EXPECT_EQ(figures[key]["value"].kind, Json::kNumber) << key;
  }
  EXPECT_GT(figures["disturbed_max_zmp_error"]["value"].number, 0.05);
  EXPECT_LT(figures["reactive_max_zmp_error"]["value"].number, 1e-3);
  EXPECT_EQ(figures["reactive_max_zmp_error"]["first_frame"].number, 150);
  EXPECT_EQ(figures["undisturbed_max_zmp_error"]["last_frame"].number, 400);

  // The table on stdout, the warning (with the fix) on stderr, the scripts kept, no PNG.
  EXPECT_NE(r.out.find("150..260"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("apt-get install gnuplot-nox"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out / "fig2.gp"));
  EXPECT_TRUE(fs::exists(out / "fig6.dat"));
  EXPECT_FALSE(fs::exists(out / "fig2.png"));
  for (const auto& entry : fs::directory_iterator(out)) {
    EXPECT_NE(entry.path().extension(), ".part") << entry.path();
  }
}

TEST(CliLipmExample, DrawsBothFiguresWithGnuplot) {
  if (!rstep::experiments::findProgram("gnuplot")) GTEST_SKIP() << "gnuplot not installed";
  TempDir dir;
  const Outcome r = rstep("lipm-example --out " + quote(dir.path().string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* png : {"fig2.png", "fig6.png"}) {
    EXPECT_EQ(readFile(dir / png).substr(0, 8), "\x89PNG\r\n\x1a\n") << png;
  }
}

TEST(CliLipmExample, ReadsTheReferenceFile) {
  if (!fs::exists(kPublishedFile)) GTEST_SKIP() << kPublishedFile << " not found";
  TempDir dir;
  const Outcome r =
      rstep("lipm-example --zmp-ref " + quote(kPublishedFile) + " --out " + quote(dir.path()),
            kNoGnuplot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json summary = parseJson(readFile(dir / "summary.json"));
  EXPECT_EQ(summary["zmp_ref_source"].string, kPublishedFile);
  EXPECT_EQ(summary["zmp_ref_samples"].number, 691);
  EXPECT_NEAR(summary["figures"]["disturbed_max_zmp_error"]["value"].number, 0.143423, 1e-6);
}

TEST(CliLipmExample, BadReferencesExit2AndWriteNothing) {
  TempDir dir;
  {
    std::ofstream(dir / "bad.csv") << "0\n0.01\nzero\n";
    std::ofstream(dir / "short.csv") << "0\n0.01\n0.02\n";
  }
  const std::pair<fs::path, const char*> cases[] = {
      {dir / "missing.csv", "missing.csv"},
      {dir / "bad.csv", "line 3"},
      {dir / "short.csv", "zmp_ref"},
  };
  for (const auto& [file, named] : cases) {
    const fs::path out = dir / "out";
    const Outcome r = rstep("lipm-example --zmp-ref " + quote(file) + " --out " + quote(out));
    EXPECT_EQ(r.exit_code, 2) << file;
    EXPECT_NE(r.err.find(named), std::string::npos) << r.err;
    EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
    EXPECT_FALSE(fs::exists(out)) << "output written for " << file;
  }
}

// ---------------------------------------------------------------------------------------------
// rstep demo

TEST(CliDemo, WritesTheReportWithProgress) {
  TempDir dir;
  const Outcome r = rstep("demo --out " + quote(dir.path()), kNoGnuplot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("report.md"), std::string::npos) << r.out;
  const std::string report = readFile(dir / "report.md");
  // Progress: "[i/n] what" for every stage, the report last.
  for (const char* stage :
       {R"(\[1/\d+\] gains)", R"(\[2/\d+\] LIPM example)",
        R"(\[\d+/\d+\] walking engine on the LIPM robot)", R"(\[(\d+)/\1\] report)"}) {
    EXPECT_TRUE(std::regex_search(r.err, std::regex(stage))) << stage << "\n" << r.err;
  }
  // The walking engine's push, without and with reactive stepping.
  EXPECT_TRUE(fs::exists(dir / "walk-no-reactive" / "summary.json"));
  EXPECT_TRUE(fs::exists(dir / "walk-reactive" / "log.csv"));
  EXPECT_NE(report.find("| no reactive stepping | yes, at"), std::string::npos) << report;
  EXPECT_NE(report.find("| reactive stepping | no |"), std::string::npos) << report;
  EXPECT_NE(report.find("| Gi |"), std::string::npos);
  EXPECT_NE(report.find("sum of Gd"), std::string::npos);
  EXPECT_NE(report.find("spectral radius"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "gains.json"));
  EXPECT_TRUE(fs::exists(dir / "lipm-builtin" / "summary.json"));
  EXPECT_NE(report.find("gnuplot-nox"), std::string::npos);  // plots skipped, and said so
  // The LIPM envelope with the command's defaults and the capture-point baseline.
  EXPECT_TRUE(fs::exists(dir / "envelope-lipm" / "envelope.json"));
  EXPECT_EQ(lines(readFile(dir / "envelope-lipm" / "envelope.csv")).size(), 1u + 3u * 8u * 10u);
  EXPECT_NE(report.find("median ratio capture_point / no_reactive"), std::string::npos);
  EXPECT_NE(report.find("Push-recovery envelope on the LIPM robot"), std::string::npos);
  EXPECT_NE(report.find("median ratio reactive / no_reactive"), std::string::npos);
  // With sensor noise (data/engine/lipm_noise.yaml) reactive stepping raises the thresholds from
  // the front by far more than half (2.8 times the median, docs/engine.md).
  EXPECT_NE(report.find("Push-recovery envelope on the LIPM robot with sensor noise"),
            std::string::npos);
  const std::vector<std::string> noisy =
      lines(readFile(dir / "envelope-lipm-noise" / "envelope.csv"));
  EXPECT_EQ(noisy.size(), 1u + 4u * 8u * 10u);
  std::map<std::string, double> front;  // sum of the thresholds at 180 deg, by configuration
  for (std::size_t i = 1; i < noisy.size(); ++i) {
    std::vector<std::string> f;
    std::stringstream row(noisy[i]);
    for (std::string cell; std::getline(row, cell, ',');) f.push_back(cell);
    if (f.size() > 7 && f[1] == "180") front[f[0]] += std::stod(f[7]);
  }
  EXPECT_GT(front["reactive"], 1.5 * front["no_reactive"]);
  // The gyro's CoM velocity (engine.feedback: velocity) raises them by a quarter (1.27 times).
  EXPECT_GT(front["velocity"], 1.15 * front["reactive"]);
#if defined(RSTEP_HAVE_MUJOCO) && defined(RSTEP_HAVE_MPC)
  // The MPC on the MuJoCo Nao beside the preview engine: it walks the 10 s undisturbed.
  EXPECT_NE(report.find("The MPC on the MuJoCo Nao, beside the preview engine"), std::string::npos);
  EXPECT_NE(report.find("| mpc | no fall |"), std::string::npos) << report;
#endif
#ifdef RSTEP_HAVE_MUJOCO
  // One push trial on the MuJoCo Nao with and one without reactive stepping.
  EXPECT_TRUE(
      std::regex_search(r.err, std::regex(R"(\[\d+/\d+\] walking engine on the MuJoCo Nao)")))
      << r.err;
  EXPECT_TRUE(fs::exists(dir / "mujoco-push" / "results.json"));
  EXPECT_TRUE(fs::exists(dir / "mujoco-push" / "trials.csv"));
  EXPECT_NE(report.find("| reactive | 6."), std::string::npos) << report;
  EXPECT_NE(report.find("| no_reactive | 6."), std::string::npos) << report;
  EXPECT_EQ(lines(readFile(dir / "envelope-mujoco" / "envelope.csv")).size(), 1u + 2u * 4u * 4u);
  // The robot profiles: stiff and real_nao walk 10 s with their parameter sets.
  EXPECT_NE(report.find("Robot profiles of the MuJoCo Nao"), std::string::npos);
  EXPECT_TRUE(std::regex_search(report, std::regex(R"(\| stiff \|[^\n]*\| no fall \|)"))) << report;
  EXPECT_TRUE(std::regex_search(report, std::regex(R"(\| real_nao \|[^\n]*\| no fall \|)")))
      << report;
  // Pushes from the front on real_nao: the legs' set with reactive stepping survives both, the
  // tilt model's set falls from both.
  EXPECT_TRUE(std::regex_search(
      report,
      std::regex(
          R"(\| `data/engine/mujoco_real_nao_legs.yaml` \| reactive \| no fall \| no fall \|)")))
      << report;
  EXPECT_TRUE(std::regex_search(
      report,
      std::regex(
          R"(\| `data/engine/mujoco_real_nao_steps.yaml` \| reactive \| no fall \| no fall \|)")))
      << report;
  EXPECT_TRUE(std::regex_search(
      report,
      std::regex(
          R"(\| `data/engine/mujoco_real_nao.yaml` \| reactive \| fell at [0-9.]+ s \| fell at [0-9.]+ s \|)")))
      << report;
#endif
  // rstep finds ../shared beside its source tree, as the test does.
  if (fs::exists(kPublishedFile)) {
    EXPECT_TRUE(fs::exists(dir / "lipm-published" / "summary.json"));
    EXPECT_NE(report.find("Every figure agrees with the published one"), std::string::npos)
        << report;
  }
}

// ---------------------------------------------------------------------------------------------
// rstep walk

TEST(CliWalk, WritesLogSummaryAndPlots) {
  TempDir dir;
  const fs::path out = dir.path() / "walk";
  const Outcome r =
      rstep("walk --plant lipm --speed 0.1,0,0 --duration 6 --push 3:-8,0 --out " + quote(out),
            kNoGnuplot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string summary = readFile(out / "summary.json");
  for (const char* key : {"\"fell\": false", "\"fall_time\": null", "\"duration\":", "\"steps\":",
                          "\"modified_steps\":", "\"max_zmp_error\":"}) {
    EXPECT_NE(summary.find(key), std::string::npos) << key << "\n" << summary;
  }
  const std::string log = readFile(out / "log.csv");
  EXPECT_EQ(log.rfind("time,frame,", 0), 0u);
  EXPECT_NE(log.find("zmp_ref_x"), std::string::npos);
  EXPECT_NE(log.find("q_LKneePitch"), std::string::npos);
  EXPECT_EQ(lines(log).size(), 601u);  // header + 600 frames
  EXPECT_TRUE(fs::exists(out / "top.gp"));

  const Outcome n =
      rstep("walk --duration 6 --push 3.1:-20,0 --no-reactive --out " + quote(dir.path() / "n"),
            kNoGnuplot);
  ASSERT_EQ(n.exit_code, 0) << n.err;
  EXPECT_NE(readFile(dir.path() / "n" / "summary.json").find("\"fell\": true"), std::string::npos);

  // The shipped parameter file gives the library's defaults: the same walk.
  const Outcome c = rstep("walk --duration 6 --push 3:-8,0 --config " +
                              quote(fs::path(RSTEP_SOURCE_DIR) / "data/engine/default.yaml") +
                              " --out " + quote(dir.path() / "c"),
                          kNoGnuplot);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(readFile(dir.path() / "c" / "log.csv"), log);
}

// Runs `rstep <command> <case> --out <out>` for every case: each exits with 2, says on one line
// of stderr what it names, and writes nothing at `out`.
void expectRefused(const std::string& command,
                   const std::vector<std::pair<std::string, std::string>>& cases,
                   const fs::path& out) {
  for (const auto& [args, named] : cases) {
    const Outcome r = rstep(command + " " + args + " --out " + quote(out));
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(named), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(lines(r.err).size(), 1u) << args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << "output written for " << args;
  }
}

TEST(CliWalk, BadArgumentsExitTwoAndWriteNothing) {
  TempDir dir;
  const fs::path out = dir.path() / "walk";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"--speed 0.1,0", "--speed"},
      {"--speed a,b,c", "--speed"},
      {"--duration -1", "--duration"},
      {"--push 3", "--push"},
      {"--push 3:1", "--push force"},
      {"--push 3:1,2:-1", "duration"},
      {"--push 99:1,2 --duration 5", "--push[0].time"},
      {"--plant moon", "--plant"},
      {"--robot /nonexistent.yaml", "nonexistent"},
      {"--delay 99", "--delay"},
      {"--config /nonexistent.yaml", "nonexistent"},
      {"--controller fuzzy", "--controller"}};
  expectRefused("walk", cases, out);
}

#ifdef RSTEP_HAVE_MPC
TEST(CliWalk, TheMpcWalksTheSamePlantFromTheSameRequest) {
  TempDir dir;
  const Outcome r =
      rstep("walk --controller mpc --duration 6 --push 3:-8,0 --out " + quote(dir.path() / "mpc"),
            kNoGnuplot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string summary = readFile(dir.path() / "mpc" / "summary.json");
  for (const char* key : {"\"controller\": \"mpc\"", "\"fell\": false",
                          "\"steps\":", "\"modified_steps\": null", "\"solves\": 60"}) {
    EXPECT_NE(summary.find(key), std::string::npos) << key << "\n" << summary;
  }
  EXPECT_TRUE(fs::exists(dir.path() / "mpc" / "log.csv"));
  // Turning, with the structured solver: the feet follow the yaw request.
  const Outcome turning = rstep(
      "walk --controller mpc --solver riccati --speed 0.05,0,0.3 "
      "--duration 4 --out " +
          quote(dir.path() / "t"),
      kNoGnuplot);
  ASSERT_EQ(turning.exit_code, 0) << turning.err;
  const std::string turned = readFile(dir.path() / "t" / "summary.json");
  for (const char* key : {"\"solver\": \"riccati\"", "\"fell\": false", "\"failed_solves\": 0"}) {
    EXPECT_NE(turned.find(key), std::string::npos) << key << "\n" << turned;
  }
  EXPECT_NE(readFile(dir.path() / "t" / "log.csv").find("support_yaw"), std::string::npos);
  // --solver belongs to the MPC and has two values.
  for (const char* bad : {"walk --solver riccati", "walk --controller mpc --solver qpoases"}) {
    const Outcome refused = rstep(std::string(bad) + " --out " + quote(dir.path() / "bad"));
    EXPECT_EQ(refused.exit_code, 2) << bad;
    EXPECT_NE(refused.err.find("--solver"), std::string::npos) << refused.err;
    EXPECT_FALSE(fs::exists(dir.path() / "bad")) << bad;
  }
}
#endif

#ifdef RSTEP_HAVE_MUJOCO
// ---------------------------------------------------------------------------------------------
// rstep walk --plant mujoco, rstep experiment push|pendulum|beam

TEST(CliWalkMujoco, WritesLogSummaryAndPlots) {
  TempDir dir;
  const fs::path out = dir.path() / "walk";
  const Outcome r =
      rstep("walk --plant mujoco --duration 2 --push 1:-20,0 --pendulum 0.5 --out " + quote(out),
            kNoGnuplot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("walk (mujoco):"), std::string::npos) << r.out;
  const std::string summary = readFile(out / "summary.json");
  for (const char* key : {"\"plant\": \"mujoco\"", "\"fell\":", "\"steps\":", "\"max_tilt\":",
                          "\"pendulum\": {", "\"push_descriptions\": [\"20 N for 0.1 s"}) {
    EXPECT_NE(summary.find(key), std::string::npos) << key << "\n" << summary;
  }
  const std::string log = readFile(out / "log.csv");
  EXPECT_EQ(log.rfind("time,frame,", 0), 0u);
  for (const char* column :
       {"com_true_z", "torso_tilt", "sole_force_l", "q_true_LKneePitch", "q_LKneePitch",
        "com_meas_x", "com_obs_x", "sole_true_l_x", "sole_true_r_pitch"}) {
    EXPECT_NE(log.find(column), std::string::npos) << column;
  }
  // One row a frame of the run (which ends a second after a fall).
  const Json json = parseJson(summary);
  const double duration = json.find("duration")->number;
  EXPECT_EQ(lines(log).size(), 1u + static_cast<std::size_t>(std::lround(duration / 0.01)));
  EXPECT_TRUE(fs::exists(out / "x.gp"));
}

#ifdef RSTEP_HAVE_MPC
TEST(CliWalkMujoco, TheMpcWalksAsTheEnginesBalanceControllerAndReportsItsSolves) {
  TempDir dir;
  const fs::path out = dir.path() / "walk";
  const Outcome r =
      rstep("walk --plant mujoco --controller mpc --duration 3 --out " + quote(out), kNoGnuplot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("no fall"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mpc (riccati, every frame): "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" 0 failed"), std::string::npos) << r.out;
  EXPECT_NE(readFile(out / "summary.json").find("\"plant\": \"mujoco\""), std::string::npos);
}
#endif

TEST(CliWalkMujoco, BadArgumentsExitTwoAndWriteNothing) {
  TempDir dir;
  const fs::path out = dir.path() / "walk";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"--plant mujoco --pendulum 1:50", "momentum = 50"},
      {"--plant mujoco --pendulum x", "--pendulum time"},
      {"--plant mujoco --pendulum 20 --duration 5", "--pendulum.time = 20"},
      {"--plant mujoco --beam 1,2,3,4", "--beam"},
      {"--plant mujoco --beam 0.2 --beam-length 0", "--beam.length = 0"},
      {"--plant mujoco --push 1:5000,0", "--push"},
      {"--plant mujoco --fsr-noise 9", "--fsr-noise = 9"},
      {"--plant mujoco --com-noise 0.01", "--com-noise"},
      {"--plant mujoco --controller mpc --solver qpoases", "--solver = 'qpoases'"},
      {"--plant mujoco --config /nonexistent.yaml", "nonexistent"},
      {"--plant mujoco --torque-scale 20", "mujoco.torque_scale = 20"},
      {"--torque-scale 2", "--plant mujoco"},
      {"--pendulum 1", "--plant mujoco"},
      {"--plant moon", "lipm or mujoco"}};
  expectRefused("walk", cases, out);
  // A video needs a display: without one the message says how to get one.
  const Outcome v =
      rstep("walk --plant mujoco --video " + quote(dir.path() / "v.mp4") + " --out " + quote(out),
            "DISPLAY= ");
  EXPECT_EQ(v.exit_code, 2) << v.err;
  EXPECT_NE(v.err.find("xvfb-run -a"), std::string::npos) << v.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(dir.path() / "v.mp4"));
}

TEST(CliWalkMujoco, AModelFileSetsTheProfilesOptionsAndItsErrorsNameTheKey) {
  TempDir dir;
  // A profile's options, printed as a model file, walk exactly as the profile does.
  const Outcome printed = rstep("config --print-model real_nao");
  ASSERT_EQ(printed.exit_code, 0) << printed.err;
  EXPECT_NE(printed.out.find("  servo: second_order"), std::string::npos) << printed.out;
  EXPECT_NE(printed.out.find("  command_delay_frames: 2"), std::string::npos) << printed.out;
  const fs::path same = dir.path() / "real_nao.yaml";
  std::ofstream(same) << printed.out;
  const std::string walk = "walk --plant mujoco --duration 1.5 --profile real_nao --config " +
                           std::string(RSTEP_SOURCE_DIR "/data/engine/mujoco_real_nao.yaml");
  ASSERT_EQ(rstep(walk + " --out " + quote(dir.path() / "a")).exit_code, 0);
  ASSERT_EQ(rstep(walk + " --model " + quote(same) + " --out " + quote(dir.path() / "b")).exit_code,
            0);
  EXPECT_EQ(readFile(dir.path() / "a" / "log.csv"), readFile(dir.path() / "b" / "log.csv"));
  // One key changed: a different robot.
  const fs::path faster = dir.path() / "faster.yaml";
  std::ofstream(faster) << "mujoco:\n  servo_time_constant: 0.019\n";
  ASSERT_EQ(
      rstep(walk + " --model " + quote(faster) + " --out " + quote(dir.path() / "c")).exit_code, 0);
  EXPECT_NE(readFile(dir.path() / "a" / "log.csv"), readFile(dir.path() / "c" / "log.csv"));

  const fs::path bad = dir.path() / "bad.yaml";
  std::ofstream(bad) << "mujoco:\n  joint_noise: 0\n  delay_frames: 40\n";
  const Outcome refused =
      rstep(walk + " --model " + quote(bad) + " --out " + quote(dir.path() / "d"));
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("mujoco.delay_frames = 40 (" + bad.string() + " line 3)"),
            std::string::npos)
      << refused.err;
  EXPECT_FALSE(fs::exists(dir.path() / "d"));
  EXPECT_EQ(rstep("walk --model " + quote(same) + " --out " + quote(dir.path() / "e")).exit_code,
            2);
  EXPECT_EQ(rstep("config --print-model moon").exit_code, 2);
}

TEST(CliExperiment, TheTrialExperimentsCompareTheConfigurationsTheyAreGiven) {
  TempDir dir;
  const fs::path out = dir.path() / "push";
  const Outcome r = rstep(
      "experiment push --configurations no_observer,capture_point --trials 1 --time 1 "
      "--duration 2 --jobs 2 --out " +
          quote(out),
      kNoGnuplot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Fisher's exact test (no_observer vs capture_point"), std::string::npos)
      << r.out;
  const Json results = parseJson(readFile(out / "results.json"));
  const Json& configurations = *results.find("configurations");
  ASSERT_EQ(configurations.items.size(), 2u);
  EXPECT_EQ(configurations.items[0].find("name")->string, "no_observer");
  EXPECT_EQ(configurations.items[1].find("name")->string, "capture_point");
  // Each trial walked its configuration's engine.
  const Json open_loop = parseJson(readFile(out / "trial_no_observer" / "summary.json"));
  EXPECT_EQ(open_loop.find("observer")->number, 0);
  const Json capture = parseJson(readFile(out / "trial_capture_point" / "summary.json"));
  EXPECT_EQ(capture.find("observer")->number, 1);
  EXPECT_EQ(capture.find("reactive")->number, 1);
  const Outcome bad = rstep("experiment pendulum --configurations reactive,moon --out " +
                            quote(dir.path() / "bad"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--configurations"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir.path() / "bad"));
}

TEST(CliExperiment, APushExperimentWritesTrialsResultsAndPlots) {
  TempDir dir;
  const fs::path out = dir.path() / "push";
  const Outcome r = rstep(
      "experiment push --trials 1 --time 1 --duration 2 --jobs 2 --seed 5 "
      "--out " +
          quote(out),
      kNoGnuplot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Progress: one line a trial (stderr is not a terminal here).
  EXPECT_TRUE(std::regex_search(r.err, std::regex(R"(trial 2/2 \(#\d (no_)?reactive\))"))) << r.err;
  EXPECT_NE(r.out.find("Fisher"), std::string::npos) << r.out;
  const Json results = parseJson(readFile(out / "results.json"));
  ASSERT_EQ(results.kind, Json::kObject);
  EXPECT_EQ(results.keys, (std::vector<std::string>{"experiment", "configurations", "fisher_p"}));
  EXPECT_EQ(results.find("experiment")->string, "push");
  const Json& configurations = *results.find("configurations");
  ASSERT_EQ(configurations.items.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const Json& c = configurations.items[i];
    EXPECT_EQ(c.keys, (std::vector<std::string>{"name", "trials", "falls", "fall_rate_ci95"}));
    EXPECT_EQ(c.find("name")->string, i == 0 ? "reactive" : "no_reactive");
    EXPECT_EQ(c.find("trials")->number, 1);
    EXPECT_EQ(c.find("fall_rate_ci95")->items.size(), 2u);
  }
  EXPECT_GT(results.find("fisher_p")->number, 0.0);
  const std::vector<std::string> trials = lines(readFile(out / "trials.csv"));
  ASSERT_EQ(trials.size(), 3u);
  EXPECT_EQ(trials[1].rfind("0,reactive,", 0), 0u) << trials[1];
  EXPECT_EQ(trials[2].rfind("1,no_reactive,", 0), 0u) << trials[2];
  EXPECT_NE(readFile(out / "results.md").find("| configuration | trials | falls |"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(out / "fig9_reactive.gp"));
  EXPECT_TRUE(fs::exists(out / "trial_no_reactive" / "log.csv"));
  // Nothing of the staging directory is left beside --out.
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename(), "push") << entry.path();
  }
  // The same with one job: the same trials.
  const Outcome one = rstep(
      "experiment push --trials 1 --time 1 --duration 2 --jobs 1 --seed 5 "
      "--out " +
          quote(dir.path() / "one"),
      kNoGnuplot);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(readFile(dir.path() / "one" / "trials.csv"), readFile(out / "trials.csv"));
}

TEST(CliExperiment, BadArgumentsExitTwoAndWriteNothing) {
  TempDir dir;
  const fs::path out = dir.path() / "e";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"moon", "experiment = 'moon': must be one of"},
      {"", "an experiment is required"},
      {"push --trials 0", "--trials = 0"},
      {"push --trials -2", "--trials = -2"},
      {"push --jobs 0", "--jobs = 0: must be an integer in [1, 64]"},
      {"push --jobs 65", "--jobs = 65"},
      {"push --push-force 0", "--push-force = 0"},
      {"push --time 9 --duration 5", "--time = 9"},
      {"push --bogus", "--bogus"},
      {"pendulum --momentum 50", "--momentum = 50"},
      {"pendulum --azimuth 500", "--azimuth = 500"},
      {"beam --layout diagonal", "--layout = 'diagonal'"},
      {"beam --beam-length -1", "--beam-length = -1"},
      {"beam --speed 0", "--speed = 0"},
      {"push --config /nonexistent.yaml", "nonexistent"},
      {"push --robot /nonexistent.yaml", "nonexistent"}};
  expectRefused("experiment", cases, out);
  // A broken config file: its line named, nothing written.
  const fs::path broken = dir.path() / "broken.yaml";
  std::ofstream(broken) << "engine:\n  observer_feedback: [1\n";
  const Outcome b = rstep("experiment push --config " + quote(broken) + " --out " + quote(out));
  EXPECT_EQ(b.exit_code, 2) << b.err;
  EXPECT_NE(b.err.find("broken.yaml"), std::string::npos) << b.err;
  EXPECT_FALSE(fs::exists(out));
  const Outcome v = rstep("experiment push --video --out " + quote(out), "DISPLAY= ");
  EXPECT_EQ(v.exit_code, 2) << v.err;
  EXPECT_NE(v.err.find("xvfb-run -a"), std::string::npos) << v.err;
  EXPECT_FALSE(fs::exists(out));
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename(), "broken.yaml") << entry.path();
  }
}
#endif

}  // namespace
