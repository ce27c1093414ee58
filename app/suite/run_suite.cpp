#include "app/suite/run_suite.hpp"

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <numeric>
#include <optional>
#include <set>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "app/frame_options.hpp"
#include "app/realtime_backend.hpp"
#include "app/suite/baseline_store.hpp"
#include "app/suite/code_version.hpp"
#include "app/suite/content_hash.hpp"
#include "app/suite/external_renderer.hpp"
#include "app/suite/reference_cache.hpp"
#include "app/suite/results.hpp"
#include "compare/compare.hpp"
#include "compare/error_histogram.hpp"
#include "compare/heatmap.hpp"
#include "realtime/rasterizer.hpp"
#include "reference/coverage_ambiguity.hpp"
#include "scene/atomic_file.hpp"
#include "scene/error.hpp"
#include "scene/image_io.hpp"

namespace valo::suite {
namespace fs = std::filesystem;
namespace {

// The readable name of a case's reference in OUTPUT/references (unique within a run).
std::string referenceName(const SuiteCase& c) {
  const RealtimeConfig& r = c.realtime;
  return fmt::format("{}.{}.{}{}.{}x{}", c.scene->name, reference::surfaceName(c.against),
                     scene::lightingModelName(r.lighting),
                     c.againstSame && r.tessellation ? fmt::format(".t{}", r.tessellation) : "", r.width, r.height);
}

// What decides whether a case's result can be reused unchanged (--incremental).
std::string caseKey(const Suite& suite, const SuiteCase& c, const std::string& today) {
  const RealtimeConfig& r = c.realtime;
  ContentHash h;
  h.add("valo.case/1").add(kCode).add(c.id).add(c.gate).add(suite.frames).add(referenceKey(c));
  h.add(realtime::shadingName(r.technique)).add(r.backend).add(realtime::interpolationName(r.interpolation));
  h.add(r.shaderLighting ? r.shaderLighting->contentHash : "");
  if (!c.scene->ignore.empty()) h.add(ignoreKey(c.scene->ignore, today));
  if (c.subpixelBits) h.add("subpixel_bits").add(c.subpixelBits);
  // Any expectation may match any case (its conditions read the driver, known once it ran).
  for (const Expectation& e : suite.expectations) h.add(e.text).add(e.note).add(e.expires).add(today > e.expires);
  return h.hex();
}

// The digest of an image's values (not its file, whose metadata holds timings).
std::string pixelDigest(const scene::Image& image) {
  const auto& pixels = image.pixels();
  return ContentHash()
      .add(std::string_view(reinterpret_cast<const char*>(pixels.data()), pixels.size() * sizeof(float)))
      .hex();
}

// What a case's reference is ray-cast from, and how.
scene::Scene referenceScene(const SuiteCase& c) {
  return scene::sceneForFrame(c.scene->scene, 0, 0, c.realtime.lighting);
}
reference::ReferenceOptions referenceOptions(const SuiteCase& c) {
  reference::ReferenceOptions options;
  options.surface = c.against;
  options.width = c.realtime.width, options.height = c.realtime.height;
  options.segments = c.againstSame ? c.realtime.tessellation : 0;
  return options;
}

// Gives the heap's free memory back to the system when the process has grown by 32 MiB since the
// last time, or `always` (the run's renders are done). glibc keeps what a reference render freed
// (Embree's BVH of a mesh scene, the tessellations) and, as the heap fragments, grows with the
// references rendered: a cold 5,040-case suite peaked at 1.37 GB against 0.19 GB with its
// references cached. A trim costs tens of milliseconds (after every render it doubled the run's
// time); reading the resident size costs microseconds (docs/performance.md, "Suites at scale").
void returnFreedMemory(bool always = false) {
#ifdef __GLIBC__
  static std::mutex mutex;
  static std::size_t after = 0;  // resident bytes after the last trim
  const auto resident = [] {
    std::size_t pages = 0, pagesResident = 0;
    if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
      if (std::fscanf(f, "%zu %zu", &pages, &pagesResident) != 2) pagesResident = 0;
      std::fclose(f);
    }
    return pagesResident * std::size_t(sysconf(_SC_PAGESIZE));
  };
  const std::lock_guard lock(mutex);
  if (const std::size_t now = resident(); always || after == 0 || now > after + (std::size_t(32) << 20)) {
    if (after || always) malloc_trim(0);
    after = resident();
  }
#endif
}

struct Reference {
  compare::ComparedImage image;  // linear, labelled with the reference's name
  ReferenceRecord info;
};

// The references of one run: each rendered or read from the cache once, kept while a case of
// this run still needs it, then dropped. What is kept is bounded (RunOptions::maxReferenceBytes):
// beyond the bound, the least recently used reference that no case is using is dropped and read
// back from the cache when a later case needs it. Safe to call from the --jobs workers: one
// reference is made once, by whichever case asks first, while the others that need it wait.
class References {
 public:
  References(fs::path cache, fs::path output, std::size_t maxBytes)
      : cache_(std::move(cache)), output_(std::move(output)), maxBytes_(maxBytes) {}

