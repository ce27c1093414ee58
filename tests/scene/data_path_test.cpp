#include <fstream>

#include <gtest/gtest.h>

#include "scene/data_path.hpp"
#include "tests/scratch.hpp"

namespace valo::scene {
namespace {

namespace fs = std::filesystem;

TEST(DataPath, SceneFolderFirstThenEachEntryInOrder) {
  const fs::path root = test::scratchPath("data-path");
  fs::remove_all(root);
  for (const char* d : {"scene", "a", "b"}) fs::create_directories(root / d);
  std::ofstream(root / "a" / "m.obj") << "a";
  std::ofstream(root / "b" / "m.obj") << "b";
  std::ofstream(root / "b" / "only-b.obj") << "b";
  const DataPath path({root / "a", root / "b"});

  EXPECT_EQ(path.resolve("m.obj", root / "scene"), root / "a" / "m.obj");
  EXPECT_EQ(path.resolve("only-b.obj", root / "scene"), root / "b" / "only-b.obj");
  std::ofstream(root / "scene" / "m.obj") << "s";
  EXPECT_EQ(path.resolve("m.obj", root / "scene"), root / "scene" / "m.obj");
  EXPECT_EQ(path.resolve("missing.obj", root / "scene"), std::nullopt);
  fs::remove_all(root);
}

TEST(DataPath, OptionComesBeforeEnvironmentAndBuiltInDefault) {
  ::setenv("VALO_DATA_PATH", "/env/one:/env/two", 1);
  const DataPath path = DataPath::fromEnvironment("/opt/x::/opt/y");
  ::unsetenv("VALO_DATA_PATH");
  ASSERT_GE(path.dirs().size(), 4u);
  EXPECT_EQ(path.dirs()[0], "/opt/x");
  EXPECT_EQ(path.dirs()[1], "/opt/y");
  EXPECT_EQ(path.dirs()[2], "/env/one");
  EXPECT_EQ(path.dirs()[3], "/env/two");
}

}  // namespace
}  // namespace valo::scene
