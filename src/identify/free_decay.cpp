// Free-decay identification: matrix pencil start, Levenberg-Marquardt refinement, covariance CIs.
#include "inshape/error.hpp"
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <unsupported/Eigen/NonLinearOptimization>

#include "detail.hpp"
#include "inshape/identify.hpp"

namespace inshape {

namespace {

using identify_detail::detrended;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kZ95 = 1.959963984540054;  // two-sided 95 % normal quantile (n >> p, so t ~ z)

struct Pole {
  double omega;  // natural [rad/s]
  double zeta;
};

// Hua & Sarkar (1990) matrix pencil, the SVD variant with the right singular subspace taken from
// the eigenvectors of Y^T Y: poles z of y[k] = sum c_m z_m^k + noise, order `order`, pencil L = N/3.
std::vector<std::complex<double>> matrix_pencil(const std::vector<double>& y, int order) {
  const Eigen::Index n = static_cast<Eigen::Index>(y.size());
  const Eigen::Index L = n / 3;
  if (L < order + 1) return {};
  Eigen::MatrixXd Y(n - L, L + 1);
  for (Eigen::Index i = 0; i < n - L; ++i)
    for (Eigen::Index j = 0; j <= L; ++j) Y(i, j) = y[static_cast<std::size_t>(i + j)];
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Y.transpose() * Y);
  // Eigenvalues ascending: the signal subspace is the last `order` eigenvectors.
  const Eigen::MatrixXd V = es.eigenvectors().rightCols(order);
  const Eigen::MatrixXd V1 = V.topRows(L), V2 = V.bottomRows(L);
  // V1 A = V2 (least squares): eig(A) are the poles (rows of Y span the shifted pole vectors).
  const Eigen::MatrixXd A = V1.completeOrthogonalDecomposition().solve(V2);
  Eigen::EigenSolver<Eigen::MatrixXd> eig(A);
  std::vector<std::complex<double>> z;
  for (Eigen::Index i = 0; i < eig.eigenvalues().size(); ++i) z.push_back(eig.eigenvalues()(i));
  return z;
}

// The model x = c0 + c1 tau + sum_k exp(-zeta w tau)(a cos(w_d tau) + b sin(w_d tau)), parameters
// [w_k, zeta_k, a_k, b_k]..., c0, c1.
struct DecayModel {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;

  const std::vector<double>* tau;
  const std::vector<double>* data;
  int modes;

  int inputs() const { return 4 * modes + 2; }
  int values() const { return static_cast<int>(tau->size()); }

