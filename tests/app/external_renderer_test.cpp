// External renderers as suite backends (docs/external-renderers.md), end to end through the valo
// executable: a renderer that works (valo raster behind a script, so its image is known good), one
// for each way a renderer fails, arguments with spaces and quotes reaching argv intact, and the
// outputs checked by the schema and junit validators.
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/run_valo.hpp"

namespace {

namespace fs = std::filesystem;
using valo::test::readJson;
using valo::test::readText;
using valo::test::Result;
using valo::test::valo;

// A folder whose name holds a space and a quote, so that every path placeholder has them.
fs::path scratch(const std::string& name) {
  const fs::path dir = valo::test::scratchPath("external " + name + " it's");
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A path as the shell that runs valo must see it.
std::string q(const fs::path& p) {
  std::string out = "'";
  for (char ch : p.string()) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

// A renderer in Python: records its argv, then has valo raster draw the case (so a correct
// renderer), optionally dropping the coverage channel.
fs::path writeScriptRenderer(const fs::path& dir) {
  const fs::path script = dir / "render.py";
  std::ofstream(script) << "import json, subprocess, sys\n"
                           "scene, out, size, technique, label, argv_file, drop_alpha = sys.argv[1:8]\n"
                           "json.dump(sys.argv[1:], open(argv_file, 'w'))\n"
                           "subprocess.run(['"
                        << VALO_EXECUTABLE
                        << "', 'raster', scene, '-o', out, '--size', size, '--shading', technique],\n"
                           "               check=True, stdout=subprocess.DEVNULL)\n"
                           "if drop_alpha == 'yes':\n"
                           "    subprocess.run(['oiiotool', out, '--ch', 'R,G,B', '-o', out], check=True)\n";
  return script;
}

void writeImage(const fs::path& file, int width, int height, int channels, float value, bool nanHole) {
  std::vector<float> pixels(std::size_t(width) * height * channels, value);
  if (nanHole)
    for (int c = 0; c < 3; ++c) pixels[(std::size_t(height / 2) * width + width / 2) * channels + c] = NAN;
  const auto out = OIIO::ImageOutput::create(file.string());
  ASSERT_TRUE(out);
  OIIO::ImageSpec spec(width, height, channels,
                       file.extension() == ".png" ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
  ASSERT_TRUE(out->open(file.string(), spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()));
  out->close();
}

// One suite per test: the thesis sphere, Phong, 64x48, judged against `same` with a tight gate.
fs::path writeSuite(const fs::path& dir, const std::string& renderers, const std::string& backends) {
  const fs::path file = dir / "suite.json";
  std::ofstream(file) << R"({"name": "external", "frames": 1, "renderers": )" << renderers
                      << R"(, "defaults": {"backends": )" << backends
                      << R"(, "techniques": ["phong"], "sizes": ["64x48"], "against": ["same"],
                      "gates": {"same": "interior.p999<1e-4,interior.max<1e-3"}},
  "scenes": [{"scene": ")"
                      << VALO_DATA_DIR << R"(/scenes/thesis-sphere.json"}]})";
  return file;
}

TEST(ExternalRenderer, AWorkingRendererPassesAndItsArgumentsArriveIntact) {
  const fs::path dir = scratch("working");
  const fs::path script = writeScriptRenderer(dir), argvFile = dir / "argv.json";
  const std::string tricky = R"(--label={case} with "double" and 'single' quotes $HOME `x`)";
  const nlohmann::json renderers = {{"script",
                                     {{"command",
                                       {"python3", script.string(), "{scene}", "{output}", "{width}x{height}",
                                        "{technique}", tricky, argvFile.string(), "no"}},
                                      {"env", {{"VALO_TEST_MARK", "1"}}}}}};
  const fs::path out = dir / "out";
  const Result r =
      valo("suite " + q(writeSuite(dir, renderers.dump(), R"(["script"])")) + " -o " + q(out) + " --explain");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("$ thesis-sphere.phong.phong.script.64x48: (cd "), std::string::npos) << r.out;
  const nlohmann::json argv = readJson(argvFile);
  ASSERT_EQ(argv.size(), 7u) << argv;
  EXPECT_EQ(argv[0], fs::absolute(std::string(VALO_DATA_DIR) + "/scenes/thesis-sphere.json").string());
  EXPECT_EQ(argv[1], (fs::absolute(out) / "external/thesis-sphere.phong.phong.script.64x48/output.exr").string());
  EXPECT_EQ(argv[2], "64x48");
  EXPECT_EQ(argv[3], "phong");
  EXPECT_EQ(argv[4], R"(--label=thesis-sphere.phong.phong.script.64x48 with "double" and 'single' quotes $HOME `x`)");
  const nlohmann::json results = readJson(out / "results.json");
  ASSERT_EQ(results["cases"].size(), 1u);
  const nlohmann::json& c = results["cases"][0];
  EXPECT_EQ(c["status"], "pass") << c.dump(2);
  EXPECT_EQ(c["backend"], "script");
  EXPECT_EQ(c["external"]["exit_code"], 0);
  EXPECT_EQ(c["external"]["coverage_from_reference"], false);
  EXPECT_EQ(c["realtime"]["frames"], 1);
  EXPECT_TRUE(fs::exists(out / c["realtime"]["exr"].get<std::string>()));
  // The exported scene the renderer could have read instead.
  EXPECT_TRUE(fs::exists(out / "external/thesis-sphere.phong.phong.script.64x48/scene.gltf"));
  EXPECT_EQ(readJson(out / "external/thesis-sphere.phong.phong.script.64x48/camera.json")["width"], 64);
}

