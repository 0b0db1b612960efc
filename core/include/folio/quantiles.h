#pragma once
// The median and the 90th percentile of a sample, as every report of errors gives them: the
// sorted values' elements at n/2 and min(n-1, 9n/10) (nearest rank, no interpolation); both 0
// for an empty sample.
#include <algorithm>
#include <vector>

namespace folio {

struct MedianP90 {
    double median = 0, p90 = 0;
};

inline MedianP90 median_and_p90(std::vector<double> v) {
    if (v.empty()) return {};
    std::sort(v.begin(), v.end());
    return {v[v.size() / 2], v[std::min(v.size() - 1, v.size() * 9 / 10)]};
}

}  // namespace folio
