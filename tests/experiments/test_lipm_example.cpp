// The paper's LIPM example (section VI-A, Figs. 2 and 6): the built-in
// reference, the published one with its figures, the input checks and the outputs' layout.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "rstep/experiments/lipm_example.hpp"
#include "rstep/experiments/lipm_example_output.hpp"
#include "temp_dir.hpp"

namespace rstep::experiments {
namespace {

const std::string kPublishedFile = RSTEP_SHARED_DIR "/data/lipm_example/zmp_ref.csv";

LipmExampleResult runBuiltin() {
  LipmExampleInput input;
  input.zmp_ref = builtinWalkInPlaceReference();
  auto result = runLipmExample(input);
  if (!result) ADD_FAILURE() << result.error().message();
  return std::move(result).value();
}

// The example with the published reference, or nothing when ../shared is not there.
std::optional<LipmExampleResult> runPublished() {
  if (!std::filesystem::exists(kPublishedFile)) return std::nullopt;
  auto zmp_ref = readZmpReference(kPublishedFile);
  if (!zmp_ref) {
    ADD_FAILURE() << zmp_ref.error().message();
    return std::nullopt;
  }
  LipmExampleInput input;
  input.zmp_ref = std::move(zmp_ref).value();
  input.zmp_ref_source = kPublishedFile;
  auto result = runLipmExample(input);
  if (!result) ADD_FAILURE() << result.error().message();
  return std::move(result).value();
}

double figure(const LipmExampleResult& result, const std::string& key) {
  for (const LipmFigure& f : lipmExampleFigures(result)) {
    if (f.key == key) return f.value;
  }
  ADD_FAILURE() << "no figure " << key;
  return NAN;
}

void writeFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

// ---------------------------------------------------------------------------------------------
// Built-in reference

TEST(LipmExampleBuiltin, ReferenceHasTheAmplitudeAndRhythmOfThePublishedOne) {
  const std::vector<double> y = builtinWalkInPlaceReference();
  ASSERT_EQ(y.size(), 700u);
  double amplitude = 0;
  for (const double v : y) amplitude = std::max(amplitude, std::abs(v));
  EXPECT_NEAR(amplitude, 0.032, 1e-12);

  // Zero crossings (linearly interpolated frame numbers) after the standing phase, where the
  // reference is exactly 0: one every 0.18 s = 18 frames.
  std::vector<double> crossings;
  for (std::size_t i = 1; i < y.size(); ++i) {
    const double a = y[i - 1], b = y[i];
    if ((a < 0 && b >= 0) || (a > 0 && b <= 0)) {
      crossings.push_back(static_cast<double>(i) + a / (a - b));  // frame of y[i-1] is i
    }
  }
  ASSERT_GE(crossings.size(), 30u);  // 7 s of walking in place
  for (std::size_t i = 1; i < crossings.size(); ++i) {
    EXPECT_NEAR(crossings[i] - crossings[i - 1], 18.0, 1e-6) << "crossing " << i;
  }
}

TEST(LipmExampleBuiltin, ReactiveRunTracksItsModifiedReferenceWhereTheDisturbedRunDoesNot) {
  const LipmExampleResult r = runBuiltin();
  const FrameWindow w = kTrackingWindow;
  ASSERT_EQ(w.first, 150);
  ASSERT_EQ(w.last, 260);
  EXPECT_GT(r.disturbed.maxZmpError(w.first, w.last), 0.05);
  EXPECT_LT(r.reactive.maxZmpError(w.first, w.last), 1e-3);
  // Before the disturbance the two runs are the undisturbed one.
  EXPECT_LT(r.disturbed.maxZmpError(100, 169), 1e-3);
}

TEST(LipmExampleBuiltin, UndisturbedRunTracksTheReference) {
  const LipmExampleResult r = runBuiltin();
  EXPECT_LT(r.undisturbed.maxZmpError(kUndisturbedWindow.first, kUndisturbedWindow.last), 1e-3);
}

TEST(LipmExampleBuiltin, ModificationActsFromTheStepFrameOn) {
  // Theorem 1: p_ref' = p_ref before T + t0, p_ref + m from it on (the script shifts the N + 1
  // samples s..s+N of each step s).
  const LipmExampleResult r = runBuiltin();
  const std::vector<double>& original = r.input.zmp_ref;
  for (int f = 1; f < 195; ++f) {
    ASSERT_EQ(r.reactive.p_ref[f - 1], original[f - 1]) << "frame " << f;
  }
  EXPECT_NEAR(r.reactive.p_ref[194] - original[194], r.modification_at_step[0], 1e-15);
  EXPECT_NEAR(r.reactive.p_ref[229] - original[229], r.modification_at_step[1], 1e-15);
  EXPECT_NE(r.modification_at_step[0], 0.0);
  // The runs without modification keep the reference as it was.
  EXPECT_EQ(r.disturbed.p_ref, std::vector<double>(original.begin(), original.begin() + 400));
}

// ---------------------------------------------------------------------------------------------
// Published reference, against the published figures

TEST(LipmExamplePublished, ReproducesThePublishedFigures) {
  const auto r = runPublished();
  if (!r) GTEST_SKIP() << kPublishedFile << " not found";
  // The figures as the authors' reference computation printed them [m].
  const std::pair<const char*, double> expected[] = {
      {"disturbed_max_zmp_error", 0.143423},      {"reactive_max_zmp_error", 0.000265133},
      {"undisturbed_max_zmp_error", 0.000193576}, {"modification_at_195", -0.01701172},
      {"modification_at_230", -0.013420161},
  };
  for (const auto& [key, value] : expected) {
    EXPECT_NEAR(figure(*r, key), value, 1e-5 * std::abs(value)) << key;
  }
  // And to every printed digit (the comparison `rstep demo` reports).
  for (const PublishedFigure& p : kPublishedFigures) {
    EXPECT_TRUE(agreesToPrintedDigits(figure(*r, std::string(p.key)), p.printed)) << p.key;
  }
}

TEST(LipmExamplePublished, IsDeterministic) {
  const auto a = runPublished();
  if (!a) GTEST_SKIP() << kPublishedFile << " not found";
  const auto b = runPublished();
  ASSERT_TRUE(b);
  for (const auto run : {&LipmExampleResult::undisturbed, &LipmExampleResult::disturbed,
                         &LipmExampleResult::reactive}) {
    const LipmRun& x = (*a).*run;
    const LipmRun& y = (*b).*run;
    EXPECT_EQ(x.p_ref, y.p_ref);
    EXPECT_EQ(x.c, y.c);
    EXPECT_EQ(x.cd, y.cd);
    EXPECT_EQ(x.p, y.p);
  }
  EXPECT_EQ(a->modification_at_step, b->modification_at_step);
}

TEST(LipmExampleFigures, AgreementToPrintedDigitsIsHalfAUnitOfTheLastDigit) {
  EXPECT_TRUE(agreesToPrintedDigits(0.1434226695, "0.143423"));
  EXPECT_TRUE(agreesToPrintedDigits(0.1434225, "0.143423"));   // 5e-7 away
  EXPECT_FALSE(agreesToPrintedDigits(0.1434224, "0.143423"));  // 6e-7 away
  EXPECT_TRUE(agreesToPrintedDigits(-0.01701172019, "-0.01701172"));
  EXPECT_FALSE(agreesToPrintedDigits(0.01701172019, "-0.01701172"));
}

// ---------------------------------------------------------------------------------------------
// Bad input

TEST(LipmExampleInput, ReadZmpReferenceReadsOneValueALineAndSkipsBlankLines) {
  test::TempDir dir;
  writeFile(dir / "ref.csv", "0\n0.25\n\n-1e-3\r\n  7 \n");
  auto values = readZmpReference((dir / "ref.csv").string());
  ASSERT_TRUE(values) << values.error().message();
  EXPECT_EQ(*values, (std::vector<double>{0.0, 0.25, -1e-3, 7.0}));
}

TEST(LipmExampleInput, ReadZmpReferenceRefusesAMissingFile) {
  test::TempDir dir;
  const std::string path = (dir / "missing.csv").string();
  auto values = readZmpReference(path);
  ASSERT_FALSE(values);
  EXPECT_EQ(values.error().parameter, "--zmp-ref");
  EXPECT_NE(values.error().message().find(path), std::string::npos);
}

TEST(LipmExampleInput, ReadZmpReferenceRefusesABadLineAndNamesIt) {
  test::TempDir dir;
  for (const std::string bad : {"abc", "0.1 0.2", "0.1x", "nan", "inf"}) {
    writeFile(dir / "ref.csv", "0\n0.1\n" + bad + "\n0\n");
    auto values = readZmpReference((dir / "ref.csv").string());
    ASSERT_FALSE(values) << "'" << bad << "' accepted";
    EXPECT_NE(values.error().message().find("line 3"), std::string::npos)
        << values.error().message();
  }
}

TEST(LipmExampleInput, ReadZmpReferenceRefusesAnEmptyFile) {
  test::TempDir dir;
  writeFile(dir / "ref.csv", "\n\n");
  EXPECT_FALSE(readZmpReference((dir / "ref.csv").string()));
}

TEST(RunLipmExample, RefusesAReferenceTooShortForTheFramesAndThePreview) {
  LipmExampleInput input;
  input.zmp_ref = builtinWalkInPlaceReference(400);  // needs 400 + N + 1 = 501
  auto result = runLipmExample(input);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().parameter, "zmp_ref");
  EXPECT_NE(result.error().message().find("501"), std::string::npos) << result.error().message();

