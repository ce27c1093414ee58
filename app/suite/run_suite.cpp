#include "app/suite/run_suite.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <optional>
#include <set>

#include <fmt/format.h>

#include "app/frame_options.hpp"
#include "app/realtime_backend.hpp"
#include "app/suite/code_version.hpp"
#include "app/suite/content_hash.hpp"
#include "app/suite/results.hpp"
#include "compare/compare.hpp"
#include "compare/error_histogram.hpp"
#include "compare/heatmap.hpp"
#include "realtime/rasterizer.hpp"
#include "scene/atomic_file.hpp"
#include "scene/error.hpp"
#include "scene/image_io.hpp"

namespace valo::suite {
namespace fs = std::filesystem;
namespace {

// The readable name of a case's reference in OUTPUT/references (unique within a run).
std::string referenceName(const SuiteCase& c) {
  const RealtimeConfig& r = c.realtime;
  return fmt::format("{}.{}.{}{}.{}x{}", c.scene->name, reference::surfaceName(c.against), scene::lightingModelName(r.lighting),
                     c.againstSame && r.tessellation ? fmt::format(".t{}", r.tessellation) : "", r.width, r.height);
}

// What decides whether a case's result can be reused unchanged (--incremental).
std::string caseKey(const Suite& suite, const SuiteCase& c) {
  const RealtimeConfig& r = c.realtime;
  ContentHash h;
  h.add("valo.case/1").add(kCode).add(c.id).add(c.gate).add(suite.frames).add(referenceKey(c));
  h.add(realtime::shadingName(r.technique)).add(r.backend).add(interpolationName(r.interpolation));
  return h.hex();
}

struct Reference {
  scene::Image image;
  nlohmann::json info;  // key, name, source, ms, leaks, files
};

// The references of one run: each rendered or read from the cache once, kept while a case of
// this run still needs it, then dropped.
class References {
 public:
  References(fs::path cache, fs::path output) : cache_(std::move(cache)), output_(std::move(output)) {}

  void expect(const std::string& key) { ++uses_[key]; }

  const Reference& get(const SuiteCase& c, const std::string& key) {
    auto it = run_.find(key);
    if (it != run_.end()) {
      it->second.info["source"] = "run";
      it->second.info.erase("cache_discarded");
      return it->second;
    }
    Reference ref;
    const std::string name = referenceName(c);
    const fs::path cached = cache_ / (key + ".exr");
    std::string source = "cache", discarded;
    if (fs::exists(cached)) {
      // An entry that cannot be read, or was written for another key (a copied or truncated
      // file), is not trusted: it is rendered again and the record says why.
      try {
        ref.image = scene::readImage(cached).image;
        const auto stored = ref.image.metadata.find("valo:key");
        if (stored == ref.image.metadata.end() || stored->second != key)
          discarded = fmt::format("stored key {} differs", stored == ref.image.metadata.end() ? "(none)" : stored->second);
      } catch (const std::exception& e) {
        discarded = e.what();
      }
    }
    if (!fs::exists(cached) || !discarded.empty()) {
      source = "rendered";
      reference::ReferenceOptions options;
      options.surface = c.against;
      options.width = c.realtime.width, options.height = c.realtime.height;
      options.segments = c.againstSame ? c.realtime.tessellation : 0;
      const reference::ReferenceResult r =
          reference::renderReference(scene::sceneForFrame(c.scene->scene, 0, 0, c.realtime.lighting), options);
      ref.image = r.image;
      ref.image.metadata["valo:frame_ms"] = fmt::format("{}", r.stats.frameMs);
      ref.image.metadata["valo:key"] = key;
      scene::writeExr(ref.image, cached);
    }
    const auto meta = [&](const char* k) {
      auto m = ref.image.metadata.find(k);
      return m == ref.image.metadata.end() ? std::string() : m->second;
    };
    const std::string exr = "references/" + name + ".exr", png = "references/" + name + ".png";
    // The cache's file is the output's: copied, not encoded again.
    scene::writeAtomically(output_ / exr, [&](const fs::path& tmp) { fs::copy_file(cached, tmp, fs::copy_options::overwrite_existing); });
    scene::writePng(ref.image, output_ / png);
    ref.info = {{"key", key}, {"name", name}, {"source", source}, {"surface", reference::surfaceName(c.against)},
                {"ms", std::strtod(meta("valo:frame_ms").c_str(), nullptr)},
                {"leaks", std::strtoull(meta("valo:leaks").c_str(), nullptr, 10)}, {"exr", exr}, {"png", png}};
    if (!discarded.empty()) ref.info["cache_discarded"] = discarded;
    return run_.emplace(key, std::move(ref)).first->second;
  }