  int operator()(const Eigen::VectorXd& p, Eigen::VectorXd& f) const {
    evaluate(p, &f, nullptr);
    return 0;
  }
  int df(const Eigen::VectorXd& p, Eigen::MatrixXd& J) const {
    evaluate(p, nullptr, &J);
    return 0;
  }
  void evaluate(const Eigen::VectorXd& p, Eigen::VectorXd* f, Eigen::MatrixXd* J) const {
    const std::size_t n = tau->size();
    if (f) f->resize(static_cast<Eigen::Index>(n));
    if (J) J->resize(static_cast<Eigen::Index>(n), inputs());
    const Eigen::Index c = 4 * modes;
    for (std::size_t i = 0; i < n; ++i) {
      const double t = (*tau)[i];
      const auto r = static_cast<Eigen::Index>(i);
      double value = p(c) + p(c + 1) * t;
      for (int k = 0; k < modes; ++k) {
        const double w = p(4 * k), z = p(4 * k + 1), a = p(4 * k + 2), b = p(4 * k + 3);
        const double q = std::sqrt(std::max(1.0 - z * z, 1e-12));
        const double E = std::exp(-z * w * t), C = std::cos(w * q * t), S = std::sin(w * q * t);
        const double g = E * (a * C + b * S);
        value += g;
        if (J) {
          const double h = E * (-a * S + b * C) * t;  // d g / d(w_d) / ... times tau
          (*J)(r, 4 * k) = -z * t * g + h * q;
          (*J)(r, 4 * k + 1) = -w * t * g - h * w * z / q;
          (*J)(r, 4 * k + 2) = E * C;
          (*J)(r, 4 * k + 3) = E * S;
        }
      }
      if (f) (*f)(r) = value - (*data)[i];
      if (J) {
        (*J)(r, c) = 1.0;
        (*J)(r, c + 1) = t;
      }
    }
  }
};

// Linear least squares for the amplitudes (a, b per pole, c0, c1) with the poles fixed.
Eigen::VectorXd linear_amplitudes(const std::vector<double>& tau, const std::vector<double>& y,
                                  const std::vector<Pole>& poles) {
  const auto n = static_cast<Eigen::Index>(tau.size());
  const auto m = static_cast<Eigen::Index>(2 * poles.size() + 2);
  Eigen::MatrixXd B(n, m);
  Eigen::VectorXd rhs(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = tau[static_cast<std::size_t>(i)];
    for (std::size_t k = 0; k < poles.size(); ++k) {
      const double q = std::sqrt(1.0 - poles[k].zeta * poles[k].zeta);
      const double E = std::exp(-poles[k].zeta * poles[k].omega * t);
      B(i, static_cast<Eigen::Index>(2 * k)) = E * std::cos(poles[k].omega * q * t);
      B(i, static_cast<Eigen::Index>(2 * k + 1)) = E * std::sin(poles[k].omega * q * t);
    }
    B(i, m - 2) = 1.0;
    B(i, m - 1) = t;
    rhs(i) = y[static_cast<std::size_t>(i)];
  }
  return B.colPivHouseholderQr().solve(rhs);
}

struct RecordFit {
  std::vector<IdentifiedMode> modes;
  std::vector<double> sigma_omega, sigma_zeta;  // standard errors [rad/s], [-]
  std::vector<double> tau, data, model;         // for the plot
  double t0 = 0.0;
  double rho = 0.0;                             // lag-1 autocorrelation of the residuals
};

RecordFit fit_from(const std::vector<double>& t_all, const std::vector<double>& x_all, const std::string& axis,
                   const FreeDecayOptions& o, std::vector<std::string>& warnings, const std::string& where, std::size_t start) {
  const Sampling s = sampling(t_all);
  const double nyquist = s.sample_rate_hz / 2.0;
  const double band_lo = o.band_lo_hz, band_hi = o.band_hi_hz > 0 ? o.band_hi_hz : nyquist;
  const std::size_t min_rows = static_cast<std::size_t>(8 * o.modes + 16);
  if (t_all.size() - start < min_rows)
    throw InvalidArgument(where, fmt::format("{} samples", t_all.size() - start), fmt::format("at least {} samples after the start", min_rows),
                          fmt::format("only {} samples after the start of the decay at t = {} s, need {}",
                                      t_all.size() - start, t_all[std::min(start, t_all.size() - 1)], min_rows));
  RecordFit fit;
  fit.t0 = t_all[start];
  std::vector<double> tau(t_all.size() - start), x(t_all.size() - start);
  for (std::size_t i = start; i < t_all.size(); ++i) tau[i - start] = t_all[i] - fit.t0, x[i - start] = x_all[i];
  const double T = tau.back();

  // Uniform samples for the pencil: resampled if uneven, then block-averaged to at most ~600
  // samples (block averaging is linear and time-invariant, so it keeps the poles) while keeping
  // >= 10 samples per period of the highest spectral peak (FFT of the detrended window).
  std::vector<double> u = s.uniform ? x : resample_uniform(tau, x, s.sample_rate_hz);
  {
    std::vector<double> tu(u.size());
    for (std::size_t i = 0; i < u.size(); ++i) tu[i] = static_cast<double>(i);
    u = detrended(tu, u);
  }
  std::size_t n_fft = 1;
  while (n_fft < 4 * u.size()) n_fft *= 2;
  const std::vector<double> spec = identify_detail::power_spectrum(u, n_fft);
  const double df = s.sample_rate_hz / static_cast<double>(n_fft);
  const auto bin = [df](double f) { return static_cast<std::size_t>(std::max(0.0, f / df)); };
  std::vector<std::size_t> pk = identify_detail::peaks(spec, std::max(bin(band_lo), bin(1.0 / T) + 1),
                                                       std::min(bin(band_hi), spec.size() - 2), 1.5);
  double f_top = 0.0;
  for (std::size_t i = 0; i < pk.size() && i < static_cast<std::size_t>(o.modes) + 1; ++i)
    f_top = std::max(f_top, static_cast<double>(pk[i]) * df);
  if (pk.empty()) throw std::runtime_error(fmt::format("{}: no spectral peak in the band [{}, {}] Hz", where, band_lo, band_hi));
  std::size_t D = std::max<std::size_t>(1, (u.size() + 599) / 600);
  D = std::min(D, std::max<std::size_t>(1, static_cast<std::size_t>(s.sample_rate_hz / (10.0 * f_top))));
  std::vector<double> yd;
  for (std::size_t j = 0; (j + 1) * D <= u.size() && yd.size() < 600; ++j) {
    double sum = 0;
    for (std::size_t i = j * D; i < (j + 1) * D; ++i) sum += u[i];
    yd.push_back(sum / static_cast<double>(D));
  }
  const double rate_d = s.sample_rate_hz / static_cast<double>(D);

  std::vector<Pole> candidates;
  for (const std::complex<double>& z : matrix_pencil(yd, 2 * o.modes + 4)) {
    if (z.imag() <= 0.0 || std::abs(z) <= 0.0) continue;
    const std::complex<double> sp = std::log(z) * rate_d;
    const double w = std::abs(sp), zeta = -sp.real() / w;
    const double f = w / kTwoPi;
    if (f < band_lo || f > band_hi || f < 1.0 / T || zeta < -0.05 || zeta > 0.7) continue;
    candidates.push_back({w, std::max(zeta, 1e-4)});
  }
  // Spectrum peaks as further starts (damping guessed 1 %), for modes the pencil missed.
  for (std::size_t i = 0; i < pk.size() && i < static_cast<std::size_t>(o.modes); ++i) {
    const double w = kTwoPi * static_cast<double>(pk[i]) * df;
    bool near = false;
    for (const Pole& c : candidates) near = near || std::abs(c.omega - w) < kTwoPi * 3.0 * df + 0.02 * w;
    if (!near) candidates.push_back({w, 0.01});
  }
  // Keep the `modes` poles that carry the most energy over the window.
  const Eigen::VectorXd amp = linear_amplitudes(tau, x, candidates);
  std::vector<std::pair<double, std::size_t>> energy;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const double a2 = amp(static_cast<Eigen::Index>(2 * k)) * amp(static_cast<Eigen::Index>(2 * k)) +
                      amp(static_cast<Eigen::Index>(2 * k + 1)) * amp(static_cast<Eigen::Index>(2 * k + 1));
    const double sig = candidates[k].zeta * candidates[k].omega;
    energy.push_back({a2 * (sig * T > 1e-9 ? (1.0 - std::exp(-2.0 * sig * T)) / (2.0 * sig) : T), k});
  }
  std::sort(energy.rbegin(), energy.rend());
  const int m = std::min<int>(o.modes, static_cast<int>(energy.size()));
  if (m == 0) throw std::runtime_error(fmt::format("{}: no decaying oscillation found in [{}, {}] Hz", where, band_lo, band_hi));
  if (m < o.modes)
    warnings.push_back(fmt::format("{}: {} of the {} requested modes found", where, m, o.modes));
  std::vector<Pole> chosen;
  for (int k = 0; k < m; ++k) chosen.push_back(candidates[energy[static_cast<std::size_t>(k)].second]);
  const Eigen::VectorXd lin = linear_amplitudes(tau, x, chosen);