  input.zmp_ref = builtinWalkInPlaceReference(501);
  EXPECT_TRUE(runLipmExample(input));
}

TEST(RunLipmExample, RefusesBadParametersNamingThem) {
  LipmExampleInput input;
  input.zmp_ref = builtinWalkInPlaceReference();
  input.parameters.zc = -0.26;
  auto result = runLipmExample(input);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().parameter, "preview.zc");
}

// ---------------------------------------------------------------------------------------------
// Outputs

TEST(LipmExampleOutput, CsvColumnsAreFrameThenFourSignalsOfEachRun) {
  const LipmExampleResult r = runBuiltin();
  const std::vector<Column> columns = lipmExampleColumns(r);
  std::vector<std::string> names;
  for (const Column& c : columns) {
    names.push_back(c.name);
    EXPECT_EQ(c.values.size(), 400u) << c.name;
  }
  const std::vector<std::string> expected{
      "frame",           "undisturbed_p_ref", "undisturbed_c", "undisturbed_cd", "undisturbed_p",
      "disturbed_p_ref", "disturbed_c",       "disturbed_cd",  "disturbed_p",    "reactive_p_ref",
      "reactive_c",      "reactive_cd",       "reactive_p"};
  EXPECT_EQ(names, expected);
  EXPECT_EQ(columns[0].values.front(), 1.0);
  EXPECT_EQ(columns[0].values.back(), 400.0);
  EXPECT_EQ(columns[12].values, r.reactive.p);
}