  void expect(const std::string& key) { ++slots_[key].uses; }

  // The reference and the case's record of it (source "run" after the first, "cache" when it
  // was read back after the bound dropped it).
  std::pair<std::shared_ptr<const Reference>, ReferenceRecord> get(const SuiteCase& c, const std::string& key) {
    Slot* slot = nullptr;
    {
      const std::lock_guard lock(mutex_);
      slot = &slots_[key];
    }
    std::unique_lock making(slot->making);
    if (slot->reference) {
      ReferenceRecord info = slot->reference->info;
      info.source = ReferenceSource::Run;
      info.cacheDiscarded.reset();
      const std::lock_guard lock(mutex_);
      slot->lastUse = ++clock_;
      return {slot->reference, info};
    }
    std::shared_ptr<const Reference> made = make(c, key, slot->published);
    const std::lock_guard lock(mutex_);
    slot->published = true;
    slot->reference = made;
    slot->lastUse = ++clock_;
    held_ += bytes(*made);
    trim();  // never this slot, whose `making` is held: `made` is a second owner
    return {made, made->info};
  }

  // A case is done with `key`: the image is dropped after its last use.
  void release(const std::string& key) {
    Slot* slot = nullptr;
    {
      const std::lock_guard lock(mutex_);
      slot = &slots_[key];
    }
    {
      const std::lock_guard making(slot->making);
      const std::lock_guard lock(mutex_);
      if (--slot->uses == 0) drop(*slot);
    }
    const std::lock_guard lock(mutex_);
    trim();
  }

 private:
  struct Slot {
    int uses = 0;
    std::mutex making;  // held while the reference is made or read back, and to change `reference`
    std::shared_ptr<const Reference> reference;
    std::uint64_t lastUse = 0;
    bool published = false;  // its files are in OUTPUT/references
  };

  static std::size_t bytes(const Reference& r) {
    return std::size_t(r.image.image.width()) * std::size_t(r.image.image.height()) *
           std::size_t(r.image.image.channelCount()) * sizeof(float);
  }

  // Under mutex_, with the slot's `making` held.
  void drop(Slot& slot) {
    if (slot.reference) held_ -= bytes(*slot.reference);
    slot.reference.reset();
  }

  // Under mutex_, holding no slot's `making` that trim could pick: the least recently used
  // references no case holds now, dropped until what is kept fits the bound (those in use stay:
  // at most one per worker).
  void trim() {
    while (held_ > maxBytes_) {
      Slot* oldest = nullptr;
      for (auto& [key, slot] : slots_)
        if (slot.reference && slot.reference.use_count() == 1 && (!oldest || slot.lastUse < oldest->lastUse))
          oldest = &slot;
      if (!oldest) return;
      std::unique_lock making(oldest->making, std::try_to_lock);
      if (!making) return;  // being read or made right now: the next trim sees it
      drop(*oldest);
    }
  }

  // `published`: its files are in the output already (it was read back after being dropped).
  std::shared_ptr<const Reference> make(const SuiteCase& c, const std::string& key, bool published) const {
    auto ref = std::make_shared<Reference>();
    const std::string name = referenceName(c);
    ref->image.label = name;
    const fs::path cached = cache_ / (key + ".exr");
    ReferenceSource source = ReferenceSource::Cache;
    std::string discarded;
    // Looked for once: another run may rename its entry into place at any moment, and a second
    // look that found it after a first that did not would take an image never read.
    const bool found = fs::exists(cached);
    if (found) {
      // An entry that cannot be read, or was written for another key (a copied or truncated
      // file), is not trusted: it is rendered again and the record says why.
      try {
        ref->image.image = scene::readImage(cached).image;
        const auto stored = ref->image.image.metadata.find("valo:key");
        if (stored == ref->image.image.metadata.end() || stored->second != key)
          discarded = fmt::format("stored key {} differs",
                                  stored == ref->image.image.metadata.end() ? "(none)" : stored->second);
      } catch (const std::exception& e) {
        discarded = e.what();
      }
    }
    if (found && discarded.empty()) {
      touchCacheEntry(cached);  // its last use, for valo cache prune
    } else {
      source = ReferenceSource::Rendered;
      reference::ReferenceResult r = reference::renderReference(referenceScene(c), referenceOptions(c));
      ref->image.image = std::move(r.image);
      returnFreedMemory();
      ref->image.image.metadata["valo:frame_ms"] = fmt::format("{}", r.stats.frameMs);
      ref->image.image.metadata["valo:key"] = key;
      scene::writeExr(ref->image.image, cached);
    }
    const auto meta = [&](const char* k) {
      auto m = ref->image.image.metadata.find(k);
      return m == ref->image.image.metadata.end() ? std::string() : m->second;
    };
    const std::string exr = "references/" + name + ".exr", png = "references/" + name + ".png";
    // The cache's file is the output's: copied, not encoded again.
    if (!published) {
      scene::writeAtomically(output_ / exr, [&](const fs::path& tmp) {
        fs::copy_file(cached, tmp, fs::copy_options::overwrite_existing);
      });
      scene::writePng(ref->image.image, output_ / png);
    }
    ref->info = {key,
                 name,
                 source,
                 reference::surfaceName(c.against),
                 std::strtod(meta("valo:frame_ms").c_str(), nullptr),
                 std::strtoull(meta("valo:leaks").c_str(), nullptr, 10),
                 exr,
                 png,
                 std::nullopt};
    if (!discarded.empty()) ref->info.cacheDiscarded = discarded;
    return ref;
  }

