#include "app/studies/thesis_figures.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "app/realtime_backend.hpp"
#include "app/studies/claim_scenes.hpp"
#include "app/studies/highlight_shape.hpp"
#include "app/studies/outline_deviation.hpp"
#include "app/studies/slope_change.hpp"
#include "app/studies/thesis_costs.hpp"
#include "app/studies/timed_frame.hpp"
#include "app/studies/timing_verdict.hpp"
#include "app/studies/vector_diagram.hpp"
#include "compare/compare.hpp"
#include "compare/heatmap.hpp"
#include "compare/metrics.hpp"
#include "realtime/rasterizer.hpp"
#include "reference/reference.hpp"
#include "scene/atomic_file.hpp"
#include "scene/frame_channels.hpp"
#include "scene/image_io.hpp"
#include "scene/scene_file.hpp"
#include "scene/tessellation.hpp"

namespace valo::studies {
namespace fs = std::filesystem;
namespace {

using realtime::Shading;

scene::Image exact(const scene::Scene& s, bool aov = false) {
  reference::ReferenceOptions o;
  o.aov = aov;
  return reference::renderReference(s, o).image;
}

// One frame of the backend the figures are drawn with.
class Raster {
 public:
  explicit Raster(std::string backend) : backend_(std::move(backend)) {}
  scene::Image operator()(const scene::Scene& s, Shading shading, bool aov = false) const {
    realtime::RasterOptions o;
    o.shading = shading;
    o.aov = aov;
    return app::makeRenderer(s, o, backend_)(scene::Image()).image;
  }
  const std::string& backend() const { return backend_; }

 private:
  std::string backend_;
};

scene::Scene rotated(scene::Scene s, double degrees) {
  for (scene::Object& o : s.objects) o.transform.rotateDeg.y += degrees;
  return s;
}

using Channel = scene::FrameChannel;

// BT.709 luminance of the image's colour (`red` = R) or of one lighting term's R, G, B (`red` =
// SpecularR, ...), row-major.
std::vector<double> luminance(const scene::Image& image, Channel red = Channel::R) {
  const auto find = [&](int k) { return image.channel(scene::channelName(Channel(offset(red) + k))); };
  const int r = find(0), g = find(1), b = find(2);
  std::vector<double> y(std::size_t(image.width()) * image.height());
  for (int j = 0; j < image.height(); ++j)
    for (int i = 0; i < image.width(); ++i)
      y[std::size_t(j) * image.width() + i] =
          0.2126 * image.at(i, j, r) + 0.7152 * image.at(i, j, g) + 0.0722 * image.at(i, j, b);
  return y;
}

bool covered(const scene::Image& image, int x, int y) {
  return image.at(x, y, image.channel(scene::channelName(Channel::A))) > 0;
}

double interiorRmse(const scene::Image& reference, const scene::Image& test) {
  const compare::ComparedImage a{reference, compare::Encoding::Linear, "reference"},
      b{test, compare::Encoding::Linear, "test"};
  const compare::ImagePair pair(a, b);
  compare::CompareOptions o;
  o.ssim = o.flip = false;
  return compare::compareImages(pair, o).stats(compare::Mask::Interior).rmse;
}

// The triangle of the rasterized meshes seen at each pixel centre (object index above bit 32,
// triangle below; −1: background), from the reference's ray-cast of the flat surface, which
// intersects exactly those meshes.
std::vector<std::int64_t> triangleIds(const scene::Scene& s) {
  reference::ReferenceOptions o;
  o.surface = reference::Surface::Flat;
  const reference::Reference ref(s, o);
  const int w = s.camera.width, h = s.camera.height;
  std::vector<std::int64_t> ids(std::size_t(w) * h, -1);
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x)
      if (const auto hit = ref.probe(x + 0.5, y + 0.5))
        ids[std::size_t(y) * w + x] = std::int64_t(hit->object) << 32 | hit->triangle;
  });
  return ids;
}

