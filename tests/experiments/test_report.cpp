// The output helpers of the experiments (report.hpp): CSV, JSON, gnuplot scripts and runs,
// markdown. gnuplot itself is only needed by the one test that draws a PNG.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "rstep/experiments/report.hpp"
#include "temp_dir.hpp"

namespace rstep::experiments {
namespace {

namespace fs = std::filesystem;

std::string readFile(const fs::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

LinePlot twoSeriesPlot() {
  LinePlot plot;
  plot.title = "it's a test";
  plot.x_label = "time t [s]";
  plot.y_label = "y [m]";
  plot.series = {{"solid", {0.0, 1.0, 2.0}, {0.0, 0.5, NAN}, false, ""},
                 {"dashed", {0.0, 2.0}, {1.0, 1.0}, true, "black"}};
  plot.markers = {{0.5, "inside"}, {5.0, "outside"}};
  plot.x_range = std::pair{0.0, 2.0};
  return plot;
}

TEST(Report, CsvHasAHeaderAndExactValues) {
  const std::vector<Column> columns{{"a", {1.0, 0.1}}, {"b", {1.0 / 3.0, -0.0}}};
  auto text = csvText(columns);
  ASSERT_TRUE(text) << text.error().message();
  std::istringstream lines(*text);
  std::string header, row1, row2;
  std::getline(lines, header);
  std::getline(lines, row1);
  std::getline(lines, row2);
  EXPECT_EQ(header, "a,b");
  EXPECT_EQ(row1.substr(0, 2), "1,");
  // %.17g: the text reads back as the same double.
  EXPECT_EQ(std::strtod(row1.substr(2).c_str(), nullptr), 1.0 / 3.0);
  EXPECT_EQ(std::strtod(row2.c_str(), nullptr), 0.1);
}

TEST(Report, CsvRefusesRaggedColumnsAndNamesThatNeedQuoting) {
  const std::vector<Column> ragged{{"a", {1.0, 2.0}}, {"b", {1.0}}};
  EXPECT_FALSE(csvText(ragged));
  const std::vector<Column> comma{{"a,b", {1.0}}};
  EXPECT_FALSE(csvText(comma));
  EXPECT_FALSE(csvText({}));
}

TEST(Report, JsonEscapesStringsAndHasNoNonFiniteNumbers) {
  EXPECT_EQ(jsonString("a\"b\\c\nd\x01"), "\"a\\\"b\\\\c\\nd\\u0001\"");
  EXPECT_EQ(jsonNumber(NAN), "null");
  EXPECT_EQ(jsonNumber(-INFINITY), "null");
  EXPECT_EQ(jsonNumber(0.1), "0.10000000000000001");
  const std::vector<double> values{1.0, 2.5};
  EXPECT_EQ(jsonArray(values), "[1, 2.5]");
}

TEST(Report, JsonObjectsNestWithIndentation) {
  JsonObject inner;
  inner.add("x", 1.0);
  JsonObject outer;
  outer.add("name", jsonString("n")).add("inner", inner.text());
  EXPECT_EQ(outer.text(), "{\n  \"name\": \"n\",\n  \"inner\": {\n    \"x\": 1\n  }\n}");
  EXPECT_EQ(JsonObject().text(), "{}");
}

TEST(Report, GnuplotScriptDrawsEverySeriesWithItsStyle) {
  const std::string script = gnuplotScript(twoSeriesPlot(), "p.dat", "p.png");
  EXPECT_NE(script.find("set terminal pngcairo size 1000,600"), std::string::npos);
  EXPECT_NE(script.find("set output 'p.png'"), std::string::npos);
  EXPECT_NE(script.find("set title 'it''s a test'"), std::string::npos);  // quote doubled
  EXPECT_NE(script.find("set xlabel 'time t [s]'"), std::string::npos);
  EXPECT_NE(script.find("set xrange [0:2]"), std::string::npos);
  EXPECT_NE(script.find("'p.dat' index 0"), std::string::npos);
  EXPECT_NE(script.find("'' index 1"), std::string::npos);
  EXPECT_NE(script.find("dashtype 2 linecolor rgb 'black' title 'dashed'"), std::string::npos);
  EXPECT_EQ(count(script, "set arrow"), 1u);  // the marker outside the x range is left out
  EXPECT_NE(script.find("'inside'"), std::string::npos);
}

TEST(Report, PlotDataHasOneBlockPerSeriesAndMarksGaps) {
  const std::string data = plotData(twoSeriesPlot());
  EXPECT_EQ(count(data, "\n\n\n"), 1u);  // two blank lines between the blocks
  EXPECT_NE(data.find("2 NaN"), std::string::npos);
}

TEST(Report, WithoutGnuplotTheScriptAndDataAreStillWritten) {
  test::TempDir dir;
  auto plot = renderPlot(twoSeriesPlot(), dir.path(), "p", std::nullopt);
  ASSERT_TRUE(plot) << plot.error().message();
  EXPECT_FALSE(plot->rendered);
  EXPECT_TRUE(fs::exists(dir / "p.gp"));
  EXPECT_TRUE(fs::exists(dir / "p.dat"));
  EXPECT_FALSE(fs::exists(dir / "p.png"));
  EXPECT_NE(gnuplotMissingWarning().find("apt-get install gnuplot-nox"), std::string::npos);
}

TEST(Report, AFailingGnuplotIsAnErrorAndLeavesNoImage) {
  const auto failing = findProgram("false");
  if (!failing) GTEST_SKIP() << "no 'false' program";
  test::TempDir dir;
  auto plot = renderPlot(twoSeriesPlot(), dir.path(), "p", failing);
  ASSERT_FALSE(plot);
  EXPECT_NE(plot.error().message().find("p.gp"), std::string::npos) << plot.error().message();
  EXPECT_FALSE(fs::exists(dir / "p.png"));
}

TEST(Report, GnuplotDrawsAPng) {
  const auto gnuplot = findProgram("gnuplot");
  if (!gnuplot) GTEST_SKIP() << "gnuplot not installed";
  test::TempDir dir;
  auto plot = renderPlot(twoSeriesPlot(), dir.path(), "p", gnuplot);
  ASSERT_TRUE(plot) << plot.error().message();
  EXPECT_TRUE(plot->rendered);
  EXPECT_EQ(readFile(dir / "p.png").substr(0, 8), "\x89PNG\r\n\x1a\n");
}

TEST(Report, FindProgramSearchesPath) {
  EXPECT_TRUE(findProgram("sh"));
  EXPECT_FALSE(findProgram("rstep-no-such-program"));
}

TEST(Report, FilesAreWrittenWholeOrNotAtAll) {
  test::TempDir dir;
  EXPECT_FALSE(writeTextFile(dir / "a.txt", "hello"));
  EXPECT_EQ(readFile(dir / "a.txt"), "hello");
  EXPECT_FALSE(fs::exists(dir / "a.txt.part"));

  auto error = writeTextFile(dir / "missing-dir" / "b.txt", "x");
  ASSERT_TRUE(error);
  EXPECT_NE(error->message().find("b.txt"), std::string::npos) << error->message();
  EXPECT_FALSE(fs::exists(dir / "missing-dir"));
}

TEST(Report, MarkdownTablesEscapePipes) {
  MarkdownReport md;
  md.heading(2, "Figures")
      .table({"figure", "value"}, {{"max |p|", "1"}})
      .image("Fig. 2", "sub/fig2.png");
  EXPECT_EQ(md.text(),
            "## Figures\n\n| figure | value |\n| --- | --- |\n| max \\|p\\| | 1 |\n\n"
            "![Fig. 2](sub/fig2.png)\n\n");
}

}  // namespace
}  // namespace rstep::experiments