  // A case is done with `key`: the image is dropped after its last use.
  void release(const std::string& key) {
    if (--uses_[key] == 0) run_.erase(key);
  }

 private:
  fs::path cache_, output_;
  std::map<std::string, int> uses_;
  std::map<std::string, Reference> run_;
};

struct RealtimeFrame {
  std::string id;
  scene::Image image;
  nlohmann::json info;
};

RealtimeFrame renderRealtime(const SuiteCase& c, int frames, const fs::path& output) {
  const RealtimeConfig& r = c.realtime;
  realtime::RasterOptions options;
  options.shading = r.technique;
  options.lighting = r.lighting;
  options.interpolation = r.interpolation;
  options.segments = r.tessellation;
  options.width = r.width, options.height = r.height;
  const app::FrameRenderer frame = app::makeRenderer(c.scene->scene, options, r.backend);
  app::StageTimes times;
  realtime::RasterResult result;
  for (int i = 0; i < frames; ++i) {
    result = frame(std::move(result.image));
    const realtime::RasterStats& st = result.stats;
    times.add({{"vertex", st.vertexMs}, {"setup", st.setupMs}, {"raster", st.rasterMs}, {"shade", st.shadeMs},
               {"frame", st.frameMs}, {"gpu", st.gpuMs}});
  }
  RealtimeFrame f{c.realtimeId, std::move(result.image), {}};
  const std::string exr = "realtime/" + f.id + ".exr", png = "realtime/" + f.id + ".png";
  scene::writeExr(f.image, output / exr);
  scene::writePng(f.image, output / png);
  f.info = {{"id", f.id}, {"ms", times.median("frame")}, {"stages_ms", times.medians()}, {"frames", frames},
            {"triangles", result.stats.triangles}, {"drawn", result.stats.drawn}, {"exr", exr}, {"png", png}};
  return f;
}

nlohmann::json histogramJson(const compare::ErrorHistogram& h) {
  return {{"mask", "interior"}, {"log10_min", h.log10Min}, {"log10_max", h.log10Max},
          {"bins_per_decade", h.binsPerDecade}, {"counts", h.counts}, {"zero", h.zero},
          {"below", h.below}, {"above", h.above}, {"nonfinite", h.nonfinite}};
}

// Renders, compares and gates one case; fills `entry`.
void runCase(const SuiteCase& c, const Reference& ref, const RealtimeFrame& rt, const fs::path& output, nlohmann::json& entry) {
  const std::vector<compare::GateTerm> terms = c.gate.empty() ? std::vector<compare::GateTerm>{} : compare::parseGate(c.gate);
  compare::CompareOptions options;
  for (double t : compare::overThresholds(terms)) options.thresholds.push_back(t);
  const compare::ComparedImage a{ref.image, compare::Encoding::Linear, ref.info["name"].get<std::string>()};
  const compare::ComparedImage b{rt.image, compare::Encoding::Linear, rt.id};
  const compare::ImagePair pair(a, b);
  const compare::Comparison comparison = compare::compareImages(pair, options);
  nlohmann::json doc = compare::toJson(comparison, a, b, pair);
  compare::addGate(terms, doc);

  const std::string stem = "cases/" + c.id;
  const compare::HeatmapOptions heat;
  const scene::Image map = compare::heatmap(pair, heat);
  scene::writePng(map, output / (stem + ".heatmap.png"), scene::PngValues::Display);
  scene::writePng(compare::signedMap(pair, heat), output / (stem + ".signed.png"), scene::PngValues::Display);
  scene::writePng(compare::strip(pair, map, "|error| (magma)"), output / (stem + ".strip.png"), scene::PngValues::Display);
  scene::writeTextAtomically(output / (stem + ".json"), doc.dump(2) + "\n");

  entry["files"] = {{"heatmap", stem + ".heatmap.png"}, {"signed", stem + ".signed.png"},
                    {"strip", stem + ".strip.png"}, {"metrics", stem + ".json"}};
  entry["coverage"] = doc["coverage"];
  entry["metrics"] = doc["metrics"];
  entry["flip"] = doc["flip"];
  entry["histogram"] = histogramJson(compare::errorHistogram(pair, compare::Mask::Interior));
  entry["gates"] = doc["gates"];
}

nlohmann::json caseHeader(const SuiteCase& c, const std::string& key) {
  const RealtimeConfig& r = c.realtime;
  return {{"index", c.index},
          {"id", c.id},
          {"key", key},
          {"scene", c.scene->name},
          {"scene_file", c.scene->file.string()},
          {"technique", realtime::shadingName(r.technique)},
          {"lighting", scene::lightingModelName(r.lighting)},
          {"backend", r.backend},
          {"interpolation", interpolationName(r.interpolation)},
          {"tessellation", r.tessellation},
          {"width", r.width},
          {"height", r.height},
          {"against", c.againstSame ? "same" : "exact"},
          {"surface", reference::surfaceName(c.against)},
          {"gate", c.gate}};
}

// A case's status from its gates and regressions ("error" is set where it is thrown).
void settle(nlohmann::json& entry) {
  nlohmann::json failures = nlohmann::json::array();
  for (const auto& g : entry.value("gates", nlohmann::json::array())) {
    if (g["pass"].get<bool>()) continue;
    const nlohmann::json& v = g["value"];
    failures.push_back(fmt::format("{} (value {})", g["term"].get<std::string>(),
                                   v.is_null() ? "missing" : v.is_number() ? fmt::format("{:.6g}", v.get<double>()) : v.get<std::string>()));
  }
  for (const auto& r : entry.value("regressions", nlohmann::json::array()))
    if (!r["pass"].get<bool>())
      failures.push_back(fmt::format("regression {}: {}", r["term"].get<std::string>(), r.value("reason", "")));
  entry["failures"] = failures;
  entry["status"] = failures.empty() ? "pass" : "fail";
}

// What the progress line adds after a case's id.
std::string progressNote(const nlohmann::json& entry) {
  if (entry["incremental"].get<bool>()) return " (unchanged)";
  if (entry.contains("reference") && entry["reference"].contains("cache_discarded"))
    return " (cache entry discarded: " + entry["reference"]["cache_discarded"].get<std::string>() + ")";
  return "";
}

std::map<std::string, nlohmann::json> casesById(const nlohmann::json& results) {
  std::map<std::string, nlohmann::json> byId;
  for (const auto& c : results.value("cases", nlohmann::json::array())) byId[c["id"].get<std::string>()] = c;
  return byId;
}

}  // namespace

std::string referenceKey(const SuiteCase& c) {
  const RealtimeConfig& r = c.realtime;
  ContentHash h;
  h.add("valo.reference/1").add(kReferenceCode).add(c.scene->contentHash).add(reference::surfaceName(c.against));
  h.add(scene::lightingModelName(r.lighting)).add(r.width).add(r.height).add(c.againstSame ? r.tessellation : 0);
  return h.hex();
}

nlohmann::json runSuite(const Suite& suite, const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path& out = options.output;
  const fs::path cache = options.cache.empty() ? out / "cache" : options.cache;
  for (const char* dir : {"references", "realtime", "cases"}) fs::create_directories(out / dir);
  fs::create_directories(cache);
  // What a killed run left, in folders this run may not write into (every case unchanged).
  for (const fs::path& dir : {out, out / "references", out / "realtime", out / "cases", out / "report", cache})
    scene::removeStaleTemporaries(dir);

  std::vector<const SuiteCase*> cases;
  for (const SuiteCase& c : suite.cases)
    if (int(c.index % std::size_t(options.shards)) == options.shard - 1) {
      app::checkPixels({c.realtime.width, c.realtime.height}, 0, 0, options.maxPixels,
                       fmt::format("{}: case {}", suite.file.string(), c.id));
      if (const std::size_t strip = compare::stripPixels(c.realtime.width, c.realtime.height); strip > options.maxPixels)
        throw scene::InputError(fmt::format("{}: case {}: its strip image would be {} pixels, more than --max-pixels {}",
                                            suite.file.string(), c.id, strip, options.maxPixels));
      app::checkTriangles(c.scene->scene, c.realtime.tessellation, true, options.maxTriangles,
                          fmt::format("{}: case {}", suite.file.string(), c.id));
      cases.push_back(&c);
    }

  std::map<std::string, nlohmann::json> previous, baseline;
  if (options.incremental && fs::exists(out / "results.json")) previous = casesById(readResults(out / "results.json"));
  nlohmann::json baselineInfo;
  if (!options.baselineFile.empty()) {
    const nlohmann::json b = readResults(options.baselineFile);
    baseline = casesById(b);
    // A baseline of another suite would judge every case "new" and so pass it: only on request.
    const std::string theirs = b.value("suite", nlohmann::json::object()).value("name", "");
    const bool shared = std::any_of(cases.begin(), cases.end(), [&](const SuiteCase* c) { return baseline.count(c->id) > 0; });
    if (!options.allowNew && (theirs != suite.name || (!cases.empty() && !shared)))
      throw scene::InputError(fmt::format("--baseline {}: {} (pass --allow-new to judge every case as new)",
                                          options.baselineFile.string(),
                                          theirs != suite.name ? fmt::format("results of suite '{}', not '{}'", theirs, suite.name)
                                                               : "has none of this run's cases"));
    baselineInfo = {{"file", options.baselineFile.string()}, {"suite", theirs},
                    {"regress", nlohmann::json::array()}};
    for (const RegressTerm& t : options.regress) baselineInfo["regress"].push_back(t.text);
  }

  // What each case needs: its key, and whether an earlier result can stand for it.
  References references(cache, out);
  std::vector<std::string> keys, refKeys;
  std::vector<const nlohmann::json*> reuse;
  FileDigests before(out);
  // Every case's key, this shard's or not: results.json records their digest for valo merge.
  std::vector<std::string> allKeys;
  for (const SuiteCase& c : suite.cases) allKeys.push_back(caseKey(suite, c));
  for (const SuiteCase* c : cases) {
    keys.push_back(allKeys[c->index]);
    refKeys.push_back(referenceKey(*c));
    const auto p = previous.find(c->id);
    const bool reusable = p != previous.end() && p->second.value("key", "") == keys.back() &&
                          p->second.value("status", "") != "error" && !before.mismatch(p->second);
    reuse.push_back(reusable ? &p->second : nullptr);
    if (!reusable) references.expect(refKeys.back());
  }

  nlohmann::json entries = nlohmann::json::array();
  std::optional<RealtimeFrame> frame;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const SuiteCase& c = *cases[i];
    const auto caseStart = std::chrono::steady_clock::now();
    nlohmann::json entry;
    if (reuse[i]) {
      entry = *reuse[i];
      entry["incremental"] = true;
    } else {
      entry = caseHeader(c, keys[i]);
      entry["incremental"] = false;
      try {
        if (!frame || frame->id != c.realtimeId) {
          frame.reset();
          frame = renderRealtime(c, suite.frames, out);
        }
        const Reference& ref = references.get(c, refKeys[i]);
        entry["reference"] = ref.info;
        entry["realtime"] = frame->info;
        runCase(c, ref, *frame, out, entry);
        references.release(refKeys[i]);
      } catch (const std::exception& e) {
        entry["status"] = "error";
        entry["error"] = e.what();
      }
      entry["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - caseStart).count();
    }
    if (!baselineInfo.is_null() && entry.contains("metrics")) {
      const auto b = baseline.find(c.id);
      entry["regressions"] = checkRegressions(options.regress, entry["metrics"],
                                              b == baseline.end() ? nullptr : &b->second["metrics"]);
      entry["baseline_status"] = b == baseline.end() ? "new" : b->second.value("status", "");
    } else {
      entry.erase("regressions");
      entry.erase("baseline_status");
    }
    if (entry.value("status", "") != "error") settle(entry);
    if (options.progress)
      options.progress(fmt::format("[{:>{}}/{}] {:<5} {}{}", i + 1, std::to_string(cases.size()).size(), cases.size(),
                                   entry["status"].get<std::string>(), c.id, progressNote(entry)));
    entries.push_back(std::move(entry));
  }
  // The digests of what this run wrote, read after the last write (cases share realtime frames
  // and references); a kept case's other files are as its record says.
  FileDigests after(out);
  std::set<std::string> written;
  for (std::size_t i = 0; i < cases.size(); ++i)
    if (!reuse[i])
      for (const std::string& f : caseFiles(entries[i])) written.insert(f);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    nlohmann::json& entry = entries[i];
    if (entry.value("status", "") == "error") continue;
    nlohmann::json digests = reuse[i] ? entry["digests"] : nlohmann::json::object();
    for (const std::string& f : caseFiles(entry))
      if (!reuse[i] || written.count(f)) digests[f] = after.of(f);
    entry["digests"] = digests;
  }

  // What every shard of this suite must agree on to be merged: the content of each scene and the
  // key of every case, this shard's or not (a shard run after a scene file changed differs).
  nlohmann::json scenes = nlohmann::json::object();
  for (const auto& s : suite.scenes) scenes[s->name] = s->contentHash;
  ContentHash caseKeys;
  for (const std::string& key : allKeys) caseKeys.add(key);
  nlohmann::json results = {
      {"schema", kResultsSchema},
      {"suite", {{"name", suite.name}, {"file", suite.file.string()}, {"hash", suite.contentHash}, {"cases", suite.cases.size()},
                 {"frames", suite.frames}, {"scenes", scenes}, {"case_keys", caseKeys.hex()}}},
      {"valo", {{"version", VALO_VERSION}, {"code", kCode}, {"reference_code", kReferenceCode}}},
      {"shards", nlohmann::json::array({{{"index", options.shard}, {"count", options.shards}}})},
      {"cache", cache.string()},
      {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()},
      {"baseline", baselineInfo},
      {"cases", entries}};
  results["summary"] = summarize(results["cases"]);
  return results;
}

}  // namespace valo::suite
