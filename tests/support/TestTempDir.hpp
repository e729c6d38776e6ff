#pragma once
/// \file TestTempDir.hpp
/// A fresh scratch directory for the running test, removed when the object
/// goes out of scope. Unique per process and test: ctest -j runs every test
/// in its own process (gtest_discover_tests), so tests of one suite that
/// shared a fixed /tmp path raced on it (seen under the asan preset, where
/// the slower processes overlap: one test read another's captured stderr).

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace rover::test {

class TestTempDir {
 public:
  explicit TestTempDir(const std::string& tag) {
    std::string name = "rover_" + tag + "_" + std::to_string(::getpid());
    if (const auto* info = ::testing::UnitTest::GetInstance()->current_test_info())
      name += std::string("_") + info->test_suite_name() + "_" + info->name();
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TestTempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TestTempDir(const TestTempDir&) = delete;
  TestTempDir& operator=(const TestTempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace rover::test