// Claim 1 (figs. 7 and 9): flat shading shows the mesh. Over each pair of neighbouring pixels on
// different triangles, the mean luminance step of each technique's image and of the exact one;
// and where flat's error changes: the mean step of its error |e(p) − e(q)| (e = Y_flat − Y_exact)
// across triangle edges against between neighbours on one triangle. For information, the mean
// |error| next to an edge against at least 3 pixels from every edge.
Claim meshVisibility(const scene::Scene& matte, const scene::Image& reference,
                     const std::map<std::string, scene::Image>& images) {
  const std::vector<std::int64_t> ids = triangleIds(matte);
  const int w = reference.width(), h = reference.height();
  const auto id = [&](int x, int y) { return ids[std::size_t(y) * w + x]; };
  const scene::Image& flat = images.at("flat");
  std::map<std::string, std::vector<double>> Y = {{"exact", luminance(reference)}};
  for (const auto& [name, image] : images) Y[name] = luminance(image);
  const std::vector<double>&yFlat = Y["flat"], &yExact = Y["exact"];
  const auto error = [&](int x, int y) { return yFlat[std::size_t(y) * w + x] - yExact[std::size_t(y) * w + x]; };
  std::map<std::string, double> steps;
  double errorStepAcross = 0, errorStepWithin = 0;
  std::size_t across = 0, within = 0;
  for (int y = 0; y + 1 < h; ++y)
    for (int x = 0; x + 1 < w; ++x)
      for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
        const std::int64_t a = id(x, y), b = id(x + dx, y + dy);
        if (a < 0 || b < 0 || !covered(flat, x, y) || !covered(flat, x + dx, y + dy)) continue;
        const double errorStep = std::fabs(error(x, y) - error(x + dx, y + dy));
        if (a == b) {
          errorStepWithin += errorStep, ++within;
          continue;
        }
        errorStepAcross += errorStep, ++across;
        for (const auto& [name, plane] : Y)
          steps[name] += std::fabs(plane[std::size_t(y) * w + x] - plane[std::size_t(y + dy) * w + x + dx]);
      }
  nlohmann::json stepJson;
  for (auto& [name, sum] : steps) stepJson[name] = sum / double(std::max<std::size_t>(across, 1));
  errorStepAcross /= double(std::max<std::size_t>(across, 1));
  errorStepWithin /= double(std::max<std::size_t>(within, 1));

  double edgeError = 0, farError = 0;
  std::size_t edgePixels = 0, farPixels = 0;
  for (int y = 3; y + 3 < h; ++y)
    for (int x = 3; x + 3 < w; ++x) {
      const std::int64_t t = id(x, y);
      if (t < 0 || !covered(flat, x, y) || !covered(reference, x, y)) continue;
      const bool edge = id(x - 1, y) != t || id(x + 1, y) != t || id(x, y - 1) != t || id(x, y + 1) != t;
      bool far = true;
      for (int j = -3; j <= 3 && far; ++j)
        for (int i = -3; i <= 3 && far; ++i) far = id(x + i, y + j) == t;
      if (edge) edgeError += std::fabs(error(x, y)), ++edgePixels;
      if (far) farError += std::fabs(error(x, y)), ++farPixels;
    }
  const double edgeMean = edgeError / double(std::max<std::size_t>(edgePixels, 1));
  const double farMean = farError / double(std::max<std::size_t>(farPixels, 1));
  const double stepRatio = stepJson["flat"].get<double>() / stepJson["exact"].get<double>();
  const double concentration = errorStepAcross / errorStepWithin;
  return {.claim = "flat shading shows the mesh",
          .criterion =
              "flat's mean luminance step across triangle edges is at least 3x the exact image's there, "
              "and its error changes at least 3x as much across an edge as between neighbours on one triangle",
          .holds = stepRatio >= 3 && concentration >= 3,
          .verdict = std::nullopt,
          .numbers = {{"pixel_pairs_across_edges", across},
                      {"pixel_pairs_within_triangles", within},
                      {"mean_luminance_step_across_edges", stepJson},
                      {"flat_step_over_exact_step", stepRatio},
                      {"flat_error_step_across_edges", errorStepAcross},
                      {"flat_error_step_within_triangles", errorStepWithin},
                      {"error_step_across_over_within", concentration},
                      {"flat_mean_abs_error_next_to_edges", edgeMean},
                      {"flat_mean_abs_error_far_from_edges", farMean}},
          .measure = {"/flat_step_over_exact_step", 3}};
}

// Claim (figs. 9 and 12): Gouraud shading shows Mach bands at the triangle edges; Phong shading
// weakens them. Mach bands are seen where the luminance's gradient, not its value, is discontinuous
// (Ratliff, "Mach Bands", 1965; Lotto, Williams and Purves, PNAS 96(9), 1999): Gouraud's colour
// is continuous across an edge but its slope is not. Along rows and columns, over four pixels
// a, b | c, d with an edge between b and c (a, b on one triangle, c, d on another), the change of
// slope (app/studies/slope_change.hpp); the same over four pixels on one triangle as the baseline.
Claim machBands(const scene::Scene& matte, const scene::Image& reference,
                const std::map<std::string, scene::Image>& images) {
  std::vector<std::int64_t> region = triangleIds(matte);
  for (std::size_t p = 0; p < region.size(); ++p)
    if (!covered(reference, int(p % std::size_t(reference.width())), int(p / std::size_t(reference.width()))))
      region[p] = -1;
  std::map<std::string, SlopeChange> change = {{"exact", slopeChange(luminance(reference), region, reference.width())}};
  for (const auto& [name, image] : images) change[name] = slopeChange(luminance(image), region, reference.width());
  nlohmann::json json;
  for (const auto& [name, c] : change)
    json[name] = {{"slope_change_across_edges", c.across},
                  {"slope_change_within_triangles", c.within},
                  {"sharpness_across_edges", c.sharpness}};
  const auto ratio = [&](const char* name) { return change[name].across / change["exact"].across; };
  return {.claim = "Gouraud shading shows Mach bands at the triangle edges, Phong shading weakens them",
          .criterion =
              "the mean change of luminance slope across triangle edges (matte sphere) is at least 3x the "
              "exact image's there under Gouraud shading, and less under Phong shading than under Gouraud",
          .holds = ratio("gouraud") >= 3 && ratio("phong") < ratio("gouraud"),
          .verdict = std::nullopt,
          .numbers = {{"quadruples_across_edges", change["exact"].acrossCount},
                      {"quadruples_within_triangles", change["exact"].withinCount},
                      {"gouraud_over_exact_across_edges", ratio("gouraud")},
                      {"phong_over_exact_across_edges", ratio("phong")},
                      {"flat_over_exact_across_edges", ratio("flat")},
                      {"slope_change", json}},
          .measure = {"/gouraud_over_exact_across_edges", 3}};
}

