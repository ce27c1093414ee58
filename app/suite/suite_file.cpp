#include "app/suite/suite_file.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <span>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "app/frame_options.hpp"
#include "app/realtime_backend.hpp"
#include "app/suite/content_hash.hpp"
#include "compare/compare.hpp"
#include "compare/gate.hpp"
#include "scene/error.hpp"
#include "scene/json_reader.hpp"
#include "scene/scene_file.hpp"

namespace valo::suite {
namespace {

using scene::JsonNode;

// The matrix of one scene entry: the suite's defaults with the entry's keys over them.
struct Matrix {
  std::vector<realtime::Shading> techniques = {realtime::Shading::Flat, realtime::Shading::Gouraud,
                                               realtime::Shading::Phong};
  std::vector<std::string> lighting = {"scene"};  // "scene": the scene's own model, else a model's name
  std::vector<std::string> backends = {"soft"};
  std::vector<realtime::Interpolation> interpolations = {realtime::Interpolation::Perspective};
  std::vector<int> tessellations = {0};
  std::vector<std::string> sizes = {"scene"};
  std::vector<std::string> against = {"exact", "same"};
  std::map<std::string, std::string> gates;  // key: "*", "exact", "same", "TECHNIQUE.AGAINST"
  std::shared_ptr<const ShaderFile> shaderLighting;
  int subpixelBits = 0;
};

std::vector<std::string> choices(const JsonNode& node, const std::vector<std::string>& options) {
  const std::size_t n = node.expectArray();
  if (n == 0) node.fail("must list at least one value");
  std::vector<std::string> values;
  for (std::size_t i = 0; i < n; ++i) values.push_back(node[i].choice(options));
  return values;
}

template <class E, std::size_t N>
std::vector<E> choices(const JsonNode& node, const scene::EnumNames<E, N>& names) {
  std::vector<E> values;
  for (const std::string& name : choices(node, scene::allNames(names))) values.push_back(*scene::valueOf(names, name));
  return values;
}

const std::vector<std::string> kAgainst = {"exact", "same"};

// Letters, digits, '-', '_' and '.', not leading: a name that becomes part of file names.
bool fileSafe(const std::string& name) {
  return !name.empty() && name.front() != '.' && std::all_of(name.begin(), name.end(), [](unsigned char ch) {
    return std::isalnum(ch) || ch == '-' || ch == '_' || ch == '.';
  });
}

// Every "{name}" in a command argument must be a placeholder valo fills in.
void checkPlaceholders(const JsonNode& arg) {
  for (const Braced& b : bracedIn(arg.string())) {
    const std::string& name = b.name;
    const bool identifier = !name.empty() && std::all_of(name.begin(), name.end(), [](unsigned char ch) {
      return std::islower(ch) || ch == '_';
    });
    if (identifier && std::find(kPlaceholders.begin(), kPlaceholders.end(), name) == kPlaceholders.end())
      arg.fail(
          fmt::format("unknown placeholder {{{}}} (expected one of {{{}}})", name, fmt::join(kPlaceholders, "}, {")));
  }
}

std::map<std::string, std::shared_ptr<const ExternalRenderer>> readRenderers(const JsonNode& node,
                                                                             const std::filesystem::path& suiteDir) {
  if (!node.json().is_object()) node.fail("must be an object of renderers by name");
  std::map<std::string, std::shared_ptr<const ExternalRenderer>> renderers;
  for (const std::string& name : node.keys()) {
    const JsonNode r = node.at(name);
    if (!fileSafe(name))
      r.fail("a renderer's name must be letters, digits, '-', '_' and '.' (not leading): it names files");
    if (scene::valueOf(app::kBackendNames, name)) r.fail(fmt::format("'{}' is valo's own backend's name", name));
    r.expectObject({"command", "timeout_s", "techniques", "env", "output", "samples", "description"});
    auto e = std::make_shared<ExternalRenderer>();
    e->name = name;
    const JsonNode command = r.at("command");
    const std::size_t n = command.expectArray();
    if (n == 0) command.fail("must list the program and its arguments");
    for (std::size_t i = 0; i < n; ++i) {
      if (i > 0) checkPlaceholders(command[i]);
      e->command.push_back(command[i].string());
    }
    if (e->command[0].empty()) command[0].fail("must name a program");
    if (e->command[0].find('{') != std::string::npos) command[0].fail("the program cannot hold a placeholder");
    // "./render" is the suite's, not the case's fresh working directory's.
    if (const std::filesystem::path program = e->command[0];
        program.is_relative() && e->command[0].find('/') != std::string::npos)
      e->command[0] = std::filesystem::absolute(suiteDir / program).lexically_normal().string();
    if (auto v = r.find("timeout_s")) e->timeoutSeconds = v->numberAbove(0);
    if (e->timeoutSeconds > 86400) r.at("timeout_s").fail("must be at most 86400 (a day)");
    e->techniques = r.has("techniques")
                        ? choices(r.at("techniques"), realtime::kTechniqueNames)
                        : std::vector<realtime::Shading>{realtime::Shading::Flat, realtime::Shading::Gouraud,
                                                         realtime::Shading::Phong};
    if (auto v = r.find("env")) {
      if (!v->json().is_object()) v->fail("must be an object of environment variables and their values");
      for (const std::string& key : v->keys()) {
        if (key.empty() || key.find('=') != std::string::npos) v->at(key).fail("is not an environment variable's name");
        e->env[key] = v->at(key).string();
      }
    }
    if (auto v = r.find("output")) e->output = v->choice({"exr", "png"});
    if (auto v = r.find("samples")) {
      e->samples = v->integer(1, 1000);
      const bool told = std::any_of(e->command.begin() + 1, e->command.end(),
                                    [](const std::string& arg) { return arg.find("{sample}") != std::string::npos; });
      if (e->samples > 1 && !told)
        v->fail("needs {sample} in the command: each run must be told which of the frames it draws (its seed)");
    }
    renderers[name] = e;
  }
  return renderers;
}

std::shared_ptr<const ShaderFile> readShader(const JsonNode& node, const std::filesystem::path& suiteDir) {
  const std::filesystem::path file = suiteDir / node.string();
  std::ifstream in(file, std::ios::binary);
  if (!in || std::filesystem::is_directory(file)) node.fail(fmt::format("cannot read '{}'", file.string()));
  auto shader = std::make_shared<ShaderFile>();
  shader->file = file;
  shader->text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  shader->contentHash = ContentHash().add(shader->text).hex();
  return shader;
}

// A bias(α) term compares a renderer's frames with the reference: the case's backend must be a
// renderer that draws two or more ("samples").
void checkFramesFor(const SuiteCase& c, const JsonNode& entry) {
  if (c.gate.empty()) return;
  compare::CompareOptions needs;
  compare::requestFor(compare::parseGate(c.gate), needs);
  if (needs.biasAlphas.empty() || (c.realtime.external && c.realtime.external->samples >= 2)) return;
  entry.fail(
      fmt::format("case '{}': the gate \"{}\" has a bias(α) term, which needs the frames of a renderer with "
                  "\"samples\" of 2 or more; backend '{}' draws one frame",
                  c.id, c.gate, c.realtime.backend));
}

void readMatrix(const JsonNode& node, Matrix& m, const std::vector<std::string>& backends,
                const std::filesystem::path& suiteDir) {
  if (auto v = node.find("shader_lighting")) m.shaderLighting = readShader(*v, suiteDir);
  if (auto v = node.find("subpixel_bits")) m.subpixelBits = v->integer(1, 16);
  std::vector<std::string> lighting = {"scene"};
  for (const std::string& model : scene::allNames(scene::kLightingModelNames)) lighting.push_back(model);
  if (auto v = node.find("techniques")) m.techniques = choices(*v, realtime::kTechniqueNames);
  if (auto v = node.find("lighting")) m.lighting = choices(*v, lighting);
  if (auto v = node.find("backends")) m.backends = choices(*v, backends);
  if (auto v = node.find("interpolations")) m.interpolations = choices(*v, realtime::kInterpolationNames);
  if (auto v = node.find("against")) m.against = choices(*v, kAgainst);
  if (auto v = node.find("tessellations")) {
    const std::size_t n = v->expectArray();
    if (n == 0) v->fail("must list at least one value");
    m.tessellations.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const int t = (*v)[i].integer(0, 1 << 16);
      if (t > 0 && t < 3) (*v)[i].fail(fmt::format("must be 0 (the scene's own) or at least 3 segments (got {})", t));
      m.tessellations.push_back(t);
    }
  }
  if (auto v = node.find("sizes")) {
    const std::size_t n = v->expectArray();
    if (n == 0) v->fail("must list at least one value");
    m.sizes.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const std::string s = (*v)[i].string();
      if (s != "scene" && !app::parseWxH(s))
        (*v)[i].fail(fmt::format("expected \"scene\" or WxH with each in 1..65536 (got \"{}\")", s));
      m.sizes.push_back(s);
    }
  }
  if (auto v = node.find("gates")) {
    if (!v->json().is_object()) v->fail("must be an object of gate expressions");
    for (const auto& [key, value] : v->json().items()) {
      const JsonNode gate = v->at(key);
      const auto dot = key.find('.');
      const std::string against = dot == std::string::npos ? key : key.substr(dot + 1);
      const std::string technique = dot == std::string::npos ? "" : key.substr(0, dot);
      const bool known = key == "*" || (std::count(kAgainst.begin(), kAgainst.end(), against) &&
                                        (technique.empty() || scene::valueOf(realtime::kTechniqueNames, technique)));
      if (!known)
        gate.fail(
            "unknown gate key (expected \"*\", \"exact\", \"same\" or TECHNIQUE.exact|same, e.g. \"flat.exact\")");
      const std::string expression = gate.string();
      try {
        compare::parseGate(expression);
      } catch (const scene::InputError& e) {
        gate.fail(e.what());
      }
      m.gates[key] = expression;
    }
  }
}

