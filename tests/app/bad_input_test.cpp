// The bad-input catalogue: every way a user can get input wrong exits 2 with one line that names
// the file (and the key, term or option) and what is wrong — and a failed run loses nothing.
#include <filesystem>
#include <fstream>

#include <sys/stat.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/run_valo.hpp"

namespace {

namespace fs = std::filesystem;
using valo::test::Result;
using valo::test::valo;

// Each case writes into a folder of its own (ctest runs cases in parallel processes, and two
// builds' test runs may overlap).
fs::path kDir;

void useFolder(const std::string& name) {
  kDir = valo::test::scratchPath("bad-input") / name;
  fs::remove_all(kDir);
  fs::create_directories(kDir);
}

std::string caseName(const std::string& what) {
  std::string name = what;
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return name;
}
const std::string kSphere = std::string(VALO_DATA_DIR) + "/scenes/thesis-sphere.json";

std::string write(const std::string& name, const std::string& text) {
  std::ofstream(kDir / name, std::ios::binary) << text;
  return (kDir / name).string();
}

// A valo.results/1 document of suite `name` with no shard's work in it but `cases`.
std::string results(const std::string& name, const std::string& cases) {
  return R"({"schema": "valo.results/1",
  "suite": {"name": ")" +
         name + R"(", "file": "s.json", "hash": "0", "cases": 0, "frames": 1, "scenes": {}, "case_keys": "0"},
  "valo": {"version": "0", "code": "0", "reference_code": "0"}, "shards": [{"index": 1, "count": 1}],
  "cache": "cache", "seconds": 0, "baseline": null,
  "cases": )" +
         cases + R"(,
  "summary": {"cases": 0, "passed": 0, "failed": 0, "errors": 0, "unchanged": 0,
              "references": {"rendered": 0, "cache": 0, "run": 0, "cache_discarded": 0}}})";
}

// The thesis sphere with one change, as a scene file in kDir.
std::string sphereWith(const std::string& name, const std::function<void(nlohmann::json&)>& change) {
  std::ifstream in(kSphere);
  nlohmann::json j = nlohmann::json::parse(in);
  change(j);
  return write(name, j.dump(1));
}

struct Case {
  const char* what;
  std::function<std::string()> command;  // prepares the files, returns the arguments
  std::vector<std::string> message;      // substrings of the one line on stderr
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.what; }

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, ExitsTwoWithOneLineNamingTheProblem) {
  const Case& c = GetParam();
  useFolder(caseName(c.what));
  const Result r = valo(c.command());
  EXPECT_EQ(r.code, 2) << c.what << ": " << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << c.what << ": not one line: " << r.out;
  EXPECT_EQ(r.out.rfind("valo: ", 0), 0u) << c.what << ": " << r.out;
  for (const std::string& part : c.message) EXPECT_NE(r.out.find(part), std::string::npos) << c.what << ": " << r.out;
}

std::string exr(const std::string& name, const std::string& size) {
  const std::string file = (kDir / name).string();
  valo("raster " + kSphere + " -o " + file + " --shading flat --size " + size);
  return file;
}