TEST(ExternalRenderer, AnImageWithoutCoverageTakesTheReferencesAndSaysSo) {
  const fs::path dir = scratch("no-alpha");
  const fs::path script = writeScriptRenderer(dir);
  const nlohmann::json renderers = {{"rgb",
                                     {{"command",
                                       {"python3", script.string(), "{scene}", "{output}", "{width}x{height}",
                                        "{technique}", "x", (dir / "argv.json").string(), "yes"}}}}};
  const Result r = valo("suite " + q(writeSuite(dir, renderers.dump(), R"(["rgb"])")) + " -o " + q(dir / "out"));
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json c = readJson(dir / "out/results.json")["cases"][0];
  EXPECT_EQ(c["external"]["coverage_from_reference"], true);
  EXPECT_NE(c["coverage"].get<std::string>().find("the reference's coverage was used"), std::string::npos)
      << c["coverage"];
}

// Each way a renderer can fail makes its case an error (or, for NaN pixels, a failed gate) with
// the reason in results.json and junit.xml; none passes, and the suite exits 1.
TEST(ExternalRenderer, EveryFailureModeIsAnErrorOrAFailedGateWithItsReason) {
  const fs::path dir = scratch("failures");
  writeImage(dir / "small.png", 32, 24, 4, 0.5f, false);
  writeImage(dir / "nan.exr", 64, 48, 4, 0.5f, true);
  writeImage(dir / "grey.exr", 64, 48, 1, 0.5f, false);
  std::ofstream(dir / "garbage.exr") << "not an image";
  const auto cp = [&](const std::string& file, const std::string& output) {
    return nlohmann::json{{"command", {"cp", (dir / file).string(), "{output}"}}, {"output", output}};
  };
  const nlohmann::json renderers = {
      {"exit3", {{"command", {"sh", "-c", "echo 'shader compile failed: line 7' >&2; exit 3"}}}},
      {"hang", {{"command", {"sh", "-c", "sleep 60 & sleep 60"}}, {"timeout_s", 1}}},
      {"silent", {{"command", {"true"}}}},
      {"crash", {{"command", {"sh", "-c", "kill -SEGV $$"}}}},
      {"missing", {{"command", {"/nonexistent/renderer"}}}},
      {"small", cp("small.png", "png")},
      {"garbage", cp("garbage.exr", "exr")},
      {"grey", cp("grey.exr", "exr")},
      {"nan", cp("nan.exr", "exr")}};
  const auto start = std::chrono::steady_clock::now();
  const fs::path out = dir / "out";
  const Result r =
      valo("suite " +
           q(writeSuite(dir, renderers.dump(),
                        R"(["exit3", "hang", "silent", "crash", "missing", "small", "garbage", "grey", "nan"])")) +
           " -o " + q(out) + "");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 30)
      << "the hanging renderer (and the sleep it started) was not killed at its timeout";
  std::map<std::string, nlohmann::json> byBackend;
  const nlohmann::json results = readJson(out / "results.json");
  for (const auto& c : results["cases"]) byBackend[c["backend"].get<std::string>()] = c;
  ASSERT_EQ(byBackend.size(), 9u) << r.out;
  const std::map<std::string, std::string> reasons = {
      {"exit3", "exited with status 3; its stderr ends:\nshader compile failed: line 7"},
      {"hang", "timed out after 1 s and was killed"},
      {"silent", "exited with status 0 but wrote nothing to"},
      {"crash", "was killed by signal 11"},
      {"missing", "cannot start /nonexistent/renderer"},
      {"small", "wrote a 32x24 image; the case is 64x48"},
      {"garbage", "wrote an image valo cannot use"},
      {"grey", "without a R channel"}};
  for (const auto& [backend, reason] : reasons) {
    const nlohmann::json& c = byBackend[backend];
    EXPECT_EQ(c["status"], "error") << backend << ": " << c.dump(2);
    EXPECT_NE(c.value("error", "").find(reason), std::string::npos) << backend << ": " << c.value("error", "");
    EXPECT_TRUE(c.contains("external")) << backend;
  }
  EXPECT_EQ(byBackend["exit3"]["external"]["stderr_tail"], "shader compile failed: line 7");
  EXPECT_EQ(byBackend["hang"]["external"]["timed_out"], true);
  const nlohmann::json& nan = byBackend["nan"];
  EXPECT_EQ(nan["status"], "fail") << nan.dump(2);
  // A NaN pixel is an infinite error: it can never pass a gate.
  const auto& failures = nan["failures"];
  EXPECT_NE(std::find(failures.begin(), failures.end(), "interior.max<1e-3 (value inf)"), failures.end()) << failures;
  // results.json against its schema, junit.xml parsed (tests/app/validate_results.py).
  const Result v = valo::test::validateResults(out);
  EXPECT_EQ(v.code, 0) << v.out;
  const std::string junit = readText(out / "junit.xml");
  EXPECT_NE(junit.find("shader compile failed: line 7"), std::string::npos) << junit;
  EXPECT_NE(junit.find("timed out after 1 s"), std::string::npos);
}

