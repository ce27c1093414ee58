#include "compare/error_stats.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "compare/vec8.hpp"
#include "scene/check.hpp"
#include "scene/isa.hpp"

namespace valo::compare {
namespace {

constexpr int kBins = 1 << 15;  // percentiles: a histogram of the top 16 bits of |Δ| (the sign bit is
                                // clear: 15 bits), then an exact selection among the values of the
                                // bin that holds the rank
constexpr int kSubMasks = 3;    // Interior, Silhouette, Background; All is their union
constexpr double kRelEpsilon = 0.01;

struct Sums {
  std::size_t values = 0, nonfinite = 0, zeros = 0, nonfinitePixels = 0;
  double abs = 0, sq = 0, rel = 0, smape = 0;
  float peak = 0;
  float low = std::numeric_limits<float>::infinity();  // the smallest finite |Δ| above 0
  float max = -1;
  std::size_t maxIndex = 0;
  int maxChannel = 0;
  float maxRef = 0, maxTest = 0;
  std::vector<std::size_t> over;

  // Keeps the first maximum in row-major order, as a sequential scan would.
  void offerMax(float d, std::size_t index, int channel, float ref, float test) {
    if (d > max || (d == max && (index < maxIndex || (index == maxIndex && channel < maxChannel)))) {
      max = d, maxIndex = index, maxChannel = channel, maxRef = ref, maxTest = test;
    }
  }
  void add(const Sums& o) {
    values += o.values, nonfinite += o.nonfinite, zeros += o.zeros, nonfinitePixels += o.nonfinitePixels;
    abs += o.abs, sq += o.sq, rel += o.rel, smape += o.smape;
    peak = std::max(peak, o.peak);
    low = std::min(low, o.low);
    if (o.max >= 0) offerMax(o.max, o.maxIndex, o.maxChannel, o.maxRef, o.maxTest);
    over.resize(std::max(over.size(), o.over.size()));
    for (std::size_t t = 0; t < o.over.size(); ++t) over[t] += o.over[t];
  }
};

using BlockSums = std::array<std::array<Sums, kStatChannels>, kSubMasks>;
constexpr int kBlockRows = 16;  // sums are kept per block of rows and added in block order: the
                                // results do not depend on how the threads split the image

// Each population's bins start 1088 bytes further into a 4 KiB page than the last: a pixel's
// channels count into nearby bins, and at the same page offset a load would wait on the other
// channels' stores (the processor first compares only an address's low 12 bits: "4K aliasing").
constexpr std::size_t kBinStride = kBins + 272;
constexpr std::size_t kHistogramSize = std::size_t(kSubMasks) * kChannels * kBinStride;  // 1.5 MiB of counts

// In huge pages: 1.5 MiB of fresh small pages per thread cost more in page faults than the counting.
struct Histogram {
  Histogram() { std::fill(counts.data(), counts.data() + kHistogramSize, 0u); }
  scene::BigArray<std::uint32_t> counts{kHistogramSize};
  std::uint32_t* bins(int mask, int channel) {
    return counts.data() + (std::size_t(mask) * kChannels + channel) * kBinStride;
  }
  const std::uint32_t* bins(int mask, int channel) const {
    return counts.data() + (std::size_t(mask) * kChannels + channel) * kBinStride;
  }
};

// Eight values at a time (compare/vec8.hpp): the sums are kept per lane (in double) and added in
// a fixed order, so results do not depend on the compiler's vectorization.
I8 finite8(F8 v) { return (std::bit_cast<I8>(v) & 0x7f800000) != 0x7f800000; }  // −1 where v is finite
F8 abs8(F8 v) { return std::bit_cast<F8>(std::bit_cast<I8>(v) & 0x7fffffff); }
template <class V>
double sumLanes(V v) {
  double s = 0;
  for (int i = 0; i < 8; ++i) s += double(v[i]);
  return s;
}

// The first j of a run whose |Δ| is `value` and whose values are finite (non-finite ones are
// stored as |Δ| = 0), eight at a time; -1 when there is none (a run of non-finite values).
int firstFiniteAt(float value, const float* delta, const float* ref, const float* test, int n) {
  const auto holds = [&](int j) { return delta[j] == value && std::isfinite(ref[j]) && std::isfinite(test[j]); };
  int j = 0;
  for (; j + 8 <= n; j += 8)
    for (unsigned equal = laneMask(load8(delta + j) == value); equal != 0; equal &= equal - 1)
      if (holds(j + std::countr_zero(equal))) return j + std::countr_zero(equal);
  for (; j < n; ++j)
    if (holds(j)) return j;
  return -1;
}

// How many of n values are above `threshold`, eight at a time. A pass of its own over values
// in L1, once per threshold: counted inside the loops below, the counts of an unknown number of
// thresholds lived in memory and took a third of their time.
std::size_t countAbove(const float* values, int n, float threshold) {
  I8 above = {};
  int i = 0;
  for (; i + 8 <= n; i += 8) above -= load8(values + i) > threshold;
  std::size_t count = std::size_t(sumLanes(above));
  for (; i < n; ++i) count += values[i] > threshold;
  return count;
}

// Adds a run of n values of one channel and one mask to `s`; writes |Δ| (0 where non-finite) to
// `delta` and raises `pixelMax` (pooled channels) to it, +Inf where non-finite.
// Returns how many of the values are not zero (non-finite ones included).
std::size_t accumulateRun(const float* ref, const float* test, int n, std::size_t index, int channel,
                          const std::vector<double>& thresholds, Sums& s, float* delta, float* pixelMax) {
  D8 abs = {}, sq = {}, rel = {}, smape = {};
  I8 nonfinite = {}, zeros = {};
  const float inf = std::numeric_limits<float>::infinity();
  F8 peak = {}, max = F8{} - 1.0f, low = F8{} + inf;
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    // The planes stream from memory a run at a time, too short for the hardware prefetcher to
    // get ahead: 1 KiB ahead of the loads here (docs/performance.md, "compare/").
    __builtin_prefetch(ref + i + 256), __builtin_prefetch(test + i + 256);
    const F8 r0 = load8(ref + i), t0 = load8(test + i);
    const I8 fin = finite8(r0) & finite8(t0);
    // Eight equal finite values (most of a background): Δ = 0 adds nothing to the sums.
    const I8 same = (std::bit_cast<I8>(r0) == std::bit_cast<I8>(t0)) & fin;
    if (laneMask(same) == 0xffu) {
      const F8 a = abs8(r0);
      peak = a > peak ? a : peak;
      max = max > 0.0f ? max : F8{};
      zeros -= same;
      std::memset(delta + i, 0, 8 * sizeof(float));
      continue;
    }
    const F8 r = fin ? r0 : F8{}, t = fin ? t0 : F8{};
    const F8 d = abs8(t - r);
    const D8 dd = widen(d);
    abs += dd;
    sq += dd * dd;
    // The relative terms are divided in float (a third of the time in double), summed in double.
    const F8 ar = abs8(r), at = abs8(t), den = ar + at;
    rel += widen(d * d / (r * r + float(kRelEpsilon)));
    smape += widen(den > 0.0f ? 2.0f * d / (den > 0.0f ? den : 1.0f) : F8{});
    const F8 larger = ar > at ? ar : at;
    peak = larger > peak ? larger : peak;
    max = d > max ? d : max;
    low = d > 0.0f && d < low ? d : low;  // non-finite values' d is 0
    nonfinite -= ~fin;
    zeros -= fin & (d == 0.0f);
    store8(delta + i, d);
    if (pixelMax) {
      const F8 pd = fin ? d : F8{} + inf;
      const F8 pm = load8(pixelMax + i);
      const F8 raised = pd > pm ? pd : pm;
      store8(pixelMax + i, raised);
    }
  }
  double tailAbs = 0, tailSq = 0, tailRel = 0, tailSmape = 0;
  float tailPeak = 0, tailMax = -1, tailLow = inf;
  for (; i < n; ++i) {
    const bool fin = std::isfinite(ref[i]) && std::isfinite(test[i]);
    const float r = fin ? ref[i] : 0.0f, t = fin ? test[i] : 0.0f;
    const float d = std::fabs(t - r);
    const double dd = d;
    const float den = std::fabs(r) + std::fabs(t);
    tailAbs += dd, tailSq += dd * dd, tailRel += d * d / (r * r + float(kRelEpsilon));
    if (den > 0.0f) tailSmape += 2.0f * d / den;
    tailPeak = std::max(tailPeak, std::max(std::fabs(r), std::fabs(t)));
    tailMax = std::max(tailMax, d);
    if (d > 0.0f) tailLow = std::min(tailLow, d);
    s.nonfinite += !fin;
    s.zeros += fin && d == 0.0f;
    delta[i] = d;
    if (pixelMax) pixelMax[i] = std::max(pixelMax[i], fin ? d : inf);
  }
  const std::size_t zerosBefore = s.zeros, nonfiniteBefore = s.nonfinite;
  s.values += std::size_t(n);
  s.abs += sumLanes(abs) + tailAbs;
  s.sq += sumLanes(sq) + tailSq;
  s.rel += sumLanes(rel) + tailRel;
  s.smape += sumLanes(smape) + tailSmape;
  s.nonfinite += std::size_t(sumLanes(nonfinite));
  s.zeros += std::size_t(sumLanes(zeros));
  // Non-finite values count as over every threshold; their |Δ| is stored as 0, which is above
  // a negative threshold only.
  for (std::size_t k = 0; k < thresholds.size(); ++k) {
    const float threshold = float(thresholds[k]);
    s.over[k] += countAbove(delta, n, threshold) + (threshold < 0.0f ? 0 : s.nonfinite - nonfiniteBefore);
  }
  float runPeak = tailPeak, runMax = tailMax;
  for (int l = 0; l < 8; ++l)
    runPeak = std::max(runPeak, peak[l]), runMax = std::max(runMax, max[l]), s.low = std::min(s.low, low[l]);
  s.peak = std::max(s.peak, runPeak);
  s.low = std::min(s.low, tailLow);
  // The first value holding the run's maximum, when it can be the channel's.
  if (runMax >= 0 && runMax >= s.max) {
    if (const int j = firstFiniteAt(runMax, delta, ref, test, n); j >= 0)
      s.offerMax(runMax, index + std::size_t(j), channel, ref[j], test[j]);
  }
  return std::size_t(n) - (s.zeros - zerosBefore);
}

// Per pixel of a run, from the largest |Δ| of R, G, B (+Inf where non-finite): the pooled
// over-threshold counts and the non-finite pixels.
void countPixels(const float* pixelMax, int n, const std::vector<double>& thresholds, Sums& pooled) {
  pooled.nonfinitePixels += countAbove(pixelMax, n, std::numeric_limits<float>::max());
  for (std::size_t k = 0; k < thresholds.size(); ++k) pooled.over[k] += countAbove(pixelMax, n, float(thresholds[k]));
}

std::uint32_t bitsOf(float magnitude) { return std::bit_cast<std::uint32_t>(magnitude); }

// The bins a population's values above 0 fall in (inclusive; lo > hi where there are none): only
// these are added and scanned, a few thousand of the 32768.
struct BinRange {
  std::uint32_t lo = kBins, hi = 0;
  static BinRange of(const Sums& s) {
    if (!(s.low <= s.max)) return {};
    return {bitsOf(s.low) >> 16, bitsOf(s.max) >> 16};
  }
  BinRange operator|(BinRange o) const { return {std::min(lo, o.lo), std::max(hi, o.hi)}; }
};

// Which (sub-mask, channel) populations a stat population is made of.
std::vector<std::pair<int, int>> parts(Mask mask, int channel) {
  std::vector<std::pair<int, int>> p;
  for (int m = 0; m < kSubMasks; ++m) {
    if (mask != Mask::All && m != int(mask)) continue;
    if (channel == kPooled)
      for (int c = 0; c < 3; ++c) p.emplace_back(m, c);
    else
      p.emplace_back(m, channel);
  }
  return p;
}

// The planes compared: [0] the reference's, [1] the test's, by channel.
using Planes = std::array<std::array<const float*, kChannels>, 2>;

// Pass 1: sums, maxima and over-threshold counts per block of rows; histograms per thread.
struct FirstPass {
  std::vector<BlockSums> blocks;
  tbb::enumerable_thread_specific<Histogram> histograms;
};

void firstPass(const ImagePair& pair, const Planes& plane, const std::vector<double>& thresholds, FirstPass& out) {
  const int w = pair.width(), h = pair.height();
  const Mask* masks = pair.masks();
  out.blocks.resize(std::size_t((h + kBlockRows - 1) / kBlockRows));
  for (BlockSums& block : out.blocks)
    for (auto& mask : block)
      for (Sums& s : mask) s.over.assign(thresholds.size(), 0);
  const auto firstPassBlock = [&](std::size_t b) {
    Histogram& acc = out.histograms.local();
    BlockSums& block = out.blocks[b];
    std::array<std::vector<float>, kChannels> delta;
    for (std::vector<float>& d : delta) d.resize(std::size_t(w));
    std::vector<float> pixelMax(static_cast<std::size_t>(w));
    const int y0 = int(b) * kBlockRows, y1 = std::min(h, y0 + kBlockRows);
    for (int y = y0; y < y1; ++y) {
      const std::size_t row = std::size_t(y) * w;
      forEachMaskRun(masks + row, w, [&](int x0, int x1, Mask mask) {
        const int m = int(mask), n = x1 - x0;
        std::fill(pixelMax.begin(), pixelMax.begin() + n, 0.0f);
        std::size_t nonzero = 0;
        for (int c = 0; c < kChannels; ++c)
          nonzero += accumulateRun(plane[0][c] + row + x0, plane[1][c] + row + x0, n, row + x0, c, thresholds,
                                   block[m][c], delta[std::size_t(c)].data(), c < 3 ? pixelMax.data() : nullptr);
        if (nonzero == 0) return;  // a run of agreeing pixels (the background, mostly)
        // The four channels' histograms, counted together. Zeros (and non-finite values, stored
        // as 0) are counted apart: they add 0 to bin 0.
        std::array<std::uint32_t*, kChannels> bins;
        for (int c = 0; c < kChannels; ++c) bins[std::size_t(c)] = acc.bins(m, c);
        for (int i = 0; i < n; ++i)
          for (std::size_t c = 0; c < kChannels; ++c) {
            const std::uint32_t bits = bitsOf(delta[c][std::size_t(i)]);
            bins[c][bits >> 16] += bits != 0;
          }
        countPixels(pixelMax.data(), n, thresholds, block[m][kPooled]);
      });
    }
  };
  tbb::parallel_for(std::size_t(0), out.blocks.size(), scene::atIsa(scene::kernelIsa(), firstPassBlock));
}

// The blocks' sums added in block order per sub-mask and channel, the pooled channel's from R, G
// and B but for its per-pixel counts (its own).
BlockSums addBlocks(const std::vector<BlockSums>& blocks, std::size_t nt) {
  BlockSums sums;
  for (auto& mask : sums)
    for (Sums& s : mask) s.over.assign(nt, 0);
  for (const BlockSums& block : blocks)
    for (int m = 0; m < kSubMasks; ++m)
      for (int c = 0; c < kStatChannels; ++c) {
        if (c == kPooled) {
          for (std::size_t k = 0; k < nt; ++k) sums[m][c].over[k] += block[m][c].over[k];
          sums[m][c].nonfinitePixels += block[m][c].nonfinitePixels;
        } else {
          sums[m][c].add(block[m][c]);
        }
      }
  for (int m = 0; m < kSubMasks; ++m) {
    const Sums pixel = sums[m][kPooled];
    sums[m][kPooled] = Sums{};
    for (int c = 0; c < 3; ++c) sums[m][kPooled].add(sums[m][c]);
    sums[m][kPooled].over = pixel.over;
    sums[m][kPooled].nonfinitePixels = pixel.nonfinitePixels;
  }
  return sums;
}

// The threads' histograms added into the first one, over the bins each population's values fall in.
const Histogram& addHistograms(tbb::enumerable_thread_specific<Histogram>& local, const BlockSums& sums) {
  if (local.empty()) local.local();
  Histogram& histogram = *local.begin();
  for (auto acc = std::next(local.begin()); acc != local.end(); ++acc)
    for (int m = 0; m < kSubMasks; ++m)
      for (int c = 0; c < kChannels; ++c) {
        const BinRange r = BinRange::of(sums[m][c]);
        const std::uint32_t* from = acc->bins(m, c);
        std::uint32_t* to = histogram.bins(m, c);
        for (std::uint32_t bin = r.lo; bin <= r.hi; ++bin) to[bin] += from[bin];
      }
  return histogram;
}

// The sums of one stat population: its members', and for the pooled channel the per-pixel counts
// of its sub-masks.
Sums populationSums(const BlockSums& sums, Mask mask, int c, const std::vector<std::pair<int, int>>& members,
                    std::size_t nt) {
  Sums total;
  total.over.assign(nt, 0);
  for (const auto& [m, ch] : members) total.add(sums[m][ch]);
  if (c == kPooled) {
    total.over.assign(nt, 0);
    total.nonfinitePixels = 0;
    for (int m = 0; m < kSubMasks; ++m)
      if (mask == Mask::All || m == int(mask)) {
        for (std::size_t k = 0; k < nt; ++k) total.over[k] += sums[m][kPooled].over[k];
        total.nonfinitePixels += sums[m][kPooled].nonfinitePixels;
      }
  }
  return total;
}

// A population's statistics from its sums; the percentiles come from pass 2.
ErrorStats statisticsOf(const Sums& total, int c, int w, const std::vector<double>& thresholds) {
  const std::size_t nt = thresholds.size();
  ErrorStats e;
  e.values = total.values;
  e.nonfinite = total.nonfinite;
  const double n = double(total.values);
  e.mae = n > 0 ? total.abs / n : 0;
  e.mse = n > 0 ? total.sq / n : 0;
  e.rmse = std::sqrt(e.mse);
  e.relmse = n > 0 ? total.rel / n : 0;
  e.smape = n > 0 ? total.smape / n : 0;
  e.peak = std::max(1.0, double(total.peak));
  e.psnr = 20.0 * std::log10(e.peak / e.rmse);
  if (total.max >= 0) {
    e.max = total.max;
    e.maxX = int(total.maxIndex % std::size_t(w)), e.maxY = int(total.maxIndex / std::size_t(w));
    e.maxChannel = total.maxChannel, e.maxRef = total.maxRef, e.maxTest = total.maxTest;
  }
  if (total.nonfinite > 0) e.max = std::numeric_limits<double>::infinity();
  const std::size_t pixels = c == kPooled ? total.values / 3 : total.values;
  e.pixels = pixels;
  e.nonfinitePixels = c == kPooled ? total.nonfinitePixels : total.nonfinite;
  for (std::size_t k = 0; k < nt; ++k)
    e.over.push_back({thresholds[k], total.over[k], pixels ? double(total.over[k]) / double(pixels) : 0.0});
  return e;
}

// Percentiles: each rank's bin from the population's histogram; pass 2 then selects exactly
// within that bin.
struct Target {
  Mask mask;
  int channel, percentile;
  std::uint32_t bin;
  std::uint64_t rank;  // within the bin, zeros first
};
struct Wanted {
  std::vector<std::uint16_t> slot;  // per bin: 1 + the slot its values are collected in; empty: none wanted
  // Bit bin % 32 of word bin / 32 set for each wanted bin: pass 2 gathers eight values' words at
  // once. (A 256-bit filter in one register, bit bin % 256, passed five values for every one
  // wanted, each a mispredicted branch: slower, docs/performance.md.)
  std::vector<std::int32_t> filter;
};
struct PercentilePlan {
  std::vector<Target> targets;
  std::array<std::array<Wanted, kChannels>, kSubMasks> wanted;
  std::size_t slots = 0;
};

// Adds a population's percentile targets and the bins pass 2 must collect for them. `combined`
// is scratch of kBins counts.
void planPercentiles(Mask mask, int c, const Sums& total, const std::vector<std::pair<int, int>>& members,
                     const BlockSums& sums, const Histogram& histogram, std::vector<std::uint64_t>& combined,
                     PercentilePlan& out) {
  const std::uint64_t finite = total.values - total.nonfinite;
  if (finite == 0) return;
  std::uint64_t below = 0;
  std::size_t next = 0;
  std::array<std::uint64_t, kPercentiles.size()> ranks;
  for (std::size_t i = 0; i < ranks.size(); ++i)
    ranks[i] = std::uint64_t(std::ceil(kPercentiles[i] / 100.0 * double(finite))) - 1;
  // The population's histogram: its members' added one member at a time (contiguous loads;
  // added bin by bin across the members, the compiler used gathers, slow on this machine).
  BinRange range;
  for (const auto& [m, ch] : members) range = range | BinRange::of(sums[m][ch]);
  std::fill(combined.begin() + range.lo, combined.begin() + std::max(range.lo, range.hi + 1), 0);
  for (const auto& [m, ch] : members) {
    const std::uint32_t* counts = histogram.bins(m, ch);
    for (std::uint32_t bin = range.lo; bin <= range.hi; ++bin) combined[bin] += counts[bin];
  }
  // Bin 0, then the population's range.
  for (std::uint32_t bin = 0; bin <= range.hi && next < ranks.size();
       bin = bin == 0 ? std::max(range.lo, 1u) : bin + 1) {
    std::uint64_t count = bin >= range.lo ? combined[bin] : 0;
    if (bin == 0) count += total.zeros;  // zeros are counted apart from the histogram
    while (next < ranks.size() && ranks[next] < below + count) {
      out.targets.push_back({mask, c, int(next), bin, ranks[next] - below});
      // A rank among the zeros of bin 0 needs no values collected.
      if (bin != 0 || ranks[next] - below >= total.zeros)
        for (const auto& [m, ch] : members) {
          Wanted& want = out.wanted[m][ch];
          if (want.slot.empty()) want.slot.assign(kBins, 0), want.filter.assign(kBins / 32, 0);
          if (want.slot[bin] == 0) {
            want.slot[bin] = std::uint16_t(++out.slots);
            want.filter[bin / 32] |= std::int32_t(1u << (bin % 32));
          }
        }
      ++next;
    }
    below += count;
  }
}

using Collection = std::vector<std::vector<std::uint32_t>>;  // per slot: value bits

// Pass 2: the values of the wanted bins collected (bin 0's zeros are counted, not collected),
// skipping the blocks where pass 1 saw only zeros for a mask and channel.
void secondPass(const ImagePair& pair, const Planes& plane, const std::vector<BlockSums>& blocks,
                const PercentilePlan& plan, tbb::enumerable_thread_specific<Collection>& collections) {
  const int w = pair.width(), h = pair.height();
  const Mask* masks = pair.masks();
  const auto secondPassBlock = [&](std::size_t b) {
    Collection& col = collections.local();
    const int y0 = int(b) * kBlockRows, y1 = std::min(h, y0 + kBlockRows);
    for (int y = y0; y < y1; ++y) {
      const std::size_t row = std::size_t(y) * w;
      forEachMaskRun(masks + row, w, [&](int x0, int x1, Mask mask) {
        const int m = int(mask);
        for (int c = 0; c < kChannels; ++c) {
          const Wanted& want = plan.wanted[m][c];
          const Sums& seen = blocks[b][m][c];
          if (want.slot.empty() || seen.zeros + seen.nonfinite == seen.values) continue;
          const float* ref = plane[0][c] + row;
          const float* test = plane[1][c] + row;
          // One value: collected when its bin is wanted. Non-finite values have the exponent
          // bits set: above every finite bin, never wanted.
          const auto offer = [&](int i) {
            const std::uint32_t bits = bitsOf(std::fabs(test[i] - ref[i]));
            const std::uint32_t bin = bits >> 16;
            if (bits == 0 || want.slot[bin] == 0) return;
            if (std::isfinite(ref[i]) && std::isfinite(test[i])) col[want.slot[bin] - 1u].push_back(bits);
          };
          int x = x0;
          // Eight values at a time through the filter; only the values it passes are offered.
          for (; x + 8 <= x1; x += 8) {
            __builtin_prefetch(test + x + 256), __builtin_prefetch(ref + x + 256);  // as in accumulateRun
            const I8 bin = std::bit_cast<I8>(abs8(load8(test + x) - load8(ref + x))) >> 16;
            const I8 word = gather8(want.filter.data(), bin >> 5);
            for (unsigned pass = laneMask(((word >> (bin & 31)) & 1) != 0); pass != 0; pass &= pass - 1)
              offer(x + std::countr_zero(pass));
          }
          for (; x < x1; ++x) offer(x);
        }
      });
    }
  };
  tbb::parallel_for(std::size_t(0), blocks.size(), scene::atIsa(scene::kernelIsa(), secondPassBlock));
}

// Each target's value: the rank-th smallest of its bin's values, the bin's zeros first.
void selectPercentiles(const PercentilePlan& plan, const BlockSums& sums,
                       const tbb::enumerable_thread_specific<Collection>& collections, MaskedStats& stats) {
  for (const Target& target : plan.targets) {
    std::uint64_t zeros = 0;
    std::vector<std::uint32_t> values;
    for (const auto& [m, ch] : parts(target.mask, target.channel)) {
      if (target.bin == 0) zeros += sums[m][ch].zeros;
      const Wanted& want = plan.wanted[m][ch];
      if (want.slot.empty() || want.slot[target.bin] == 0) continue;
      for (const Collection& col : collections) {
        const std::vector<std::uint32_t>& v = col[want.slot[target.bin] - 1u];
        values.insert(values.end(), v.begin(), v.end());
      }
    }
    float value = 0.0f;
    if (target.rank >= zeros) {
      const auto k = std::ptrdiff_t(target.rank - zeros);
      VALO_DCHECK(std::size_t(k) < values.size(), "pass 2 gathered fewer values than the percentile's rank in its bin");
      std::nth_element(values.begin(), values.begin() + k, values.end());
      value = std::bit_cast<float>(values[std::size_t(k)]);
    }
    stats[int(target.mask)][target.channel].percentiles[std::size_t(target.percentile)] = value;
  }
}

}  // namespace

MaskedStats errorStats(const ImagePair& pair, const std::vector<double>& thresholds) {
  Planes plane;
  for (int i = 0; i < 2; ++i)
    for (int c = 0; c < kChannels; ++c) plane[i][c] = pair.plane(i == 1, Channel(c));
  FirstPass first;
  firstPass(pair, plane, thresholds, first);
  const BlockSums sums = addBlocks(first.blocks, thresholds.size());
  const Histogram& histogram = addHistograms(first.histograms, sums);
  MaskedStats stats;
  PercentilePlan plan;
  std::vector<std::uint64_t> combined(kBins);
  for (Mask mask : kMasks)
    for (int c = 0; c < kStatChannels; ++c) {
      const auto members = parts(mask, c);
      const Sums total = populationSums(sums, mask, c, members, thresholds.size());
      stats[int(mask)][c] = statisticsOf(total, c, pair.width(), thresholds);
      planPercentiles(mask, c, total, members, sums, histogram, combined, plan);
    }
  tbb::enumerable_thread_specific<Collection> collections([&plan] { return Collection(plan.slots); });
  secondPass(pair, plane, first.blocks, plan, collections);
  selectPercentiles(plan, sums, collections, stats);
  return stats;
}

}  // namespace valo::compare