const Case kCases[] = {
    {"malformed JSON",
     [] { return "scene-info " + write("malformed.json", "{\"camera\": {\n  \"fov_y_deg\": 40,,\n}"); },
     {"malformed.json", "line 2, column 19"}},
    {"unknown key",
     [] { return "scene-info " + sphereWith("unknown.json", [](auto& j) { j["colour"] = 1; }); },
     {"unknown.json:", "colour: unknown key"}},
    {"wrong type",
     [] {
       return "scene-info " +
              sphereWith("type.json", [](auto& j) { j["objects"][0]["material"]["shininess"] = "high"; });
     },
     {"type.json:", "objects[0].material.shininess: must be a number (got string)"}},
    {"out-of-range value",
     [] {
       return "scene-info " + sphereWith("range.json", [](auto& j) { j["objects"][0]["material"]["shininess"] = -3; });
     },
     {"range.json:", "objects[0].material.shininess: must be > 0 (got -3)"}},
    {"missing scene file", [] { return "scene-info " + (kDir / "none.json").string(); }, {"none.json: no such file"}},
    {"missing mesh file",
     [] {
       return "scene-info " + sphereWith("missing-mesh.json", [](auto& j) {
                j["objects"][0]["shape"] = {{"type", "mesh"}, {"path", "nothere.obj"}};
              });
     },
     {"missing-mesh.json:", "objects[0].shape.path: mesh file \"nothere.obj\" not found"}},
    {"unreadable mesh file",
     [] {
       write("garbage.obj", std::string("\x00\x01 not a mesh \xff", 15));
       return "scene-info " + sphereWith("garbage.json", [](auto& j) {
                j["objects"][0]["shape"] = {{"type", "mesh"}, {"path", "garbage.obj"}};
              });
     },
     {"garbage.obj: cannot import"}},
    {"mesh with an out-of-range index",
     [] {
       write("bad-index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
       return "scene-info " + sphereWith("bad-index.json", [](auto& j) {
                j["objects"][0]["shape"] = {{"type", "mesh"}, {"path", "bad-index.obj"}};
              });
     },
     {"bad-index.obj:", "index out of range"}},
    {"PLY whose header breaks the grammar",  // found by tests/fuzz/mesh_import_fuzz.cpp: Assimp looped forever
     [] {
       write("endless.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty l0\n0 1 0\n3 0 1 2\n");
       return "scene-info " + sphereWith("endless.json", [](auto& j) {
                j["objects"][0]["shape"] = {{"type", "mesh"}, {"path", "endless.ply"}};
              });
     },
     {"endless.ply: PLY header line 5 ('property l0'): not 'property TYPE NAME'"}},
    {"PLY face list without indices",  // found by tests/fuzz/mesh_import_fuzz.cpp: Assimp's triangulation aborted
     [] {
       write("no-indices.ply",
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
             "element face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\nx 0 1 2\n");
       return "scene-info " + sphereWith("no-indices.json", [](auto& j) {
                j["objects"][0]["shape"] = {{"type", "mesh"}, {"path", "no-indices.ply"}};
              });
     },
     {"no-indices.ply: face 0 has no vertex indices"}},
    {"mesh with a NaN coordinate",
     [] {
       write("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
       return "scene-info " + sphereWith("nan.json", [](auto& j) {
                j["objects"][0]["shape"] = {{"type", "mesh"}, {"path", "nan.obj"}};
              });
     },
     {"nan.obj: vertex 1 has a non-finite coordinate"}},
    {"image pair of different sizes",
     [] { return "compare " + exr("a.exr", "64x48") + " " + exr("b.exr", "32x24"); },
     {"b.exr: size 32x24 differs from the reference", "a.exr"}},
    {"image pair of different channel sets",
     [] {
       // A one-channel (grey) PNG against an RGB one.
       return "compare " + write("grey.pgm", "P2\n2 2\n255\n0 10\n20 30\n") + " " +
              write("colour.ppm", "P3\n2 2\n255\n0 0 0 10 10 10\n20 20 20 30 30 30\n");
     },
     {"colour.ppm: channel set", "differs from the reference"}},
    {"unreadable image",
     [] { return "compare " + (kDir / "none.exr").string() + " " + exr("c.exr", "8x8"); },
     {"none.exr: no such file"}},
    {"unsupported image format",
     [] { return "compare " + write("notes.txt", "hello") + " " + exr("d.exr", "8x8"); },
     {"notes.txt: cannot read image"}},
    {"size above --max-pixels",
     [] { return "reference " + kSphere + " -o " + (kDir / "big.exr").string() + " --size 20000x20000"; },
     {"--size 20000x20000: 20000x20000 is 400000000 pixels, more than --max-pixels 67108864"}},
    {"image above --max-pixels",
     [] { return "--max-pixels 1000 compare " + exr("e.exr", "64x48") + " " + exr("f.exr", "64x48"); },
     {"e.exr: 64x48 is 3072 pixels, more than --max-pixels 1000"}},
    {"gate expression with a typo",
     [] {
       return "compare " + exr("g.exr", "16x16") + " " + exr("h.exr", "16x16") + " --gate 'interior.max<1,rmse<1e-3x'";
     },
     {"gate term 'rmse<1e-3x': '1e-3x' is not a finite number"}},
    {"bad option value", [] { return "raster " + kSphere + " -o x.exr --shading toon"; }, {"--shading"}},
    {"suite that names a missing scene",
     [] {
       return "suite " + write("missing-scene.json", "{\"scenes\": [\n  {\"scene\": \"nowhere.json\"}\n]}") + " -o " +
              (kDir / "out").string();
     },
     {"missing-scene.json:2:", "scenes[0].scene: scene file 'nowhere.json' not found"}},
    {"suite with an unknown key",
     [] {
       return "suite " +
              write("suite-key.json", "{\"scenes\": [{\"scene\": \"" + kSphere + "\", \"technique\": [\"flat\"]}]}") +
              " -o " + (kDir / "out").string();
     },
     {"suite-key.json:1:", "scenes[0].technique: unknown key"}},
    {"suite with a gate typo",
     [] {
       return "suite " +
              write("suite-gate.json",
                    "{\"defaults\": {\"gates\": {\"exact\": \"interior.rsme<1\"}}, \"scenes\": [{\"scene\": \"" +
                        kSphere + "\"}]}") +
              " -o " + (kDir / "out").string();
     },
     {"suite-gate.json:1:", "defaults.gates.exact: gate term 'interior.rsme<1': unknown metric 'rsme'"}},
    {"suite scene name that is not a file name",
     [] {
       return "suite " +
              write("suite-name.json", "{\"scenes\": [{\"scene\": \"" + kSphere + "\", \"name\": \"../x\"}]}") +
              " -o " + (kDir / "out").string();
     },
     {"suite-name.json:1:", "scenes[0].name: must be letters, digits"}},
    {"suite with a bad --shard",
     [] { return "suite " + write("s.json", "{}") + " -o " + (kDir / "out").string() + " --shard 4/3"; },
     {"--shard: expected K/N with 1 <= K <= N (got \"4/3\")"}},
    {"merge of a folder without results",
     [] { return "merge " + kDir.string() + " -o " + (kDir / "out").string(); },
     {"results.json: cannot be read"}},
    {"regression term with a typo",
     [] { return "suite " + write("r.json", "{}") + " -o x --baseline b.json --regress interior.rmse:5p"; },
     {"--regress 'interior.rmse:5p': tolerance '5p' is not a number"}},
    {"size that wraps at 2^32",
     [] { return "raster " + kSphere + " -o " + (kDir / "w.exr").string() + " --shading flat --size 4294967328x24"; },
     {"--size: expected WxH with each in 1..65536 (got \"4294967328x24\")"}},
    {"suite size that wraps at 2^32",
     [] {
       return "suite " +
              write("wrap.json", "{\"defaults\": {\"sizes\": [\"4294967328x24\"]}, \"scenes\": [{\"scene\": \"" +
                                     kSphere + "\"}]}") +
              " -o " + (kDir / "out").string();
     },
     {"wrap.json:1:", "defaults.sizes[0]: expected \"scene\" or WxH"}},
    {"shard that wraps at 2^32",
     [] {
       return "suite " + write("s.json", "{}") + " -o " + (kDir / "out").string() + " --shard 4294967297/4294967298";
     },
     {"--shard: expected K/N"}},
    {"reference written over its scene",
     [] {
       const std::string scene = sphereWith("v.json", [](auto&) {});
       return "reference " + scene + " -o " + (kDir / "." / "v.json").string();
     },
     {"-o ", "v.json: is the input scene"}},
    {"compare metrics written over the reference",
     [] {
       return "compare " + exr("a.exr", "8x8") + " " + exr("b.exr", "8x8") + " --json " + (kDir / "a.exr").string();
     },
     {"--json ", "a.exr: is the input ref"}},
    {"output whose extension does not say what is written",
     [] { return "reference " + kSphere + " -o " + (kDir / "x.png").string() + " --size 8x8"; },
     {"x.png: writes exr, so the name must end in .exr (got \".png\")"}},
    {"two outputs that are one file",
     [] {
       return "compare " + exr("a.exr", "8x8") + " " + exr("b.exr", "8x8") + " --heatmap " + (kDir / "m.png").string() +
              " --strip " + (kDir / "m.png").string();
     },
     {"--strip ", "m.png: is also the output of --heatmap"}},
    {"merge into one of its shards",
     [] { return "merge " + kDir.string() + " -o " + kDir.string(); },
     {"is the shard folder"}},
    {"tessellation over --max-triangles",
     [] { return "raster " + kSphere + " -o " + (kDir / "t.exr").string() + " --shading flat --tessellation 65536"; },
     {"--tessellation 65536: would draw 4294836224 triangles", "more than --max-triangles 100000000"}},
    {"icosphere over --max-triangles",
     [] {
       return "reference " +
              sphereWith("ico.json",
                         [](auto& j) {
                           j["objects"][0]["tessellation"] = {{"subdivisions", 12}};
                         }) +
              " --surface phong -o " + (kDir / "i.exr").string();
     },
     {"ico.json: would draw 335544320 triangles (335544320 of them object \"sphere\"), more than --max-triangles"}},
    {"suite tessellation over --max-triangles",
     [] {
       return "suite " +
              write("tess.json",
                    "{\"defaults\": {\"tessellations\": [65536]}, \"scenes\": [{\"scene\": \"" + kSphere + "\"}]}") +
              " -o " + (kDir / "out").string();
     },
     {"tess.json: case thesis-sphere.flat.phong.soft.t65536.640x480.vs-exact: would draw 4294836224 triangles"}},
    {"output folder that is a file",
     [] {
       return "suite " + write("suite-ok.json", "{\"scenes\": [{\"scene\": \"" + kSphere + "\"}]}") + " -o " +
              write("file", "x");
     },
     {"file/references: cannot create directories: Not a directory"}},
    {"output under a file",
     [] { return "reference " + kSphere + " -o " + write("plain", "x") + "/x.exr --size 8x8"; },
     {"plain/x.exr: cannot write:", "plain is not a folder"}},
    {"output under /proc",
     [] { return "reference " + kSphere + " -o /proc/valo-x.exr --size 8x8"; },
     {"/proc/valo-x.exr: cannot write"}},
    {"--max-pixels 0",
     [] { return "--max-pixels 0 scene-info " + kSphere; },
     {"--max-pixels: must be a whole number of at least 1 (got \"0\")"}},
    {"mesh beyond the renderers' float range",
     [] {
       write("huge.obj", "v -1e30 -1e30 0\nv 1e30 -1e30 0\nv 0 1e30 0\nf 1 2 3\n");
       return "raster " +
              sphereWith("huge.json",
                         [](auto& j) {
                           j["camera"]["position"] = {0, 0, 3e30};
                           j["camera"]["far"] = 1e31;
                           j["objects"][0]["shape"] = {{"type", "mesh"}, {"path", "huge.obj"}};
                           j["objects"][0].erase("tessellation");
                         }) +
              " --shading flat -o " + (kDir / "h.exr").string();
     },
     {"huge.json: object \"sphere\" lies 3e+30 from the camera", "within 1e+18"}},
    {"point light beyond the renderers' float range",
     [] {
       return "reference " +
              sphereWith(
                  "far-light.json",
                  [](auto& j) {
                    j["lights"].push_back({{"type", "point"}, {"position", {0, 1e300, 0}}, {"intensity", {1, 1, 1}}});
                  }) +
              " -o " + (kDir / "l.exr").string();
     },
     {"far-light.json: a point light lies 1e+300 from the camera"}},
    {"duplicate JSON key",
     [] { return "scene-info " + write("dup.json", "{\n  \"ambient\": [0, 0, 0],\n  \"ambient\": [1, 1, 1]\n}\n"); },
     {"dup.json:3: duplicate key \"ambient\" (also on line 2"}},
    {"empty --gate",
     [] { return "compare " + exr("a.exr", "8x8") + " " + exr("b.exr", "8x8") + " --gate ''"; },
     {"gate '': empty term"}},
    {"--threshold nan",
     [] { return "compare " + exr("a.exr", "8x8") + " " + exr("b.exr", "8x8") + " --threshold nan"; },
     {"--threshold", "must be a finite number >= 0 (got \"nan\")"}},
    {"--threshold -1",
     [] { return "compare " + exr("a.exr", "8x8") + " " + exr("b.exr", "8x8") + " --threshold -1"; },
     {"--threshold", "must be a finite number >= 0 (got \"-1\")"}},
    {"gate bound outside double's range",
     [] { return "compare " + exr("a.exr", "8x8") + " " + exr("b.exr", "8x8") + " --gate 'max<1e-400'"; },
     {"gate term 'max<1e-400': '1e-400' is outside double's range"}},
    {"baseline of another suite",
     [] {
       const std::string baseline = write("other.json", results("other", "[]"));
       return "suite " + write("mine.json", "{\"name\": \"mine\", \"scenes\": [{\"scene\": \"" + kSphere + "\"}]}") +
              " -o " + (kDir / "out").string() + " --baseline " + baseline;
     },
     {"--baseline ", "other.json: results of suite 'other', not 'mine' (pass --allow-new"}},
    {"merge of a results.json whose case has a damaged member",
     [] {
       fs::create_directories(kDir / "damaged");
       write("damaged/results.json", results("s", "[\n{\"index\": 0, \"id\": 7}]"));
       return "merge " + (kDir / "damaged").string() + " -o " + (kDir / "out").string();
     },
     {"results.json:6: cases[0].id: must be a string (got number)"}},
    {"directory given as a scene", [] { return "scene-info " + kDir.string(); }, {": is a directory, not a file"}},
    {"directory given as a mesh",
     [] {
       fs::create_directories(kDir / "folder.obj");
       return "scene-info " + sphereWith("dir-mesh.json", [](auto& j) {
                j["objects"][0]["shape"] = {{"type", "mesh"}, {"path", "folder.obj"}};
                j["objects"][0].erase("tessellation");
              });
     },
     {"folder.obj: is a directory, not a file"}},
    {"FIFO given as an image",
     [] {
       mkfifo((kDir / "pipe.exr").c_str(), 0600);
       return "compare " + (kDir / "pipe.exr").string() + " " + exr("b.exr", "8x8");
     },
     {"pipe.exr: is a FIFO (named pipe), not a file"}},
    {"device given as an image",
     [] { return "compare /dev/null " + exr("b.exr", "8x8"); },
     {"/dev/null: is a device, not a file"}},
    {"strip above --max-pixels",
     [] {
       return "--max-pixels 4000 compare " + exr("a.exr", "64x48") + " " + exr("b.exr", "64x48") + " --strip " +
              (kDir / "s.png").string();
     },
     {"--strip ", "s.png: the map of a 64x48 pair is", "more than --max-pixels 4000"}},
    {"PNG of 0x0 pixels",  // libpng printed its own error lines before valo's
     [] {
       const std::string zero(
           "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00\x00\x00\x00\x00\x00\x08\x02"
           "\x00\x00"
           "\x00\xb4\xe9\xeb\x45\x00\x00\x00\x08\x49\x44\x41\x54\x78\x9c\x03\x00\x00\x00\x00\x01\x48\x06\x89\xd2\x00"
           "\x00\x00"
           "\x00\x49\x45\x4e\x44\xae\x42\x60\x82",
           65);
       return "compare " + write("zero.png", zero) + " " + exr("b.exr", "8x8");
     },
     {"zero.png: cannot read image:", "Invalid IHDR data"}},
};

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInput, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& p) { return caseName(p.param.what); });

