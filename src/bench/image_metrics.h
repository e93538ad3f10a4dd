// Error and agreement measures between images of one scene: relMSE and MSE against a
// reference, and the agreement of two converged images by the means of 8x8 pixel blocks.
// They compare renderers (octrace bench --cycles), so every figure is over all pixels and
// the three channels.
#pragma once
#include "image/image.h"

namespace ot::bench {

// mean((x - ref)^2 / (ref^2 + 0.01)) over pixels and channels; the 0.01 keeps dark pixels
// from dominating. Throws ot::Error when the sizes differ.
double rel_mse(const Image& x, const Image& ref);
double mse(const Image& x, const Image& ref);

// The relative difference of a and b per block of block x block pixels (channel mean of
// the block's mean): (a - b) / ((a + b) / 2), over blocks where either is above 1e-3.
struct Agreement {
  double median = 0.0;  // of |difference|
  double p95 = 0.0;     // 95th percentile of |difference|
  double mean = 0.0;    // signed: above 0 where a is brighter
  int blocks = 0;
};
Agreement block_agreement(const Image& a, const Image& b, int block = 8);

// The pixel-wise mean of two images of one size.
Image mean_image(const Image& a, const Image& b);

}  // namespace ot::bench