  fs::path cache_, output_;
  std::size_t maxBytes_;
  std::mutex mutex_;                   // guards slots_, held_, clock_ and each slot's lastUse and uses
  std::map<std::string, Slot> slots_;  // std::map: a slot's address is stable
  std::size_t held_ = 0;               // bytes of the references kept
  std::uint64_t clock_ = 0;
};

struct RealtimeFrame {
  std::string id;
  compare::ComparedImage image;
  RealtimeRecord info;
  std::optional<ExternalRun> external;
  std::string failure;  // why it could not be rendered ("" when it was): every case of the frame is an error
  std::vector<compare::ComparedImage> samples;  // a stochastic renderer's other frames (bias(α) terms)
};

// An external renderer's frame: its run's wall time is the frame time (the mean of its samples');
// its file is kept as it was written (realtime/ID.exr or .png), beside a PNG for the report.
RealtimeFrame renderWithExternal(const SuiteCase& c, const fs::path& output, const RunOptions& options) {
  RealtimeFrame f{c.realtimeId, {}, {}, {}, "", {}};
  try {
    ExternalFrame e = renderExternal(c, output / "external" / f.id, options.maxPixels, options.explain);
    const std::string ext = c.realtime.external->output;
    const std::string file = "realtime/" + f.id + "." + ext, png = "realtime/" + f.id + ".png";
    scene::writeAtomically(
        output / file, [&](const fs::path& tmp) { fs::copy_file(e.file, tmp, fs::copy_options::overwrite_existing); });
    if (ext != "png") scene::writePng(e.image.image, output / png);
    const double ms = e.run.seconds * 1e3 / e.run.samples;
    f.info = {f.id,
              ms,
              {{"process", ms}},
              e.run.samples,
              e.triangles,
              e.triangles,
              file,
              png,
              "external " + c.realtime.backend,
              pixelDigest(e.image.image)};
    f.image = std::move(e.image);
    f.samples = std::move(e.samples);
    f.external = std::move(e.run);
  } catch (const ExternalFailure& e) {
    f.failure = e.what();
    f.external = e.run();
  }
  return f;
}

RealtimeFrame renderRealtime(const SuiteCase& c, int frames, const fs::path& output, const RunOptions& runOptions) {
  if (c.realtime.external) return renderWithExternal(c, output, runOptions);
  const RealtimeConfig& r = c.realtime;
  realtime::RasterOptions options;
  options.shading = r.technique;
  options.lighting = r.lighting;
  options.interpolation = r.interpolation;
  options.segments = r.tessellation;
  options.width = r.width, options.height = r.height;
  if (r.shaderLighting) {
    options.shaderLighting = r.shaderLighting->text;
    options.shaderLightingName = r.shaderLighting->file.filename().string();
  }
  const app::FrameRenderer frame = app::makeRenderer(c.scene->scene, options, r.backend);
  app::StageTimes times;
  realtime::RasterResult result;
  for (int i = 0; i < frames; ++i) {
    result = frame(std::move(result.image));
    times.add(result.stats);
  }
  RealtimeFrame f{c.realtimeId, {std::move(result.image), compare::Encoding::Linear, c.realtimeId}, {}, {}, "", {}};
  const std::string exr = "realtime/" + f.id + ".exr", png = "realtime/" + f.id + ".png";
  scene::writeExr(f.image.image, output / exr);
  scene::writePng(f.image.image, output / png);
  f.info = {
      f.id, times.median("frame"), times.medians(),           frames, result.stats.triangles, result.stats.drawn, exr,
      png,  result.stats.device,   pixelDigest(f.image.image)};
  return f;
}

// The test image with the reference's coverage channel, for a renderer whose image has none
// (the report says so: ExternalRun::coverageFromReference).
compare::ComparedImage withCoverageOf(const compare::ComparedImage& test, const scene::Image& reference) {
  compare::ComparedImage out{{}, test.encoding, test.label};
  std::vector<std::string> channels = test.image.channels();
  channels.push_back("A");
  out.image = scene::Image(test.image.width(), test.image.height(), channels);
  const int a = reference.channel("A"), n = test.image.channelCount();
  for (int y = 0; y < test.image.height(); ++y)
    for (int x = 0; x < test.image.width(); ++x) {
      for (int k = 0; k < n; ++k) out.image.at(x, y, k) = test.image.at(x, y, k);
      out.image.at(x, y, n) = a < 0 ? 1.0f : reference.at(x, y, a);
    }
  return out;
}

// The silhouette pixels whose centres lie within the rasterizer's precision (c.subpixelBits) of
// the reference's coverage edge, found by probing the reference's geometry around them
// (reference/coverage_ambiguity.hpp): 1 for each, or empty where there is no silhouette.
std::vector<std::uint8_t> ambiguousSilhouette(const SuiteCase& c, const compare::ImagePair& pair) {
  std::vector<std::uint8_t> silhouette(pair.pixels());
  for (std::size_t p = 0; p < pair.pixels(); ++p) silhouette[p] = pair.masks()[p] == compare::Mask::Silhouette;
  if (std::find(silhouette.begin(), silhouette.end(), 1) == silhouette.end()) return {};  // no BVH to build
  const reference::Reference geometry(referenceScene(c), referenceOptions(c));
  return reference::ambiguousCoverage(geometry, pair.width(), pair.height(), silhouette,
                                      std::ldexp(1.0, -c.subpixelBits));
}

// The pixels left out, as CaseOutputs::ignored draws them: purple in an ignore region, orange
// where coverage is ambiguous.
scene::Image ignoredOverlay(int width, int height, const std::vector<std::uint8_t>& user,
                            const std::vector<std::uint8_t>& ambiguous) {
  scene::Image out(width, height, {"R", "G", "B"});
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::size_t p = std::size_t(y) * std::size_t(width) + std::size_t(x);
      const bool inRegion = !user.empty() && user[p], isAmbiguous = !ambiguous.empty() && ambiguous[p];
      if (!inRegion && !isAmbiguous) continue;
      const std::array<float, 3> colour = inRegion ? std::array{130.f, 80.f, 223.f} : std::array{255.f, 140.f, 0.f};
      for (int k = 0; k < 3; ++k) out.at(x, y, k) = colour[std::size_t(k)] / 255;
    }
  return out;
}