TEST(ExternalRenderer, ASuiteWithABadRendererIsBadInputNamingTheKey) {
  const fs::path dir = scratch("bad");
  const std::map<std::string, std::pair<std::string, std::string>> cases = {
      {"placeholder", {R"({"r": {"command": ["x", "{sceen}"]}})", "unknown placeholder {sceen}"}},
      {"own name", {R"({"soft": {"command": ["x"]}})", "'soft' is valo's own backend's name"}},
      {"no command", {R"({"r": {"command": []}})", "must list the program"}},
      {"timeout", {R"({"r": {"command": ["x"], "timeout_s": 0}})", "timeout_s"}},
      {"unknown key", {R"({"r": {"command": ["x"], "shell": true}})", "shell"}},
      {"samples untold", {R"({"r": {"command": ["x", "{output}"], "samples": 4}})", "needs {sample} in the command"}},
      {"samples range", {R"({"r": {"command": ["x", "{sample}"], "samples": 0}})", "samples"}}};
  for (const auto& [what, c] : cases) {
    const Result r = valo("suite " + q(writeSuite(dir, c.first, R"(["soft"])")) + " -o " + q(dir / "out"));
    EXPECT_EQ(r.code, 2) << what << ": " << r.out;
    EXPECT_NE(r.out.find(c.second), std::string::npos) << what << ": " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << what << ": one line\n" << r.out;
  }
  const Result r = valo("suite " + q(writeSuite(dir, "{}", R"(["nosuch"])")) + " -o " + q(dir / "out"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("nosuch"), std::string::npos) << r.out;
}

}  // namespace

