#include "app/suite/ignore_region.hpp"

#include <chrono>
#include <limits>

#include <fmt/format.h>

#include "app/frame_options.hpp"
#include "app/suite/content_hash.hpp"
#include "scene/image_io.hpp"

namespace valo::suite {
bool validDate(const std::string& text) {
  if (text.size() != 10 || text[4] != '-' || text[7] != '-') return false;
  for (std::size_t i : {0, 1, 2, 3, 5, 6, 8, 9})
    if (text[i] < '0' || text[i] > '9') return false;
  const std::chrono::year_month_day date{std::chrono::year(std::stoi(text.substr(0, 4))),
                                         std::chrono::month(unsigned(std::stoi(text.substr(5, 2)))),
                                         std::chrono::day(unsigned(std::stoi(text.substr(8, 2))))};
  return date.ok();
}

std::string IgnoreRegion::describe() const {
  if (rect) return fmt::format("rect [{}, {}, {}, {}]", (*rect)[0], (*rect)[1], (*rect)[2], (*rect)[3]);
  return "mask " + maskFile;
}

std::vector<IgnoreRegion> readIgnoreRegions(const scene::JsonNode& node, int width, int height,
                                            const std::filesystem::path& folder) {
  std::vector<IgnoreRegion> regions;
  for (std::size_t i = 0, n = node.expectArray(); i < n; ++i) {
    const scene::JsonNode r = node[i];
    r.expectObject({"rect", "size", "mask", "note", "expires"});
    IgnoreRegion region;
    region.note = r.at("note").string();
    if (region.note.find_first_not_of(" \t") == std::string::npos)
      r.at("note").fail("must say why the region is ignored");
    region.expires = r.at("expires").string();
    if (!validDate(region.expires))
      r.at("expires").fail(fmt::format("expected a date YYYY-MM-DD (got \"{}\")", region.expires));
    if (r.has("rect") == r.has("mask")) r.fail("needs one of \"rect\" [x, y, w, h] or \"mask\" (an image file)");
    if (const auto rect = r.find("rect")) {
      if (rect->expectArray() != 4) rect->fail("must be [x, y, w, h] in pixels");
      region.width = width, region.height = height;
      if (const auto size = r.find("size")) {
        const auto wxh = app::parseWxH(size->string());
        if (!wxh) size->fail(fmt::format("expected WxH with each in 1..65536 (got \"{}\")", size->string()));
        region.width = wxh->width, region.height = wxh->height;
      }
      std::array<int, 4> v{};
      for (int k = 0; k < 4; ++k) v[k] = (*rect)[k].integer(k < 2 ? 0 : 1, std::numeric_limits<int>::max());
      if (v[0] + std::int64_t(v[2]) > region.width || v[1] + std::int64_t(v[3]) > region.height)
        rect->fail(fmt::format("reaches outside the {}x{} image it is given in", region.width, region.height));
      region.rect = v;
    } else {
      if (r.has("size")) r.at("size").fail("applies to a rect: a mask is in its own image's size");
      const scene::JsonNode file = r.at("mask");
      region.maskFile = file.string();
      const std::filesystem::path path = folder / region.maskFile;
      try {
        auto image = std::make_shared<scene::Image>(scene::readImage(path).image);
        region.width = image->width(), region.height = image->height();
        region.mask = std::move(image);
      } catch (const std::exception& e) {
        file.fail(fmt::format("cannot read the mask: {}", e.what()));
      }
      region.maskDigest = ContentHash().addFile(path).hex();
    }
    regions.push_back(std::move(region));
  }
  return regions;
}

std::string todayUtc() {
  const auto days = std::chrono::floor<std::chrono::days>(std::chrono::system_clock::now());
  const std::chrono::year_month_day date{days};
  return fmt::format("{:04}-{:02}-{:02}", int(date.year()), unsigned(date.month()), unsigned(date.day()));
}

std::vector<std::uint8_t> ignoredPixels(const std::vector<IgnoreRegion>& regions, int width, int height,
                                        const std::string& today) {
  std::vector<std::uint8_t> ignored;
  for (const IgnoreRegion& r : regions) {
    if (expired(r, today)) continue;
    if (ignored.empty()) ignored.assign(std::size_t(width) * height, 0);
    for (int y = 0; y < height; ++y) {
      // The pixel centre in the region's frame.
      const int ry = int((y + 0.5) * r.height / height);
      for (int x = 0; x < width; ++x) {
        const int rx = int((x + 0.5) * r.width / width);
        const bool in = r.rect ? rx >= (*r.rect)[0] && rx < (*r.rect)[0] + (*r.rect)[2] && ry >= (*r.rect)[1] &&
                                     ry < (*r.rect)[1] + (*r.rect)[3]
                               : r.mask->at(rx, ry, 0) > 0.5f;
        if (in) ignored[std::size_t(y) * width + x] = 1;
      }
    }
  }
  return ignored;
}

std::vector<compare::GateResult> expiredIgnores(const std::vector<IgnoreRegion>& regions, const std::string& today) {
  std::vector<compare::GateResult> out;
  for (const IgnoreRegion& r : regions) {
    if (!expired(r, today)) continue;
    compare::GateResult& g = out.emplace_back();
    g.term = fmt::format("ignore {} until {}", r.describe(), r.expires);
    g.reason =
        fmt::format("expired (\"{}\"): the region is compared again; renew the date or remove the ignore", r.note);
  }
  return out;
}

std::string ignoreKey(const std::vector<IgnoreRegion>& regions, const std::string& today) {
  ContentHash h;
  h.add("valo.ignore/1");
  for (const IgnoreRegion& r : regions)
    h.add(r.describe()).add(r.maskDigest).add(r.width).add(r.height).add(r.note).add(r.expires).add(expired(r, today));
  return h.hex();
}

}  // namespace valo::suite