// Compares and gates one case, writes its maps and metrics, and fills in the comparison.
// `regress` adds what the --regress terms read (an over(T) threshold, a local(N) window ...);
// the scene's ignore regions in force `today` are left out of every metric.
void runCase(const SuiteCase& c, const Reference& ref, const RealtimeFrame& rt, const std::vector<RegressTerm>& regress,
             const std::string& today, const fs::path& output, CaseResult& entry) {
  const std::vector<compare::GateTerm> terms =
      c.gate.empty() ? std::vector<compare::GateTerm>{} : compare::parseGate(c.gate);
  compare::CompareOptions options;
  compare::requestFor(terms, options);
  for (const RegressTerm& t : regress) compare::requestFor({t.metric}, options);
  const compare::ComparedImage& a = ref.image;
  const bool borrowCoverage = rt.external && rt.image.image.channel("A") < 0;
  std::optional<compare::ComparedImage> covered;
  if (borrowCoverage) covered = withCoverageOf(rt.image, ref.image.image);
  const compare::ComparedImage& b = covered ? *covered : rt.image;
  if (entry.external) entry.external->coverageFromReference = borrowCoverage;
  compare::ImagePair pair(a, b);
  const std::vector<std::uint8_t> inRegions = ignoredPixels(c.scene->ignore, pair.width(), pair.height(), today);
  if (!inRegions.empty()) pair.ignore(inRegions);
  const std::size_t userIgnored = pair.ignoredPixels();
  const std::vector<std::uint8_t> ambiguous =
      c.subpixelBits ? ambiguousSilhouette(c, pair) : std::vector<std::uint8_t>{};
  if (!ambiguous.empty()) pair.ignore(ambiguous);
  compare::Comparison comparison = compare::compareImages(pair, options);
  if (!options.biasAlphas.empty()) {
    // The renderer's frames against the reference (suite_file.cpp checked it draws several),
    // leaving out what every metric leaves out.
    std::vector<std::uint8_t> leftOut(pair.pixels(), 0);
    for (std::size_t p = 0; p < pair.pixels(); ++p) leftOut[p] = pair.masks()[p] == compare::Mask::Ignored;
    std::vector<compare::ComparedImage> frames = {b};
    frames.insert(frames.end(), rt.samples.begin(), rt.samples.end());
    for (double alpha : options.biasAlphas)
      comparison.metrics[int(compare::Mask::All)].bias.push_back(compare::biasTest(a, frames, alpha, leftOut));
  }
  std::vector<compare::GateResult> gates = compare::evaluateGate(terms, comparison.metrics);
  for (compare::GateResult& g : expiredIgnores(c.scene->ignore, today)) gates.push_back(std::move(g));

  const std::string stem = "cases/" + c.id;
  CaseOutputs files{stem + ".heatmap.png", stem + ".signed.png", stem + ".strip.png", stem + ".json", ""};
  if (pair.ignoredPixels()) {
    files.ignored = stem + ".ignored.png";
    scene::writePng(ignoredOverlay(pair.width(), pair.height(), inRegions, ambiguous), output / files.ignored,
                    scene::PngValues::Display);
  }
  const compare::HeatmapOptions heat;
  const scene::Image map = compare::heatmap(pair, heat);
  scene::writePng(map, output / files.heatmap, scene::PngValues::Display);
  scene::writePng(compare::signedMap(pair, heat), output / files.signedMap, scene::PngValues::Display);
  scene::writePng(compare::strip(pair, map, "|error| (magma)"), output / files.strip, scene::PngValues::Display);
  scene::writeTextAtomically(output / files.metrics, compare::toJson(comparison, a, b, pair, gates).dump(2) + "\n");

  entry.files = files;
  entry.coverage = compare::coverageNote(pair);
  if (userIgnored) entry.coverage += fmt::format("; {} pixels ignored (the scene's ignore regions)", userIgnored);
  if (c.subpixelBits)
    entry.coverage += fmt::format("; {} silhouette pixels within 2^-{} px of the reference's coverage edge left out",
                                  pair.ignoredPixels() - userIgnored, c.subpixelBits);
  if (borrowCoverage) entry.coverage += "; the renderer's image has no A channel: the reference's coverage was used";
  entry.metrics = std::make_shared<const compare::Metrics>(comparison.metrics);
  if (comparison.flip) entry.flip = *comparison.flip;
  entry.histogram = compare::errorHistogram(pair, compare::Mask::Interior);
  entry.gates = gates;
}