// Claim 2 (figs. 9 and 10): Gouraud suffices for matte surfaces. Gouraud's interior RMSE against
// exact over Phong's, on the matte sphere and on the sphere with its highlight.
Claim gouraudForMatte(double matteGouraud, double mattePhong, double shinyGouraud, double shinyPhong) {
  const double matte = matteGouraud / mattePhong, shiny = shinyGouraud / shinyPhong;
  return {.claim = "Gouraud shading suffices for matte surfaces",
          .criterion =
              "on the matte sphere Gouraud's interior RMSE is within 2x of Phong's; with the highlight it is "
              "more than 2x Phong's and more than twice the matte ratio",
          .holds = matte <= 2 && shiny > 2 && shiny > 2 * matte,
          .verdict = std::nullopt,
          .numbers = {{"matte",
                       {{"gouraud_rmse", matteGouraud}, {"phong_rmse", mattePhong}, {"gouraud_over_phong", matte}}},
                      {"specular",
                       {{"gouraud_rmse", shinyGouraud}, {"phong_rmse", shinyPhong}, {"gouraud_over_phong", shiny}}}},
          .measure = {"/specular/gouraud_over_phong", 2}};
}

// The specular luminance of one object's pixels in an image with AOVs (0 elsewhere): the
// highlight claims follow one object's highlight, not the brightest pixels of several.
std::vector<double> objectSpecular(const scene::Image& image, int object) {
  std::vector<double> specular = luminance(image, Channel::SpecularR);
  const int id = image.channel("id");
  for (std::size_t p = 0; p < specular.size(); ++p)
    if (image.at(int(p % std::size_t(image.width())), int(p / std::size_t(image.width())), id) != float(object))
      specular[p] = 0;
  return specular;
}

// The highlight of an image: pixels whose specular luminance is above a threshold; its area in
// pixels.
std::size_t highlightArea(const std::vector<double>& specular, double threshold) {
  return std::size_t(std::count_if(specular.begin(), specular.end(), [&](double v) { return v > threshold; }));
}

double peak(const std::vector<double>& specular) { return *std::max_element(specular.begin(), specular.end()); }

// Writes each figure (the image and its strip against the reference) into one folder and keeps
// its record.
class FigureWriter {
 public:
  FigureWriter(const fs::path& folder, std::vector<Figure>& figures) : folder_(folder), figures_(figures) {}

  // Returns the figure's interior RMSE.
  double operator()(int number, const std::string& name, const std::string& title, const scene::Image& reference,
                    const scene::Image& image) const {
    const std::string stem = fmt::format("fig{:02}-{}", number, name);
    scene::writePng(image, folder_ / (stem + ".png"));
    const compare::ComparedImage a{reference, compare::Encoding::Linear, "exact"},
        b{image, compare::Encoding::Linear, name};
    const compare::ImagePair pair(a, b);
    const compare::Comparison c = compare::compareImages(pair, {});
    scene::writePng(compare::strip(pair, compare::heatmap(pair, {}), "|error| against exact"),
                    folder_ / (stem + ".strip.png"), scene::PngValues::Display);
    const compare::ErrorStats& interior = c.stats(compare::Mask::Interior);
    figures_.push_back({.number = number,
                        .title = title,
                        .image = stem + ".png",
                        .strip = stem + ".strip.png",
                        .interiorRmse = interior.rmse,
                        .interiorMax = interior.max,
                        .flipMean = c.metrics[int(compare::Mask::All)].flip->mean,
                        .silhouettePixels = c.metrics[int(compare::Mask::Silhouette)].pixels});
    return interior.rmse;
  }

 private:
  fs::path folder_;
  std::vector<Figure>& figures_;
};

// One image above the other (same width and channels).
scene::Image stacked(const scene::Image& top, const scene::Image& bottom) {
  scene::Image out(top.width(), top.height() + bottom.height(), top.channels());
  std::copy(top.pixels().begin(), top.pixels().end(), out.pixels().begin());
  std::copy(bottom.pixels().begin(), bottom.pixels().end(), out.pixels().begin() + std::ptrdiff_t(top.pixels().size()));
  return out;
}

// Figure 10 as the thesis composes it: the scene three times side by side, turned 0, 1/3 and 2/3
// of the rotation claim's turn, Gouraud-shaded above and Phong-shaded below; beside the exact
// images, stacked the same way.
void rotationComposite(const scene::Scene& shiny, double turnDeg, const FigureWriter& figure, const Raster& raster) {
  const scene::Scene s =
      sideBySide(shiny, 3, [&](scene::Object& o, int k) { o.transform.rotateDeg.y += turnDeg * k / 3; });
  const scene::Image e = exact(s);
  figure(10, "composite",
         fmt::format("Gouraud (above) and Phong (below), turned 0, {:.3g} and {:.3g} degrees", turnDeg / 3,
                     2 * turnDeg / 3),
         stacked(e, e), stacked(raster(s, Shading::Gouraud), raster(s, Shading::Phong)));
}