TEST(BadInput, VectorsWhoseSquareOverflowsRenderAsTheirSmallTwins) {
  // A light direction, plane normal and torus axis of magnitude 1e154..1e300 once normalized to
  // zero: ambient-only frames, a vanished plane, a torus on another axis in one renderer. Each
  // frame must equal that of the same scene written with small vectors.
  useFolder("huge-vectors");
  const auto scene = [](const std::string& name, double k) {
    return sphereWith(name, [k](auto& j) {
      j["lights"][0]["direction"] = {-1 * k, -1 * k, -1.5 * k};
      j["objects"].push_back(
          {{"name", "floor"},
           {"shape", {{"type", "plane"}, {"center", {0, -1.2, 0}}, {"normal", {0, k, 0.2 * k}}, {"size", 4}}},
           {"material", {{"kd", {0.5, 0.5, 0.5}}}}});
      j["objects"].push_back(
          {{"name", "ring"},
           {"shape", {{"type", "torus"}, {"axis", {0, k, k}}, {"major_radius", 1.3}, {"minor_radius", 0.1}}},
           {"material", {{"kd", {0.2, 0.8, 0.2}}}}});
    });
  };
  const std::string small = scene("small.json", 1), huge = scene("huge.json", 1e300), big = scene("big.json", 1e154);
  for (const std::string& command : {std::string("reference"), std::string("raster --shading phong")}) {
    const std::string stem = command.substr(0, 6);
    for (const auto& [file, name] : {std::pair{small, "small"}, std::pair{huge, "huge"}, std::pair{big, "big"}})
      ASSERT_EQ(valo(command + " " + file + " --size 96x72 -o " + (kDir / (stem + name + ".exr")).string()).code, 0);
    for (const char* name : {"huge", "big"}) {
      const Result r = valo("compare " + (kDir / (stem + "small.exr")).string() + " " +
                            (kDir / (stem + name + ".exr")).string() + " --gate 'all.max<1e-6'");
      EXPECT_EQ(r.code, 0) << command << " " << name << ": " << r.out;
    }
  }
}