// The parts of the matrix a frame is made of, by name; a mismatch test varies one of them.
constexpr std::array<const char*, 5> kFrameParts = {"technique", "lighting", "backend", "interpolation",
                                                    "tessellation"};

std::array<std::string, 5> frameParts(const RealtimeConfig& r) {
  return {realtime::shadingName(r.technique), scene::lightingModelName(r.lighting), r.backend,
          realtime::interpolationName(r.interpolation), std::to_string(r.tessellation)};
}

// A scene entry's "must_differ": for each pair of its frames that differ in `vary` alone, from
// the first value of `between` to the second, a check that their images differ as `gate` says.
std::vector<MismatchCheck> readMismatches(const JsonNode& node, std::span<const SuiteCase> cases) {
  std::vector<MismatchCheck> checks;
  for (std::size_t i = 0, n = node.expectArray(); i < n; ++i) {
    const JsonNode spec = node[i];
    spec.expectObject({"vary", "between", "gate"});
    const std::string vary = spec.at("vary").choice(std::vector<std::string>(kFrameParts.begin(), kFrameParts.end()));
    const std::size_t part = std::size_t(std::find(kFrameParts.begin(), kFrameParts.end(), vary) - kFrameParts.begin());
    const JsonNode between = spec.at("between");
    if (between.expectArray() != 2) between.fail("must be two values: [FROM, TO]");
    std::array<std::string, 2> values;
    for (int k = 0; k < 2; ++k)
      values[k] = between[k].json().is_number() ? std::to_string(between[k].integer(0, 1 << 16)) : between[k].string();
    if (values[0] == values[1]) between.fail("must be two different values");
    const JsonNode gate = spec.at("gate");
    try {
      compare::parseGate(gate.string());
    } catch (const scene::InputError& e) {
      gate.fail(e.what());
    }
    // Each frame once, by the rest of its configuration.
    std::map<std::string, std::array<std::string, 2>> pairs;  // rest → frame ids with values[0], values[1]
    std::set<std::string> seen;
    for (const SuiteCase& c : cases) {
      if (!seen.insert(c.realtimeId).second) continue;
      std::array<std::string, 5> parts = frameParts(c.realtime);
      const std::string value = parts[part];
      parts[part].clear();
      const std::string rest = fmt::format("{}|{}x{}|{}", fmt::join(parts, "|"), c.realtime.width, c.realtime.height,
                                           c.realtime.shaderLighting ? c.realtime.shaderLighting->file.string() : "");
      for (int k = 0; k < 2; ++k)
        if (value == values[k]) pairs[rest][k] = c.realtimeId;
    }
    const std::size_t before = checks.size();
    for (const auto& [rest, ids] : pairs)
      if (!ids[0].empty() && !ids[1].empty())
        checks.push_back({fmt::format("{}.differs-in-{}-{}", ids[0], vary, values[1]), ids[0], ids[1], gate.string()});
    if (checks.size() == before)
      spec.fail(fmt::format("no two frames of this scene differ only in their {}, from {} to {}", vary, values[0],
                            values[1]));
  }
  return checks;
}