// How much a technique's error changed between the first turn and another: the RMSE (R, G, B
// pooled) of (t_k − x_k) − (t_0 − x_0), t the technique's image and x the exact one, over the
// pixels all four cover with their 4-neighbours. Where the turn maps the shape onto itself (a
// sphere: x_k = x_0) it is the image's drift against its own first one.
double errorChange(const scene::Image& x0, const scene::Image& t0, const scene::Image& xk, const scene::Image& tk) {
  const auto inside = [&](int x, int y) {
    return covered(x0, x, y) && covered(t0, x, y) && covered(xk, x, y) && covered(tk, x, y);
  };
  double sum = 0;
  std::size_t n = 0;
  for (int y = 1; y + 1 < x0.height(); ++y)
    for (int x = 1; x + 1 < x0.width(); ++x) {
      if (!inside(x, y) || !inside(x - 1, y) || !inside(x + 1, y) || !inside(x, y - 1) || !inside(x, y + 1)) continue;
      for (int c = 0; c < 3; ++c) {
        const double d = (double(tk.at(x, y, c)) - xk.at(x, y, c)) - (double(t0.at(x, y, c)) - x0.at(x, y, c));
        sum += d * d, ++n;
      }
    }
  return n ? std::sqrt(sum / double(n)) : std::numeric_limits<double>::quiet_NaN();
}

// Claim 3 (fig. 10): over a turn of about one triangle's width (claim_scenes.hpp; for the thesis'
// sphere one segment, 18°), Gouraud's highlight changes shape and Phong's does not; the highlight
// followed is the brightest object's, every object turning about its own y axis. Each is
// measured against the exact image at the same turn (which, for a sphere, does not change): its
// highlight's area less the exact one's, its highlight's centroid offset from the exact one's, and
// how much its error image changes from the first turn (errorChange).
Claim highlightUnderRotation(const scene::Scene& shiny, const FigureWriter& figure, const Raster& raster) {
  // The object whose highlight is followed: the one with the brightest exact specular pixel.
  const scene::Image start = exact(shiny, true);
  const std::vector<double> startSpecular = luminance(start, Channel::SpecularR);
  const auto brightest =
      std::size_t(std::max_element(startSpecular.begin(), startSpecular.end()) - startSpecular.begin());
  const int object = int(start.at(int(brightest % std::size_t(start.width())),
                                  int(brightest / std::size_t(start.width())), start.channel("id")));
  const double turnDeg = rotationTurnDeg(shiny.objects.at(std::size_t(object)));
  // Each highlight's shape above half its own peak: Gouraud's peak is lower than the exact one's,
  // and above the exact half-peak it may have no area at all.
  const auto shapeOf = [&](const std::vector<double>& specular, int width) {
    return highlightShape(specular, width, 0.5 * peak(specular));
  };
  std::map<std::string, std::vector<double>> offsets, eccentricities, orientations, areas, drift;
  std::vector<double> exactAreas;
  nlohmann::json rows = nlohmann::json::array();
  std::map<std::string, scene::Image> first;
  scene::Image firstExact;
  for (int k = 0; k <= 5; ++k) {
    const double degrees = turnDeg * k / 6;
    const scene::Scene s = rotated(shiny, degrees);
    const scene::Image exactAov = exact(s, true);
    if (k == 0) firstExact = exactAov;
    const std::vector<double> exactSpecular = objectSpecular(exactAov, object);
    const double threshold = 0.5 * peak(exactSpecular);
    exactAreas.push_back(double(highlightArea(exactSpecular, threshold)));
    const HighlightShape exactShape = shapeOf(exactSpecular, exactAov.width());
    nlohmann::json row = {{"rotation_deg", degrees},
                          {"exact_highlight",
                           {{"area_px", exactShape.area},
                            {"centroid", {exactShape.x, exactShape.y}},
                            {"orientation_deg", exactShape.orientationDeg},
                            {"eccentricity", exactShape.eccentricity}}}};
    for (const auto& [name, shading] : {std::pair{"gouraud", Shading::Gouraud}, std::pair{"phong", Shading::Phong}}) {
      const scene::Image image = raster(s, shading, true);
      const std::vector<double> specular = objectSpecular(image, object);
      areas[name].push_back(double(highlightArea(specular, threshold)) - exactAreas.back());
      if (k == 0) first[name] = image;
      drift[name].push_back(errorChange(firstExact, first[name], exactAov, image));
      const HighlightShape shape = shapeOf(specular, image.width());
      offsets[name].push_back(std::hypot(shape.x - exactShape.x, shape.y - exactShape.y));
      eccentricities[name].push_back(shape.eccentricity);
      orientations[name].push_back(shape.orientationDeg);
      row[name] = {{"highlight_area_less_exact_px", areas[name].back()},
                   {"error_change_against_first_turn", drift[name].back()},
                   {"rmse_against_exact", interiorRmse(exactAov, image)},
                   {"own_half_peak_highlight",
                    {{"area_px", shape.area},
                     {"centroid_offset_px", offsets[name].back()},
                     {"orientation_deg", shape.orientationDeg},
                     {"eccentricity", shape.eccentricity},
                     {"peak_over_exact_peak", peak(specular) / peak(exactSpecular)}}}};
      if (name == std::string("gouraud") && (k == 0 || k == 2 || k == 4))
        figure(10, fmt::format("gouraud-rot{}", k / 2),
               fmt::format("Gouraud shading with specular, turned {:.3g} degrees", degrees), exactAov, image);
    }
    rows.push_back(row);
  }
  rotationComposite(shiny, turnDeg, figure, raster);
  const auto spreadOf = [](const std::vector<double>& v) {
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    return *hi - *lo;
  };
  const auto maxOf = [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); };
  const double exactArea = std::max(1.0, median(exactAreas));
  const double gouraudSpread = spreadOf(areas["gouraud"]) / exactArea,
               phongSpread = spreadOf(areas["phong"]) / exactArea;
  const double gouraudMoves = spreadOf(offsets["gouraud"]), phongMoves = spreadOf(offsets["phong"]);
  const double gouraudDrift = maxOf(drift["gouraud"]), phongDrift = maxOf(drift["phong"]);
  return {.claim = "Gouraud's highlight changes shape as the object rotates, Phong's does not",
          .criterion =
              "over a turn of one triangle's width, each against the exact image at the same turn: the "
              "spread (max − min) of Gouraud's highlight area less the exact one's is at least 3x Phong's, "
              "Gouraud's error image changes at least 3x as much (RMSE against the first turn's), and its "
              "highlight (above half its own peak) moves at least 3x as far: the spread of its centroid's "
              "offset from the exact highlight's",
          .holds = gouraudSpread >= 3 * phongSpread && gouraudDrift >= 3 * phongDrift && gouraudMoves >= 3 * phongMoves,
          .verdict = std::nullopt,
          .numbers = {{"object", shiny.objects[std::size_t(object)].name},
                      {"turn_deg", turnDeg},
                      {"exact_highlight_area_px", exactArea},
                      {"gouraud_max_centroid_offset_px", maxOf(offsets["gouraud"])},
                      {"phong_max_centroid_offset_px", maxOf(offsets["phong"])},
                      {"gouraud_centroid_offset_spread_px", gouraudMoves},
                      {"gouraud_over_phong_centroid_spread", gouraudMoves / phongMoves},
                      {"phong_centroid_offset_spread_px", phongMoves},
                      {"gouraud_orientation_spread_deg", spreadOf(orientations["gouraud"])},
                      {"phong_orientation_spread_deg", spreadOf(orientations["phong"])},
                      {"gouraud_eccentricity_spread", spreadOf(eccentricities["gouraud"])},
                      {"phong_eccentricity_spread", spreadOf(eccentricities["phong"])},
                      {"gouraud_area_spread_over_exact_area", gouraudSpread},
                      {"phong_area_spread_over_exact_area", phongSpread},
                      {"gouraud_max_error_change", gouraudDrift},
                      {"phong_max_error_change", phongDrift},
                      {"rotations", rows}},
          .measure = {"/gouraud_over_phong_centroid_spread", 3}};
}

