// The reference cache shared by many processes, and valo cache stats|prune. The oracles: each
// entry read back by OpenImageIO with its stored key equal to its name, the folder's listing, and
// file times set by the test.
#include <filesystem>
#include <fstream>
#include <set>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/run_valo.hpp"

namespace {

namespace fs = std::filesystem;
using valo::test::readJson;
using valo::test::Result;
using valo::test::valo;

fs::path freshDir(const std::string& name) {
  const fs::path dir = valo::test::scratchPath("cache-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Flat and Phong at two tessellations against exact and same: 8 cases, 5 references.
fs::path writeSuite(const fs::path& dir) {
  std::ofstream(dir / "suite.json") << R"({"name": "cache", "frames": 1,
    "defaults": {"techniques": ["flat", "phong"], "tessellations": [8, 32], "sizes": ["96x72"],
                 "gates": {"same": "interior.p999<1e-4"}},
    "scenes": [{"scene": ")" << VALO_DATA_DIR
                                    << R"(/scenes/thesis-sphere.json"}]})";
  return dir / "suite.json";
}

std::vector<fs::path> entries(const fs::path& cache) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(cache)) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// Eight runs of one suite start together on one empty cache: every one renders (some of) the
// same five references and writes them under the same keys. All pass, the cache holds exactly
// five whole entries and no temporary, and every run saw the same images.
TEST(ReferenceCache, ManyProcessesWritingTheSameKeysLeaveOneWholeEntryEach) {
  const fs::path dir = freshDir("concurrent");
  const fs::path suite = writeSuite(dir), cache = dir / "shared";
  constexpr int kRuns = 8;
  std::string script = "cd " + dir.string() + "; ";
  for (int i = 0; i < kRuns; ++i)
    script += "(VALO_DATA_PATH=" + std::string(VALO_SHARED_MESHES) + " " + VALO_EXECUTABLE + " suite " +
              suite.string() + " -o out" + std::to_string(i) + " --cache " + cache.string() + " -q > log" +
              std::to_string(i) + " 2>&1; echo $? > rc" + std::to_string(i) + ") & ";
  script += "wait";
  valo::test::run(script);
  nlohmann::json first;
  for (int i = 0; i < kRuns; ++i) {
    std::ifstream rc(dir / ("rc" + std::to_string(i)));
    int code = -1;
    rc >> code;
    std::ifstream log(dir / ("log" + std::to_string(i)));
    EXPECT_EQ(code, 0) << "run " << i << ":\n" << std::string(std::istreambuf_iterator<char>(log), {});
    nlohmann::json metrics;
    const nlohmann::json results = readJson(dir / ("out" + std::to_string(i)) / "results.json");
    for (const auto& c : results["cases"]) metrics[c["id"].get<std::string>()] = c["metrics"];
    if (i == 0) first = metrics;
    EXPECT_EQ(metrics, first) << "run " << i << " saw other references";
  }
  const std::vector<fs::path> files = entries(cache);
  ASSERT_EQ(files.size(), 5u);
  for (const fs::path& f : files) {
    EXPECT_EQ(f.extension(), ".exr") << f;
    auto in = OIIO::ImageInput::open(f.string());
    ASSERT_TRUE(in) << f << ": " << OIIO::geterror();
    EXPECT_EQ(in->spec().get_string_attribute("valo:key"), f.stem().string()) << f;
    std::vector<float> pixels(std::size_t(in->spec().image_pixels()) * in->spec().nchannels);
    EXPECT_TRUE(in->read_image(0, 0, 0, -1, OIIO::TypeDesc::FLOAT, pixels.data())) << f << ": " << in->geterror();
  }
  const Result stats = valo("cache stats " + cache.string() + " --json");
  ASSERT_EQ(stats.code, 0) << stats.out;
  const nlohmann::json j = nlohmann::json::parse(stats.out);
  EXPECT_EQ(j["entries"], 5);
  EXPECT_EQ(j["temporaries"], 0);
  std::uintmax_t bytes = 0;
  for (const fs::path& f : files) bytes += fs::file_size(f);
  EXPECT_EQ(j["bytes"], bytes);
}

// prune: by age first, then the least recently used beyond the size; a run's reads count as use.
TEST(ReferenceCache, PruneRemovesByLastUseAndSize) {
  const fs::path dir = freshDir("prune");
  const fs::path suite = writeSuite(dir), cache = dir / "cache";
  ASSERT_EQ(valo("suite " + suite.string() + " -o " + (dir / "a").string() + " --cache " + cache.string() + " -q").code,
            0);
  std::vector<fs::path> files = entries(cache);
  ASSERT_EQ(files.size(), 5u);
  std::ofstream(cache / "notes.txt") << "not an entry: prune leaves it";
  // Last used 40, 35, 20, 10 and 0 days ago.
  const auto now = fs::file_time_type::clock::now();
  const int days[] = {40, 35, 20, 10, 0};
  for (int i = 0; i < 5; ++i) fs::last_write_time(files[i], now - std::chrono::hours(24 * days[i]));

  Result r = valo("cache prune " + cache.string() + " --older-than 30d --dry-run");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("would remove 2 entries"), std::string::npos) << r.out;
  EXPECT_EQ(entries(cache).size(), 6u) << "a dry run removes nothing";
  r = valo("cache prune " + cache.string() + " --older-than 30d");
  EXPECT_EQ(r.code, 0) << r.out;
  const auto sorted = [](std::vector<fs::path> v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  EXPECT_EQ(entries(cache), sorted({cache / "notes.txt", files[2], files[3], files[4]}));

  // Keep at most the newest entry's size: the 20- and 10-day-old ones go.
  r = valo("cache prune " + cache.string() + " --max-size " + std::to_string(fs::file_size(files[4])));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(entries(cache), sorted({cache / "notes.txt", files[4]}));

  // A run that takes an entry from the cache marks it used now.
  fs::last_write_time(files[4], now - std::chrono::hours(24 * 50));
  ASSERT_EQ(valo("suite " + suite.string() + " -o " + (dir / "b").string() + " --cache " + cache.string() + " -q").code,
            0);
  EXPECT_LT(fs::file_time_type::clock::now() - fs::last_write_time(files[4]), std::chrono::hours(1));

  for (const std::string bad : {"--max-size 20Q", "--older-than 30", "--older-than -1d", ""}) {
    const Result b = valo("cache prune " + cache.string() + " " + bad);
    EXPECT_EQ(b.code, 2) << bad << ": " << b.out;
  }
}

}  // namespace