  Eigen::VectorXd p(4 * m + 2);
  for (int k = 0; k < m; ++k) {
    p(4 * k) = chosen[static_cast<std::size_t>(k)].omega;
    p(4 * k + 1) = chosen[static_cast<std::size_t>(k)].zeta;
    p(4 * k + 2) = lin(2 * k);
    p(4 * k + 3) = lin(2 * k + 1);
  }
  p(4 * m) = lin(2 * m);
  p(4 * m + 1) = lin(2 * m + 1);
  DecayModel model{&tau, &x, m};
  Eigen::LevenbergMarquardt<DecayModel> lm(model);
  lm.parameters.maxfev = 400 * (4 * m + 3);
  lm.parameters.xtol = 1e-12;
  lm.parameters.ftol = 1e-12;
  lm.minimize(p);

  // Covariance s^2 (J^T J)^-1 (Gauss-Newton at the optimum), s^2 = RSS / (n - p).
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  model.evaluate(p, &r, &J);
  const double n = static_cast<double>(tau.size());
  const double dof = n - static_cast<double>(p.size());
  double s2 = r.squaredNorm() / dof;
  // Correlated residuals (a low-passed sensor, an unmodelled slow motion) make s^2 (J^T J)^-1 too
  // small; an AR(1) residual inflates the variance of a mean by (1 + rho)/(1 - rho).
  double c0 = 0, c1 = 0;
  for (Eigen::Index i = 0; i < r.size(); ++i) c0 += r(i) * r(i);
  for (Eigen::Index i = 1; i < r.size(); ++i) c1 += r(i) * r(i - 1);
  const double rho = c0 > 0 ? c1 / c0 : 0.0;
  fit.rho = rho;
  if (rho > 0.2) {
    const double factor = (1.0 + rho) / (1.0 - std::min(rho, 0.99));
    s2 *= factor;
    warnings.push_back(fmt::format("{}: residuals are correlated (lag-1 r = {:.2f}); confidence intervals widened {:.2f}x",
                                   where, rho, std::sqrt(factor)));
  }
  const Eigen::MatrixXd cov = s2 * (J.transpose() * J).completeOrthogonalDecomposition().pseudoInverse();
  double var_x = 0, mean_x = 0;
  for (double v : x) mean_x += v;
  mean_x /= n;
  for (double v : x) var_x += (v - mean_x) * (v - mean_x);
  const double r2 = var_x > 0 ? 1.0 - r.squaredNorm() / var_x : 0.0;
  // A fit that leaves much of the signal unexplained, in residuals that are not noise (correlated:
  // an unmodelled motion, a click, another mode), gives intervals that describe the noise of the
  // wrong model. Below half the variance explained: refused. Below 90 %: the intervals are widened
  // by sqrt((1 - R^2) / 0.1) on top of the AR(1) factor (1 at R^2 = 0.9, 2.2x at 0.5; a stated
  // heuristic, docs/identify.md). Uncorrelated residuals (white noise) keep their intervals.
  if (r2 < 0.5 && rho > 0.5)
    throw std::runtime_error(fmt::format(
        "{}: the fit explains only {:.0f} % of the signal's variance and its residuals are correlated (lag-1 r = {:.2f}): "
        "an unmodelled motion, not noise, so no honest interval can be given; narrow the band to the mode, raise the mode "
        "count, or use the spectrum method", where, 100 * r2, rho));
  if (r2 < 0.5) warnings.push_back(fmt::format("{}: the fit explains only {:.0f} % of the signal's variance", where, 100 * r2));
  double widen = 1.0;
  if (r2 < 0.9 && rho > 0.2) {
    widen = std::sqrt((1.0 - r2) / 0.1);
    warnings.push_back(fmt::format("{}: the fit explains {:.0f} % of the signal's variance (correlated residuals): confidence "
                                   "intervals widened a further {:.2f}x", where, 100 * r2, widen));
  }

