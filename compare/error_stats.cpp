#include "compare/error_stats.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <map>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

namespace valo::compare {
namespace {

constexpr int kBins = 1 << 16;  // percentiles: a histogram of the top 16 bits of |Δ|, then an exact
                                 // selection among the values of the bin that holds the rank
constexpr int kSubMasks = 3;     // Interior, Silhouette, Background; All is their union
constexpr double kRelEpsilon = 0.01;

struct Sums {
  std::size_t values = 0, nonfinite = 0, zeros = 0;
  double abs = 0, sq = 0, rel = 0, smape = 0;
  float peak = 0;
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
    values += o.values, nonfinite += o.nonfinite, zeros += o.zeros;
    abs += o.abs, sq += o.sq, rel += o.rel, smape += o.smape;
    peak = std::max(peak, o.peak);
    if (o.max >= 0) offerMax(o.max, o.maxIndex, o.maxChannel, o.maxRef, o.maxTest);
    over.resize(std::max(over.size(), o.over.size()));
    for (std::size_t t = 0; t < o.over.size(); ++t) over[t] += o.over[t];
  }
};

using BlockSums = std::array<std::array<Sums, kStatChannels>, kSubMasks>;
constexpr int kBlockRows = 16;  // sums are kept per block of rows and added in block order: the
                                // results do not depend on how the threads split the image

struct Histogram {
  std::vector<std::uint32_t> counts = std::vector<std::uint32_t>(std::size_t(kSubMasks) * kChannels * kBins, 0);
  std::uint32_t* bins(int mask, int channel) { return counts.data() + (std::size_t(mask) * kChannels + channel) * kBins; }
};

std::uint32_t bitsOf(float magnitude) { return std::bit_cast<std::uint32_t>(magnitude); }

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

}  // namespace

const char* statChannelName(int channel) { return channel == kPooled ? "rgb" : channelName(Channel(channel)); }

