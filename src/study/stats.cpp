// Medians with order-statistic intervals and the Wilcoxon signed-rank test (study.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "inshape/error.hpp"
#include "inshape/study.hpp"

namespace inshape::study {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

double median_sorted(const std::vector<double>& v) {
  const std::size_t n = v.size();
  if (n == 0) return kNaN;
  if (n % 2 == 1) return v[n / 2];
  const double a = v[n / 2 - 1], b = v[n / 2];
  if (std::isinf(a) || std::isinf(b)) return a == b ? a : (std::isinf(b) ? b : a);
  return 0.5 * (a + b);
}

// P(Binomial(n, 1/2) <= k), summed in log space (n up to millions stays finite).
double binomial_half_cdf(std::size_t n, std::size_t k) {
  double sum = 0;
  const double ln2n = static_cast<double>(n) * std::log(2.0);
  for (std::size_t i = 0; i <= k; ++i)
    sum += std::exp(std::lgamma(double(n) + 1) - std::lgamma(double(i) + 1) - std::lgamma(double(n - i) + 1) - ln2n);
  return sum;
}

double normal_sf(double z) { return 0.5 * std::erfc(z / std::sqrt(2.0)); }
}  // namespace

MedianInterval median_interval(std::vector<double> v) {
  for (double x : v)
    if (std::isnan(x)) throw InvalidArgument("v", "NaN", "numbers", "median_interval: a value is NaN");
  std::sort(v.begin(), v.end());
  MedianInterval r;
  r.n = v.size();
  r.median = median_sorted(v);
  r.lo = r.hi = kNaN;
  const std::size_t n = v.size();
  // l: the largest rank with P(B <= l - 1) <= 0.025.
  std::size_t l = 0;
  while (l + 1 <= n / 2 && binomial_half_cdf(n, l) <= 0.025) ++l;
  if (l >= 1) r.lo = v[l - 1], r.hi = v[n - l];
  return r;
}

WilcoxonResult wilcoxon_signed_rank(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size())
    throw InvalidArgument("b", std::to_string(b.size()), fmt::format("{} values, as a", a.size()), "wilcoxon: a and b must have the same length");
  WilcoxonResult r;
  std::vector<double> all, d;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isnan(a[i]) || std::isnan(b[i])) throw InvalidArgument(std::isnan(a[i]) ? "a" : "b", "NaN", "numbers", "wilcoxon: a value is NaN");
    double di = (std::isinf(a[i]) && a[i] == b[i]) ? 0.0 : a[i] - b[i];
    all.push_back(di);
    if (di != 0.0) d.push_back(di);
  }
  std::sort(all.begin(), all.end());
  r.median_difference = median_sorted(all);
  const std::size_t n = d.size();
  r.n = n;
  if (n == 0) return r;
  std::vector<std::size_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](std::size_t i, std::size_t j) { return std::abs(d[i]) < std::abs(d[j]); });
  std::vector<double> rank(n);
  double tie_term = 0;  // sum (t^3 - t) over tie groups
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j + 1 < n && std::abs(d[idx[j + 1]]) == std::abs(d[idx[i]])) ++j;
    const double avg = 0.5 * (double(i + 1) + double(j + 1));
    for (std::size_t k = i; k <= j; ++k) rank[idx[k]] = avg;
    const double t = double(j - i + 1);
    tie_term += t * t * t - t;
    i = j + 1;
  }
  for (std::size_t i = 0; i < n; ++i) (d[i] > 0 ? r.w_plus : r.w_minus) += rank[i];
  r.statistic = std::min(r.w_plus, r.w_minus);
  r.rank_biserial = (r.w_plus - r.w_minus) / (r.w_plus + r.w_minus);
  const double nn = double(n);
  if (n <= 50 && tie_term == 0) {
    // Exact: the number of sign patterns with W+ = w, by the subset-sum recursion over ranks 1..n.
    const std::size_t top = n * (n + 1) / 2;
    std::vector<double> count(top + 1, 0.0);
    count[0] = 1;
    for (std::size_t k = 1; k <= n; ++k)
      for (std::size_t w = top; w >= k; --w) count[w] += count[w - k];
    const auto t = static_cast<std::size_t>(r.statistic);
    double below = 0;
    for (std::size_t w = 0; w <= t; ++w) below += count[w];
    r.p_value = std::min(1.0, 2.0 * below / std::ldexp(1.0, static_cast<int>(n)));
    r.exact = true;
  } else {
    const double mean = nn * (nn + 1) / 4;
    const double var = nn * (nn + 1) * (2 * nn + 1) / 24 - tie_term / 48;
    const double z = (r.statistic - mean) / std::sqrt(var);
    r.p_value = std::min(1.0, 2.0 * normal_sf(std::abs(z)));
  }
  (void)kInf;
  return r;
}

}  // namespace inshape::study