  for (int k = 0; k < m; ++k) {
    const double w = p(4 * k), z = p(4 * k + 1);
    const double sw = widen * std::sqrt(std::max(cov(4 * k, 4 * k), 0.0)), sz = widen * std::sqrt(std::max(cov(4 * k + 1, 4 * k + 1), 0.0));
    if (z < 0) warnings.push_back(fmt::format("{}: mode at {:.4g} Hz grows (damping {:.3g} < 0)", where, w / kTwoPi, z));
    if (w / kTwoPi < band_lo || w / kTwoPi > band_hi || z >= 0.95) {
      warnings.push_back(fmt::format("{}: dropped a fitted term at {:.4g} Hz with damping {:.3g} (outside the band or "
                                     "not oscillatory)", where, w / kTwoPi, z));
      continue;
    }
    if (kZ95 * sw > 0.05 * w || kZ95 * sz > std::max(z, 1e-3))
      warnings.push_back(fmt::format("{}: the mode at {:.4g} Hz is poorly determined (95 % CI +-{:.2g} % in frequency, "
                                     "+-{:.2g} in damping): noise, or no such mode in the band", where, w / kTwoPi,
                                     100 * kZ95 * sw / w, kZ95 * sz));
    IdentifiedMode mode;
    mode.frequency_hz = w / kTwoPi;
    mode.damping = z;
    mode.frequency_ci_lo = (w - kZ95 * sw) / kTwoPi;
    mode.frequency_ci_hi = (w + kZ95 * sw) / kTwoPi;
    mode.damping_ci_lo = std::max(0.0, z - kZ95 * sz);
    mode.damping_ci_hi = z + kZ95 * sz;
    mode.amplitude = std::hypot(p(4 * k + 2), p(4 * k + 3));
    mode.axis = axis;
    fit.modes.push_back(mode);
    fit.sigma_omega.push_back(sw);
    fit.sigma_zeta.push_back(sz);
  }
  if (fit.modes.empty())
    throw std::runtime_error(fmt::format("{}: no decaying oscillation found in [{}, {}] Hz", where, band_lo, band_hi));
  // Sort by frequency (so records can be matched mode by mode).
  std::vector<std::size_t> order(fit.modes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return fit.modes[a].frequency_hz < fit.modes[b].frequency_hz; });
  RecordFit sorted = fit;
  for (std::size_t i = 0; i < order.size(); ++i) {
    sorted.modes[i] = fit.modes[order[i]];
    sorted.sigma_omega[i] = fit.sigma_omega[order[i]];
    sorted.sigma_zeta[i] = fit.sigma_zeta[order[i]];
  }
  sorted.tau = tau;
  sorted.data = x;
  sorted.model.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) sorted.model[i] = x[i] + r(static_cast<Eigen::Index>(i));
  return sorted;
}

