#pragma once
// Files the tests write go under one folder of this process's own in the temporary folder
// (ctest runs tests in parallel processes, and two builds' test runs may overlap). The folder
// is removed when the test program ends with every test passed; a failing run keeps it, to be
// looked at.
#include <unistd.h>
#include <filesystem>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

namespace valo::test {

inline std::filesystem::path scratchRoot() {
  return std::filesystem::temp_directory_path() / ("valo-test-" + std::to_string(::getpid()));
}

class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    if (!::testing::UnitTest::GetInstance()->Passed()) return;
    std::error_code ignored;
    std::filesystem::remove_all(scratchRoot(), ignored);
  }
};

// Registered once per test program, before main runs the tests.
inline ::testing::Environment* const kScratchCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

// A path named `name` in the scratch folder, which is created; the path itself is not.
inline std::filesystem::path scratchPath(const std::string& name) {
  std::filesystem::create_directories(scratchRoot());
  return scratchRoot() / name;
}

// An empty folder named `name` in the scratch folder (a test's own: emptied if it was there).
inline std::filesystem::path scratchFolder(const std::string& name) {
  const std::filesystem::path dir = scratchPath(name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace valo::test
