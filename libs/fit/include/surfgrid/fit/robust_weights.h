// robust_weights: the weights of one iteratively reweighted least-squares step (--robust), for
// data with outliers (Huber 1981; Beaton & Tukey 1974; Holland & Welsch 1977).
//
// In: residuals r_k (model units; point-to-surface distances), the loss. Out: weights in
// [floor, 1] and the robust scale s = 1.4826 median|r| (the MAD, consistent with a Gaussian sigma).
// Huber, c = 1.345 s: w = 1 for |r| <= c, c/|r| beyond. Tukey biweight, c = 4.685 s:
// w = (1 - (r/c)^2)^2 for |r| < c, else 0 (95% efficiency at Gaussian noise for both constants).
// Weights are floored at 1e-6 so that a pole whose data are all outliers keeps a (tiny) weight and
// the system stays positive definite. A scale of 0 (an exact fit to half the points or more) gives
// all weights 1. noexcept apart from allocation. Cost O(m).
#pragma once

#include <vector>

namespace sg::fit {

enum class RobustLoss { None, Huber, Tukey };

struct RobustWeights {
  std::vector<double> weights; // m
  double scale = 0;            // model units
};

RobustWeights robust_weights(const std::vector<double>& residuals, RobustLoss loss);

} // namespace sg::fit