// The decay starts at --start, or at the largest deviation of the detrended signal. A record that
// also holds the forced part (the motion before a stop) leaves correlated residuals from there;
// then later starts are tried (the largest deviation after 1/8, 2/8, ... of the record) and the fit
// with the whitest residuals is kept, and said.
RecordFit fit_record(const std::vector<double>& t_all, const std::vector<double>& x_all, const std::string& axis,
                     const FreeDecayOptions& o, std::vector<std::string>& warnings, const std::string& where) {
  if (!std::isnan(o.start_time)) {
    std::size_t start = 0;
    while (start < t_all.size() && t_all[start] < o.start_time) ++start;
    return fit_from(t_all, x_all, axis, o, warnings, where, start);
  }
  const std::vector<double> y = detrended(t_all, x_all);
  const std::size_t n = y.size(), min_rows = static_cast<std::size_t>(8 * o.modes + 16);
  std::vector<std::size_t> starts;
  for (std::size_t k = 0; k < 5; ++k) {
    std::size_t idx = k * n / 8;
    for (std::size_t i = k * n / 8; i < n; ++i)
      if (std::abs(y[i]) > std::abs(y[idx])) idx = i;
    if (n - idx >= min_rows && std::find(starts.begin(), starts.end(), idx) == starts.end()) starts.push_back(idx);
  }
  if (starts.empty()) starts.push_back(0);
  std::vector<std::string> first_warnings;
  RecordFit best = fit_from(t_all, x_all, axis, o, first_warnings, where, starts[0]);
  std::vector<std::string> best_warnings = first_warnings;
  for (std::size_t k = 1; k < starts.size() && best.rho > 0.5; ++k) {
    std::vector<std::string> w;
    try {
      RecordFit f = fit_from(t_all, x_all, axis, o, w, where, starts[k]);
      if (f.rho < best.rho - 0.05) best = std::move(f), best_warnings = std::move(w);
    } catch (const std::exception&) {
      // a later start with no oscillation left: keep the earlier fit
    }
  }
  if (best.t0 != t_all[starts[0]])
    best_warnings.insert(best_warnings.begin(),
                         fmt::format("{}: the decay taken to start at t = {:.6g} s (from the largest deviation at {:.6g} s "
                                     "the residuals stay correlated: a forced part? `start_time` sets it)",
                                     where, best.t0, t_all[starts[0]]));
  warnings.insert(warnings.end(), best_warnings.begin(), best_warnings.end());
  return best;
}

}  // namespace

