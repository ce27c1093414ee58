#include "scene/isa.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "scene/error.hpp"

namespace valo::scene {
namespace {

// The cap setMaxIsa gave: 0 none, else 1 + the level.
std::atomic<int> capSet{0};

std::optional<Isa> environmentCap() {
  const char* value = std::getenv("VALO_MAX_ISA");
  if (value == nullptr || *value == '\0') return std::nullopt;
  const std::optional<Isa> isa = valueOf(kIsaNames, value);
  if (isa && *isa != Isa::Native) return isa;
  throw InputError(fmt::format("VALO_MAX_ISA: '{}' is not one of x86-64-v2, x86-64-v3, x86-64-v4", value));
}

}  // namespace

std::vector<Isa> runnableIsas() {
#if defined(VALO_ISA_LEVELS)
  // The build's baseline is x86-64-v2, so every machine it runs on has v2. GCC knows the levels
  // by name (the psABI's feature sets); Clang 14 knows their features: v3's AVX2, FMA and BMI
  // (its F16C, MOVBE and LZCNT came with them in every such CPU), v4's AVX-512 F, BW, CD, DQ, VL.
  std::vector<Isa> levels{Isa::X86_64_V2};
  __builtin_cpu_init();
#if defined(__clang__)
  const bool v3 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") &&
                  __builtin_cpu_supports("bmi2");
  const bool v4 = v3 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                  __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
                  __builtin_cpu_supports("avx512vl");
#else
  const bool v3 = __builtin_cpu_supports("x86-64-v3"), v4 = __builtin_cpu_supports("x86-64-v4");
#endif
  if (v3) levels.push_back(Isa::X86_64_V3);
  if (v4) levels.push_back(Isa::X86_64_V4);
  return levels;
#else
  return {Isa::Native};
#endif
}

Isa kernelIsa() {
  const std::vector<Isa> levels = runnableIsas();
  const int set = capSet.load();
  const std::optional<Isa> cap = set != 0 ? std::optional<Isa>(Isa(set - 1)) : environmentCap();
  if (levels.front() == Isa::Native || !cap) return levels.back();
  Isa best = levels.front();
  for (Isa level : levels)
    if (level <= *cap) best = level;
  return best;
}

void setMaxIsa(std::optional<Isa> cap) { capSet.store(cap ? int(*cap) + 1 : 0); }

std::string isaDescription(Isa isa) {
  const std::vector<Isa> levels = runnableIsas();
  if (isa == Isa::Native) return "native (built for the building machine, VALO_NATIVE=ON)";
  std::vector<std::string_view> names;
  for (Isa level : levels) names.push_back(nameOf(kIsaNames, level));
  const std::string_view what = isa == Isa::X86_64_V4 ? "AVX-512" : isa == Isa::X86_64_V3 ? "AVX2, FMA" : "SSE4.2";
  return fmt::format("{} ({}; portable build, runnable here: {})", nameOf(kIsaNames, isa), what,
                     fmt::join(names, ", "));
}

}  // namespace valo::scene
