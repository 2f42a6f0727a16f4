// `rstep lipm-example` end to end (app/cmd_lipm_example.cpp): the CSV, the summary and the
// figures, with and without gnuplot, the published reference read, bad references refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "cli_support.hpp"
#include "rstep/experiments/report.hpp"

namespace {

using namespace rstep::test;  // NOLINT(google-build-using-namespace): the helpers of cli_support
using rstep::test::rstep;     // hides the namespace rstep for unqualified calls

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

}  // namespace