Identification identify_free_decay(const std::vector<Trace>& traces, const FreeDecayOptions& o) {
  if (o.modes < 1 || o.modes > 8) throw InvalidArgument("modes", fmt::format("{}", o.modes), "1..8", fmt::format("{} is not in 1..8", o.modes));
  if (o.band_lo_hz < 0 || o.band_hi_hz < 0 || (o.band_hi_hz > 0 && o.band_hi_hz <= o.band_lo_hz))
    throw InvalidArgument("band", fmt::format("[{}, {}]", o.band_lo_hz, o.band_hi_hz), "0 <= LO < HI [Hz]",
                          fmt::format("[{}, {}] Hz must have 0 <= LO < HI", o.band_lo_hz, o.band_hi_hz));
  if (traces.empty()) throw InvalidArgument("traces", "none", "at least one record", "identify: no input records");
  Identification out;
  for (const Trace& tr : traces) out.rows += tr.time.size();
  out.method = "free-decay";
  std::vector<double> rates;
  // Per axis: every record's fit.
  std::vector<std::string> axes;
  std::vector<std::vector<RecordFit>> fits;
  std::vector<std::string> refused;  // axes whose fit was refused
  for (const Trace& tr : traces) {
    const Sampling s = sampling(tr.time);
    rates.push_back(s.sample_rate_hz);
    if (!s.uniform)
      out.warnings.push_back(fmt::format("{}: uneven sampling (intervals deviate up to {:.1f} % from the median {:.6g} s); "
                                         "the fit uses the recorded times, the starting estimate a uniform resampling",
                                         tr.source, 100 * s.max_deviation, 1.0 / s.sample_rate_hz));
    if (tr.skipped_rows > 0) out.warnings.push_back(fmt::format("{}: {} bad rows skipped", tr.source, tr.skipped_rows));
    for (std::size_t c = 0; c < tr.columns.size(); ++c) {
      const std::string where = tr.source + " " + tr.names[c];
      RecordFit f;
      try {
        f = fit_record(tr.time, tr.columns[c], tr.names[c], o, out.warnings, where);
      } catch (const std::runtime_error& e) {
        // One axis of several that gives no (honest) mode: the others still can; said, and the
        // error stands when no axis is left.
        if (traces.size() * tr.columns.size() == 1) throw;
        out.warnings.push_back(fmt::format("{} (axis left out)", e.what()));
        refused.push_back(e.what());
        continue;
      }
      out.samples += f.tau.size();
      const auto it = std::find(axes.begin(), axes.end(), tr.names[c]);
      if (it == axes.end()) {
        axes.push_back(tr.names[c]);
        fits.push_back({});
        Identification::Curve curve{tr.names[c], {}, {}, {}};
        const std::size_t step = std::max<std::size_t>(1, f.tau.size() / 4000);
        for (std::size_t i = 0; i < f.tau.size(); i += step) {
          curve.x.push_back(f.tau[i] + f.t0);
          curve.data.push_back(f.data[i]);
          curve.model.push_back(f.model[i]);
        }
        out.curves.push_back(std::move(curve));
        fits.back().push_back(std::move(f));
      } else {
        fits[static_cast<std::size_t>(it - axes.begin())].push_back(std::move(f));
      }
    }
  }
  if (fits.empty()) throw std::runtime_error(refused.empty() ? "identify: no mode found" : refused.front());
  std::sort(rates.begin(), rates.end());
  out.sample_rate_hz = rates[rates.size() / 2];
  // Several records of one axis: inverse-variance weighted means, mode by mode (sorted by frequency).
  for (std::size_t a = 0; a < axes.size(); ++a) {
    std::size_t count = fits[a].front().modes.size();
    for (const RecordFit& f : fits[a]) count = std::min(count, f.modes.size());
    for (std::size_t k = 0; k < count; ++k) {
      if (fits[a].size() == 1) {
        out.modes.push_back(fits[a][0].modes[k]);
        continue;
      }
      double ww = 0, w = 0, wz = 0, z = 0, amp = 0;
      for (const RecordFit& f : fits[a]) {
        const double sw = std::max(f.sigma_omega[k], 1e-15), sz = std::max(f.sigma_zeta[k], 1e-15);
        ww += 1 / (sw * sw);
        w += kTwoPi * f.modes[k].frequency_hz / (sw * sw);
        wz += 1 / (sz * sz);
        z += f.modes[k].damping / (sz * sz);
        amp += f.modes[k].amplitude / static_cast<double>(fits[a].size());
      }
      IdentifiedMode m = fits[a][0].modes[k];
      const double omega = w / ww, zeta = z / wz;
      // Records that scatter more than their intervals say (different loads, a drifting machine):
      // the standard errors are scaled by the Birge ratio sqrt(chi^2 / (n - 1)) when it exceeds 1
      // (Birge 1932, Phys. Rev. 40, 207), so the combined interval covers the spread.
      double chi_w = 0, chi_z = 0;
      for (const RecordFit& f : fits[a]) {
        const double sw_i = std::max(f.sigma_omega[k], 1e-15), sz_i = std::max(f.sigma_zeta[k], 1e-15);
        chi_w += std::pow((kTwoPi * f.modes[k].frequency_hz - omega) / sw_i, 2);
        chi_z += std::pow((f.modes[k].damping - zeta) / sz_i, 2);
      }
      const double dof_r = static_cast<double>(fits[a].size() - 1);
      const double sw = std::sqrt(std::max(1.0, chi_w / dof_r) / ww), sz = std::sqrt(std::max(1.0, chi_z / dof_r) / wz);
      m.frequency_hz = omega / kTwoPi;
      m.damping = zeta;
      m.frequency_ci_lo = (omega - kZ95 * sw) / kTwoPi;
      m.frequency_ci_hi = (omega + kZ95 * sw) / kTwoPi;
      m.damping_ci_lo = std::max(0.0, zeta - kZ95 * sz);
      m.damping_ci_hi = zeta + kZ95 * sz;
      m.amplitude = amp;
      for (const RecordFit& f : fits[a])
        if (std::abs(f.modes[k].frequency_hz - m.frequency_hz) > 3 * kZ95 * f.sigma_omega[k] / kTwoPi)
          out.warnings.push_back(fmt::format("{}: records disagree on mode {} ({:.5g} Hz vs combined {:.5g} Hz); the "
                                             "interval is widened to their scatter", axes[a], k + 1,
                                             f.modes[k].frequency_hz, m.frequency_hz));
      out.modes.push_back(m);
    }
  }
  out.details = fmt::format("damped-sinusoid least squares (Levenberg-Marquardt) with offset and linear drift, "
                            "started from a matrix pencil; 95 % CIs = estimate +- 1.96 standard errors from s^2 (J^T J)^-1");
  return out;
}

Identification identify_free_decay(const std::vector<double>& t, const std::vector<double>& x, const FreeDecayOptions& o) {
  if (t.size() != x.size())
    throw InvalidArgument("x", std::to_string(x.size()), fmt::format("{} samples, as t", t.size()),
                          "identify: t and x must have the same length");
  if (t.size() < 16) throw InvalidArgument("t", std::to_string(t.size()), "at least 16 samples", "identify: at least 16 samples are needed");
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(x[i]))
      throw InvalidArgument(std::isfinite(t[i]) ? "x" : "t", fmt::format("{}", std::isfinite(t[i]) ? x[i] : t[i]),
                            "finite samples", fmt::format("identify: sample {} is not finite", i));
    if (i > 0 && !(t[i] > t[i - 1]))
      throw InvalidArgument("t", fmt::format("{}", t[i]), "increasing times", fmt::format("identify: t[{}] does not increase", i));
  }
  Trace tr{"signal", t, {"x"}, {x}, 0, false};
  return identify_free_decay(std::vector<Trace>{tr}, o);
}

}  // namespace inshape
