// Klipper's shapers and their metrics (residual vibration, smoothing, max acceleration) scored over
// a PSD as Klipper's shaper_calibrate.py does (its definitions reimplemented; see recommend.hpp).
#include "inshape/error.hpp"
#include <algorithm>
#include <cctype>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "detail.hpp"
#include "inshape/identify.hpp"
#include "inshape/recommend.hpp"

namespace inshape {

namespace {

constexpr double kPi = std::numbers::pi;

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

const std::vector<KlipperShaperInfo>& klipper_shapers() {
  // Klipper's shaper_defs.py INPUT_SHAPERS (name, min_freq).
  static const std::vector<KlipperShaperInfo> list = {{"zv", 21.0},  {"mzv", 23.0},      {"zvd", 29.0},
                                                      {"ei", 29.0},  {"2hump_ei", 39.0}, {"3hump_ei", 48.0}};
  return list;
}

std::string klipper_shaper_name(std::string_view name) {
  const std::string n = lower(name);
  if (n == "ei2" || n == "2hump_ei") return "2hump_ei";
  if (n == "ei3" || n == "3hump_ei") return "3hump_ei";
  for (const KlipperShaperInfo& s : klipper_shapers())
    if (n == s.name) return n;
  return {};
}

KlipperImpulses klipper_shaper(std::string_view name_in, double f, double zeta) {
  const std::string name = klipper_shaper_name(name_in);
  if (name.empty())
    throw InvalidArgument("klipper_shaper", std::string(name_in), "zv, mzv, zvd, ei, 2hump_ei, 3hump_ei",
                          fmt::format("'{}' is not one of Klipper's shapers (zv, mzv, zvd, ei, 2hump_ei, 3hump_ei)", name_in));
  if (!(f > 0) || !std::isfinite(f)) throw InvalidArgument("frequency_hz", fmt::format("{}", f), "a finite number > 0 [Hz]");
  if (!(zeta >= 0 && zeta < 1)) throw InvalidArgument("damping_ratio", fmt::format("{}", zeta), "a number in [0, 1)");
  const double vtol = 0.05;  // Klipper's 1 / SHAPER_VIBRATION_REDUCTION
  const double df = std::sqrt(1 - zeta * zeta);
  const double K = std::exp(-zeta * kPi / df), td = 1.0 / (f * df);
  KlipperImpulses s;
  if (name == "zv") {
    s.a = {1.0, K};
    s.t = {0.0, 0.5 * td};
  } else if (name == "zvd") {
    s.a = {1.0, 2 * K, K * K};
    s.t = {0.0, 0.5 * td, td};
  } else if (name == "mzv") {
    const double k = std::exp(-0.75 * zeta * kPi / df);
    const double a1 = 1 - 1 / std::sqrt(2.0), a2 = (std::sqrt(2.0) - 1) * k, a3 = a1 * k * k;
    s.a = {a1, a2, a3};
    s.t = {0.0, 0.375 * td, 0.75 * td};
  } else if (name == "ei") {
    const double a1 = 0.25 * (1 + vtol), a2 = 0.5 * (1 - vtol) * K, a3 = a1 * K * K;
    s.a = {a1, a2, a3};
    s.t = {0.0, 0.5 * td, td};
  } else if (name == "2hump_ei") {
    const double v2 = vtol * vtol, x = std::cbrt(v2 * (std::sqrt(1 - v2) + 1));
    const double a1 = (3 * x * x + 2 * x + 3 * v2) / (16 * x), a2 = (0.5 - a1) * K, a3 = a2 * K, a4 = a1 * K * K * K;
    s.a = {a1, a2, a3, a4};
    s.t = {0.0, 0.5 * td, td, 1.5 * td};
  } else {
    const double k2 = K * K;
    const double a1 = 0.0625 * (1 + 3 * vtol + 2 * std::sqrt(2 * (vtol + 1) * vtol)), a2 = 0.25 * (1 - vtol) * K;
    const double a3 = (0.5 * (1 + vtol) - 2 * a1) * k2, a4 = a2 * k2, a5 = a1 * k2 * k2;
    s.a = {a1, a2, a3, a4, a5};
    s.t = {0.0, 0.5 * td, td, 1.5 * td, 2 * td};
  }
  return s;
}

double klipper_residual(const KlipperImpulses& s, double f, double zeta) {
  double sum = 0;
  for (double a : s.a) sum += a;
  const double w = 2 * kPi * f, wd = w * std::sqrt(1 - zeta * zeta);
  double S = 0, C = 0;
  for (std::size_t i = 0; i < s.a.size(); ++i) {
    const double W = s.a[i] * std::exp(-zeta * w * (s.t.back() - s.t[i]));
    S += W * std::sin(wd * s.t[i]);
    C += W * std::cos(wd * s.t[i]);
  }
  return std::sqrt(S * S + C * C) / sum;
}

double klipper_smoothing(const KlipperImpulses& s, double accel, double scv) {
  const double half = accel * 0.5;
  double sum = 0, ts = 0;
  for (std::size_t i = 0; i < s.a.size(); ++i) sum += s.a[i], ts += s.a[i] * s.t[i];
  ts /= sum;
  double o90 = 0, o180 = 0;
  for (std::size_t i = 0; i < s.a.size(); ++i) {
    const double d = s.t[i] - ts;
    if (s.t[i] >= ts) o90 += s.a[i] * (scv + half * d) * d;
    o180 += s.a[i] * half * d * d;
  }
  return std::max(o90 * std::sqrt(2.0) / sum, o180 / sum);
}

double klipper_max_accel(const KlipperImpulses& s, double scv) {
  // find_shaper_max_accel: _bisect for the acceleration at which the smoothing is TARGET_SMOOTHING.
  const auto ok = [&](double a) { return klipper_smoothing(s, a, scv) <= 0.12; };
  if (!ok(1e-9)) return 0.0;
  double left = 1, right = 1;
  while (!ok(left)) right = left, left *= 0.5;
  if (right == left)
    while (ok(right)) right *= 2;
  while (right - left > 1e-8) {
    const double mid = (left + right) / 2;
    (ok(mid) ? left : right) = mid;
  }
  return left;
}

ScoredPsd klipper_scored_psd(const std::vector<double>& f, const std::vector<double>& psd, bool normalized, double max_freq) {
  if (f.size() != psd.size())
    throw InvalidArgument("psd", std::to_string(psd.size()), fmt::format("{} values, one per frequency", f.size()),
                          "klipper_scored_psd: frequency and PSD lengths differ");
  ScoredPsd out;
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (!(f[k] <= max_freq)) break;
    double v = normalized ? psd[k] : psd[k] / (f[k] + 0.1);  // normalize_to_frequencies
    if (f[k] < 5.0) v = 0.0;
    out.frequency_hz.push_back(f[k]);
    out.psd.push_back(v);
  }
  return out;
}

double klipper_remaining_vibrations(const KlipperImpulses& s, const ScoredPsd& p, const std::vector<double>& dampings) {
  const double pmax = *std::max_element(p.psd.begin(), p.psd.end());
  const double thr = pmax / 20.0;  // SHAPER_VIBRATION_REDUCTION
  double all = 0;
  for (double v : p.psd) all += std::max(v - thr, 0.0);
  all = std::max(all, 1e-10);
  double worst = 0;
  for (double z : dampings) {
    double rem = 0;
    for (std::size_t k = 0; k < p.psd.size(); ++k) rem += std::max(klipper_residual(s, p.frequency_hz[k], z) * p.psd[k] - thr, 0.0);
    worst = std::max(worst, rem / all);
  }
  return worst;
}

std::vector<double> PsdRecommendation::response(const PsdCandidate& c) const {
  const KlipperImpulses s = klipper_shaper(c.shaper, c.frequency_hz, c.damping_ratio);
  std::vector<double> v(psd.frequency_hz.size(), 0.0);
  for (double z : test_dampings)
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = std::max(v[k], klipper_residual(s, psd.frequency_hz[k], z));
  return v;
}

namespace {

// Remaining vibration of an equally spaced shaper (every Klipper shaper: t_i = i tau) over the
// bins, the worst over the test dampings: sum_i a_i e^{-zeta w (t_n - t_i)} e^{j w_d t_i} by
// recurrence in r = e^{-zeta w tau} and e^{j w_d tau}: one exp and one sincos per bin instead of one
// per impulse (the tests check it against the direct sum).
struct FastScorer {
  const ScoredPsd& p;
  std::vector<double> zetas;
  double thr = 0, all = 0;
  std::vector<std::size_t> active;  // bins with psd > 0: the others add nothing (max(0 - thr, 0))
  FastScorer(const ScoredPsd& psd, const std::vector<double>& z) : p(psd), zetas(z) {
    const double pmax = *std::max_element(p.psd.begin(), p.psd.end());
    thr = pmax / 20.0;
    for (double v : p.psd) all += std::max(v - thr, 0.0);
    all = std::max(all, 1e-10);
    for (std::size_t k = 0; k < p.psd.size(); ++k)
      if (p.psd[k] > thr) active.push_back(k);  // v <= 1: v p - thr > 0 needs p > thr
  }
  double operator()(const KlipperImpulses& s) const {
    const std::size_t n = s.a.size();
    const double tau = s.t[1] - s.t[0];
    double sum = 0;
    for (double a : s.a) sum += a;
    double worst = 0;
    for (double z : zetas) {
      const double zd = std::sqrt(1 - z * z);
      double rem = 0;
      for (std::size_t k : active) {
        const double w = 2 * kPi * p.frequency_hz[k];
        // sum_i a_i e^{-z w (T - t_i)} e^{j wd t_i} = e^{-z w T} sum_i a_i q^i, q = e^{(z w + j wd) tau};
        // computed as sum_i a_i r^{n-1-i} e^{j wd i tau} with r = e^{-z w tau} <= 1 (no overflow).
        const double r = std::exp(-z * w * tau);
        const std::complex<double> rot = std::polar(1.0, w * zd * tau);
        std::complex<double> acc(0, 0), ph(1, 0);
        double rp = std::pow(r, static_cast<double>(n - 1));
        const double rinv = r > 0 ? 1.0 / r : 0.0;
        for (std::size_t i = 0; i < n; ++i) {
          acc += s.a[i] * rp * ph;
          ph *= rot;
          rp *= rinv;
        }
        const double v = std::abs(acc) / sum;
        rem += std::max(v * p.psd[k] - thr, 0.0);
      }
      worst = std::max(worst, rem / all);
    }
    return worst;
  }
};

double score_of(double smoothing, double v) { return smoothing * (std::pow(v, 1.5) + 0.2 * v + 0.01); }

}  // namespace

PsdRecommendation recommend_psd(const ScoredPsd& psd, const PsdRecommendOptions& o) {
  if (psd.frequency_hz.size() != psd.psd.size() || psd.psd.size() < 8)
    throw InvalidArgument("psd", fmt::format("{} bins", psd.psd.size()), "at least 8 bins up to 200 Hz",
                          fmt::format("the PSD has {} bins up to 200 Hz, at least 8 are needed (a record sampled "
                                      "at >= 400 Hz, as Klipper's accelerometers are)", psd.psd.size()));
  if (!(*std::max_element(psd.psd.begin(), psd.psd.end()) > 0))
    throw InvalidArgument("psd", "zero", "a PSD with power above 5 Hz", "the PSD is zero above 5 Hz: nothing to shape");
  if (o.shapers.empty()) throw InvalidArgument("shapers", "", "a non-empty list of Klipper shapers", "the list is empty");
  if (!(o.frequency_step_hz > 0)) throw InvalidArgument("frequency_step_hz", fmt::format("{}", o.frequency_step_hz), "a number > 0 [Hz]");
  for (double z : o.design_dampings)
    if (!(z > 0 && z < 1)) throw InvalidArgument("design_dampings", fmt::format("{}", z), "numbers in (0, 1)", fmt::format("{} is not in (0, 1)", z));
  for (double z : o.test_dampings)
    if (!(z >= 0 && z < 1)) throw InvalidArgument("test_dampings", fmt::format("{}", z), "numbers in [0, 1)", fmt::format("{} is not in [0, 1)", z));
  if (!(o.max_smoothing >= 0)) throw InvalidArgument("max_smoothing", fmt::format("{}", o.max_smoothing), "a number >= 0",
                          fmt::format("{} must be >= 0", o.max_smoothing));
  std::vector<std::string> names;
  for (const std::string& s : o.shapers) {
    const std::string k = klipper_shaper_name(s);
    if (k.empty())
      throw InvalidArgument("shapers", s, "zv, mzv, zvd, ei, 2hump_ei, 3hump_ei", fmt::format("'{}' is not a shaper Klipper runs; for a printer: zv, mzv, zvd, ei, "
                                              "2hump_ei (ei2), 3hump_ei (ei3)", s));
    if (std::find(names.begin(), names.end(), k) == names.end()) names.push_back(k);
  }
  PsdRecommendation rec;
  rec.psd = psd;
  rec.test_dampings = o.test_dampings;
  const FastScorer score(rec.psd, o.test_dampings);
  const auto min_freq = [](const std::string& n) {
    for (const KlipperShaperInfo& s : klipper_shapers())
      if (n == s.name) return s.min_freq_hz;
    return 0.0;
  };
  const auto evaluate = [&](const std::string& n, double f, double z) {
    PsdCandidate c;
    c.shaper = n;
    c.frequency_hz = f;
    c.damping_ratio = z;
    const KlipperImpulses s = klipper_shaper(n, f, z);
    c.smoothing = klipper_smoothing(s, 5000.0, o.scv);
    c.vibration = score(s);
    c.score = score_of(c.smoothing, c.vibration);
    return c;
  };
  // Klipper's own pick: AUTOTUNE_SHAPERS at DEFAULT_DAMPING_RATIO, fit_shaper then find_best_shaper.
  {
    std::vector<std::string> kset;
    for (const std::string& s : o.klipper_shapers) {
      const std::string k = klipper_shaper_name(s);
      if (k.empty())
        throw InvalidArgument("klipper_shapers", s, "zv, mzv, zvd, ei, 2hump_ei, 3hump_ei", fmt::format("'{}' is not one of Klipper's shapers", s));
      kset.push_back(k);
    }
    if (kset.empty()) throw InvalidArgument("klipper_shapers", "", "a non-empty list of Klipper shapers", "the list is empty");
    // find_best_shaper goes through INPUT_SHAPERS in their order.
    std::vector<std::string> ordered;
    for (const KlipperShaperInfo& s : klipper_shapers())
      if (std::find(kset.begin(), kset.end(), s.name) != kset.end()) ordered.push_back(s.name);
    for (const std::string& n : ordered) {
      std::vector<PsdCandidate> results;
      PsdCandidate best;
      bool have = false, stopped = false;
      const double f0 = min_freq(n);
      const auto count = static_cast<long>(std::ceil((o.max_shaper_frequency_hz - f0) / 0.2 - 1e-9));  // np.arange
      for (long i = count - 1; i >= 0; --i) {
        const double f = f0 + 0.2 * static_cast<double>(i);
        PsdCandidate c = evaluate(n, f, 0.1);
        if (o.max_smoothing > 0 && c.smoothing > o.max_smoothing && have) {
          stopped = true;  // fit_shaper returns best_res here, without the lower-score selection
          break;
        }
        results.push_back(c);
        if (!have || best.vibration > c.vibration) best = c, have = true;
      }
      PsdCandidate selected = best;
      for (auto it = results.rbegin(); it != results.rend() && !stopped; ++it)
        if (it->vibration < best.vibration * 1.1 && it->score < selected.score) selected = *it;
      rec.klipper_per_shaper.push_back(selected);
    }
    PsdCandidate pick = rec.klipper_per_shaper.front();
    for (const PsdCandidate& s : rec.klipper_per_shaper)
      if (s.score * 1.2 < pick.score || (s.score * 1.05 < pick.score && s.smoothing * 1.1 < pick.smoothing)) pick = s;
    rec.klipper_pick = pick;
  }
  // Every shaper asked for, at every grid frequency and design damping.
  std::vector<PsdCandidate> all;
  for (const std::string& n : names) {
    const double f0 = min_freq(n);
    const auto count = static_cast<long>(std::ceil((o.max_shaper_frequency_hz - f0) / o.frequency_step_hz - 1e-9));
    for (double z : o.design_dampings)
      for (long i = 0; i < count; ++i) all.push_back(evaluate(n, f0 + o.frequency_step_hz * static_cast<double>(i), z));
  }
  for (const PsdCandidate& c : rec.klipper_per_shaper)  // Klipper's own points, exactly
    if (std::find(names.begin(), names.end(), c.shaper) != names.end()) all.push_back(c);
  // Refinement: around each shaper's point of least score among those no worse than Klipper's pick
  // (else its least vibration), and around Klipper's pick, the frequency at 0.1 Hz and the design
  // damping at 0.005: a point there can beat Klipper's in both vibration and smoothing.
  if (o.refine_hz > 0) {
    std::vector<PsdCandidate> seeds;
    const PsdCandidate& kp = rec.klipper_pick;
    for (const std::string& n : names) {
      const PsdCandidate* b = nullptr;
      for (const PsdCandidate& c : all)
        if (c.shaper == n && c.vibration <= kp.vibration && c.smoothing <= kp.smoothing && (!b || c.score < b->score)) b = &c;
      if (!b)
        for (const PsdCandidate& c : all)
          if (c.shaper == n && (!b || c.score < b->score)) b = &c;
      if (b) seeds.push_back(*b);
      if (n == kp.shaper) seeds.push_back(kp);
    }
    for (const PsdCandidate& seed : seeds) {
      const double lo = std::max(min_freq(seed.shaper), seed.frequency_hz - o.refine_hz);
      const double hi = std::min(o.max_shaper_frequency_hz, seed.frequency_hz + o.refine_hz);
      for (double f = std::round(lo * 10) / 10; f <= hi + 1e-9; f += 0.1)
        for (int j = 0; j <= 30; ++j) {
          const double z = 0.05 + 0.005 * j;
          all.push_back(evaluate(seed.shaper, std::round(f * 10) / 10, z));
        }
    }
  }
  std::sort(all.begin(), all.end(), [](const PsdCandidate& a, const PsdCandidate& b) {
    return a.smoothing != b.smoothing ? a.smoothing < b.smoothing : a.vibration < b.vibration;
  });
  double least = INFINITY;
  for (const PsdCandidate& c : all)
    if (c.vibration < least) rec.front.push_back(c), least = c.vibration;
  const PsdCandidate& k = rec.klipper_pick;
  const auto within = [&](const PsdCandidate& c) { return o.max_smoothing <= 0 || c.smoothing <= o.max_smoothing; };
  const PsdCandidate* chosen = nullptr;
  for (const PsdCandidate& c : rec.front)
    if (c.vibration <= k.vibration && c.smoothing <= k.smoothing && within(c) && (!chosen || c.score < chosen->score)) chosen = &c;
  if (!chosen) {
    // Klipper's pick exceeds max_smoothing: the least vibration within it, else the least smoothing.
    for (const PsdCandidate& c : rec.front)
      if (within(c) && (!chosen || c.vibration < chosen->vibration)) chosen = &c;
    if (!chosen) {
      chosen = &rec.front.front();
      rec.warnings.push_back(fmt::format("no shaper keeps the smoothing within `max_smoothing` {:g}; the least smoothing is {:.3g}",
                                         o.max_smoothing, chosen->smoothing));
    }
  }
  rec.chosen = *chosen;
  rec.dominates_klipper = rec.chosen.vibration <= k.vibration && rec.chosen.smoothing <= k.smoothing;
  // Per shaper: its eligible point (no worse than Klipper's pick in both) of lowest score, else its
  // least vibration within max_smoothing: the table's rows.
  for (const std::string& n : names) {
    const PsdCandidate* b = nullptr;
    for (const PsdCandidate& c : all)
      if (c.shaper == n && c.vibration <= k.vibration && c.smoothing <= k.smoothing && within(c) && (!b || c.score < b->score)) b = &c;
    if (!b)
      for (const PsdCandidate& c : all)
        if (c.shaper == n && within(c) && (!b || c.vibration < b->vibration)) b = &c;
    if (b) rec.best_per_shaper.push_back(*b);
  }
  for (PsdCandidate* c : {&rec.chosen, &rec.klipper_pick}) c->max_accel = klipper_max_accel(klipper_shaper(c->shaper, c->frequency_hz, c->damping_ratio), o.scv);
  for (auto* list : {&rec.best_per_shaper, &rec.klipper_per_shaper})
    for (PsdCandidate& c : *list) c.max_accel = klipper_max_accel(klipper_shaper(c.shaper, c.frequency_hz, c.damping_ratio), o.scv);
  return rec;
}

}  // namespace inshape
