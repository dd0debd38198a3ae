#include "inshape/shaper.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "core/detail/check.hpp"
#include "core/detail/vibration.hpp"
#include "inshape/mode.hpp"

namespace inshape {

Shaper::Shaper(std::vector<Impulse> impulses) : impulses_(std::move(impulses)) {
  // The field is the constructor's `impulses`; the problem says which impulse.
  const auto invalid = [](std::string value, std::string allowed, std::string problem) {
    detail::invalid("impulses", std::move(value), std::move(allowed), std::move(problem));
  };
  if (impulses_.empty()) invalid("none", "at least one impulse", "a shaper needs at least one impulse, got none");
  double sum = 0.0, abs_sum = 0.0;
  for (std::size_t i = 0; i < impulses_.size(); ++i) {
    const Impulse& p = impulses_[i];
    if (!std::isfinite(p.amplitude))
      invalid(detail::value_text(p.amplitude), "finite amplitudes",
              fmt::format("amplitude of impulse {} must be finite, got {}", i + 1, p.amplitude));
    if (!std::isfinite(p.time))
      invalid(detail::value_text(p.time), "finite times", fmt::format("time of impulse {} must be finite, got {}", i + 1, p.time));
    if (p.time < 0.0)
      invalid(detail::value_text(p.time), "times >= 0 s", fmt::format("time of impulse {} must be >= 0 s, got {}", i + 1, p.time));
    if (i > 0 && p.time < impulses_[i - 1].time)
      invalid(detail::value_text(p.time), "non-decreasing times",
              fmt::format("times must be non-decreasing, but impulse {} (t = {}) comes before "
                          "impulse {} (t = {})", i + 1, p.time, i, impulses_[i - 1].time));
    sum += p.amplitude;
    abs_sum += std::abs(p.amplitude);
  }
  if (impulses_.front().time != 0.0)
    invalid(detail::value_text(impulses_.front().time), "a first impulse at t = 0 s",
            fmt::format("first impulse must be at t = 0 s, got t = {} (shift all times by "
                        "-{})", impulses_.front().time, impulses_.front().time));
  if (!(std::abs(sum) > 1e-12 * std::max(1.0, abs_sum)))
    invalid(detail::value_text(sum), "amplitudes with a nonzero sum",
            fmt::format("amplitudes must not sum to zero (sum = {}); a shaper passes a "
                        "constant command with gain sum A_i", sum));
}

static std::vector<Impulse> zip(std::span<const double> amplitudes, std::span<const double> times) {
  if (amplitudes.size() != times.size())
    detail::invalid("times", std::to_string(times.size()), fmt::format("{} times, one per amplitude", amplitudes.size()),
                    fmt::format("a shaper's {} amplitudes but {} times; they must pair up", amplitudes.size(), times.size()));
  std::vector<Impulse> out(amplitudes.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {amplitudes[i], times[i]};
  return out;
}

Shaper::Shaper(std::span<const double> amplitudes, std::span<const double> times)
    : Shaper(zip(amplitudes, times)) {}

std::vector<double> Shaper::amplitudes() const {
  std::vector<double> a;
  a.reserve(size());
  for (const Impulse& p : impulses_) a.push_back(p.amplitude);
  return a;
}

std::vector<double> Shaper::times() const {
  std::vector<double> t;
  t.reserve(size());
  for (const Impulse& p : impulses_) t.push_back(p.time);
  return t;
}

double Shaper::sum() const {
  double s = 0.0;
  for (const Impulse& p : impulses_) s += p.amplitude;
  return s;
}

double Shaper::first_moment() const {
  double m = 0.0;
  for (const Impulse& p : impulses_) m += p.amplitude * p.time;
  return m;
}

// Seed eq 2. t_1 = 0, so the sum from i = 2 equals the whole first moment.
double Shaper::normalized_overtravel(double design_period) const {
  detail::require_positive(design_period, "design_period", "s");
  return first_moment() / design_period;
}

// Seed eq 1.
double Shaper::overtravel(double v_stop) const {
  detail::require_finite(v_stop, "v_stop", "m/s");
  return v_stop * first_moment();
}

double Shaper::max_partial_sum() const {
  double s = 0.0, best = -INFINITY;
  for (const Impulse& p : impulses_) best = std::max(best, s += p.amplitude);
  return best;
}

double Shaper::min_partial_sum() const {
  double s = 0.0, best = INFINITY;
  for (const Impulse& p : impulses_) best = std::min(best, s += p.amplitude);
  return best;
}

Shaper Shaper::normalized() const {
  const double s = sum();
  std::vector<Impulse> out = impulses_;
  for (Impulse& p : out) p.amplitude /= s;
  return Shaper(std::move(out));
}

Shaper Shaper::convolve(const Shaper& other) const {
  std::vector<Impulse> out;
  out.reserve(size() * other.size());
  for (const Impulse& a : impulses_)
    for (const Impulse& b : other.impulses_) out.push_back({a.amplitude * b.amplitude, a.time + b.time});
  std::stable_sort(out.begin(), out.end(),
                   [](const Impulse& x, const Impulse& y) { return x.time < y.time; });
  return Shaper(std::move(out)).merged(1e-12);
}

Shaper Shaper::merged(double tolerance) const {
  if (!std::isfinite(tolerance) || tolerance < 0.0)
    detail::invalid("tolerance", detail::value_text(tolerance), "a finite number >= 0 [s]");
  std::vector<Impulse> out;
  std::size_t i = 0;
  while (i < impulses_.size()) {
    // A cluster: consecutive impulses each within `tolerance` of the previous one.
    std::size_t j = i + 1;
    while (j < impulses_.size() && impulses_[j].time - impulses_[j - 1].time <= tolerance) ++j;
    double a = 0.0, moment = 0.0, abs_a = 0.0;
    for (std::size_t k = i; k < j; ++k) {
      a += impulses_[k].amplitude;
      moment += impulses_[k].amplitude * impulses_[k].time;
      abs_a += std::abs(impulses_[k].amplitude);
    }
    double t = impulses_[i].time;
    if (i > 0 && std::abs(a) > 1e-9 * abs_a) t = std::clamp(moment / a, impulses_[i].time, impulses_[j - 1].time);
    if (i == 0 || std::abs(a) > 1e-14) out.push_back({a, t});
    i = j;
  }
  return Shaper(std::move(out));
}

Shaper Shaper::time_scaled(double factor) const {
  detail::require_positive(factor, "factor");
  std::vector<Impulse> out = impulses_;
  for (Impulse& p : out) {
    const double t = p.time * factor;
    // A time that overflows, or a nonzero one that underflows to a denormal or 0 (merging impulses
    // at t = 0 silently), is an error naming the factor, not "time of impulse i must be finite".
    if (p.time > 0 && !(std::isfinite(t) && t >= std::numeric_limits<double>::min()))
      detail::invalid("factor", detail::value_text(factor), "a factor keeping every impulse time a normal double",
                      fmt::format("time scale factor {:g}: impulse time {:g} s becomes {:g} s, outside the normal "
                                  "double range [{:g}, {:g}] (retuned to a mode of unusable frequency?)", factor, p.time,
                                  t, std::numeric_limits<double>::min(), std::numeric_limits<double>::max()));
    p.time = t;
  }
  return Shaper(std::move(out));
}

Shaper Shaper::retuned(double from_hz, double to_hz) const {
  detail::require_positive(from_hz, "from_hz", "Hz");
  detail::require_positive(to_hz, "to_hz", "Hz");
  return time_scaled(from_hz / to_hz);
}

Shaper Shaper::digitized(double sample_period, const Mode& mode, DigitizeMethod method) const {
  detail::require_positive(sample_period, "sample_period", "s");
  const double ts = sample_period;
  std::map<long long, double> samples;  // sample index -> amplitude
  for (const Impulse& p : impulses_) {
    const double position = p.time / ts;
    if (position > 1e15)
      detail::invalid("sample_period", detail::value_text(ts), fmt::format(">= {} s (at most 1e15 samples)", duration() / 1e15),
                      fmt::format("{} s is too small for a shaper of duration {} s", ts, duration()));
    if (method == DigitizeMethod::kNearest) {
      samples[std::llround(position)] += p.amplitude;
      continue;
    }
    // Snap times within 1e-9 samples of the grid, so exact multiples are not split.
    const double nearest = std::round(position);
    const long long k = std::abs(position - nearest) < 1e-9 ? static_cast<long long>(nearest)
                                                          : static_cast<long long>(std::floor(position));
    const double f = std::abs(position - nearest) < 1e-9 ? 0.0 : position - static_cast<double>(k);
    samples[k] += p.amplitude * (1.0 - f);
    if (f > 0.0) samples[k + 1] += p.amplitude * f;
  }

  if (method == DigitizeMethod::kSplitKeepMode) {
    if (ts > mode.damped_period() / 4)
      detail::invalid("sample_period", detail::value_text(ts), fmt::format("at most a quarter period, {} s", mode.damped_period() / 4),
                      fmt::format("{} s is too coarse to keep the vibration of the {} Hz mode "
                                  "(use at most a quarter period, {} s)", ts, mode.frequency_hz(),
                                  mode.damped_period() / 4));
    // Restore sum A, sum A t and the vibration vector at the design mode by the minimum-norm change
    // of the amplitudes on the occupied samples (at least four of them: add following samples).
    while (samples.size() < 4) samples.emplace(samples.rbegin()->first + 1, 0.0);
    const double t_ref = duration();
    const auto target = detail::vibration_vector(impulses_, mode.omega(), mode.damping(), t_ref);
    const double sigma = mode.omega() * mode.damping();
    const double wd = mode.damped_omega();
    // The minimum-norm change is computed by Gram-Schmidt on the 4 constraint rows with explicit
    // loops (not a library decomposition): `inshape export` prints the same arithmetic into the
    // generated C for run-time retuning (src/export/print_c.cpp, NAME_digitize), so a retuned
    // exported filter gives this function's amplitudes bit for bit. Keep the two in step.
    const std::size_t m = samples.size();
    std::vector<double> val, q[4];
    for (auto& row : q) row.resize(m);
    std::size_t c = 0;
    for (const auto& [k, a] : samples) {
      const double t = static_cast<double>(k) * ts;
      const double g = std::exp(sigma * (t - t_ref));
      q[0][c] = 1.0, q[1][c] = t, q[2][c] = g * std::cos(wd * t), q[3][c] = g * std::sin(wd * t);
      val.push_back(a);
      ++c;
    }
    const std::vector<double> rows[4] = {q[0], q[1], q[2], q[3]};
    const double wanted[4] = {sum(), first_moment(), target.real(), target.imag()};
    double resid[4], rr[4][4], z[4];
    for (int i = 0; i < 4; ++i) {
      resid[i] = wanted[i];
      for (c = 0; c < m; ++c) resid[i] -= q[i][c] * val[c];
    }
    // rows = Rg^T Q^T (Q orthonormal columns, Gram-Schmidt twice); minimum norm: delta = Q z with
    // Rg^T z = resid.
    bool full_rank = true;
    for (int i = 0; i < 4 && full_rank; ++i) {
      double norm0 = 0.0, norm = 0.0;
      for (c = 0; c < m; ++c) norm0 += q[i][c] * q[i][c];
      for (int j = 0; j < 4; ++j) rr[j][i] = 0.0;
      for (int pass = 0; pass < 2; ++pass)
        for (int j = 0; j < i; ++j) {
          double dot = 0.0;
          for (c = 0; c < m; ++c) dot += q[j][c] * q[i][c];
          for (c = 0; c < m; ++c) q[i][c] -= dot * q[j][c];
          rr[j][i] += dot;
        }
      for (c = 0; c < m; ++c) norm += q[i][c] * q[i][c];
      norm = std::sqrt(norm);
      if (!(norm > 1e-13 * std::sqrt(norm0))) full_rank = false;
      rr[i][i] = norm;
      for (c = 0; c < m && full_rank; ++c) q[i][c] /= norm;
    }
    double worst = INFINITY;
    if (full_rank) {
      for (int i = 0; i < 4; ++i) {
        z[i] = resid[i];
        for (int j = 0; j < i; ++j) z[i] -= rr[j][i] * z[j];
        z[i] /= rr[i][i];
      }
      for (c = 0; c < m; ++c)
        for (int i = 0; i < 4; ++i) val[c] += z[i] * q[i][c];
      worst = 0.0;
      for (int i = 0; i < 4; ++i) {
        double left = wanted[i];
        for (c = 0; c < m; ++c) left -= rows[i][c] * val[c];
        worst = std::max(worst, std::abs(left));
      }
    }
    const double scale = 1.0 + std::abs(first_moment());
    if (!(worst <= 1e-9 * scale)) {
      // The sample period is at most a quarter period here (checked above), so "too coarse" would
      // be a false cause (second tester's finding 41). A shaper far shorter than the mode's period
      // (w x duration ~ 1e-5) makes the cos/sin rows collinear with the sum and first-moment rows:
      // the correction is singular, and such a shaper was made for another mode.
      const double periods = duration() / mode.damped_period();
      if (periods < 1e-2)
        detail::invalid("mode", fmt::format("{:g} Hz", mode.frequency_hz()), "the mode the shaper was made for", fmt::format(
            "cannot keep the vibration of the {:g} Hz mode when digitizing: the shaper lasts {:g} s, {:.3g} of the "
            "mode's {:g} s period, too short for its vibration at that mode to be corrected on the {} s grid (the "
            "correction is singular); a shaper this short was made for a faster mode: digitize it at that mode, or "
            "with the split method", mode.frequency_hz(), duration(), periods, mode.damped_period(), ts));
      detail::invalid("sample_period", detail::value_text(ts), "a grid the correction meets",
                      fmt::format("cannot keep the vibration of the {:g} Hz mode when digitizing on the {} s grid: the "
                                  "correction leaves a residual of {:.3g} (allowed {:.3g})", mode.frequency_hz(), ts,
                                  worst, 1e-9 * scale));
    }
    // A positive shaper (ZV, ZVD, EI, ...) must stay positive: the correction cancels an
    // O((w Ts)^2) error with amplitudes that need not be small (on 3 adjacent taps it is
    // ill-conditioned: the 5 m ZV at 10 ms became 0.5, 0.2839, 0.2705, -0.0544, a step response
    // overshooting the command by 5.4 %). Then keep the plain split (kSplit: positive, sum and first
    // moment exact, residual vibration O((w Ts)^2), ~1e-5 of the unshaped at 10 ms on a 5 m crane).
    // print_c.cpp / print_st.cpp NAME_digitize do the same.
    const bool positive = std::all_of(impulses_.begin(), impulses_.end(), [](const Impulse& p) { return p.amplitude >= 0.0; });
    const bool stays_positive = !positive || std::all_of(val.begin(), val.end(), [](double a) { return a >= 0.0; });
    c = 0;
    if (stays_positive)
      for (auto& [k, a] : samples) a = val[c++];
  }

  std::vector<Impulse> out;
  for (const auto& [k, a] : samples)
    if (k == 0 || a != 0.0) out.push_back({a, static_cast<double>(k) * ts});
  return Shaper(std::move(out));
}

}  // namespace inshape
