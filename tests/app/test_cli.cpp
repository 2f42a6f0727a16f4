// The rstep program end to end: runs the built binary (RSTEP_BINARY) through the shell and
// checks exit codes, stdout, stderr and the files written. No test needs gnuplot: the runs
// that write outputs hide it (PATH without it) unless they check the plots themselves.
// The commands are tested in test_cmd_<command>.cpp, beside this file; this one tests the
// program itself (app/main.cpp).
#include <gtest/gtest.h>

#include <string>

#include "cli_support.hpp"

namespace {

using namespace rstep::test;  // NOLINT(google-build-using-namespace): the helpers of cli_support
using rstep::test::rstep;     // hides the namespace rstep for unqualified calls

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

}  // namespace
