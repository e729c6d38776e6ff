// The README's "Chapter 4 reproduced" table: `chapter4_table` on two small
// fixture results directories prints exactly the expected Markdown, and
// scripts/update_chapter4_table.sh replaces the block between the markers
// (and only it), is idempotent, and leaves the README untouched on error.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "ChildProcess.hpp"
#include "rover/core/Error.hpp"
#include "rover/studies/Chapter4Table.hpp"

using namespace rover;
using namespace rover::test;

namespace {

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

// Two studies' thesis_comparison.csv as writeThesisComparison writes them:
// numbers, a trend that holds and one that does not (with a '|' to escape),
// a value the study could not compute (nan), a thesis value of 0 (no
// relative difference) and a calibration target. Plus a directory without
// the file and a stray file, both ignored.
fs::path fixture(const std::string& name) {
  const fs::path dir = scratch(name) / "results";
  write(dir / "beta_study" / "thesis_comparison.csv",
        "item,thesis_value,our_value,unit,relative_difference,note\n"
        "default NFD,158.1,158,N,-0.000632511068943,calibration target; thesis L1070\n");
  write(dir / "alpha_study" / "thesis_comparison.csv",
        "item,thesis_value,our_value,unit,relative_difference,note\n"
        "\"length, minimum\",0.3,0.30281402531842455,m,0.009380084394748541,\"thesis L1134, Fig. 4.24\"\n"
        "torque,60,55.5,N*m,-0.075,thesis L1157\n"
        "a trend holds,1,1,-,0,trend: something\n"
        "a trend fails,1,0,-,-1,trend: other | pipe\n"
        "missing,12,nan,N,,study could not compute\n"
        "zero,0,3,N,,thesis value zero\n");
  write(dir / "no_comparison" / "results.csv", "x\n1\n");
  write(dir / "stray.csv", "item\n");
  return dir;
}

const char* const kExpected =
    "| study | item | thesis | ours | unit | relative difference | note |\n"
    "|---|---|---|---|---|---|---|\n"
    "| `alpha_study` | length, minimum | 0.3 | 0.3028 | m | +0.9 % | thesis L1134, Fig. 4.24 |\n"
    "| `alpha_study` | torque | 60 | 55.5 | N*m | -7.5 % | thesis L1157 |\n"
    "| `alpha_study` | a trend holds | yes | yes | - |  | trend: something |\n"
    "| `alpha_study` | a trend fails | yes | no | - |  | trend: other \\| pipe |\n"
    "| `alpha_study` | missing | 12 | n/a | N |  | study could not compute |\n"
    "| `alpha_study` | zero | 0 | 3 | N |  | thesis value zero |\n"
    "| `beta_study` | default NFD | 158.1 | 158 | N | -0.1 % | calibration target; thesis L1070 |\n";

}  // namespace

TEST(Chapter4Table, LibraryGivesTheExpectedTable) {
  const fs::path dir = fixture("c4_library");
  EXPECT_EQ(study::chapter4Table(study::readChapter4Results(dir)), kExpected);
}

TEST(Chapter4Table, ToolPrintsTheExpectedTable) {
  const fs::path dir = fixture("c4_tool");
  std::string out, err;
  ASSERT_EQ(run({bin("chapter4_table"), dir.string()}, dir.parent_path() / "tool", &out, &err), 0) << err;
  EXPECT_EQ(out, kExpected);
  EXPECT_EQ(err, "");
}

TEST(Chapter4Table, BadInputIsExit2WithOneLineAndNoTable) {
  const fs::path base = scratch("c4_bad");
  write(base / "empty" / "x" / "results.csv", "a\n1\n");
  write(base / "malformed" / "s" / "thesis_comparison.csv",
        "item,thesis_value,our_value,unit,relative_difference,note\nx,abc,1,N,,n\n");
  write(base / "nocolumn" / "s" / "thesis_comparison.csv", "item,thesis_value\nx,1\n");
  for (const char* d : {"missing", "empty", "malformed", "nocolumn"}) {
    std::string out, err;
    EXPECT_EQ(run({bin("chapter4_table"), (base / d).string()}, base / (std::string(d) + "_log"), &out, &err), 2) << d;
    EXPECT_EQ(out, "") << d;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << d << ": " << err;
  }
}

TEST(Chapter4Table, ScriptReplacesOnlyTheMarkedBlockAtomically) {
  const fs::path dir = fixture("c4_script");
  const fs::path readme = dir.parent_path() / "README.md";
  const std::string before = "# Title\n\ntext before\n\n<!-- chapter4-table -->\n";
  const std::string after = "<!-- /chapter4-table -->\n\ntext after | kept\n";
  write(readme, before + "| an old table |\n| typed by hand |\n" + after);
  const std::string script = std::string(ROVER_SOURCE_DIR) + "/scripts/update_chapter4_table.sh";
  const std::vector<std::string> env{"CHAPTER4_TABLE=" + bin("chapter4_table")};
  std::string err;
  ASSERT_EQ(run({"/bin/bash", script, dir.string(), readme.string()}, dir.parent_path() / "s1", nullptr, &err, env), 0)
      << err;
  EXPECT_EQ(readFile(readme), before + kExpected + after);
  // Idempotent.
  ASSERT_EQ(run({"/bin/bash", script, dir.string(), readme.string()}, dir.parent_path() / "s2", nullptr, &err, env), 0)
      << err;
  EXPECT_EQ(readFile(readme), before + kExpected + after);
  // No temporary file left beside the README.
  int files = 0;
  for (const auto& e : fs::directory_iterator(readme.parent_path())) files += e.is_regular_file();
  EXPECT_EQ(files, 5);  // README.md and the .out, .err logs of the two runs

  // A README without the end marker, or a results directory the tool rejects: exit 2, README unchanged.
  const std::string broken = "# Title\n<!-- chapter4-table -->\nold\n";
  write(readme, broken);
  EXPECT_EQ(run({"/bin/bash", script, dir.string(), readme.string()}, dir.parent_path() / "s3", nullptr, &err, env), 2);
  EXPECT_EQ(readFile(readme), broken);
  write(readme, before + after);
  EXPECT_EQ(run({"/bin/bash", script, (dir / "missing").string(), readme.string()}, dir.parent_path() / "s4", nullptr,
                &err, env),
            2);
  EXPECT_EQ(readFile(readme), before + after);
}