// Claim 4: the Blinn-Phong exponent whose highlight best matches Phong's, fitted on the exact
// sphere (golden-section search on log n over the specular term's RMSE).
Claim blinnExponentFit(const scene::Scene& shiny) {
  nlohmann::json fits = nlohmann::json::array();
  bool holds = true;
  for (double phongExponent : {10.0, 30.0, 100.0}) {
    scene::Scene s = shiny;
    for (scene::Object& o : s.objects) o.material.shininess = phongExponent;
    s.lightingModel = scene::LightingModel::Phong;
    const scene::Image target = exact(s, true);
    int spec[3];
    for (int c = 0; c < 3; ++c) spec[c] = target.channel(scene::channelName(Channel(offset(Channel::SpecularR) + c)));
    const auto cost = [&](double logN) {
      scene::Scene blinn = s;
      blinn.lightingModel = scene::LightingModel::BlinnPhong;
      for (scene::Object& o : blinn.objects) o.material.shininess = std::exp(logN);
      const scene::Image image = exact(blinn, true);
      double sum = 0;
      std::size_t n = 0;
      for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
          if (!covered(image, x, y)) continue;
          for (int c : spec) sum += std::pow(double(image.at(x, y, c)) - double(target.at(x, y, c)), 2), ++n;
        }
      return std::sqrt(sum / double(n));
    };
    double lo = std::log(phongExponent / 2), hi = std::log(phongExponent * 16);
    const double g = (std::sqrt(5.0) - 1) / 2;
    double a = hi - g * (hi - lo), b = lo + g * (hi - lo), fa = cost(a), fb = cost(b);
    for (int i = 0; i < 40 && hi - lo > 1e-4; ++i) {
      if (fa < fb)
        hi = b, b = a, fb = fa, a = hi - g * (hi - lo), fa = cost(a);
      else
        lo = a, a = b, fa = fb, b = lo + g * (hi - lo), fb = cost(b);
    }
    const double fitted = std::exp(0.5 * (lo + hi));
    const double sameExponentRmse = cost(std::log(phongExponent)), fittedRmse = cost(std::log(fitted));
    holds = holds && fitted >= 2 * phongExponent && fittedRmse < sameExponentRmse;
    fits.push_back({{"phong_exponent", phongExponent},
                    {"fitted_blinn_exponent", fitted},
                    {"ratio", fitted / phongExponent},
                    {"specular_rmse_at_fitted", fittedRmse},
                    {"specular_rmse_with_phong_exponent", sameExponentRmse}});
  }
  return {.claim = "Blinn-Phong needs a different exponent than Phong for the same highlight",
          .criterion =
              "the best-matching Blinn-Phong exponent is at least twice Phong's and matches better than "
              "Phong's own exponent (the known relation: n_blinn ≈ 4 n_phong)",
          .holds = holds,
          .verdict = std::nullopt,
          .numbers = {{"known_ratio", 4}, {"fits", fits}},
          .measure = {"/fits/1/ratio", 2}};
}

