// Atomic outputs leave nothing behind: a temporary is removed when its write fails, when the
// process is stopped by a signal, and, after a kill -9, by the next write into its folder. The
// oracle is the folder's listing, and the child's wait status for how it ended.
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "scene/atomic_file.hpp"
#include "tests/scratch.hpp"

namespace {

namespace fs = std::filesystem;

fs::path freshFolder(const std::string& name) {
  const fs::path dir = valo::test::scratchPath("atomic-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A PID that no process has: a child's, after it was reaped.
pid_t deadPid() {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);
  return child;
}

TEST(AtomicFile, AFailedWriteLeavesNeitherTheTemporaryNorAChangedDestination) {
  const fs::path dir = freshFolder("failed");
  valo::scene::writeTextAtomically(dir / "out.txt", "old");
  EXPECT_THROW(valo::scene::writeAtomically(dir / "out.txt",
                                            [](const fs::path& tmp) {
                                              std::ofstream(tmp) << "half";
                                              throw std::runtime_error("disk full");
                                            }),
               std::runtime_error);
  EXPECT_EQ(listing(dir), std::vector<std::string>{"out.txt"});
  std::ifstream in(dir / "out.txt");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "old");
}

TEST(AtomicFile, SigtermWhileWritingRemovesTheTemporaryAndEndsByTheSignal) {
  for (int signal : {SIGTERM, SIGINT}) {
    const fs::path dir = freshFolder("signal-" + std::to_string(signal));
    const pid_t child = fork();
    if (child == 0) {
      valo::scene::removeTemporariesOnSignal();
      valo::scene::writeAtomically(dir / "image.exr", [&](const fs::path& tmp) {
        std::ofstream(tmp) << "partial";
        raise(signal);  // as if the user pressed ^C or CI cancelled the job mid-write
      });
      _exit(0);  // not reached: the handler ends the process by the signal
    }
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signal) << "status " << status;
    EXPECT_TRUE(listing(dir).empty()) << listing(dir).front();
  }
}

TEST(AtomicFile, TheNextWriteIntoAFolderRemovesTemporariesOfProcessesThatAreGone) {
  const fs::path dir = freshFolder("stale");
  const std::string stale = ".image.tmp-" + std::to_string(deadPid()) + "-3.exr";
  const std::string live = ".image.tmp-" + std::to_string(getppid()) + "-0.exr";  // the test runner's parent
  for (const std::string& name : {stale, live, std::string(".notes.tmp-x.txt"), std::string("keep.exr")})
    std::ofstream(dir / name) << "x";
  valo::scene::writeTextAtomically(dir / "out.txt", "new");
  EXPECT_EQ(listing(dir), (std::vector<std::string>{live, ".notes.tmp-x.txt", "keep.exr", "out.txt"}));
}

// In a folder many machines share, another machine's temporary names a process this one cannot
// see: it is kept (its writer may be running) until it is a day old.
TEST(AtomicFile, AnotherMachinesTemporaryIsKeptUntilItIsADayOld) {
  const fs::path dir = freshFolder("foreign");
  const std::string fresh = ".ref.tmp-" + std::to_string(deadPid()) + ".othermachine-0.exr";
  const std::string old = ".ref.tmp-" + std::to_string(deadPid()) + ".othermachine-1.exr";
  const std::string mine = ".ref.tmp-" + std::to_string(deadPid()) + "-2.exr";  // no host: this machine's
  for (const std::string& name : {fresh, old, mine}) std::ofstream(dir / name) << "x";
  fs::last_write_time(dir / old, fs::file_time_type::clock::now() - std::chrono::hours(25));
  EXPECT_EQ(valo::scene::removeStaleTemporaries(dir), 2u);
  EXPECT_EQ(listing(dir), (std::vector<std::string>{fresh}));
}

}  // namespace