namespace {

// examples/suite.json gates examples/minimal-renderer; the same renderer with a realistic bug
// (the interpolated normal left unnormalized) fails it, and junit.xml names the failing gate.
TEST(ExternalRenderer, TheExampleSuitePassesAndTheBuggedRendererFailsByName) {
  const std::string path = "PATH=" + fs::path(VALO_MINIMAL_RENDERER).parent_path().string() + ":$PATH";
  const fs::path dir = scratch("example");
  const Result good =
      valo("suite " + q(fs::path(VALO_SOURCE_DIR) / "examples/suite.json") + " -o " + q(dir / "good") + " -q", path);
  ASSERT_EQ(good.code, 0) << good.out;
  EXPECT_EQ(readJson(dir / "good/results.json")["summary"]["passed"], 10);

  std::string suite = readText(fs::path(VALO_SOURCE_DIR) / "examples/suite.json");
  const std::string data = std::string("\"") + VALO_DATA_DIR + "/";
  for (std::size_t at; (at = suite.find("\"../data/")) != std::string::npos;) suite.replace(at, 9, data);
  const std::string args = R"("{lighting}"])";
  ASSERT_NE(suite.find(args), std::string::npos);
  suite.replace(suite.find(args), args.size(), R"("{lighting}", "--bug=unnormalized-normal"])");
  std::ofstream(dir / "bugged.json") << suite;
  const Result bad = valo("suite " + q(dir / "bugged.json") + " -o " + q(dir / "bad") + " -q", path);
  EXPECT_EQ(bad.code, 1) << bad.out;
  const std::string junit = readText(dir / "bad/junit.xml");
  const std::string failing = R"(name="thesis-sphere.phong.phong.minimal.t64.320x240.vs-same")";
  const std::size_t at = junit.find(failing);
  ASSERT_NE(at, std::string::npos) << junit;
  const std::string testcase = junit.substr(at, junit.find("</testcase>", at) - at);
  EXPECT_NE(testcase.find("<failure message=\"interior.p999&lt;1e-4 (value"), std::string::npos) << testcase;
}

}  // namespace