// RMSE (R, G, B pooled) against `reference` over the pixels where both images (with AOVs) see
// object `k`, and so do their 4-neighbours: one object's error, away from its silhouette.
double objectRmse(const scene::Image& reference, const scene::Image& test, int k) {
  const int id = reference.channel("id"), w = reference.width(), h = reference.height();
  const auto sees = [&](int x, int y) { return reference.at(x, y, id) == float(k) && test.at(x, y, id) == float(k); };
  double sum = 0;
  std::size_t n = 0;
  for (int y = 1; y + 1 < h; ++y)
    for (int x = 1; x + 1 < w; ++x) {
      if (!sees(x, y) || !sees(x - 1, y) || !sees(x + 1, y) || !sees(x, y - 1) || !sees(x, y + 1)) continue;
      for (int c = 0; c < 3; ++c) sum += std::pow(double(test.at(x, y, c)) - double(reference.at(x, y, c)), 2), ++n;
    }
  return n ? std::sqrt(sum / double(n)) : std::numeric_limits<double>::quiet_NaN();
}

std::vector<std::uint8_t> coverage(const scene::Image& image) {
  std::vector<std::uint8_t> mask(std::size_t(image.width()) * image.height());
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) mask[std::size_t(y) * image.width() + x] = covered(image, x, y);
  return mask;
}

// Claim (fig. 12): under Phong shading the mesh can no longer be seen, but for its outline. Inside,
// Phong's luminance step across triangle edges against the exact image's there (claim 1's
// measurement, `steps`); at the silhouette, the Hausdorff distance between the pixels the exact
// sphere and the tessellated one cover. It does not apply to a scene of meshes alone: a mesh's
// exact surface is the mesh (reference.hpp, Surface::Exact), its outline the polygonal one.
Claim phongOutline(const scene::Scene& shiny, const scene::Image& shinyExact, const scene::Image& shinyPhong,
                   const nlohmann::json& steps) {
  const OutlineDeviation outline = outlineDeviation(coverage(shinyExact), coverage(shinyPhong), shinyExact.width());
  const double stepRatio = steps["phong"].get<double>() / steps["exact"].get<double>();
  const bool applies = std::any_of(shiny.objects.begin(), shiny.objects.end(), [](const scene::Object& o) {
    return !std::holds_alternative<scene::MeshShape>(o.shape);
  });
  Claim c{.claim = "under Phong shading the mesh is no longer seen inside the outline, but the outline stays polygonal",
          .criterion =
              "Phong's mean luminance step across triangle edges is within 1.5x the exact image's (matte "
              "sphere, claim 1), and its outline lies at least 2 px (Hausdorff distance) from the exact "
              "sphere's: one pixel is what any two coverages of one outline may differ by",
          .holds = stepRatio <= 1.5 && outline.hausdorffPx >= 2,
          .verdict = std::nullopt,
          .numbers = {{"phong_step_over_exact_step", stepRatio},
                      {"outline_hausdorff_px", outline.hausdorffPx},
                      {"outline_pixels_differing", outline.differing}},
          .measure = {"/outline_hausdorff_px", 2}};
  if (!applies) {
    c.holds = true, c.verdict = Verdict::NotApplicable;
    c.numbers["not_applicable"] = "the scene has no analytic shape: a mesh's exact outline is its polygonal one";
  }
  return c;
}

// Claim 5: the hybrid the thesis proposes (Gouraud for the matte objects, Phong for the specular
// ones; thesis-hybrid.json's per-object "shading") keeps Phong's accuracy where it matters and
// costs less than Phong everywhere. Its error per object against all-Phong's and all-Gouraud's,
// and its frame time against theirs from alternated runs (medians, bootstrap 95 % intervals).
Claim hybridShading(const scene::Scene& s, const Raster& raster, int rounds) {
  const scene::Image reference = exact(s, true);
  const std::vector<std::pair<std::string, Shading>> techniques = {
      {"gouraud", Shading::Gouraud}, {"phong", Shading::Phong}, {"hybrid", Shading::Scene}};
  std::vector<std::function<double()>> runs;
  nlohmann::json error;
  std::map<std::string, std::vector<double>> objectError;
  for (const auto& [name, shading] : techniques) {
    const scene::Image image = raster(s, shading, true);
    error[name]["interior_rmse"] = interiorRmse(reference, image);
    for (std::size_t k = 0; k < s.objects.size(); ++k) {
      objectError[name].push_back(objectRmse(reference, image, int(k)));
      error[name]["object_rmse"][s.objects[k].name] = objectError[name].back();
    }
    realtime::RasterOptions o;
    o.shading = shading;
    runs.push_back(timedFrame(s, o, raster.backend()).run);
  }
  const std::vector<std::vector<double>> times = alternatedTimes(runs, rounds);
  nlohmann::json frame;
  for (std::size_t t = 0; t < techniques.size(); ++t) frame[techniques[t].first + "_median_ms"] = median(times[t]);
  const RatioInterval overPhong = medianRatio(times[2], times[1]), overGouraud = medianRatio(times[2], times[0]);
  // The per-object criterion: Phong's pixels on each specular object, within 2x of Phong's error
  // on each matte one (the Gouraud-for-matte criterion, claim 2).
  bool accurate = true;
  for (std::size_t k = 0; k < s.objects.size(); ++k) {
    const double hybrid = objectError["hybrid"][k], phong = objectError["phong"][k];
    accurate = accurate && (s.objects[k].shading == scene::Technique::Phong ? hybrid == phong : hybrid <= 2 * phong);
  }
  return {
      .claim = "the hybrid (Gouraud for matte objects, Phong for specular ones) keeps Phong's accuracy at less cost",
      .criterion =
          "on each specular object the hybrid's error is all-Phong's, on each matte one within 2x of it; "
          "its frame time over all-Phong's: median ratio of alternated runs, bootstrap 95 % interval below 1",
      .holds = accurate,
      .verdict = accurate ? costsLess(overPhong) : Verdict::Contradicts,
      .numbers = {{"scene", s.file.filename().string()},
                  {"backend", raster.backend()},
                  {"rounds", rounds},
                  {"error_against_exact", error},
                  {"frame", frame},
                  {"hybrid_over_phong", ratioJson(overPhong)},
                  {"costs_less_than_phong", scene::nameOf(kVerdictNames, costsLess(overPhong))},
                  {"hybrid_over_gouraud", ratioJson(overGouraud)}},
      .measure = {"/hybrid_over_phong/median_ratio", 1}};
}