TEST(BadInput, AnUnknownInstructionSetLevelIsNamed) {
  useFolder("max-isa");
  const std::string out = (kDir / "frame.exr").string();
  const Result r = valo("raster " + kSphere + " -o " + out + " --shading phong --size 32x24", "VALO_MAX_ISA=avx9000");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(r.out, "valo: VALO_MAX_ISA: 'avx9000' is not one of x86-64-v2, x86-64-v3, x86-64-v4\n");
  EXPECT_FALSE(fs::exists(out));
  // A known level is what --explain reports (a native build has one level, whatever the cap).
  const Result capped =
      valo("raster " + kSphere + " -o " + out + " --shading phong --size 32x24 --explain", "VALO_MAX_ISA=x86-64-v2");
  EXPECT_EQ(capped.code, 0) << capped.out;
#if defined(VALO_ISA_LEVELS)
  EXPECT_NE(capped.out.find("instruction set: x86-64-v2 (SSE4.2"), std::string::npos) << capped.out;
#else
  EXPECT_NE(capped.out.find("instruction set: native"), std::string::npos) << capped.out;
#endif
}

TEST(BadInput, ALinearImageAgainstADisplayImageIsComparedWithAWarning) {
  useFolder("mixed-encodings");
  const std::string linear = exr("frame.exr", "32x24");
  ASSERT_EQ(valo("raster " + kSphere + " -o " + (kDir / "frame2.exr").string() + " --shading flat --size 32x24 --png " +
                 (kDir / "frame.png").string())
                .code,
            0);
  const Result r =
      valo("compare " + linear + " " + (kDir / "frame.png").string() + " --json " + (kDir / "m.json").string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(
      r.out.find("warning: " + (kDir / "frame.png").string() + " is a display image (sRGB) and " + linear + " linear"),
      std::string::npos)
      << r.out;
  std::ifstream in(kDir / "m.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_TRUE(j.contains("warnings")) << j.dump();
  EXPECT_NE(j["warnings"][0].get<std::string>().find("compare like with like"), std::string::npos);
  // Like with like: no warning.
  const Result same = valo("compare " + linear + " " + (kDir / "frame2.exr").string());
  EXPECT_EQ(same.out.find("warning"), std::string::npos) << same.out;
}

TEST(BadInput, AFailedRunLeavesEarlierOutputsIntactAndNoPartialFile) {
  useFolder("atomic");
  const fs::path out = kDir / "kept.exr";
  ASSERT_EQ(valo("raster " + kSphere + " -o " + out.string() + " --shading flat --size 32x24").code, 0);
  const auto before = fs::file_size(out);
  const std::string json = sphereWith("broken.json", [](auto& j) { j["objects"][0]["material"]["shininess"] = -1; });
  EXPECT_EQ(valo("raster " + json + " -o " + out.string() + " --shading flat").code, 2);
  EXPECT_EQ(fs::file_size(out), before);
  // A compare whose gate fails still writes its outputs whole; one that cannot read leaves none.
  const fs::path metrics = kDir / "metrics.json";
  EXPECT_EQ(valo("compare " + out.string() + " " + (kDir / "none.exr").string() + " --json " + metrics.string()).code,
            2);
  EXPECT_FALSE(fs::exists(metrics));
  for (const auto& entry : fs::directory_iterator(kDir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
}

}  // namespace