#if defined(VALO_HAS_GL) || defined(VALO_HAS_VULKAN)
namespace {

// The backends built here that compile GLSL.
std::vector<std::string> glslBackends() {
  std::vector<std::string> backends;
#ifdef VALO_HAS_GL
  backends.push_back("gl");
#endif
#ifdef VALO_HAS_VULKAN
  backends.push_back("vulkan");
#endif
  return backends;
}

const fs::path kValoLighting = fs::path(VALO_SOURCE_DIR) / "realtime/shaders/lighting.glsl";
const fs::path kBuggyLighting = fs::path(VALO_SOURCE_DIR) / "examples/shader-lighting/unnormalized-half.glsl";

// valo's own lighting.glsl passed as the user's file draws the very image the backend draws
// without it (so the hook replaces the function and nothing else), and the buggy one does not.
TEST(ShaderLighting, ValosOwnFunctionAsTheUsersDrawsTheSameImage) {
  for (const std::string& backend : glslBackends()) {
    const fs::path dir = scratch("glsl-same-" + backend);
    const std::string scene = std::string(VALO_DATA_DIR) + "/scenes/multi-object.json";
    const std::string base = "raster " + scene + " --backend " + backend + " --shading phong --size 160x120 -o ";
    ASSERT_EQ(valo(base + q(dir / "own.exr")).code, 0) << backend;
    const Result user = valo(base + q(dir / "user.exr") + " --shader-lighting " + q(kValoLighting));
    ASSERT_EQ(user.code, 0) << backend << ": " << user.out;
    const Result same = valo("compare " + q(dir / "own.exr") + " " + q(dir / "user.exr") + " --gate 'all.max<=0'");
    EXPECT_EQ(same.code, 0) << backend << ": " << same.out;
    ASSERT_EQ(valo(base + q(dir / "bug.exr") + " --shader-lighting " + q(kBuggyLighting)).code, 0) << backend;
    const Result differs = valo("compare " + q(dir / "own.exr") + " " + q(dir / "bug.exr") + " --gate 'all.max<=0'");
    EXPECT_EQ(differs.code, 1) << backend << ": multi-object.json is Blinn-Phong: the bug must show\n" << differs.out;
  }
}

TEST(ShaderLighting, ACompileErrorExitsTwoWithTheLogOnTheUsersLines) {
  const fs::path dir = scratch("glsl-error");
  std::ofstream(dir / "my_lighting.glsl") << "// line 1\n"
                                             "Terms shade(vec3 P, vec3 N, vec3 V) {\n"
                                             "  Terms t = Terms(vec3(0.0), vec3(0.0), vec3(0.0));\n"
                                             "  t.diffuse = uKd * undeclaredThing;\n"
                                             "  return t;\n"
                                             "}\n";
  // Each driver or compiler words the error its own way; all name the user's line.
  for (const std::string& backend : glslBackends()) {
    const Result r =
        valo("raster " + std::string(VALO_DATA_DIR) + "/scenes/thesis-sphere.json --backend " + backend +
             " --shading phong -o " + q(dir / "x.exr") + " --shader-lighting " + q(dir / "my_lighting.glsl"));
    EXPECT_EQ(r.code, 2) << backend << ": " << r.out;
    EXPECT_NE(r.out.find("my_lighting.glsl:4: error:"), std::string::npos) << backend << ": " << r.out;
    EXPECT_NE(r.out.find("undeclaredThing"), std::string::npos) << backend << ": " << r.out;
    EXPECT_FALSE(fs::exists(dir / "x.exr")) << backend;
  }
  const Result soft = valo("raster " + std::string(VALO_DATA_DIR) + "/scenes/thesis-sphere.json --shading phong -o " +
                           q(dir / "x.exr") + " --shader-lighting " + q(dir / "my_lighting.glsl"));
  EXPECT_EQ(soft.code, 2) << soft.out;
  EXPECT_NE(soft.out.find("only the gl and vulkan backends run GLSL"), std::string::npos) << soft.out;
}

// The suite key: the correct function passes the `same` gate, the buggy one fails it by name, on
// every backend that runs GLSL.
TEST(ShaderLighting, ASuitesBuggyShaderFailsItsGateAndTheCorrectOnePasses) {
  const fs::path dir = scratch("glsl-suite");
  const std::vector<std::string> backends = glslBackends();
  std::ofstream(dir / "suite.json") << R"({"name": "glsl", "frames": 1,
    "defaults": {"techniques": ["phong", "gouraud"], "backends": )"
                                    << nlohmann::json(backends).dump() << R"(, "sizes": ["96x72"], "against": ["same"],
                 "gates": {"same": "interior.p999<1e-4"}},
    "scenes": [{"scene": ")" << VALO_DATA_DIR
                                    << R"(/scenes/multi-object.json", "name": "valos", "shader_lighting": ")"
                                    << kValoLighting.string() << R"("},
               {"scene": ")" << VALO_DATA_DIR
                                    << R"(/scenes/multi-object.json", "name": "buggy", "shader_lighting": ")"
                                    << kBuggyLighting.string() << R"("}]})";
  const Result r = valo("suite " + q(dir / "suite.json") + " -o " + q(dir / "out"));
  EXPECT_EQ(r.code, 1) << r.out;
  const nlohmann::json results = readJson(dir / "out/results.json");
  ASSERT_EQ(results["cases"].size(), 4 * backends.size()) << r.out;
  for (const auto& c : results["cases"]) {
    const std::string id = c["id"];
    EXPECT_TRUE(std::any_of(backends.begin(), backends.end(), [&](const std::string& b) {
      return id.find("." + b + ".glsl-") != std::string::npos;
    })) << id;
    EXPECT_EQ(c["status"], id.starts_with("buggy") ? "fail" : "pass") << id << ": " << c.dump(2);
  }
  const std::string junit = readText(dir / "out/junit.xml");
  for (const std::string& b : backends)
    EXPECT_NE(junit.find("name=\"buggy.phong.blinn-phong." + b + ".glsl-unnormalized-half.96x72.vs-same\""),
              std::string::npos)
        << junit;
  EXPECT_NE(junit.find("<failure message=\"interior.p999&lt;1e-4"), std::string::npos) << junit;
}

}  // namespace
#endif

