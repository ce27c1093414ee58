// valo bench: the sweep's outputs, its Pareto frontier and cheapest-configuration answers
// recomputed here by brute force from the points it reports, and its page in headless Chromium.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/run_valo.hpp"

namespace {

namespace fs = std::filesystem;

TEST(Bench, SweepReportsEveryPointWithAParetoFrontierAndCheapestAnswersThatCheckOut) {
  const fs::path out = valo::test::scratchPath("bench");
  fs::remove_all(out);
  const valo::test::Result r =
      valo::test::valo("bench " + std::string(VALO_DATA_DIR) + "/scenes/thesis-sphere.json -o " + out.string() +
                       " --tessellations 8,16,32,64 --frames 1 --backends soft --lighting phong --size 160x120 "
                       "--targets 0.05,0.01,1e-9");
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(out / "bench.json");
  const auto j = nlohmann::json::parse(in);
  const auto& points = j["points"];
  ASSERT_EQ(points.size(), 12u) << "3 techniques x 4 tessellations";
  std::ifstream csv(out / "bench.csv");
  EXPECT_EQ(std::count(std::istreambuf_iterator<char>(csv), std::istreambuf_iterator<char>(), '\n'), 13);

  // Pareto: no other point is at least as fast and at least as accurate, and better in one.
  for (const auto& p : points) {
    bool dominated = false;
    for (const auto& q : points)
      dominated = dominated || (q["frame_ms"] <= p["frame_ms"] && q["interior_rmse"] <= p["interior_rmse"] &&
                                (q["frame_ms"] < p["frame_ms"] || q["interior_rmse"] < p["interior_rmse"]));
    EXPECT_EQ(p["pareto"].get<bool>(), !dominated) << p["id"];
  }
  // The cheapest point under each target, by brute force.
  const auto& cheapest = j["analysis"]["phong"]["cheapest_below"];
  ASSERT_EQ(cheapest.size(), 3u);
  for (const auto& c : cheapest) {
    const nlohmann::json* best = nullptr;
    for (const auto& p : points)
      if (p["interior_rmse"].get<double>() <= c["target"].get<double>() &&
          (!best || p["frame_ms"] < (*best)["frame_ms"]))
        best = &p;
    if (best)
      EXPECT_EQ(c["point"], (*best)["id"]) << c;
    else
      EXPECT_TRUE(c["point"].is_null()) << c;
  }
  EXPECT_TRUE(cheapest[2]["point"].is_null()) << "nothing reaches 1e-9";
  // More segments, less error, for each technique (the sweep measures what it says). From 16
  // segments on: at 8 the polygon's interior stops well short of the limb, where flat's error is
  // largest, so flat at 8 segments measures less error than at 16.
  for (const char* technique : {"flat", "gouraud", "phong"}) {
    double previous = 1;
    for (const auto& p : points)
      if (p["technique"] == technique && p["tessellation"] >= 16) {
        EXPECT_LT(p["interior_rmse"].get<double>(), previous) << p["id"];
        previous = p["interior_rmse"];
      }
  }

  // The page: no errors, three plots drawn.
  const valo::test::Result page = valo::test::chromiumDom(out / "index.html", out / "profile", out / "chromium.log");
  ASSERT_EQ(page.code, 0) << page.out;
  const std::string& dom = page.out;
  const std::string html = dom.substr(0, dom.find("<head>"));
  EXPECT_NE(html.find("data-errors=\"0\""), std::string::npos) << html;
  const std::string charts = valo::test::htmlAttribute(html, "data-charts");
  ASSERT_FALSE(charts.empty()) << html;
  const auto painted = nlohmann::json::parse(charts);
  for (const char* chart : {"pareto", "error", "time"}) EXPECT_GT(painted.value(chart, 0), 1000) << chart;
}

}  // namespace
