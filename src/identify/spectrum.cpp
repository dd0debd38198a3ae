// Forced-response identification: Welch PSD, peaks, half-power damping corrected for the window.
#include "inshape/error.hpp"
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "detail.hpp"
#include "inshape/identify.hpp"

namespace inshape {

namespace {

constexpr double kZ95 = 1.959963984540054;
constexpr double kPi = std::numbers::pi;

// Per-bin sums over Welch segments (Welch 1967): sum of the segment periodograms and of their
// squares, so the average and an effective number of averages can be formed per bin.
struct WelchSums {
  std::vector<double> sum, sum_sq;
  std::size_t segments = 0;
};

void welch_accumulate(const std::vector<double>& x, double rate, std::size_t seg, WelchSums& acc) {
  const std::vector<double> w = identify_detail::hann(seg);
  double w2 = 0;
  for (double v : w) w2 += v * v;
  const double scale = 1.0 / (rate * w2);  // density scaling, as scipy.signal.welch(scaling='density')
  const std::size_t bins = seg / 2 + 1;
  if (acc.sum.empty()) acc.sum.assign(bins, 0.0), acc.sum_sq.assign(bins, 0.0);
  std::vector<double> buf(seg), p;
  identify_detail::PowerSpectrum fft(seg);
  for (std::size_t start = 0; start + seg <= x.size(); start += seg / 2) {
    double mean = 0;
    for (std::size_t i = 0; i < seg; ++i) mean += x[start + i];
    mean /= static_cast<double>(seg);
    for (std::size_t i = 0; i < seg; ++i) buf[i] = (x[start + i] - mean) * w[i];
    fft(buf, p);
    for (std::size_t k = 0; k < bins; ++k) {
      const bool edge = k == 0 || (seg % 2 == 0 && k == bins - 1);
      const double v = p[k] * scale * (edge ? 1.0 : 2.0);
      acc.sum[k] += v;
      acc.sum_sq[k] += v * v;
    }
    ++acc.segments;
  }
}

// Hann window's spectral kernel |W(nu)|^2 / |W(0)|^2, nu in bins: W(nu) ~ sinc(nu) / (1 - nu^2).
double hann_kernel(double nu) {
  if (std::abs(nu) < 1e-9) return 1.0;
  if (std::abs(std::abs(nu) - 1.0) < 1e-7) return 0.25;
  const double s = std::sin(kPi * nu) / (kPi * nu) / (1.0 - nu * nu);
  return s * s;
}

// |T(f)|^2 of a base-excited mode (absolute transmissibility): (1 + (2 zeta r)^2) /
// ((1 - r^2)^2 + (2 zeta r)^2), r = f / f_n.
double transmissibility2(double f, double fn, double zeta) {
  const double r = f / fn, c = 2 * zeta * r;
  return (1 + c * c) / ((1 - r * r) * (1 - r * r) + c * c);
}

struct Measured {
  double peak_hz, width_hz;
};

// What the estimator reads off PSD bins p (spacing delta, bin k the highest): the peak by
// log-parabolic (Gaussian) interpolation, exact for a Gaussian and close for a Hann main lobe,
// and the half-power points by linear interpolation between bins. The model is read off the same
// bins, so the coarse sampling biases both alike.
Measured read_peak(const std::vector<double>& p, std::size_t k, double delta, double f0) {
  const double la = std::log(p[k - 1]), lb = std::log(p[k]), lc = std::log(p[k + 1]);
  const double den = la - 2 * lb + lc;
  const double peak = f0 + static_cast<double>(k) * delta + (den < 0 ? 0.5 * (la - lc) / den * delta : 0.0);
  const double level = p[k] / 2;
  std::size_t l = k, r = k;
  while (l > 0 && p[l] > level) --l;
  while (r + 1 < p.size() && p[r] > level) ++r;
  const double f1 = f0 + (static_cast<double>(l) + (level - p[l]) / (p[l + 1] - p[l])) * delta;
  const double f2 = f0 + (static_cast<double>(r - 1) + (p[r - 1] - level) / (p[r - 1] - p[r])) * delta;
  return {peak, f2 - f1};
}

// |T|^2 smeared by the window kernel (what a Welch PSD estimates), sampled on the PSD's bins
// f = j delta, then read like the data.
Measured measure_model(double fn, double zeta, double delta) {
  const double b = 2 * zeta * fn;
  const double h = std::max(std::min(b, delta) / 20.0, delta / 400.0);
  const double half = 6 * b + 8 * delta, kernel_half = 8 * delta;
  const auto nk = static_cast<long>(kernel_half / h);
  const auto nc = static_cast<long>(half / h);
  std::vector<double> kernel(static_cast<std::size_t>(2 * nk + 1));
  for (long j = -nk; j <= nk; ++j) kernel[static_cast<std::size_t>(j + nk)] = hann_kernel(static_cast<double>(j) * h / delta);
  const long ns = nc + nk;
  std::vector<double> s(static_cast<std::size_t>(2 * ns + 1));
  for (long i = -ns; i <= ns; ++i) {
    const double f = fn + static_cast<double>(i) * h;
    s[static_cast<std::size_t>(i + ns)] = f > 0 ? transmissibility2(f, fn, zeta) : 0.0;
  }
  // Bins j delta inside the convolved span.
  const auto j0 = static_cast<long>(std::ceil((fn - half + h) / delta)), j1 = static_cast<long>(std::floor((fn + half - h) / delta));
  std::vector<double> bins;
  for (long j = std::max(j0, 1L); j <= j1; ++j) {
    const double u = (static_cast<double>(j) * delta - fn) / h;
    const auto i = static_cast<long>(std::floor(u));
    const double frac = u - static_cast<double>(i);
    double v[2];
    for (int q = 0; q < 2; ++q) {
      double acc = 0;
      for (long m = -nk; m <= nk; ++m) acc += s[static_cast<std::size_t>(i + q - m + ns)] * kernel[static_cast<std::size_t>(m + nk)];
      v[q] = acc;
    }
    bins.push_back(v[0] + frac * (v[1] - v[0]));
  }
  const double f0 = static_cast<double>(std::max(j0, 1L)) * delta;
  std::size_t k = static_cast<std::size_t>(std::max_element(bins.begin(), bins.end()) - bins.begin());
  k = std::clamp<std::size_t>(k, 1, bins.size() - 2);
  return read_peak(bins, k, delta, f0);
}
}  // namespace

Psd welch_psd(const std::vector<double>& x, double rate_hz, std::size_t segment) {
  if (segment < 8 || segment > x.size())
    throw InvalidArgument("segment", std::to_string(segment), fmt::format("[8, {}] samples", x.size()));
  WelchSums acc;
  welch_accumulate(x, rate_hz, segment, acc);
  Psd psd;
  psd.segments = acc.segments;
  psd.segment = segment;
  for (std::size_t k = 0; k < acc.sum.size(); ++k) {
    psd.frequency_hz.push_back(static_cast<double>(k) * rate_hz / static_cast<double>(segment));
    psd.density.push_back(acc.sum[k] / static_cast<double>(acc.segments));
  }
  return psd;
}

namespace {

// Half-power (-3 dB) damping of a resonance measured through a Welch PSD with a Hann window of
// `segment` samples at `rate_hz`: the model |T(f)|^2 of a base-excited mode (transmissibility,
// flat input) smeared by the window's spectral kernel is matched to the measured peak frequency
// and half-power width. Returns {natural frequency, damping}; resolved = false when the measured
// width is within 10 % of the window's own, where the damping is only an upper bound.
struct HalfPowerResult {
  double frequency_hz, damping;
  bool resolved;
};
HalfPowerResult half_power_corrected(double peak_hz, double width_hz, double rate_hz, std::size_t segment) {
  if (!(peak_hz > 0) || !(width_hz > 0) || !(rate_hz > 0) || segment < 8)
    throw InvalidArgument(!(peak_hz > 0) ? "peak_hz" : !(width_hz > 0) ? "width_hz" : !(rate_hz > 0) ? "rate_hz" : "segment",
                          fmt::format("{}", !(peak_hz > 0) ? peak_hz : !(width_hz > 0) ? width_hz : !(rate_hz > 0) ? rate_hz : static_cast<double>(segment)),
                          "peak, width and rate > 0, segment >= 8", "half_power_corrected: peak, width and rate must be > 0, segment >= 8");
  const double delta = rate_hz / static_cast<double>(segment);
  // The window alone (Hann: 1.44 bins at -3 dB) sets the narrowest peak a PSD can show.
  const double window_width = measure_model(peak_hz, 1e-7, delta).width_hz;
  double fn = peak_hz, zeta = std::max(width_hz * width_hz - window_width * window_width, 1e-4 * width_hz * width_hz);
  zeta = std::sqrt(zeta) / (2 * peak_hz);
  bool converged = false;
  for (int it = 0; it < 60; ++it) {
    const Measured m = measure_model(fn, zeta, delta);
    const double rf = peak_hz / m.peak_hz, rz = width_hz / m.width_hz;
    fn *= rf;
    // The measured width grows slower than zeta when the window dominates: a damped update.
    zeta = std::clamp(zeta * std::pow(rz, 1.5), 1e-6, 0.9);
    if (std::abs(rf - 1) < 1e-10 && std::abs(rz - 1) < 1e-8) {
      converged = true;
      break;
    }
  }
  const bool resolved = converged && width_hz > 1.1 * window_width;
  return {fn, zeta, resolved};
}

}  // namespace

Identification identify_spectrum(const std::vector<Trace>& traces, const SpectrumOptions& o) {
  if (o.modes < 1 || o.modes > 8) throw InvalidArgument("modes", fmt::format("{}", o.modes), "1..8", fmt::format("{} is not in 1..8", o.modes));
  if (o.band_lo_hz < 0 || o.band_hi_hz < 0 || (o.band_hi_hz > 0 && o.band_hi_hz <= o.band_lo_hz))
    throw InvalidArgument("band", fmt::format("[{}, {}]", o.band_lo_hz, o.band_hi_hz), "0 <= LO < HI [Hz]",
                          fmt::format("[{}, {}] Hz must have 0 <= LO < HI", o.band_lo_hz, o.band_hi_hz));
  if (traces.empty()) throw InvalidArgument("traces", "none", "at least one record", "identify: no input records");
  Identification out;
  for (const Trace& tr : traces) out.rows += tr.time.size();
  out.method = "spectrum";
  const double rate = sampling(traces.front().time).sample_rate_hz;  // common rate of every record
  out.sample_rate_hz = rate;
  std::size_t shortest = traces.front().time.size();
  for (const Trace& tr : traces) shortest = std::min(shortest, tr.time.size());
  const bool klipper = traces.front().klipper;
  const double exponent = std::isnan(o.input_exponent) ? (klipper ? 2.0 : 0.0) : o.input_exponent;
  if (!std::isfinite(exponent) || std::abs(exponent) > 4)
    throw InvalidArgument("input_exponent", fmt::format("{}", exponent), "[-4, 4]",
                          fmt::format("{} is not in [-4, 4]", exponent));
  const bool given_band = o.band_lo_hz > 0 || o.band_hi_hz > 0;
  // Each record's columns, on the common rate.
  std::vector<std::pair<const Trace*, std::vector<std::vector<double>>>> records;
  for (const Trace& tr : traces) {
    const Sampling s = sampling(tr.time);
    const bool resample = !s.uniform || std::abs(s.sample_rate_hz - rate) > 0.01 * rate;
    if (resample)
      out.warnings.push_back(fmt::format("{}: {} sampling (median {:.6g} Hz, intervals deviate up to {:.1f} %); "
                                         "resampled to {:.6g} Hz by linear interpolation",
                                         tr.source, s.uniform ? "different" : "uneven", s.sample_rate_hz,
                                         100 * s.max_deviation, rate));
    if (tr.skipped_rows > 0) out.warnings.push_back(fmt::format("{}: {} bad rows skipped", tr.source, tr.skipped_rows));
    std::vector<std::vector<double>> columns;
    for (std::size_t c = 0; c < tr.columns.size(); ++c) {
      columns.push_back(resample ? resample_uniform(tr.time, tr.columns[c], rate) : tr.columns[c]);
      shortest = std::min(shortest, columns.back().size());
    }
    records.emplace_back(&tr, std::move(columns));
  }
  if (o.segment != 0 && (o.segment < 16 || o.segment > shortest))
    throw InvalidArgument("segment", fmt::format("{}", o.segment), fmt::format("[16, {}]", shortest),
                          fmt::format("{} samples must be in [16, {}] (the shortest record)", o.segment, shortest));
  const double nyq = rate / 2;
  const auto welch_all = [&](std::size_t segment, std::vector<std::string>& names, std::vector<WelchSums>& acc) {
    names.clear();
    acc.clear();
    for (const auto& record : records)
      for (std::size_t c = 0; c < record.second.size(); ++c) {
        auto it = std::find(names.begin(), names.end(), record.first->names[c]);
        if (it == names.end()) {
          names.push_back(record.first->names[c]);
          acc.push_back({});
          it = names.end() - 1;
        }
        welch_accumulate(record.second[c], rate, segment, acc[static_cast<std::size_t>(it - names.begin())]);
      }
  };
  // Below this many bins a peak is not resolved: the Hann main lobe (+-2 bins) reaches 0 Hz, where
  // each segment's mean was removed, and the peak reading has no lower neighbour to interpolate.
  constexpr double kMinPeakBins = 4.0;
  // Bins per peak the default segment aims for: the frequency reading's bias is then well below
  // 1 % (test SpectrumFindsCraneSway), and the record still gives several averages at typical rates.
  constexpr double kTargetPeakBins = 16.0;
  std::vector<std::string> axes;
  std::vector<WelchSums> sums;
  std::size_t seg = o.segment;
  if (seg == 0 && klipper) {
    // Klipper sweeps (resonances of 20..150 Hz at ~3200 Hz): about 1 Hz bins, several averages.
    seg = 16;
    while (static_cast<double>(seg * 2) <= rate && seg * 2 <= shortest / 4) seg *= 2;
  } else if (seg == 0) {
    // Other records (crane sway of 0.05..2 Hz logged at 20..1000 Hz): the segment from the data.
    // The whole record's periodogram finds the strongest component in the band; the segment then
    // gives it kTargetPeakBins bins (a 0.2 Hz sway needs 80 s segments: often the whole record).
    welch_all(shortest, axes, sums);
    const double whole_delta = rate / static_cast<double>(shortest);
    const double lo = std::max(o.band_lo_hz, 2 * whole_delta), hi = o.band_hi_hz > 0 ? std::min(o.band_hi_hz, 0.95 * nyq) : 0.95 * nyq;
    double strongest_hz = 0.0, strongest = -1.0;
    for (const WelchSums& acc : sums)
      for (std::size_t k = 1; k < acc.sum.size(); ++k) {
        const double f = static_cast<double>(k) * whole_delta;
        const double v = acc.sum[k] / static_cast<double>(acc.segments) / std::pow(f, exponent);
        if (f >= lo && f <= hi && v > strongest) strongest = v, strongest_hz = f;
      }
    seg = shortest;
    if (strongest_hz > 0)
      seg = std::clamp<std::size_t>(static_cast<std::size_t>(std::ceil(kTargetPeakBins * rate / strongest_hz)), 16, shortest);
  }
  if (seg != shortest || sums.empty()) welch_all(seg, axes, sums);
  for (const auto& record : records)
    for (const auto& column : record.second) out.samples += column.size();
  const double delta = rate / static_cast<double>(seg);
  // The band: for Klipper sweeps from 1 % of Nyquist (below, the test's motion itself); else from
  // 2 bins, so that a slow sway is searched at whatever resolution the segment has.
  const double lo_hz = o.band_lo_hz > 0 ? o.band_lo_hz : (klipper ? std::max(0.01 * nyq, 2 * delta) : 2 * delta);
  const double hi_hz = o.band_hi_hz > 0 ? std::min(o.band_hi_hz, 0.95 * nyq) : 0.95 * nyq;
  // The segment needed to give a component at f Hz kMinPeakBins bins.
  const auto segment_for = [&](double f) { return static_cast<std::size_t>(std::ceil(kMinPeakBins * rate / f)); };
  const auto resolution_advice = [&](double f) {
    const std::size_t need = segment_for(f);
    if (need <= shortest)
      return fmt::format("use a segment of {} samples or more ({:.4g} s; the record has {} samples)", need,
                         static_cast<double>(need) / rate, shortest);
    return fmt::format("the record ({:.4g} s) holds {:.2g} cycles of it, {} are needed: record longer, or use "
                       "the free-decay method", static_cast<double>(shortest) / rate,
                       f * static_cast<double>(shortest) / rate, kMinPeakBins);
  };
  std::vector<std::string> problems;  // why an axis gave no mode, for the error when none does
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const WelchSums& acc = sums[a];
    const std::size_t bins = acc.sum.size();
    std::vector<double> p(bins), freq(bins), keff(bins);
    for (std::size_t k = 0; k < bins; ++k) {
      p[k] = acc.sum[k] / static_cast<double>(acc.segments);
      freq[k] = static_cast<double>(k) * delta;
      // Effective number of averages (participation ratio): all segments for stationary data, only
      // the segments that cover a bin for a sweep. Hann at 50 % overlap adds 1.056x variance.
      keff[k] = acc.sum_sq[k] > 0 ? acc.sum[k] * acc.sum[k] / acc.sum_sq[k] / 1.056 : 1.0;
    }
    out.curves.push_back({axes[a], freq, p, {}});
    for (std::size_t k = 1; k < bins && exponent != 0.0; ++k) p[k] /= std::pow(freq[k], exponent);
    const auto lo_bin = static_cast<std::size_t>(std::ceil(lo_hz / delta));
    const auto hi_bin = std::min(static_cast<std::size_t>(std::floor(hi_hz / delta)), bins - 2);
    const std::vector<std::size_t> pk = identify_detail::peaks(p, lo_bin, hi_bin, 2.0);
    // The PSD's maximum (0 Hz excluded): outside the band it is a component the search ignores.
    std::size_t top = 1;
    for (std::size_t k = 1; k < bins; ++k)
      if (p[k] > p[top]) top = k;
    if ((top < lo_bin || top > hi_bin) && (pk.empty() || p[top] > p[pk.front()])) {
      const double f = static_cast<double>(top) * delta;
      std::string text = fmt::format(
          "{}: the strongest component ({:.4g} Hz, {:.3g} x the {}) lies outside the search band [{:.4g}, {:.4g}] Hz",
          axes[a], f, pk.empty() ? 0.0 : p[top] / p[pk.front()],
          pk.empty() ? "band's largest value" : fmt::format("peak at {:.4g} Hz", static_cast<double>(pk.front()) * delta),
          lo_hz, hi_hz);
      if (pk.empty()) text = fmt::format("{}: the strongest component ({:.4g} Hz) lies outside the search band [{:.4g}, {:.4g}] Hz",
                                          axes[a], f, lo_hz, hi_hz);
      if (top < lo_bin && klipper && !given_band)
        // A sweep's low end (the test's own motion, not a resonance): a longer segment would smear
        // the sweep and read its peaks too narrow (finding of issue 24), so no segment advice.
        text += "; below the band: the test's own low-frequency motion, not a resonance (ignored)";
      else if (top < lo_bin && !given_band)
        text += fmt::format(", below what {:.4g} Hz bins resolve: {}", delta, resolution_advice(std::max(f, delta)));
      else
        text += "; give a band around it to search there";
      // With the default band a peak found beside a stronger ignored component would be read
      // confidently and wrongly (a crane mode below 1 % of Nyquist): no mode from this axis.
      // With a band given, the user chose to look there: a warning.
      if (!given_band && !klipper) {
        problems.push_back(text);
        continue;
      }
      out.warnings.push_back(text);
    }
    if (pk.empty()) {
      const std::string text = fmt::format("{}: no resonance peak (at least 3 dB above both sides) in [{:.4g}, {:.4g}] Hz",
                                           axes[a], lo_hz, hi_hz);
      out.warnings.push_back(text);
      problems.push_back(text);
      continue;
    }
    if (pk.size() < static_cast<std::size_t>(o.modes))
      out.warnings.push_back(fmt::format("{}: {} of the {} requested peaks found", axes[a], pk.size(), o.modes));
    std::vector<IdentifiedMode> found;
    for (std::size_t i = 0; i < pk.size() && i < static_cast<std::size_t>(o.modes); ++i) {
      const std::size_t k = pk[i];
      const Measured seen = read_peak(p, k, delta, 0.0);
      const double peak_hz = seen.peak_hz;
      if (!(peak_hz >= kMinPeakBins * delta)) {
        const std::string text = fmt::format("{}: the peak at {:.4g} Hz is {:.2g} bins of {:.4g} Hz above 0 Hz, fewer than "
                                             "the {} needed to resolve it: {}", axes[a], peak_hz, peak_hz / delta, delta,
                                             kMinPeakBins, resolution_advice(peak_hz));
        out.warnings.push_back(text);
        problems.push_back(text);
        continue;
      }
      const double level = p[k] / 2;
      std::size_t l = k, r = k;
      while (l > 0 && p[l] > level) --l;
      while (r + 1 < bins && p[r] > level) ++r;
      const double f1 = 0.0, f2 = seen.width_hz;
      const HalfPowerResult hp = half_power_corrected(peak_hz, f2 - f1, rate, seg);
      // Noise of the crossings: sigma_P = P / sqrt(K_eff) at the crossing and at the peak (the
      // level), over the PSD's slope there (Bendat & Piersol, Random Data, 4th ed., sec. 8.5).
      const double slope1 = (p[l + 1] - p[l]) / delta, slope2 = (p[r - 1] - p[r]) / delta;
      const double sp = p[k] / std::sqrt(keff[k]);
      const double s1 = std::sqrt(std::pow(level / std::sqrt(keff[l]), 2) + sp * sp / 4) / std::max(slope1, 1e-300);
      const double s2 = std::sqrt(std::pow(level / std::sqrt(keff[r]), 2) + sp * sp / 4) / std::max(slope2, 1e-300);
      const double sb = std::hypot(s1, s2), sf = sb / 2;
      const HalfPowerResult hp_w = half_power_corrected(peak_hz, f2 - f1 + std::max(sb, 1e-6 * (f2 - f1)), rate, seg);
      const double dzdb = (hp_w.damping - hp.damping) / std::max(sb, 1e-6 * (f2 - f1));
      const double sz = std::abs(dzdb) * sb;
      IdentifiedMode m;
      m.frequency_hz = hp.frequency_hz;
      m.damping = hp.damping;
      m.frequency_ci_lo = hp.frequency_hz - kZ95 * sf;
      m.frequency_ci_hi = hp.frequency_hz + kZ95 * sf;
      m.damping_ci_lo = std::max(0.0, hp.damping - kZ95 * sz);
      m.damping_ci_hi = hp.damping + kZ95 * sz;
      m.amplitude = out.curves.back().data[k];
      m.axis = axes[a];
      if (!hp.resolved) {
        m.damping_ci_lo = 0.0;
        out.warnings.push_back(fmt::format("{}: the peak at {:.4g} Hz is no wider than the window's resolution ({:.3g} Hz "
                                           "bins): damping {:.3g} is an upper bound; {}",
                                           axes[a], peak_hz, delta, hp.damping,
                                           klipper ? "a longer segment would not help on a sweep (each segment would span more "
                                                     "of the sweep: the peak would read narrower than it is); a free decay (a tap) measures it"
                                                   : "use a longer segment or free decay"));
      }
      found.push_back(m);
    }
    std::sort(found.begin(), found.end(), [](const IdentifiedMode& x, const IdentifiedMode& y) { return x.frequency_hz < y.frequency_hz; });
    out.modes.insert(out.modes.end(), found.begin(), found.end());
  }
  if (out.modes.empty()) {
    std::string why;
    for (const std::string& p : problems) why += "; " + p;
    throw std::runtime_error(fmt::format("identify: spectrum: no mode found ({} samples, {:.4g} Hz bins){} (a free "
                                         "decay? the free-decay method)", seg, delta, why));
  }
  const std::size_t segs = sums.empty() ? 0 : sums.front().segments;
  out.klipper = klipper;
  out.details = fmt::format("Welch PSD, Hann window of {} samples ({:.4g} Hz bins), 50 % overlap, {} segments per axis, "
                            "mean removed per segment; peaks read off PSD / f^{:g} (the excitation's spectrum); damping from the half-power bandwidth matched to the base-excited "
                            "|T|^2 smeared by the window; 95 % CIs from the PSD variance at the half-power points (noise only)",
                            seg, delta, segs, exponent);
  return out;
}

Identification identify_spectrum(const std::vector<double>& t, const std::vector<double>& x, const SpectrumOptions& o) {
  if (t.size() != x.size())
    throw InvalidArgument("x", std::to_string(x.size()), fmt::format("{} samples, as t", t.size()),
                          "identify: t and x must have the same length");
  if (t.size() < 64) throw InvalidArgument("t", std::to_string(t.size()), "at least 64 samples", "identify: the spectrum needs at least 64 samples");
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(x[i]))
      throw InvalidArgument(std::isfinite(t[i]) ? "x" : "t", fmt::format("{}", std::isfinite(t[i]) ? x[i] : t[i]),
                            "finite samples", fmt::format("identify: sample {} is not finite", i));
    if (i > 0 && !(t[i] > t[i - 1]))
      throw InvalidArgument("t", fmt::format("{}", t[i]), "increasing times", fmt::format("identify: t[{}] does not increase", i));
  }
  Trace tr{"signal", t, {"x"}, {x}, 0, false};
  return identify_spectrum(std::vector<Trace>{tr}, o);
}

}  // namespace inshape