// Each of the thesis' definitions on the specular sphere, against the exact one, for the
// techniques it changes.
std::vector<DefinitionCost> definitionCosts(const scene::Scene& shiny, const scene::Image& shinyExact,
                                            const Raster& raster) {
  struct Departure {
    const char *variant, *value;
    scene::Variants variants;
    std::vector<Shading> techniques;
  };
  using scene::FlatNormal, scene::VertexNormals, scene::PhongNormal;
  const Departure departures[] = {{"flat_normal",
                                   "provoking-vertex",
                                   {FlatNormal::Provoking, VertexNormals::Own, PhongNormal::Renormalized},
                                   {Shading::Flat}},
                                  {"vertex_normals",
                                   "face-average",
                                   {FlatNormal::Face, VertexNormals::FaceAverage, PhongNormal::Renormalized},
                                   {Shading::Gouraud, Shading::Phong}},
                                  {"phong_normal",
                                   "interpolated",
                                   {FlatNormal::Face, VertexNormals::Own, PhongNormal::Interpolated},
                                   {Shading::Phong}}};
  std::vector<DefinitionCost> costs;
  for (const Departure& d : departures) {
    scene::Scene thesis = shiny;
    thesis.variants = d.variants;
    for (scene::Object& o : thesis.objects) o.vertexNormals = d.variants.vertexNormals;
    for (const Shading technique : d.techniques)
      costs.push_back({d.variant, d.value, realtime::shadingName(technique),
                       interiorRmse(shinyExact, raster(shiny, technique)),
                       interiorRmse(shinyExact, raster(thesis, technique))});
  }
  return costs;
}

std::string markdown(const ThesisFigures& r) {
  std::string md =
      "# The thesis' figures, regenerated\n\n| fig. | what | image | beside exact | interior RMSE | FLIP mean "
      "|\n|---|---|---|---|---|---|\n";
  for (const Figure& f : r.figures)
    md += fmt::format("| {} | {} | [png]({}) | [strip]({}) | {:.3g} | {:.4f} |\n", f.number, f.title, f.image, f.strip,
                      f.interiorRmse, f.flipMean);
  md +=
      "\n## The thesis' definitions, and what each costs against the exact sphere\n\n| variant | technique | "
      "valo's RMSE | the thesis' RMSE | ratio |\n|---|---|---|---|---|\n";
  for (const DefinitionCost& d : r.definitions)
    md += fmt::format("| `{}: {}` | {} | {:.4g} | {:.4g} | {:.2f} |\n", d.variant, d.value, d.technique, d.valoRmse,
                      d.thesisRmse, d.thesisRmse / d.valoRmse);
  md += fmt::format("\n## What the claims were measured on ({} triangles)\n\n", r.triangles);
  for (const auto& [role, how] : r.scenes.items()) md += fmt::format("- **{}**: {}\n", role, how.get<std::string>());
  md += fmt::format("\n## The claims, measured\n\nEach number below is reproduced by `{}`.\n\n", r.command);
  for (const Claim& c : r.claims)
    md += fmt::format("- **{}**: {}{}. Criterion: {}.\n  Numbers: `{}`\n", c.claim,
                      scene::nameOf(kVerdictNames, c.verdictOf()), c.holds ? "" : " (DOES NOT HOLD)", c.criterion,
                      c.numbers.dump());
  return md;
}

// The claims' scenes at the options' size and tessellation: the thesis' spheres from data/, or
// those derived from the options' scene (claim_scenes.hpp).
ClaimScenes claimScenes(const fs::path& dataDir, const scene::DataPath& dataPath, const FiguresOptions& options) {
  const auto load = [&](const fs::path& file) {
    scene::Scene s = scene::loadScene(file, dataPath);
    if (options.width > 0) s.camera.width = options.width, s.camera.height = options.height;
    for (scene::Object& o : s.objects)
      if (options.tessellation > 0 && !std::holds_alternative<scene::MeshShape>(o.shape))
        o.tessellation = scene::tessellationForSegments(o.shape, options.tessellation);
    return s;
  };
  if (!options.scene.empty()) {
    ClaimScenes c = deriveClaimScenes(load(options.scene));
    c.derivation["scene"] = options.scene.string();
    return c;
  }
  const fs::path scenes = dataDir / "scenes";
  ClaimScenes c{.specular = load(scenes / "thesis-sphere.json"),
                .matte = load(scenes / "thesis-sphere-matte.json"),
                .hybrid = load(scenes / "thesis-hybrid.json"),
                .derivation = {{"scene", "data/scenes/thesis-sphere.json"},
                               {"specular", "data/scenes/thesis-sphere.json"},
                               {"matte", "data/scenes/thesis-sphere-matte.json"},
                               {"hybrid", "data/scenes/thesis-hybrid.json"}}};
  return c;
}

}  // namespace