// The most specific gate for a case: TECHNIQUE.AGAINST, then AGAINST, then "*".
std::string gateFor(const Matrix& m, const std::string& technique, const std::string& against) {
  for (const std::string& key : {technique + "." + against, against, std::string("*")})
    if (auto it = m.gates.find(key); it != m.gates.end()) return it->second;
  return "";
}

}  // namespace

std::vector<Braced> bracedIn(const std::string& arg) {
  std::vector<Braced> out;
  for (std::size_t open = arg.find('{'); open != std::string::npos; open = arg.find('{', open + 1)) {
    const std::size_t close = arg.find('}', open);
    if (close == std::string::npos) break;
    out.push_back({open, close, arg.substr(open + 1, close - open - 1)});
    open = close;
  }
  return out;
}

Suite loadSuite(const std::filesystem::path& file, const scene::DataPath& dataPath) {
  const auto doc = scene::JsonDocument::load(file);
  const JsonNode root = doc->root();
  root.expectObject({"name", "description", "frames", "renderers", "defaults", "scenes", "expectations"});
  Suite suite;
  suite.file = file;
  suite.name = root.has("name") ? root.at("name").string() : file.stem().string();
  suite.contentHash = ContentHash().addFile(file).hex();
  if (auto v = root.find("frames")) suite.frames = v->integer(1, 1000);
  if (auto v = root.find("renderers")) suite.renderers = readRenderers(*v, file.parent_path());
  if (auto v = root.find("expectations")) suite.expectations = readExpectations(*v);
  std::vector<std::string> backends = scene::allNames(app::kBackendNames);
  for (const auto& [name, renderer] : suite.renderers) backends.push_back(name);
  Matrix defaults;
  if (auto v = root.find("defaults")) {
    v->expectObject({"techniques", "lighting", "backends", "interpolations", "tessellations", "sizes", "against",
                     "gates", "shader_lighting", "subpixel_bits"});
    readMatrix(*v, defaults, backends, file.parent_path());
  }

  const JsonNode entries = root.at("scenes");
  const std::size_t n = entries.expectArray();
  if (n == 0) entries.fail("must list at least one scene");
  std::set<std::string> ids, names;
  for (std::size_t e = 0; e < n; ++e) {
    const JsonNode entry = entries[e];
    entry.expectObject({"scene", "name", "techniques", "lighting", "backends", "interpolations", "tessellations",
                        "sizes", "against", "gates", "shader_lighting", "subpixel_bits", "ignore", "must_differ"});
    Matrix m = defaults;
    const auto gates = m.gates;
    m.gates.clear();
    readMatrix(entry, m, backends, file.parent_path());
    if (entry.has("shader_lighting") && std::none_of(m.backends.begin(), m.backends.end(), app::runsGlsl))
      entry.at("shader_lighting")
          .fail("has a shader_lighting but no gl or vulkan case to run it (add \"gl\" or \"vulkan\" to its backends)");
    for (const auto& [key, expression] : gates) m.gates.try_emplace(key, expression);  // the entry's win

    const JsonNode sceneNode = entry.at("scene");
    const std::string path = sceneNode.string();
    const auto resolved = dataPath.resolve(path, file.parent_path());
    if (!resolved)
      sceneNode.fail(fmt::format("scene file '{}' not found (looked beside the suite and on the data path)", path));
    auto s = std::make_shared<SuiteScene>();
    s->file = *resolved;
    s->name = resolved->stem().string();
    if (auto v = entry.find("name")) {
      s->name = v->string();
      if (!fileSafe(s->name))
        v->fail("must be letters, digits, '-', '_' and '.' (not leading): it names the case's files");
    }
    if (!names.insert(s->name).second)
      sceneNode.fail(fmt::format("a second scene named '{}' (give one a different \"name\")", s->name));
    s->scene = scene::loadScene(*resolved, dataPath);
    s->contentHash = sceneContentHash(*resolved, s->scene);
    s->line = entry.document().lineOf({{"scenes", 0}, {"", e}});
    const std::size_t firstCase = suite.cases.size();
    if (auto v = entry.find("ignore"))
      s->ignore = readIgnoreRegions(*v, s->scene.camera.width, s->scene.camera.height, file.parent_path());
    suite.scenes.push_back(s);

    for (const realtime::Shading technique : m.techniques)
      for (const std::string& lighting : m.lighting)
        for (const std::string& backend : m.backends) {
          const auto external = suite.renderers.find(backend);
          const auto& offered = external == suite.renderers.end() ? m.techniques : external->second->techniques;
          if (std::find(offered.begin(), offered.end(), technique) == offered.end()) continue;
          for (const realtime::Interpolation interpolation : m.interpolations)
            for (int tessellation : m.tessellations)
              for (const std::string& size : m.sizes) {
                SuiteCase c;
                c.scene = s;
                RealtimeConfig& r = c.realtime;
                r.technique = technique;
                r.lighting = scene::valueOf(scene::kLightingModelNames, lighting).value_or(s->scene.lightingModel);
                r.backend = backend;
                if (external != suite.renderers.end()) r.external = external->second;
                if (app::runsGlsl(backend)) r.shaderLighting = m.shaderLighting;
                r.interpolation = interpolation;
                r.tessellation = tessellation;
                r.width = s->scene.camera.width, r.height = s->scene.camera.height;
                if (const auto wxh = app::parseWxH(size)) r.width = wxh->width, r.height = wxh->height;
                c.realtimeId = fmt::format("{}.{}.{}.{}{}{}{}.{}x{}", s->name, realtime::shadingName(technique),
                                           scene::lightingModelName(r.lighting), backend,
                                           r.shaderLighting ? ".glsl-" + r.shaderLighting->file.stem().string() : "",
                                           interpolation == realtime::Interpolation::Screen ? ".screen" : "",
                                           tessellation ? fmt::format(".t{}", tessellation) : "", r.width, r.height);
                for (const std::string& against : m.against) {
                  c.againstSame = against == "same";
                  c.against = c.againstSame ? app::techniqueSurface(r.technique) : reference::Surface::Exact;
                  c.gate = gateFor(m, realtime::shadingName(technique), against);
                  checkFramesFor(c, entry);
                  c.subpixelBits = m.subpixelBits;
                  c.id = fmt::format("{}.vs-{}", c.realtimeId, against);
                  if (!ids.insert(c.id).second)
                    entry.fail(fmt::format("case '{}' appears twice (a value repeated in the matrix?)", c.id));
                  c.index = suite.cases.size();
                  suite.cases.push_back(c);
                }
              }
        }
    if (auto v = entry.find("must_differ")) {
      const std::span<const SuiteCase> ofEntry(suite.cases.data() + firstCase, suite.cases.size() - firstCase);
      for (MismatchCheck& check : readMismatches(*v, ofEntry)) suite.mismatches.push_back(std::move(check));
    }
  }
  return suite;
}

}  // namespace valo::suite
