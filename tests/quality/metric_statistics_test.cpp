// metric_statistics: percentiles by linear interpolation, non-finite values counted apart and
// ranked worst, worst cells by the metric's direction.
#include "surfgrid/quality/metric_statistics.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace sg::quality;

TEST_CASE("metric_statistics percentiles of 0..100 are the percent values", "[quality]") {
  std::vector<double> v;
  for (int k = 100; k >= 0; --k) v.push_back(k); // unsorted on purpose
  const auto s = metric_statistics(v, *find_metric("skew"), 101, 3);
  CHECK(s.count == 101);
  CHECK(s.non_finite == 0);
  CHECK(s.min == 0);
  CHECK(s.max == 100);
  CHECK(s.mean == Approx(50));
  CHECK(s.p1 == Approx(1));
  CHECK(s.p5 == Approx(5));
  CHECK(s.p50 == Approx(50));
  CHECK(s.p95 == Approx(95));
  CHECK(s.p99 == Approx(99));
  REQUIRE(s.worst.size() == 3);
  CHECK(s.worst[0].value == 100); // skew: high is worse
  CHECK(s.worst[0].i == 0);
  CHECK(s.worst[2].value == 98);
}

TEST_CASE("metric_statistics interpolates between order statistics", "[quality]") {
  const std::vector<double> sorted = {0, 10};
  CHECK(percentile_of_sorted(sorted, 95) == Approx(9.5));
  CHECK(percentile_of_sorted({3.0}, 1) == 3.0);
  CHECK(std::isnan(percentile_of_sorted({}, 50)));
}

TEST_CASE("metric_statistics keeps non-finite and Verdict-infinite values apart", "[quality]") {
  const double inf = std::numeric_limits<double>::infinity();
  // 2 x 3 cells: values by cell (i,j), i fastest.
  const std::vector<double> v = {0.9, 0.5, std::nan(""), 0.7, 1e30, inf};
  const auto s = metric_statistics(v, *find_metric("scaled_jacobian"), 2, 4);
  CHECK(s.count == 3);
  CHECK(s.non_finite == 3);
  CHECK(s.min == 0.5);
  CHECK(s.max == 0.9);
  CHECK(s.mean == Approx(0.7));
  REQUIRE(s.worst.size() == 4);
  // Non-finite first (storage order), then the smallest scaled Jacobian.
  CHECK((s.worst[0].i == 0 && s.worst[0].j == 1));
  CHECK((s.worst[1].i == 0 && s.worst[1].j == 2));
  CHECK((s.worst[2].i == 1 && s.worst[2].j == 2));
  CHECK(s.worst[3].value == 0.5);
  CHECK((s.worst[3].i == 1 && s.worst[3].j == 0));
}

TEST_CASE("metric_statistics ranks far_from_one and far_from_zero metrics", "[quality]") {
  const std::vector<double> ratio = {1.0, 0.25, 3.0, 1.1};
  const auto r = metric_statistics(ratio, *find_metric("length_ratio"), 4, 2);
  CHECK(r.worst[0].value == 0.25); // |log 0.25| > |log 3|
  CHECK(r.worst[1].value == 3.0);
  const std::vector<double> cosines = {0.1, -0.8, 0.5};
  const auto c = metric_statistics(cosines, *find_metric("conformality_angle"), 3, 1);
  CHECK(c.worst[0].value == -0.8);
}

TEST_CASE("metric_statistics with no finite value", "[quality]") {
  const auto s = metric_statistics({std::nan("")}, *find_metric("skew"), 1, 5);
  CHECK(s.count == 0);
  CHECK(std::isnan(s.min));
  CHECK(std::isnan(s.p50));
  CHECK(s.worst.size() == 1);
}
