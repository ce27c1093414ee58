#pragma once
// Variance-aware gating of a stochastic renderer (a path tracer, TAA, any renderer whose frames
// are random samples of the image): N frames against valo's exact reference. At each pixel and
// each of R, G, B a t-test asks whether the frames' mean could be the reference's value, so the
// noise is judged by its own variance rather than by a threshold (docs/gating.md, "Stochastic
// renderers"). Jung, Stuart, Hanika and Dachsbacher (JCGT 9(2), 2020, "Detecting Bias in Monte
// Carlo Renderers using Welch's t-test") compare two sets of frames with Welch's test; the
// reference here is exact, with no variance of its own, and Welch's statistic with one variance
// 0 is the one-sample t with N − 1 degrees of freedom. The 3 × pixels tests are corrected for
// multiple comparison by Šidák's α' = 1 − (1 − α)^(1/m): an unbiased renderer fails with
// probability α at most, whatever the image's size.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "compare/image_pair.hpp"

namespace valo::compare {

struct BiasStats {
  int frames = 0;
  double alpha = 0;          // the chance asked for that an unbiased image fails
  double threshold = 0;      // the p-value below which one test rejects (Šidák)
  std::size_t tests = 0;     // pixel × channel tests
  std::size_t rejected = 0;  // tests that rejected
  std::size_t pixels = 0;    // pixels with a test that rejected
  double fraction = 0;       // of the image's pixels
  double minP = 1;           // the smallest p-value, at minX, minY
  int minX = -1, minY = -1;
};

// P(|T| ≥ |t|) for Student's t with `dof` degrees of freedom (the regularized incomplete beta
// function I_x(dof/2, 1/2) at x = dof / (dof + t²), by its continued fraction).
double studentTwoSided(double t, double dof);

// `frames` (at least 2) against `reference`, each taken as ImagePair takes an image (linear
// colour, display images decoded). A pixel whose frames all equal the reference passes; a
// constant other value, or a non-finite one, rejects with p = 0. Throws scene::InputError for
// a frame whose size or channels do not match. The pixels where `leftOut` (one byte a pixel, or
// empty) is non-zero are not tested: neither counted in the tests nor in the fraction.
BiasStats biasTest(const ComparedImage& reference, const std::vector<ComparedImage>& frames, double alpha,
                   const std::vector<std::uint8_t>& leftOut = {});

}  // namespace valo::compare
