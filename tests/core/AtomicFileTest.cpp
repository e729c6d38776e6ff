#include <gtest/gtest.h>

#include <filesystem>

#include "TestTempDir.hpp"
#include "rover/core/AtomicFile.hpp"

using namespace rover;

// Nothing appears at the target until commit(); an abandoned file leaves no trace.
TEST(AtomicFile, CommitOrNothing) {
  const rover::test::TestTempDir scratch("atomic");
  const auto dir = scratch / "out";  // not created: AtomicFile makes the parent
  const auto target = dir / "out.csv";
  {
    AtomicFile f(target);
    f.stream() << "half";
    EXPECT_FALSE(std::filesystem::exists(target));
  }
  EXPECT_FALSE(std::filesystem::exists(target));
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  writeFileAtomic(target, "old\n");
  {
    AtomicFile f(target);
    f.stream() << "new\n";
    EXPECT_EQ(readTextFile(target), "old\n");  // the old file survives until commit
    f.commit();
  }
  EXPECT_EQ(readTextFile(target), "new\n");
}
