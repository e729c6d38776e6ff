#include <gtest/gtest.h>

#include <string>

#include "TestTempDir.hpp"
#include "rover/core/AtomicFile.hpp"
#include "rover/core/Error.hpp"
#include "rover/core/JsonFile.hpp"

using namespace rover;

namespace {

std::string jsonErrorOf(const std::filesystem::path& file) {
  try {
    (void)readJsonFile(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// A valid file parses to the document written.
TEST(JsonFile, ReadsWhatWasWritten) {
  const rover::test::TestTempDir scratch("jsonfile");
  writeFileAtomic(scratch / "ok.json", "{\n  \"a\": 1.5,\n  \"b\": [1, 2]\n}\n");
  const nlohmann::json j = readJsonFile(scratch / "ok.json");
  EXPECT_EQ(j.at("a").get<double>(), 1.5);
  EXPECT_EQ(j.at("b").size(), 2u);
}

// A syntax error names the file and the line of the offending byte: a stray
// token on line 3, and a file cut off after line 2 (the error is at its end).
TEST(JsonFile, SyntaxErrorNamesFileAndLine) {
  const rover::test::TestTempDir scratch("jsonfile");
  const auto bad = scratch / "bad.json";
  writeFileAtomic(bad, "{\n  \"a\": 1,\n  \"b\": x\n}\n");
  const std::string e = jsonErrorOf(bad);
  EXPECT_NE(e.find(bad.string() + ":3:"), std::string::npos) << e;
  EXPECT_NE(e.find("not valid JSON"), std::string::npos) << e;

  const auto cut = scratch / "cut.json";
  writeFileAtomic(cut, "{\n  \"a\": 1,\n");
  const std::string c = jsonErrorOf(cut);
  EXPECT_NE(c.find(cut.string() + ":3:"), std::string::npos) << c;
}

// A missing file is an InputError naming it, not a parse error.
TEST(JsonFile, MissingFileIsNamed) {
  const rover::test::TestTempDir scratch("jsonfile");
  const std::string e = jsonErrorOf(scratch / "none.json");
  EXPECT_NE(e.find("none.json"), std::string::npos) << e;
  EXPECT_EQ(e.find("not valid JSON"), std::string::npos) << e;
}