CaseResult caseHeader(const SuiteCase& c, const std::string& key) {
  const RealtimeConfig& r = c.realtime;
  CaseResult e;
  e.index = c.index;
  e.id = c.id;
  e.key = key;
  e.scene = c.scene->name;
  e.sceneFile = c.scene->file.string();
  e.technique = realtime::shadingName(r.technique);
  e.lighting = scene::lightingModelName(r.lighting);
  e.backend = r.backend;
  e.interpolation = realtime::interpolationName(r.interpolation);
  e.tessellation = r.tessellation;
  e.width = r.width, e.height = r.height;
  e.against = c.againstSame ? "same" : "exact";
  e.surface = reference::surfaceName(c.against);
  e.gate = c.gate;
  return e;
}

// A case judged against a baseline store: its regressions against the first of its approved
// records they all pass against (else the first), and a failure where its frame is one the
// store rejected.
// Returns the store's file it was judged against ("" when new).
std::string judgeAgainstStore(BaselineStore& store, const std::vector<RegressTerm>& regress,
                              const std::string& platform, CaseResult& entry) {
  const BaselineStore::Found found = store.find(entry.id, platform, entry.realtime->driver);
  entry.regressions = checkRegressions(regress, *entry.metrics, nullptr);
  entry.baselineStatus = "new";
  entry.baselines.clear();
  bool passed = false;
  for (const CaseResult& positive : found.positives) {
    CaseResult::BaselineRecord& b = entry.baselines.emplace_back();
    b.file = found.file.string();
    b.driver = positive.realtime ? positive.realtime->driver : "";
    b.samePixels = positive.realtime && positive.realtime->pixels == entry.realtime->pixels;
    b.regressions = checkRegressions(regress, *entry.metrics, &positive);
    b.pass = std::all_of(b.regressions.begin(), b.regressions.end(), [](const RegressionResult& r) { return r.pass; });
    if (entry.baselines.size() == 1 || (b.pass && !passed)) {
      entry.regressions = b.regressions;
      entry.baselineStatus = nameOf(kCaseStatusNames, positive.status);
    }
    passed = passed || b.pass;
  }
  if (const auto bad = store.rejected(entry.id, platform, entry.realtime->driver, entry.realtime->pixels)) {
    RegressionResult r;
    r.term = "rejected";
    r.reason = fmt::format("the frame has the pixels of a result rejected on {} (\"{}\")", bad->date, bad->note);
    entry.regressions->push_back(std::move(r));
  }
  return found.file.string();
}

// A case's status from its gates and regressions ("error" is set where it is thrown).
void settle(CaseResult& entry) {
  entry.failures.clear();
  entry.warnings.clear();
  for (const compare::GateResult& g : entry.gates) {
    const std::string what =
        fmt::format("{} (value {}{})", g.term, g.value ? fmt::format("{:.6g}", *g.value) : "missing",
                    g.outcome == compare::GateOutcome::UnexpectedPass ? ", an unexpected pass: tighten the range" : "");
    if (!g.pass) entry.failures.push_back(what);
    if (g.warning()) entry.warnings.push_back(what);
  }
  if (entry.regressions)
    for (const RegressionResult& r : *entry.regressions)
      if (!r.pass) entry.failures.push_back(fmt::format("regression {}: {}", r.term, r.reason));
  entry.status = entry.failures.empty() ? CaseStatus::Pass : CaseStatus::Fail;
}

