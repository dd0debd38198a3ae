// Which identification a recording asks for: its excitation read from the data (a sweep, plucks,
// a steady shake, a free decay) and identify(), which picks the method from it (identify.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "detail.hpp"
#include "inshape/error.hpp"
#include "inshape/identify.hpp"

namespace inshape {

namespace {

// How far the envelope of y strays from an exponential: the RMS over windows of one period of the
// strongest FFT component, the standard deviation of its log about a straight line (0 for a free
// decay without noise, ~0.5 for a randomly excited narrowband response). Infinity when y holds
// fewer than 6 such windows (too short to tell).
double envelope_scatter(const std::vector<double>& y, double rate) {
  if (y.size() < 64) return INFINITY;
  std::size_t n_fft = 1;
  while (n_fft < 4 * y.size()) n_fft *= 2;
  const std::vector<double> w = identify_detail::hann(y.size());
  std::vector<double> yw(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) yw[i] = y[i] * w[i];
  const std::vector<double> p = identify_detail::power_spectrum(yw, n_fft);
  std::size_t top = 1;
  for (std::size_t k = 2; k < p.size(); ++k)
    if (p[k] > p[top]) top = k;
  const double f = static_cast<double>(top) * rate / static_cast<double>(n_fft);
  const auto window = static_cast<std::size_t>(std::max(8.0, std::round(rate / f)));
  const std::size_t count = y.size() / window;
  if (count < 6) return INFINITY;
  std::vector<double> u, v;
  for (std::size_t j = 0; j < count; ++j) {
    double e = 0;
    for (std::size_t i = j * window; i < (j + 1) * window; ++i) e += y[i] * y[i];
    if (!(e > 0)) return INFINITY;
    u.push_back(static_cast<double>(j));
    v.push_back(0.5 * std::log(e / static_cast<double>(window)));
  }
  const std::vector<double> r = identify_detail::detrended(u, v);
  double ss = 0;
  for (double x : r) ss += x * x;
  return std::sqrt(ss / static_cast<double>(count - 2));
}

}  // namespace

const char* excitation_name(Excitation e) {
  switch (e) {
    case Excitation::kSweep: return "sweep";
    case Excitation::kPluck: return "pluck";
    case Excitation::kFreeDecay: return "free decay";
    case Excitation::kShake: return "shake";
    default: return "unknown";
  }
}

ExcitationReading classify_excitation(const Trace& tr) {
  ExcitationReading out;
  const double rate = sampling(tr.time).sample_rate_hz;
  // Windows of ~0.25 s (a power of two, >= 64 samples): energy and dominant frequency in
  // [5, min(200, 0.45 rate)] Hz of the sum of the axes' periodograms (each window's mean removed).
  std::size_t win = 64;
  while (static_cast<double>(win * 2) <= 0.25 * rate) win *= 2;
  const std::size_t count = tr.time.size() / win;
  if (count < 8) {
    out.why = fmt::format("{} windows of {} samples: too short to tell", count, win);
    return out;
  }
  const std::vector<double> w = identify_detail::hann(win);
  identify_detail::PowerSpectrum fft(win);
  std::vector<double> energy(count), dominant(count), buf(win), p;
  const double f_lo = 5.0, f_hi = std::min(200.0, 0.45 * rate);
  for (std::size_t j = 0; j < count; ++j) {
    std::vector<double> sum(win / 2 + 1, 0.0);
    double e = 0;
    for (const std::vector<double>& x : tr.columns) {
      double mean = 0;
      for (std::size_t i = 0; i < win; ++i) mean += x[j * win + i];
      mean /= static_cast<double>(win);
      for (std::size_t i = 0; i < win; ++i) {
        const double v = x[j * win + i] - mean;
        e += v * v;
        buf[i] = v * w[i];
      }
      fft(buf, p);
      for (std::size_t k = 0; k < sum.size(); ++k) sum[k] += p[k];
    }
    energy[j] = e;
    std::size_t best = 0;
    for (std::size_t k = 1; k < sum.size(); ++k) {
      const double f = static_cast<double>(k) * rate / static_cast<double>(win);
      if (f >= f_lo && f <= f_hi && (best == 0 || sum[k] > sum[best])) best = k;
    }
    dominant[j] = static_cast<double>(best) * rate / static_cast<double>(win);
  }
  std::vector<double> sorted = energy;
  std::sort(sorted.begin(), sorted.end());
  const double median = std::max(sorted[count / 2], 1e-300), top = sorted.back();
  // Sweep: over the windows carrying energy, the dominant frequency rises with time (Spearman rank
  // correlation >= 0.7) across at least a factor 2.
  std::vector<double> tj, fj;
  for (std::size_t j = 0; j < count; ++j)
    if (energy[j] >= 0.05 * median) tj.push_back(static_cast<double>(j)), fj.push_back(dominant[j]);
  const auto ranks = [](const std::vector<double>& v) {
    std::vector<std::size_t> idx(v.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
    std::vector<double> r(v.size());
    for (std::size_t i = 0; i < idx.size();) {
      std::size_t k = i;
      while (k + 1 < idx.size() && v[idx[k + 1]] == v[idx[i]]) ++k;
      for (std::size_t m = i; m <= k; ++m) r[idx[m]] = 0.5 * static_cast<double>(i + k);
      i = k + 1;
    }
    return r;
  };
  double rho = 0;
  if (tj.size() >= 8) {
    const std::vector<double> a = ranks(tj), b = ranks(fj);
    double ma = 0, mb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
    ma /= static_cast<double>(a.size()), mb /= static_cast<double>(b.size());
    double sab = 0, saa = 0, sbb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) sab += (a[i] - ma) * (b[i] - mb), saa += (a[i] - ma) * (a[i] - ma), sbb += (b[i] - mb) * (b[i] - mb);
    rho = saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
  }
  std::vector<double> fs = fj;
  std::sort(fs.begin(), fs.end());
  const double f10 = fs.empty() ? 0 : fs[fs.size() / 10], f90 = fs.empty() ? 0 : fs[fs.size() * 9 / 10];
  out.burstiness = top / median;
  out.sweep_correlation = rho;
  if (rho >= 0.7 && f10 > 0 && f90 >= 2 * f10) {
    out.excitation = Excitation::kSweep;
    out.why = fmt::format("the dominant frequency climbs from {:.3g} to {:.3g} Hz through the record (rank correlation {:.2f}): a "
                          "resonance sweep", f10, f90, rho);
  } else if (out.burstiness >= 30) {
    out.excitation = Excitation::kPluck;
    // The strongest burst, up to where the next one starts (the energy falls below 1/100 of the
    // peak, then rises above 1/10 again), so the free decay fits one pluck.
    std::size_t jmax = 0;
    for (std::size_t j = 1; j < count; ++j)
      if (energy[j] > energy[jmax]) jmax = j;
    std::size_t jend = count;
    bool quiet = false;
    for (std::size_t j = jmax + 1; j < count; ++j) {
      if (energy[j] < 0.01 * top) quiet = true;
      if (quiet && energy[j] > 0.1 * top) {
        jend = j;
        break;
      }
    }
    out.pluck_start = tr.time[jmax * win];
    out.pluck_end = tr.time[std::min(jend * win, tr.time.size()) - 1];
    out.why = fmt::format("short bursts {:.3g}x the median energy of its {:.2g} s windows, at a steady frequency (rank correlation "
                          "{:.2f}): plucks or taps, each a free decay", out.burstiness, static_cast<double>(win) / rate, rho);
  } else {
    out.excitation = Excitation::kShake;
    out.why = fmt::format("neither a sweep (rank correlation {:.2f}) nor bursts ({:.3g}x the median energy): a steady shake", rho,
                          out.burstiness);
  }
  return out;
}

Identification identify(const std::vector<Trace>& traces, const IdentifyOptions& o) {
  if (traces.empty()) throw InvalidArgument("traces", "none", "at least one record", "identify: no input records");
  IdentifyMethod method = o.method;
  std::string why;
  double steady_start = std::numeric_limits<double>::quiet_NaN();  // auto: a steady sway's fit start
  Excitation excitation = Excitation::kUnknown;
  double exponent = o.input_exponent;
  double band_lo = o.band_lo_hz, band_hi = o.band_hi_hz;
  std::vector<Trace> cut;  // plucks: each record cut to its strongest pluck
  if (traces.front().klipper) {
    const ExcitationReading r = classify_excitation(traces.front());
    excitation = r.excitation;
    if (method == IdentifyMethod::kAuto) {
      if (r.excitation == Excitation::kPluck) {
        method = IdentifyMethod::kFreeDecay;
        // Plucked belts ring at 50-200 Hz; the accelerometer's clicks (a kHz transient) are not a mode.
        const double rate = sampling(traces.front().time).sample_rate_hz;
        if (band_lo == 0 && band_hi == 0) band_lo = 5.0, band_hi = std::min(400.0, 0.45 * rate);
        why = fmt::format("Klipper accelerometer data, {}: free decay{} of the strongest pluck (t = {:.6g} .. {:.6g} s)", r.why,
                          o.band_lo_hz == 0 && o.band_hi_hz == 0 ? fmt::format(" in [{:g}, {:.4g}] Hz (`band` to change)", band_lo, band_hi) : "",
                          r.pluck_start, r.pluck_end);
        for (const Trace& tr : traces) {
          Trace c = tr;
          c.time.clear();
          for (auto& col : c.columns) col.clear();
          for (std::size_t i = 0; i < tr.time.size(); ++i)
            if (tr.time[i] >= r.pluck_start && tr.time[i] <= r.pluck_end) {
              c.time.push_back(tr.time[i]);
              for (std::size_t k = 0; k < tr.columns.size(); ++k) c.columns[k].push_back(tr.columns[k][i]);
            }
          if (c.time.size() >= 64) cut.push_back(std::move(c));
        }
      } else {
        method = IdentifyMethod::kSpectrum;
        if (r.excitation == Excitation::kShake && std::isnan(exponent)) exponent = 0.0;
        why = fmt::format("Klipper accelerometer data, {}: spectrum{}", r.why,
                          r.excitation == Excitation::kShake ? " with a flat excitation (`input_exponent` 0)" : "");
      }
    }
  }
  if (method == IdentifyMethod::kAuto) {
    {
      // A free decay loses energy: RMS of the last quarter well below the first quarter's.
      // From the fit's start (given, or the largest deviation), as the free-decay fit would.
      std::vector<double> y = identify_detail::detrended(traces.front().time, traces.front().columns.front());
      std::size_t start = 0;
      if (std::isnan(o.start_time)) {
        for (std::size_t i = 0; i < y.size(); ++i)
          if (std::abs(y[i]) > std::abs(y[start])) start = i;
      } else {
        while (start + 1 < y.size() && traces.front().time[start] < o.start_time) ++start;
      }
      y.erase(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(std::min(start, y.size() - 8)));
      const std::size_t q = y.size() / 4;
      double first = 0, last = 0;
      for (std::size_t i = 0; i < q; ++i) first += y[i] * y[i], last += y[y.size() - 1 - i] * y[y.size() - 1 - i];
      const bool decays = last < 0.8 * first;  // RMS ratio < 0.89: even a lightly damped crane qualifies
      // A sway that barely decays (an undamped or very lightly damped pendulum) is still a free
      // motion: its envelope follows an exponential closely, where a randomly excited response's
      // envelope wanders (a Rayleigh-distributed amplitude: log scatter ~0.5). Its largest
      // deviation can lie anywhere, so this looks from the first swing within 90 % of it, and the
      // fit starts there.
      double steadiness = 0.0;
      if (!decays && std::isnan(o.start_time)) {
        const std::vector<double> whole = identify_detail::detrended(traces.front().time, traces.front().columns.front());
        std::size_t swing = 0;
        while (swing < start && std::abs(whole[swing]) < 0.9 * std::abs(whole[start])) ++swing;
        steadiness = envelope_scatter(std::vector<double>(whole.begin() + static_cast<std::ptrdiff_t>(swing), whole.end()),
                                      sampling(traces.front().time).sample_rate_hz);
        if (steadiness < 0.1) steady_start = traces.front().time[swing];
      } else if (!decays) {
        steadiness = envelope_scatter(y, sampling(traces.front().time).sample_rate_hz);
      }
      const bool free_motion = decays || steadiness < 0.1;
      method = free_motion ? IdentifyMethod::kFreeDecay : IdentifyMethod::kSpectrum;
      why = fmt::format("the signal's RMS {} from the first to the last quarter ({:.3g} x){}: {}",
                        decays ? "decays" : "does not decay", std::sqrt(last / std::max(first, 1e-300)),
                        decays ? "" : fmt::format(", its envelope {} an exponential (log scatter {:.2g})",
                                                  steadiness < 0.1 ? "follows" : "does not follow", steadiness),
                        free_motion ? "free decay" : "spectrum");
    }
  }
  Identification out;
  for (const Trace& tr : traces) out.rows += tr.time.size();
  if (method == IdentifyMethod::kFreeDecay) {
    FreeDecayOptions f;
    f.modes = o.modes;
    f.band_lo_hz = band_lo;
    f.band_hi_hz = band_hi;
    f.start_time = std::isnan(o.start_time) ? steady_start : o.start_time;
    out = identify_free_decay(cut.empty() ? traces : cut, f);
    if (!cut.empty()) {
      out.rows = 0;
      for (const Trace& tr : traces) out.rows += tr.time.size();
    }
  } else {
    SpectrumOptions s;
    s.modes = o.modes;
    s.band_lo_hz = o.band_lo_hz;
    s.band_hi_hz = o.band_hi_hz;
    s.segment = o.segment;
    s.input_exponent = exponent;
    out = identify_spectrum(traces, s);
  }
  if (!why.empty()) out.warnings.insert(out.warnings.begin(), "method auto: " + why);
  out.klipper = traces.front().klipper;
  if (excitation != Excitation::kUnknown) out.excitation = excitation;
  else if (!why.empty()) out.excitation = method == IdentifyMethod::kFreeDecay ? Excitation::kFreeDecay : Excitation::kShake;
  return out;
}

}  // namespace inshape
