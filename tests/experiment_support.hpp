// Helpers of the tests that run whole experiments (run/experiment.hpp).
#pragma once

#include <vector>

#include "run/experiment.hpp"

namespace srse::test {

/// The mean over trials first..last (1-based, inclusive) of the per-trial mean steps.
inline double mean_over(const std::vector<TrialStats>& s, int first, int last) {
  double sum = 0;
  for (int t = first; t <= last; ++t) sum += s[t - 1].mean;
  return sum / (last - first + 1);
}

}  // namespace srse::test