// What the progress line adds after a case's id.
std::string progressNote(const CaseResult& entry) {
  if (entry.incremental) return " (unchanged)";
  if (entry.reference && entry.reference->cacheDiscarded)
    return " (cache entry discarded: " + *entry.reference->cacheDiscarded + ")";
  return "";
}

std::map<std::string, CaseResult> casesById(const SuiteResults& results) {
  std::map<std::string, CaseResult> byId;
  for (const CaseResult& c : results.cases) byId[c.id] = c;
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

SuiteResults runSuite(const Suite& suite, const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path& out = options.output;
  const std::string today = options.today.empty() ? todayUtc() : options.today;
  const std::string platform = platformName();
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
      if (const std::size_t strip = compare::stripPixels(c.realtime.width, c.realtime.height);
          strip > options.maxPixels)
        throw scene::InputError(
            fmt::format("{}: case {}: its strip image would be {} pixels, more than --max-pixels {}",
                        suite.file.string(), c.id, strip, options.maxPixels));
      app::checkTriangles(c.scene->scene, c.realtime.tessellation, true, options.maxTriangles,
                          fmt::format("{}: case {}", suite.file.string(), c.id));
      cases.push_back(&c);
    }

  std::map<std::string, CaseResult> previous, baseline;
  if (options.incremental && fs::exists(out / "results.json")) previous = casesById(readResults(out / "results.json"));
  std::optional<BaselineInfo> baselineInfo;
  std::optional<BaselineStore> store;
  if (!options.baselineFile.empty() && fs::is_directory(options.baselineFile)) {
    store.emplace(options.baselineFile);
    baselineInfo = BaselineInfo{options.baselineFile.string(), suite.name, {}};
    for (const RegressTerm& t : options.regress) baselineInfo->regress.push_back(t.text);
  } else if (!options.baselineFile.empty()) {
    const SuiteResults b = readResults(options.baselineFile);
    baseline = casesById(b);
    // A baseline of another suite would judge every case "new" and so pass it: only on request.
    const std::string& theirs = b.suite.name;
    const bool shared =
        std::any_of(cases.begin(), cases.end(), [&](const SuiteCase* c) { return baseline.count(c->id) > 0; });
    if (!options.allowNew && (theirs != suite.name || (!cases.empty() && !shared)))
      throw scene::InputError(
          fmt::format("--baseline {}: {} (pass --allow-new to judge every case as new)", options.baselineFile.string(),
                      theirs != suite.name ? fmt::format("results of suite '{}', not '{}'", theirs, suite.name)
                                           : "has none of this run's cases"));
    baselineInfo = BaselineInfo{options.baselineFile.string(), theirs, {}};
    for (const RegressTerm& t : options.regress) baselineInfo->regress.push_back(t.text);
  }

  // What each case needs: its key, and whether an earlier result can stand for it.
  References references(cache, out, options.maxReferenceBytes);
  std::vector<std::string> keys, refKeys;
  std::vector<const CaseResult*> reuse;
  FileDigests before(out);
  // Every case's key, this shard's or not: results.json records their digest for valo merge.
  std::vector<std::string> allKeys;
  for (const SuiteCase& c : suite.cases) allKeys.push_back(caseKey(suite, c, today));
  for (const SuiteCase* c : cases) {
    keys.push_back(allKeys[c->index]);
    refKeys.push_back(referenceKey(*c));
    const auto p = previous.find(c->id);
    // An external renderer's case always runs again: valo cannot know what its program depends on.
    const bool reusable = !c->realtime.external && p != previous.end() && p->second.key == keys.back() &&
                          p->second.status != CaseStatus::Error && !before.mismatch(p->second);
    reuse.push_back(reusable ? &p->second : nullptr);
    if (!reusable) references.expect(refKeys.back());
  }

  std::vector<std::optional<CaseResult>> finished(cases.size());  // by position in `cases`
  std::mutex glMutex;
  // The results of the cases done so far. The digests are of what this run wrote, read after
  // its last write for the final results (cases share realtime frames and references), and as
  // the files stand for a checkpoint; a kept case's other files are as its record says.
  const auto assemble = [&](const std::vector<std::size_t>& done, FileDigests& digests, bool complete) {
    std::vector<CaseResult> entries;
    std::set<std::string> written;
    for (std::size_t i : done)
      if (!reuse[i])
        for (const std::string& f : caseFiles(*finished[i])) written.insert(f);
    entries.reserve(done.size());
    for (std::size_t i : done) {
      // The final results take the records (a large suite's would not fit twice); a checkpoint copies.
      CaseResult entry = complete ? std::move(*finished[i]) : *finished[i];
      if (entry.status != CaseStatus::Error) {
        if (!reuse[i]) entry.digests.clear();
        for (const std::string& f : caseFiles(entry))
          if (!reuse[i] || written.count(f)) entry.digests[f] = digests.of(f);
      }
      entries.push_back(std::move(entry));
    }
    // What every shard of this suite must agree on to be merged: the content of each scene and
    // the key of every case, this shard's or not (a shard run after a scene file changed differs).
    SuiteResults r;
    r.suite = {suite.name, suite.file.string(), suite.contentHash, suite.cases.size(), suite.frames, {},
               "",         suite.mismatches};
    for (const auto& s : suite.scenes) r.suite.scenes[s->name] = s->contentHash;
    ContentHash caseKeys;
    for (const std::string& key : allKeys) caseKeys.add(key);
    r.suite.caseKeys = caseKeys.hex();
    r.valo = {VALO_VERSION, kCode, kReferenceCode, platformName()};
    r.shards = {{options.shard, options.shards}};
    r.cache = cache.string();
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.baseline = baselineInfo;
    r.complete = complete;
    r.cases = std::move(entries);
    if (complete) {
      // The mismatch tests whose two frames this run rendered (a shard's others are judged by valo merge).
      std::set<std::string> frames;
      for (const SuiteCase* c : cases) frames.insert(c->realtimeId);
      r.mismatches = checkMismatches(suite.mismatches, out, frames);
    }
    r.summary = summarize(r.cases, r.mismatches);
    return r;
  };
  // Checkpoints: results.json of the cases done so far, at most every second and taking at most
  // a fortieth of the run, so that a run's time stays linear in its cases (each file is hashed
  // once, as it stands when first named).
  FileDigests sofar(out);
  auto nextCheckpoint = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  SuiteProgress progress{0, cases.size(), 0, 0, 0, ""};

  // One case: its realtime frame (shared with the other cases of the frame, rendered by the first),
  // its reference, the comparison, the gates and the regressions.
  const auto runOne = [&](std::size_t i, std::optional<RealtimeFrame>& frame) {
    const SuiteCase& c = *cases[i];
    const auto caseStart = std::chrono::steady_clock::now();
    CaseResult entry;
    if (reuse[i]) {
      entry = *reuse[i];
      entry.incremental = true;
    } else {
      entry = caseHeader(c, keys[i]);
      try {
        if (!frame || frame->id != c.realtimeId) {
          frame.reset();
          try {
            // The GL and Vulkan backends draw one frame at a time, whatever --jobs says: one GL
            // context, and drivers (llvmpipe, lavapipe) that use every core themselves.
            std::unique_lock gl(glMutex, std::defer_lock);
            if (app::runsGlsl(c.realtime.backend)) gl.lock();
            frame = renderRealtime(c, suite.frames, out, options);
          } catch (const std::exception& e) {  // e.g. no OpenGL: every case of the frame says why
            frame = RealtimeFrame{c.realtimeId, {}, {}, {}, e.what(), {}};
          }
        }
        entry.external = frame->external;
        if (!frame->failure.empty()) throw std::runtime_error(frame->failure);
        const auto [ref, refInfo] = references.get(c, refKeys[i]);
        entry.reference = refInfo;
        entry.realtime = frame->info;
        runCase(c, *ref, *frame, options.regress, today, out, entry);
        references.release(refKeys[i]);
        entry.status = CaseStatus::Pass;  // settled below
      } catch (const std::exception& e) {
        entry.status = CaseStatus::Error;
        entry.error = e.what();
      }
      entry.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - caseStart).count();
    }
    entry.regressions.reset();
    entry.baselineStatus.clear();
    entry.baselines.clear();
    if (store && entry.metrics && entry.realtime) {
      const std::string file = judgeAgainstStore(*store, options.regress, platform, entry);
      if (options.explain)
        options.explain(fmt::format("baseline {}: {} (platform {}, driver \"{}\")", c.id,
                                    file.empty() ? "new to the store" : file, platform, entry.realtime->driver));
    } else if (baselineInfo && entry.metrics) {
      const auto b = baseline.find(c.id);
      entry.regressions = checkRegressions(options.regress, *entry.metrics, b == baseline.end() ? nullptr : &b->second);
      entry.baselineStatus = b == baseline.end() ? "new" : nameOf(kCaseStatusNames, b->second.status);
    }
    if (entry.status != CaseStatus::Error) settle(entry);
    return entry;
  };

  // Cases are done in groups that share a realtime frame (consecutive in the matrix), by
  // --jobs workers; their results are recorded, reported and checkpointed in the order they end.
  std::vector<std::pair<std::size_t, std::size_t>> groups;  // [begin, end) in `cases`
  for (std::size_t i = 0; i < cases.size(); ++i)
    if (groups.empty() || cases[i]->realtimeId != cases[i - 1]->realtimeId)
      groups.emplace_back(i, i + 1);
    else
      groups.back().second = i + 1;
  std::vector<std::size_t> order;  // indices into `cases`, in the order they finished
  std::mutex recording;
  const auto record = [&](std::size_t i, CaseResult entry) {
    // A kept case was settled by the same expectations: they are in its key.
    if (!entry.incremental) applyExpectations(suite.expectations, platform, today, entry);
    const std::lock_guard lock(recording);
    ++progress.done;
    progress.failed += entry.status == CaseStatus::Fail;
    progress.errors += entry.status == CaseStatus::Error;
    progress.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress.line =
        fmt::format("[{:>{}}/{}] {:<5} {}{}", progress.done, std::to_string(cases.size()).size(), cases.size(),
                    nameOf(kCaseStatusNames, entry.status), cases[i]->id, progressNote(entry));
    finished[i] = std::move(entry);
    order.push_back(i);
    if (options.progress) options.progress(progress);
    if (options.checkpoint && progress.done < cases.size() && std::chrono::steady_clock::now() >= nextCheckpoint) {
      const auto writing = std::chrono::steady_clock::now();
      std::vector<std::size_t> done = order;
      std::sort(done.begin(), done.end());
      options.checkpoint(assemble(done, sofar, false));
      const auto now = std::chrono::steady_clock::now();
      nextCheckpoint =
          now + std::max<std::chrono::steady_clock::duration>(std::chrono::seconds(1), 40 * (now - writing));
    }
  };
  // A group run until each of its cases passes or --retries is spent. Every attempt renders the
  // frame again and judges every case of the group on it, so that a case's files and metrics
  // are always of one frame: the last attempt's. A case that passed in one attempt and failed or
  // could not run in another is flaky; one that never passed keeps its last status. A crash or
  // a timeout is never a pass.
  const auto runRetried = [&](std::size_t first, std::size_t last, std::optional<RealtimeFrame>& frame) {
    std::vector<CaseResult> entries;
    std::vector<std::vector<CaseResult::Attempt>> attempts(last - first);
    for (int attempt = 0;; ++attempt) {
      entries.clear();
      for (std::size_t i = first; i < last; ++i) entries.push_back(runOne(i, frame));
      bool again = false;
      for (std::size_t k = 0; k < entries.size(); ++k) {
        if (entries[k].incremental) continue;
        attempts[k].push_back({entries[k].status, entries[k].failures, entries[k].error});
        again = again || entries[k].status != CaseStatus::Pass;
      }
      if (!again || attempt == options.retries) break;
      frame.reset();
      for (std::size_t i = first; i < last; ++i)
        if (!reuse[i]) references.expect(refKeys[i]);  // each attempt releases them once more
    }
    for (std::size_t k = 0; k < entries.size(); ++k) {
      CaseResult& entry = entries[k];
      const std::vector<CaseResult::Attempt>& runs = attempts[k];
      if (runs.size() < 2) continue;
      const auto passed = [](const CaseResult::Attempt& a) { return a.status == CaseStatus::Pass; };
      const auto bad = std::find_if_not(runs.begin(), runs.end(), passed);
      if (std::any_of(runs.begin(), runs.end(), passed) && bad != runs.end()) {
        std::vector<std::string> statuses;
        for (const CaseResult::Attempt& a : runs) statuses.emplace_back(nameOf(kCaseStatusNames, a.status));
        entry.status = CaseStatus::Flaky;
        entry.warnings.push_back(fmt::format(
            "flaky: {} in {} attempts; attempt {}: {}", fmt::join(statuses, ", "), runs.size(), bad - runs.begin() + 1,
            bad->status == CaseStatus::Error ? bad->error : fmt::format("{}", fmt::join(bad->failures, "; "))));
      }
      entry.attempts = std::move(attempts[k]);
    }
    return entries;
  };
  std::atomic<std::size_t> nextGroup{0};
  std::exception_ptr failure;  // what no case could catch (a full disk): the run stops with it
  const auto work = [&] {
    try {
      std::optional<RealtimeFrame> frame;
      for (std::size_t g; (g = nextGroup++) < groups.size();) {
        const auto [first, last] = groups[g];
        if (options.retries == 0) {
          for (std::size_t i = first; i < last; ++i) record(i, runOne(i, frame));
        } else {
          std::vector<CaseResult> entries = runRetried(first, last, frame);
          for (std::size_t i = first; i < last; ++i) record(i, std::move(entries[i - first]));
        }
        frame.reset();
      }
    } catch (...) {
      const std::lock_guard lock(recording);
      if (!failure) failure = std::current_exception();
      nextGroup = groups.size();
    }
  };
  std::vector<std::thread> workers;
  for (int w = 1; w < std::min<int>(options.jobs, int(groups.size())); ++w) workers.emplace_back(work);
  work();
  for (std::thread& t : workers) t.join();
  if (failure) std::rethrow_exception(failure);

  std::vector<std::size_t> all(cases.size());
  std::iota(all.begin(), all.end(), std::size_t(0));
  sofar = FileDigests(out);  // the checkpoints' digests: done with
  FileDigests after(out);
  returnFreedMemory(true);  // before the outputs of the run are written
  return assemble(all, after, true);
}

}  // namespace valo::suite