TEST(LipmExampleOutput, FiguresComeInTheOrderAndWithTheKeysOfThePublishedOnes) {
  const std::vector<LipmFigure> figures = lipmExampleFigures(runBuiltin());
  ASSERT_EQ(figures.size(), kPublishedFigures.size());
  for (std::size_t i = 0; i < figures.size(); ++i) {
    EXPECT_EQ(figures[i].key, kPublishedFigures[i].key);
  }
  EXPECT_EQ(figures[3].frames.text(), "195");
  EXPECT_EQ(figures[0].frames.text(), "150..260");
}

TEST(LipmExampleOutput, PlotsShowTheFiguresTimeSpanWithEventMarkers) {
  const LipmExampleResult r = runBuiltin();
  for (const LinePlot& plot : {lipmFig2(r), lipmFig6(r)}) {
    ASSERT_TRUE(plot.x_range);
    EXPECT_EQ(*plot.x_range, (std::pair{1.0, 2.5}));
    EXPECT_EQ(plot.markers.size(), 5u);  // 3 disturbances, 2 steps
    EXPECT_NE(plot.x_label.find("[s]"), std::string::npos);
    EXPECT_NE(plot.y_label.find("[m]"), std::string::npos);
    for (const Series& s : plot.series) EXPECT_EQ(s.x.size(), s.y.size()) << s.title;
  }
  EXPECT_NEAR(lipmFig2(r).markers[0].x, 1.70, 1e-12);  // frame 170 at 170 * dt
}

}  // namespace
}  // namespace rstep::experiments