MaskedStats errorStats(const ImagePair& pair, const std::vector<double>& thresholds) {
  const int w = pair.width(), h = pair.height();
  const std::size_t nt = thresholds.size();
  const std::vector<Mask>& masks = pair.masks();
  std::array<std::array<const float*, kChannels>, 2> plane;
  for (int i = 0; i < 2; ++i)
    for (int c = 0; c < kChannels; ++c) plane[i][c] = pair.plane(i == 1, Channel(c));

  // Pass 1: sums, maxima and over-threshold counts per block of rows; histograms per thread.
  std::vector<BlockSums> blocks(std::size_t((h + kBlockRows - 1) / kBlockRows));
  for (BlockSums& block : blocks)
    for (auto& mask : block)
      for (Sums& s : mask) s.over.assign(nt, 0);
  tbb::enumerable_thread_specific<Histogram> local;
  tbb::parallel_for(std::size_t(0), blocks.size(), [&](std::size_t b) {
    Histogram& acc = local.local();
    BlockSums& block = blocks[b];
    std::vector<char> anyOver(nt);
    const int y0 = int(b) * kBlockRows, y1 = std::min(h, y0 + kBlockRows);
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t p = std::size_t(y) * w + x;
        const int m = int(masks[p]);
        std::fill(anyOver.begin(), anyOver.end(), 0);
        for (int c = 0; c < kChannels; ++c) {
          Sums& s = block[m][c];
          const float r = plane[0][c][p], t = plane[1][c][p];
          ++s.values;
          if (!std::isfinite(r) || !std::isfinite(t)) {
            ++s.nonfinite;
            for (std::size_t k = 0; k < nt; ++k) ++s.over[k];
            if (c < 3) std::fill(anyOver.begin(), anyOver.end(), 1);
            continue;
          }
          const float d = std::fabs(t - r);
          const double dd = d;
          s.abs += dd;
          s.sq += dd * dd;
          s.rel += dd * dd / (double(r) * r + kRelEpsilon);
          const double sum = std::fabs(double(r)) + std::fabs(double(t));
          if (sum > 0) s.smape += 2.0 * dd / sum;
          s.peak = std::max(s.peak, std::max(std::fabs(r), std::fabs(t)));
          s.offerMax(d, p, c, r, t);
          s.zeros += d == 0.0f;
          ++acc.bins(m, c)[bitsOf(d) >> 16];
          for (std::size_t k = 0; k < nt; ++k)
            if (d > thresholds[k]) {
              ++s.over[k];
              if (c < 3) anyOver[k] = 1;
            }
        }
        Sums& pooled = block[m][kPooled];
        for (std::size_t k = 0; k < nt; ++k) pooled.over[k] += std::size_t(anyOver[k]);
      }
  });

  BlockSums sums;
  for (auto& mask : sums)
    for (Sums& s : mask) s.over.assign(nt, 0);
  for (const BlockSums& block : blocks)
    for (int m = 0; m < kSubMasks; ++m)
      for (int c = 0; c < kStatChannels; ++c) {
        if (c == kPooled) {
          // Pooled per-value sums are the channels' sums; only the pixel over-counts are its own.
          for (std::size_t k = 0; k < nt; ++k) sums[m][c].over[k] += block[m][c].over[k];
        } else {
          sums[m][c].add(block[m][c]);
        }
      }
  std::vector<std::uint64_t> histogram(std::size_t(kSubMasks) * kChannels * kBins, 0);
  for (const Histogram& acc : local)
    for (std::size_t i = 0; i < histogram.size(); ++i) histogram[i] += acc.counts[i];
  for (int m = 0; m < kSubMasks; ++m) {
    std::vector<std::size_t> pixelOver = sums[m][kPooled].over;
    sums[m][kPooled] = Sums{};
    for (int c = 0; c < 3; ++c) sums[m][kPooled].add(sums[m][c]);
    sums[m][kPooled].over = pixelOver;
  }

  // Percentiles: find each rank's bin, then select exactly within that bin (pass 2).
  struct Target {
    Mask mask;
    int channel, percentile;
    std::uint32_t bin;
    std::uint64_t rank;  // within the bin, zeros first
  };
  std::vector<Target> targets;
  std::array<std::array<std::vector<char>, kChannels>, kSubMasks> wanted;
  MaskedStats stats;
  for (Mask mask : kMasks)
    for (int c = 0; c < kStatChannels; ++c) {
      Sums total;
      total.over.assign(nt, 0);
      const auto members = parts(mask, c);
      for (const auto& [m, ch] : members) total.add(sums[m][ch]);
      if (c == kPooled) {
        total.over.assign(nt, 0);
        for (int m = 0; m < kSubMasks; ++m)
          if (mask == Mask::All || m == int(mask))
            for (std::size_t k = 0; k < nt; ++k) total.over[k] += sums[m][kPooled].over[k];
      }
      ErrorStats& e = stats[int(mask)][c];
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
      for (std::size_t k = 0; k < nt; ++k)
        e.over.push_back({thresholds[k], total.over[k], pixels ? double(total.over[k]) / double(pixels) : 0.0});

      const std::uint64_t finite = total.values - total.nonfinite;
      if (finite == 0) continue;
      std::uint64_t below = 0;
      std::size_t next = 0;
      std::array<std::uint64_t, kPercentiles.size()> ranks;
      for (std::size_t i = 0; i < ranks.size(); ++i)
        ranks[i] = std::uint64_t(std::ceil(kPercentiles[i] / 100.0 * double(finite))) - 1;
      for (std::uint32_t bin = 0; bin < kBins && next < ranks.size(); ++bin) {
        std::uint64_t count = 0;
        for (const auto& [m, ch] : members) count += histogram[(std::size_t(m) * kChannels + ch) * kBins + bin];
        while (next < ranks.size() && ranks[next] < below + count) {
          targets.push_back({mask, c, int(next), bin, ranks[next] - below});
          for (const auto& [m, ch] : members) {
            if (wanted[m][ch].empty()) wanted[m][ch].assign(kBins, 0);
            wanted[m][ch][bin] = 1;
          }
          ++next;
        }
        below += count;
      }
    }

  // Pass 2: collect the values of the wanted bins (bin 0's zeros are counted, not collected).
  using Collected = std::map<std::uint32_t, std::vector<std::uint32_t>>;  // bin -> value bits
  using Collection = std::array<std::array<Collected, kChannels>, kSubMasks>;
  tbb::enumerable_thread_specific<Collection> collections;
  tbb::parallel_for(tbb::blocked_range<int>(0, h, 16), [&](const tbb::blocked_range<int>& rows) {
    Collection& col = collections.local();
    for (int y = rows.begin(); y < rows.end(); ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t p = std::size_t(y) * w + x;
        const int m = int(masks[p]);
        for (int c = 0; c < kChannels; ++c) {
          if (wanted[m][c].empty()) continue;
          const float r = plane[0][c][p], t = plane[1][c][p];
          if (!std::isfinite(r) || !std::isfinite(t)) continue;
          const std::uint32_t bits = bitsOf(std::fabs(t - r));
          if (bits != 0 && wanted[m][c][bits >> 16]) col[m][c][bits >> 16].push_back(bits);
        }
      }
  });
  for (const Target& target : targets) {
    std::uint64_t zeros = 0;
    std::vector<std::uint32_t> values;
    for (const auto& [m, ch] : parts(target.mask, target.channel)) {
      if (target.bin == 0) zeros += sums[m][ch].zeros;
      for (Collection& col : collections) {
        const auto it = col[m][ch].find(target.bin);
        if (it != col[m][ch].end()) values.insert(values.end(), it->second.begin(), it->second.end());
      }
    }
    float value = 0.0f;
    if (target.rank >= zeros) {
      const auto k = std::ptrdiff_t(target.rank - zeros);
      std::nth_element(values.begin(), values.begin() + k, values.end());
      value = std::bit_cast<float>(values[std::size_t(k)]);
    }
    stats[int(target.mask)][target.channel].percentiles[std::size_t(target.percentile)] = value;
  }
  return stats;
}

}  // namespace valo::compare
