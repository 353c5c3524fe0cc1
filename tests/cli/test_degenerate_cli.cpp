// End to end: a mesh whose every face repeats a vertex id ("3 0 0 0") has nothing to cut. Every
// command that needs faces refuses it as bad input (exit 2, one line naming the problem) and
// leaves no output behind, instead of reading a missing Reeb graph arc.
#include <gtest/gtest.h>

#include <fstream>

#include "support/run_cli.hpp"

namespace {

namespace fs = std::filesystem;
using reebshape::testing::count_lines;
using reebshape::testing::quote;
using reebshape::testing::run_cli;
using reebshape::testing::scratch_dir;

TEST(CliDegenerate, NoUsableFaceIsExitTwo) {
  const auto dir = scratch_dir("degenerate");
  const fs::path mesh = dir / "points.off";
  { std::ofstream(mesh) << "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 0 0\n3 0 0 0\n"; }
  for (const char* command : {"segment", "skeleton"}) {
    const fs::path out =
        dir / (std::string(command) + (std::string(command) == "segment" ? ".seg" : ".json"));
    const auto r = run_cli(std::string(command) + " " + quote(mesh.string()) + " -o " + quote(out.string()));
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.err;
    EXPECT_EQ(count_lines(r.err, ""), 1u) << command << ": " << r.err;
    EXPECT_NE(r.err.find("face"), std::string::npos) << command << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << command;
  }
}

}  // namespace
