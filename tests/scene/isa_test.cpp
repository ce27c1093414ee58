// Instruction-set levels (scene/isa.hpp) against the kernel's own account of the CPU: the flags
// /proc/cpuinfo lists, with the x86-64 psABI's definition of each level.
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "scene/error.hpp"
#include "scene/isa.hpp"

namespace valo::scene {
namespace {

std::set<std::string> cpuFlags() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("flags", 0) == 0) {
      std::istringstream words(line.substr(line.find(':') + 1));
      return {std::istream_iterator<std::string>(words), std::istream_iterator<std::string>()};
    }
  return {};
}

bool hasAll(const std::set<std::string>& flags, std::initializer_list<const char*> names) {
  return std::all_of(names.begin(), names.end(), [&](const char* n) { return flags.count(n) != 0; });
}

bool contains(const std::vector<Isa>& levels, Isa isa) {
  return std::find(levels.begin(), levels.end(), isa) != levels.end();
}

// Restores the process' cap and VALO_MAX_ISA after a test.
struct CapGuard {
  ~CapGuard() {
    setMaxIsa(std::nullopt);
    unsetenv("VALO_MAX_ISA");
  }
};

TEST(Isa, RunnableLevelsAreTheOnesTheCpuHas) {
  const std::vector<Isa> levels = runnableIsas();
  ASSERT_FALSE(levels.empty());
  if (levels.front() == Isa::Native) GTEST_SKIP() << "a native build has one level";
  const std::set<std::string> flags = cpuFlags();
  if (flags.empty()) GTEST_SKIP() << "no /proc/cpuinfo flags to compare with";
  EXPECT_EQ(levels.front(), Isa::X86_64_V2);
  EXPECT_TRUE(hasAll(flags, {"sse4_2", "popcnt", "ssse3", "cx16"})) << "x86-64-v2 is the build's baseline";
  // v3 also has LZCNT, which the kernel lists as "abm" only where CPUID's AMD leaf has it (a virtual
  // machine may leave it out), so it is not asked for here.
  EXPECT_EQ(contains(levels, Isa::X86_64_V3),
            hasAll(flags, {"avx", "avx2", "bmi1", "bmi2", "f16c", "fma", "movbe", "xsave"}));
  EXPECT_EQ(contains(levels, Isa::X86_64_V4),
            hasAll(flags, {"avx512f", "avx512bw", "avx512cd", "avx512dq", "avx512vl"}));
  EXPECT_TRUE(std::is_sorted(levels.begin(), levels.end()));
}

TEST(Isa, KernelIsaIsTheHighestRunnableUnderTheCap) {
  const CapGuard guard;
  const std::vector<Isa> levels = runnableIsas();
  EXPECT_EQ(kernelIsa(), levels.back());
  if (levels.front() == Isa::Native) return;
  for (Isa cap : {Isa::X86_64_V2, Isa::X86_64_V3, Isa::X86_64_V4}) {
    setMaxIsa(cap);
    const Isa expected = contains(levels, cap) ? cap : levels.back();
    EXPECT_EQ(kernelIsa(), expected) << "cap " << nameOf(kIsaNames, cap);
  }
  setMaxIsa(std::nullopt);
  EXPECT_EQ(kernelIsa(), levels.back());
}

TEST(Isa, EnvironmentCapsTheLevelAndABadNameIsAnInputError) {
  const CapGuard guard;
  const std::vector<Isa> levels = runnableIsas();
  setenv("VALO_MAX_ISA", "x86-64-v2", 1);
  EXPECT_EQ(kernelIsa(), levels.front() == Isa::Native ? Isa::Native : Isa::X86_64_V2);
  setMaxIsa(levels.back());  // the process' cap wins over the environment's
  EXPECT_EQ(kernelIsa(), levels.back());
  setMaxIsa(std::nullopt);
  setenv("VALO_MAX_ISA", "avx9000", 1);  // an error in every build, also where nothing is capped
  try {
    (void)kernelIsa();
    ADD_FAILURE() << "VALO_MAX_ISA=avx9000 was accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "VALO_MAX_ISA: 'avx9000' is not one of x86-64-v2, x86-64-v3, x86-64-v4");
  }
}

TEST(Isa, RunAtCallsTheBodyOnceAtEveryLevel) {
  for (Isa isa : runnableIsas()) {
    int calls = 0;
    double sum = 0;
    runAt(isa, [&] {
      ++calls;
      for (int i = 1; i <= 100; ++i) sum += 1.0 / i;
    });
    EXPECT_EQ(calls, 1) << nameOf(kIsaNames, isa);
    EXPECT_NEAR(sum, 5.187377517639621, 1e-12) << nameOf(kIsaNames, isa);  // H_100
  }
}

TEST(Isa, DescriptionNamesTheLevel) {
  for (Isa isa : runnableIsas()) EXPECT_NE(isaDescription(isa).find(nameOf(kIsaNames, isa)), std::string::npos);
}

}  // namespace
}  // namespace valo::scene