bool ThesisFigures::allHold() const {
  return std::all_of(claims.begin(), claims.end(), [](const Claim& c) { return c.holds; });
}

nlohmann::json toJson(const ThesisFigures& r) {
  nlohmann::json figures = nlohmann::json::array(), claims = nlohmann::json::array();
  for (const Figure& f : r.figures)
    figures.push_back({{"figure", f.number},
                       {"title", f.title},
                       {"image", f.image},
                       {"strip", f.strip},
                       {"interior_rmse", compare::jsonNumber(f.interiorRmse)},
                       {"interior_max", compare::jsonNumber(f.interiorMax)},
                       {"silhouette_pixels", f.silhouettePixels},
                       {"flip_mean", compare::jsonNumber(f.flipMean)}});
  for (const Claim& c : r.claims)
    claims.push_back(
        {{"claim", c.claim},
         {"criterion", c.criterion},
         {"holds", c.holds},
         {"verdict", scene::nameOf(kVerdictNames, c.verdictOf())},
         {"command", r.command},
         {"measure",
          {{"pointer", c.measure.pointer}, {"value", compare::jsonNumber(c.measured())}, {"bound", c.measure.bound}}},
         {"numbers", c.numbers}});
  nlohmann::json definitions = nlohmann::json::array();
  for (const DefinitionCost& d : r.definitions)
    definitions.push_back({{"variant", d.variant},
                           {"value", d.value},
                           {"technique", d.technique},
                           {"valo_interior_rmse", compare::jsonNumber(d.valoRmse)},
                           {"thesis_interior_rmse", compare::jsonNumber(d.thesisRmse)}});
  return {{"schema", "valo.figures/1"}, {"command", r.command}, {"figures", figures}, {"claims", claims},
          {"definitions", definitions}, {"vectors", r.vectors}, {"scenes", r.scenes}, {"triangles", r.triangles}};
}

ThesisFigures thesisFigures(const fs::path& dataDir, const scene::DataPath& dataPath, const fs::path& out,
                            const FiguresOptions& options) {
  const Raster raster(options.backend);
  const ClaimScenes scenes = claimScenes(dataDir, dataPath, options);
  const scene::Scene &shiny = scenes.specular, &matte = scenes.matte;
  fs::create_directories(out);
  ThesisFigures result;
  result.command = fmt::format("valo figures -o OUT --backend {} --rounds {}", options.backend, options.rounds);
  if (!options.scene.empty()) result.command += fmt::format(" --scene {}", options.scene.string());
  if (options.tessellation > 0) result.command += fmt::format(" --tessellation {}", options.tessellation);
  if (options.width > 0) result.command += fmt::format(" --size {}x{}", options.width, options.height);
  result.scenes = scenes.derivation;
  for (const scene::Object& o : shiny.objects) result.triangles += std::size_t(scene::objectTriangles(o));
  const FigureWriter figure(out, result.figures);

  const scene::Image shinyExact = exact(shiny), matteExact = exact(matte);
  figure(1, "wireframe", "The surface as triangles", shinyExact, raster(shiny, Shading::Wireframe));
  figure(3, "unlit", "Unlit: one colour, no shape", shinyExact, raster(shiny, Shading::Unlit));
  std::map<std::string, scene::Image> matteImages = {{"flat", raster(matte, Shading::Flat)},
                                                     {"gouraud", raster(matte, Shading::Gouraud)},
                                                     {"phong", raster(matte, Shading::Phong)}};
  figure(7, "flat-matte", "Flat shading without specular", matteExact, matteImages["flat"]);
  const double matteGouraud =
      figure(9, "gouraud-matte", "Gouraud shading without specular", matteExact, matteImages["gouraud"]);
  const double mattePhong = interiorRmse(matteExact, matteImages["phong"]);
  const double shinyPhong = figure(12, "phong", "Phong shading", shinyExact, raster(shiny, Shading::Phong));
  const double shinyGouraud = interiorRmse(shinyExact, raster(shiny, Shading::Gouraud));

  result.claims.push_back(meshVisibility(matte, matteExact, matteImages));
  result.claims.push_back(machBands(matte, matteExact, matteImages));
  result.claims.push_back(gouraudForMatte(matteGouraud, mattePhong, shinyGouraud, shinyPhong));
  result.claims.push_back(highlightUnderRotation(shiny, figure, raster));
  result.claims.push_back(phongOutline(shiny, shinyExact, raster(shiny, Shading::Phong),
                                       result.claims[0].numbers["mean_luminance_step_across_edges"]));
  result.claims.push_back(blinnExponentFit(shiny));
  result.definitions = definitionCosts(shiny, shinyExact, raster);
  try {
    const LightingVectors vectors = lightingVectors(shiny);
    drawLightingVectors(shiny, vectors, out / "vectors.png");
    result.vectors = toJson(vectors);
  } catch (const std::invalid_argument& e) {
    result.vectors = {{"not_drawn", e.what()}};
  }
  for (Claim& c : thesisCosts(shiny, {options.backend, options.rounds})) result.claims.push_back(std::move(c));
  result.claims.push_back(hybridShading(scenes.hybrid, raster, options.rounds));

  scene::writeTextAtomically(out / "figures.json", toJson(result).dump(2) + "\n");
  scene::writeTextAtomically(out / "figures.md", markdown(result));
  return result;
}

}  // namespace valo::studies
