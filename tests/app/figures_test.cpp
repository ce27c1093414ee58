// valo figures: every figure written, every claim of the thesis measured and holding, and the
// fitted Blinn-Phong exponent near the known n_blinn ≈ 4 n_phong (an expectation from theory,
// not from valo).
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/run_valo.hpp"

namespace {

namespace fs = std::filesystem;

TEST(Figures, RegeneratesTheFiguresAndEveryClaimHoldsWithItsNumbers) {
  const fs::path out = valo::test::scratchPath("figures");
  fs::remove_all(out);
  const valo::test::Result r = valo::test::valo("figures --data " + std::string(VALO_DATA_DIR) + " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(out / "figures.json");
  const auto j = nlohmann::json::parse(in);
  std::set<int> numbers;
  for (const auto& f : j["figures"]) {
    numbers.insert(f["figure"].get<int>());
    EXPECT_TRUE(fs::exists(out / f["image"].get<std::string>())) << f;
    EXPECT_TRUE(fs::exists(out / f["strip"].get<std::string>())) << f;
  }
  EXPECT_EQ(numbers, (std::set<int>{1, 3, 7, 9, 10, 12}));
  ASSERT_EQ(j["claims"].size(), 4u);
  for (const auto& c : j["claims"]) {
    EXPECT_TRUE(c["holds"].get<bool>()) << c.dump(1);
    EXPECT_FALSE(c["numbers"].empty()) << c["claim"];
  }
  for (const auto& fit : j["claims"][3]["numbers"]["fits"]) {
    EXPECT_GT(fit["ratio"].get<double>(), 3.0) << fit;
    EXPECT_LT(fit["ratio"].get<double>(), 5.0) << fit;
  }
  EXPECT_TRUE(fs::exists(out / "figures.md"));
}

}  // namespace
