// The valo executable as users run it: exit codes (docs/design.md) and the one-line messages.
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/run_valo.hpp"

namespace {

namespace fs = std::filesystem;

using valo::test::Result;
using valo::test::valo;

const std::string kData = VALO_DATA_DIR;

fs::path scratch(const std::string& name) { return valo::test::scratchPath("cli-" + name); }

TEST(Cli, HelpAndVersionSucceed) {
  EXPECT_EQ(valo("--help").code, 0);
  const Result v = valo("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.out.rfind("valo ", 0), 0u) << v.out;
  for (const char* sub :
       {"scene-info", "reference", "raster", "compare", "suite", "merge", "bench", "stress", "figures", "demo"})
    EXPECT_EQ(valo(std::string(sub) + " --help").code, 0) << sub;
}

TEST(Cli, BadUsageExitsTwo) {
  EXPECT_EQ(valo("").code, 2);
  EXPECT_EQ(valo("no-such-command").code, 2);
  EXPECT_EQ(valo("raster " + kData + "/scenes/thesis-sphere.json -o x.exr --shading toon").code, 2);
}

TEST(Cli, SceneInfoJsonCountsTheTessellation) {
  const Result r = valo("scene-info --json " + kData + "/scenes/thesis-sphere.json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto info = nlohmann::json::parse(r.out);
  // UV sphere 20 x 10: 2 * 20 * (10 - 1) triangles.
  EXPECT_EQ(info["triangles"], 360);
  EXPECT_EQ(info["objects"][0]["closed"], true);
  const Result over = valo("scene-info --json --tessellation 64 " + kData + "/scenes/thesis-sphere.json");
  EXPECT_EQ(nlohmann::json::parse(over.out)["triangles"], 2 * 64 * 31);
}

TEST(Cli, SceneInfoResolvesMeshesThroughTheDataPath) {
  const Result r = valo("scene-info " + kData + "/scenes/meshes.json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("spot"), std::string::npos);
}

TEST(Cli, BadSceneExitsTwoWithOneLineNamingTheFile) {
  const fs::path bad = scratch("bad.json");
  std::ofstream(bad) << "{\"camera\": {}, \"objects\": []}";
  const Result r = valo("scene-info " + bad.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "valo: " + bad.string() + ":1: camera: missing required key \"position\"\n");
  const Result missing = valo("scene-info /nonexistent/scene.json");
  EXPECT_EQ(missing.code, 2);
  EXPECT_EQ(missing.out, "valo: /nonexistent/scene.json: no such file\n");
}

TEST(Cli, ReferenceWritesTheImageAndItsStats) {
  const fs::path dir = scratch("reference");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Result r = valo("reference " + kData + "/scenes/thesis-sphere.json -o " + (dir / "ref.exr").string() +
                        " --size 64x48 --png " + (dir / "ref.png").string() + " --repeat 3 --stats " +
                        (dir / "stats.json").string() + " --explain");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(dir / "ref.exr"));
  EXPECT_TRUE(fs::exists(dir / "ref.png"));
  std::ifstream in(dir / "stats.json");
  const auto stats = nlohmann::json::parse(in);
  EXPECT_EQ(stats["frames"], 3);
  EXPECT_EQ(stats["width"], 64);
  EXPECT_TRUE(stats["median_ms"].contains("hit"));
  EXPECT_NE(r.out.find("single directional light"), std::string::npos) << r.out;
  EXPECT_EQ(
      valo("reference " + kData + "/scenes/thesis-sphere.json -o " + (dir / "x.exr").string() + " --size 64by48").code,
      2);
  EXPECT_EQ(valo("reference " + kData + "/scenes/thesis-sphere.json -o /nonexistent/dir/x.exr").code, 2);
}

TEST(Cli, RasterWritesTheImageAndRejectsBadOptions) {
  const fs::path dir = scratch("raster");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Result r =
      valo("raster " + kData + "/scenes/multi-object.json -o " + (dir / "out.exr").string() +
           " --shading gouraud --lighting phong --tessellation 24 --interpolation screen --size 96x54 --aov --repeat 2"
           " --stats " +
           (dir / "stats.json").string() + " --explain");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(dir / "out.exr"));
  EXPECT_NE(r.out.find("screen-linear"), std::string::npos) << r.out;
  std::ifstream in(dir / "stats.json");
  EXPECT_EQ(nlohmann::json::parse(in)["frames"], 2);
  EXPECT_EQ(valo("raster " + kData + "/scenes/multi-object.json -o x.exr").code, 2) << "--shading is required";
  EXPECT_EQ(valo("raster " + kData + "/scenes/multi-object.json -o x.exr --shading phong --tessellation 2").code, 2);
}

#ifdef VALO_HAS_GL
TEST(Cli, GlBackendWithAnImpossibleEglPlatformExitsTwoAndSaysWhy) {
  const Result r = valo("raster " + kData + "/scenes/thesis-sphere.json -o " + scratch("gl.exr").string() +
                            " --shading phong --backend gl",
                        "VALO_EGL_PLATFORM=no-such-platform");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(r.out.rfind("valo: no EGL display: ", 0), 0u) << r.out;
  const Result ok = valo("raster " + kData + "/scenes/thesis-sphere.json -o " + scratch("gl.exr").string() +
                         " --shading phong --backend gl --explain");
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_NE(ok.out.find("OpenGL"), std::string::npos) << ok.out;
}
#endif

#ifdef VALO_HAS_VULKAN
TEST(Cli, VulkanBackendWithAnImpossibleDeviceExitsTwoAndSaysWhy) {
  const std::string raster = "raster " + kData + "/scenes/thesis-sphere.json -o " + scratch("vk.exr").string() +
                             " --shading phong --backend vulkan";
  for (const char* device : {"VALO_VULKAN_DEVICE=99", "VALO_VULKAN_DEVICE=first"}) {
    const Result r = valo(raster, device);
    EXPECT_EQ(r.code, 2) << device << ": " << r.out;
    EXPECT_EQ(r.out.rfind("valo: no Vulkan device: VALO_VULKAN_DEVICE=", 0), 0u) << r.out;
    EXPECT_NE(r.out.find("0 llvmpipe"), std::string::npos) << "the devices there are: " << r.out;
  }
  const Result none = valo(raster, "VK_ICD_FILENAMES=/nonexistent/icd.json");
  EXPECT_EQ(none.code, 2) << none.out;
  EXPECT_EQ(none.out.rfind("valo: no Vulkan device: the loader finds no driver", 0), 0u) << none.out;
  const Result ok = valo(raster + " --explain", "VALO_VULKAN_DEVICE=0");
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_NE(ok.out.find("Vulkan: llvmpipe"), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("(validation on)"), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("timestamp queries"), std::string::npos) << ok.out;
}
#endif

TEST(Cli, CompareWritesMetricsMapsAndGates) {
  const fs::path dir = scratch("compare");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string scene = kData + "/scenes/thesis-sphere.json";
  const std::string ref = (dir / "ref.exr").string(), test = (dir / "test.exr").string();
  ASSERT_EQ(valo("reference " + scene + " -o " + ref + " --size 96x64 --surface gouraud").code, 0);
  ASSERT_EQ(valo("raster " + scene + " -o " + test + " --size 96x64 --shading gouraud").code, 0);
  ASSERT_EQ(valo("raster " + scene + " -o " + (dir / "small.exr").string() + " --size 48x32 --shading gouraud").code,
            0);

  const Result r = valo("compare " + ref + " " + test + " --heatmap " + (dir / "h.png").string() + " --signed " +
                        (dir / "s.png").string() + " --strip " + (dir / "strip.png").string() + " --json " +
                        (dir / "m.json").string() + " --gate 'interior.max<0.5,flip.mean<1'");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"h.png", "s.png", "strip.png"}) EXPECT_TRUE(fs::exists(dir / f)) << f;
  std::ifstream in(dir / "m.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["schema"], "valo.compare/1");
  EXPECT_EQ(j["pass"], true);
  EXPECT_EQ(j["gates"].size(), 2u);
  EXPECT_EQ(j["flip"]["mode"], "hdr");
  for (const char* mask : {"all", "interior", "silhouette", "background"})
    for (const char* key : {"pixels", "rgb", "r", "g", "b", "y", "ssim", "flip"})
      EXPECT_TRUE(j["metrics"][mask].contains(key)) << mask << "." << key;

  // A failing term: exit 1, and the output names it with its value.
  const Result fail = valo("compare " + ref + " " + test + " --gate 'interior.max<0.5,interior.rmse<1e-12'");
  EXPECT_EQ(fail.code, 1) << fail.out;
  EXPECT_NE(fail.out.find("gate interior.rmse<1e-12: FAIL"), std::string::npos) << fail.out;
  EXPECT_NE(fail.out.find("gate interior.max<0.5: pass"), std::string::npos) << fail.out;

  // Bad input: exit 2 with one line naming the file or the term.
  const Result size = valo("compare " + ref + " " + (dir / "small.exr").string());
  EXPECT_EQ(size.code, 2);
  EXPECT_NE(size.out.find("small.exr: size 48x32 differs from the reference"), std::string::npos) << size.out;
  const Result missing = valo("compare " + ref + " " + (dir / "none.exr").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.out.find("none.exr: no such file"), std::string::npos) << missing.out;
  const Result typo = valo("compare " + ref + " " + test + " --gate 'interior.rsme<1'");
  EXPECT_EQ(typo.code, 2);
  EXPECT_NE(typo.out.find("gate term 'interior.rsme<1': unknown metric 'rsme'"), std::string::npos) << typo.out;
  EXPECT_EQ(valo("compare " + ref + " " + test + " --flip-exposures 3:1").code, 2);
}

// OpenImageIO (260 shared libraries) is a module valo opens only when an image needs it
// (scene/oiio_module.hpp). The oracle is the dynamic loader's own trace (glibc's LD_DEBUG=files),
// which names every library a process loads.
TEST(Cli, OpenImageIOIsLoadedOnlyWhereAnImageNeedsIt) {
  const fs::path dir = scratch("lazy-oiio");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string scene = kData + "/scenes/thesis-sphere.json";
  const std::string ref = (dir / "ref.exr").string(), test = (dir / "test.exr").string();
  ASSERT_EQ(valo("reference " + scene + " -o " + ref + " --size 48x32").code, 0);
  ASSERT_EQ(valo("raster " + scene + " -o " + test + " --size 48x32 --shading gouraud").code, 0);
  const auto loads = [](const Result& r, const char* library) {
    return r.out.find(std::string("file=") + library) != std::string::npos;
  };
  for (const std::string& args : {std::string("--version"), "compare " + ref + " " + test}) {
    const Result r = valo(args, "LD_DEBUG=files");
    ASSERT_EQ(r.code, 0) << args << "\n" << r.out;
    EXPECT_FALSE(loads(r, "libOpenImageIO.so")) << args << " loaded OpenImageIO";
    EXPECT_FALSE(loads(r, "libvalo_oiio.so")) << args << " loaded valo's OpenImageIO module";
  }
  // A PNG map to write: the module, and OpenImageIO through it.
  const Result png = valo("compare " + ref + " " + test + " --heatmap " + (dir / "h.png").string(), "LD_DEBUG=files");
  ASSERT_EQ(png.code, 0) << png.out;
  EXPECT_TRUE(loads(png, "libvalo_oiio.so")) << png.out.substr(0, 4000);
  EXPECT_TRUE(loads(png, "libOpenImageIO.so")) << png.out.substr(0, 4000);
  EXPECT_TRUE(fs::exists(dir / "h.png"));
}

TEST(Cli, DemoRunsTheDefaultSuiteAndSaysWhereTheReportIs) {
  const fs::path out = scratch("demo");
  fs::remove_all(out);
  const Result r = valo("demo --data " + kData + " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find((out / "report" / "index.html").string()), std::string::npos) << "demo says where to look";
  for (const char* file : {"results.json", "junit.xml", "summary.md", "report/index.html"})
    EXPECT_TRUE(fs::exists(out / file)) << file;
  std::ifstream in(out / "results.json");
  const auto results = nlohmann::json::parse(in);
  EXPECT_EQ(results["summary"]["passed"], results["cases"].size());
  // Each technique judged against the exact sphere and against the ray-cast of its own technique
  // on the same mesh: the second is implementation error, far below the first.
  std::map<std::string, double> rmse;
  for (const auto& c : results["cases"])
    rmse[c["id"].get<std::string>()] = c["metrics"]["interior"]["rgb"]["rmse"].get<double>();
  for (const char* technique : {"flat", "gouraud", "phong"}) {
    const std::string id = std::string("thesis-sphere.") + technique + ".phong.soft.t16.640x480.vs-";
    ASSERT_TRUE(rmse.count(id + "exact") && rmse.count(id + "same")) << id;
    EXPECT_LT(rmse[id + "same"], rmse[id + "exact"] / 10) << id;
  }
}

}  // namespace