namespace {

// The renderer ends within 10 s of valo being stopped; one that does not is killed here.
void expectStopped(pid_t renderer) {
  bool gone = false;
  for (int i = 0; i < 400 && !gone; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    gone = ::kill(renderer, 0) != 0;
  }
  EXPECT_TRUE(gone) << "renderer " << renderer << " still runs after valo was stopped";
  if (!gone) ::kill(renderer, SIGKILL);
}

// A valo stopped by SIGTERM while a renderer runs takes the renderer's process group with it
// (the renderer has a group of its own, out of reach of the terminal's signals).
TEST(ExternalRenderer, StoppingValoStopsTheRendererItRuns) {
  const fs::path dir = scratch("stopped");
  const fs::path pidFile = dir / "renderer.pid";
  const nlohmann::json renderers = {
      {"slow", {{"command", {"sh", "-c", "echo $$ > \"$0\"; exec sleep 120", pidFile.string()}}}}};
  const std::string command = "VALO_DATA_PATH=" + std::string(VALO_SHARED_MESHES) + " " + VALO_EXECUTABLE + " suite " +
                              q(writeSuite(dir, renderers.dump(), R"(["slow"])")) + " -o " + q(dir / "out") +
                              " >/dev/null 2>&1 & echo $!";
  const pid_t valoPid = std::stoi(valo::test::run(command).out);
  pid_t renderer = 0;
  for (int i = 0; i < 400 && !renderer; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    std::ifstream in(pidFile);
    in >> renderer;
  }
  ASSERT_GT(renderer, 0) << "the renderer never started";
  ASSERT_EQ(::kill(valoPid, SIGTERM), 0);
  expectStopped(renderer);
}

// Two renderers running at once, on two of the suite's threads: stopping valo stops both (each
// thread's program has a slot of its own that the signal handler reads).
TEST(ExternalRenderer, StoppingValoStopsEveryRendererRunningAtOnce) {
  const fs::path dir = scratch("stopped-two");
  const fs::path pidFiles[] = {dir / "first.pid", dir / "second.pid"};
  nlohmann::json renderers;
  renderers["first"] = {{"command", {"sh", "-c", "echo $$ > \"$0\"; exec sleep 120", pidFiles[0].string()}}};
  renderers["second"] = {{"command", {"sh", "-c", "echo $$ > \"$0\"; exec sleep 120", pidFiles[1].string()}}};
  const std::string command = "VALO_DATA_PATH=" + std::string(VALO_SHARED_MESHES) + " " + VALO_EXECUTABLE + " suite " +
                              q(writeSuite(dir, renderers.dump(), R"(["first", "second"])")) + " -o " + q(dir / "out") +
                              " --jobs 2 >/dev/null 2>&1 & echo $!";
  const pid_t valoPid = std::stoi(valo::test::run(command).out);
  pid_t running[2] = {0, 0};
  for (int i = 0; i < 800 && !(running[0] && running[1]); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    for (int k = 0; k < 2; ++k)
      if (!running[k]) std::ifstream(pidFiles[k]) >> running[k];
  }
  ASSERT_GT(running[0], 0) << "the first renderer never started";
  ASSERT_GT(running[1], 0) << "the second renderer never started";
  ASSERT_EQ(::kill(valoPid, SIGTERM), 0);
  for (const pid_t renderer : running) expectStopped(renderer);
}

}  // namespace
