// The designer's certificate (designer_detail.hpp): a candidate checked against every constraint of
// its spec (sum 1, seed eqs 3-5, V = 0 at the modes, V <= vtol over the bands on a dense grid with
// local refinement), and a certified candidate as the DesignResult.

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <Eigen/Core>

#include "design/designer_detail.hpp"
#include "core/detail/vibration.hpp"

namespace inshape::design_detail {

// The time residual vibration is measured from: the last impulse that acts (issue 27). A trailing
// zero-amplitude impulse must not move it: on a damped mode V decays as exp(-zeta w t_ref), so
// zv-zo at damping 0.95 "certified" [1, 0, -0] at [0, 0.0088, 3.845] s (the unshaped step) with
// V = 1.1e-10 only because the zero at 3.845 s measured V 3.8 periods late.
namespace {

double reference_time(const std::vector<Impulse>& p) {
  for (std::size_t i = p.size(); i-- > 1;)
    if (std::abs(p[i].amplitude) > kZeroAmplitude) return p[i].time;
  return p.front().time;
}

}  // namespace

double band_vibration(const std::vector<Impulse>& p, double omega, double zeta) {
  return std::abs(detail::vibration_vector(p, omega, zeta, reference_time(p)));
}

namespace {

// V at count + 1 evenly spaced frequencies w_lo + k dw, without a sin/cos/exp per sample: each
// impulse's term A_i exp(w q_i), q_i = zeta (t_i - t_n) + j sqrt(1 - zeta^2) t_i (the vibration
// vector of detail/vibration.hpp), is geometric in k with ratio exp(dw q_i), so one complex
// multiply per impulse and sample steps it. The terms are re-seeded by direct evaluation every
// kReseed samples, which keeps the recurrence's rounding growth below ~1e-14 relative.
void band_grid(const std::vector<Impulse>& p, double w_lo, double dw, double zeta, int count, std::vector<double>& v) {
  constexpr int kReseed = 128;
  const Eigen::Index n = static_cast<Eigen::Index>(p.size());
  const double tn = reference_time(p), root = std::sqrt(1 - zeta * zeta);
  Eigen::ArrayXcd q(n), ratio(n), term(n);
  Eigen::ArrayXd amp(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Impulse& imp = p[static_cast<std::size_t>(i)];
    q(i) = {zeta * (imp.time - tn), root * imp.time};
    amp(i) = imp.amplitude;
  }
  ratio = (dw * q).exp();
  v.resize(static_cast<std::size_t>(count) + 1);
  for (int k = 0; k <= count; ++k) {
    if (k % kReseed == 0) term = amp * ((w_lo + dw * k) * q).exp();
    else term *= ratio;
    v[static_cast<std::size_t>(k)] = std::abs(term.sum());
  }
}

}  // namespace

Certificate certify(const Context& ctx, const std::vector<Impulse>& p) {
  const DesignSpec& spec = ctx.spec;
  Certificate cert;
  cert.violation = 0.0;
  auto note = [&](double v, const std::string& what) {
    if (!(v <= cert.violation)) cert.violation = std::isfinite(v) ? v : INFINITY, cert.worst = what;
  };
  double sum = 0.0, moment = 0.0;
  for (const Impulse& q : p) sum += q.amplitude, moment += q.amplitude * q.time;
  note(std::abs(sum - 1.0) / 1e-12, "sum of amplitudes = 1");
  if (spec.overtravel == OvertravelConstraint::kZero)
    note(std::abs(moment) / kOvertravelTolerance, "zero overtravel (eq 4)");
  if (spec.overtravel == OvertravelConstraint::kAtMost)
    note((moment - spec.max_overtravel) / kOvertravelTolerance, "overtravel bound (eq 3)");
  double partial = 0.0;
  for (const Impulse& q : p) {
    partial += q.amplitude;
    if (spec.max_partial_sum) note((partial - *spec.max_partial_sum) / 1e-9, "max partial sum");
    if (spec.min_partial_sum) note((*spec.min_partial_sum - partial) / 1e-9, "min partial sum");
  }
  if (spec.objective == DesignObjective::kMinimumOvertravel)
    note((p.back().time - spec.max_duration_s.value_or(0.0) / ctx.tau_ref) / (1e-9 * (1 + p.back().time)), "duration bound");
  const double spacing = effective_spacing(spec, ctx.tau_ref) / ctx.tau_ref;
  for (std::size_t i = 1; i < p.size(); ++i)
    if (spacing > 0) note((spacing - (p[i].time - p[i - 1].time)) / (1e-9 * spacing), "minimum spacing");
  if (const double window = cluster_window(spec) / ctx.tau_ref; window > 0) {
    const double bound = cluster_bound(spec);
    for (std::size_t i = 0; i + 1 < p.size(); ++i) {
      double run = p[i].amplitude;
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        run += p[j].amplitude;
        note((std::abs(run) - bound - (p[j].time - p[i].time) / window) / 1e-9, "cluster bound (eq 5 for runs)");
      }
    }
  }
  for (std::size_t c = 0; c < spec.constraints.size(); ++c) {
    const VibrationConstraint& vc = spec.constraints[c];
    const double omega0 = 2 * std::numbers::pi * vc.mode.frequency_hz() * ctx.tau_ref;
    cert.vibration_at_modes.push_back(band_vibration(p, omega0, vc.mode.damping()));
    if (vc.kind == VibrationConstraint::Kind::kZeroVibration) {
      for (double z : zero_dampings(vc)) {
        const double t_ref = reference_time(p);
        for (int k = 0; k <= vc.derivatives; ++k) {
          std::complex<double> w = 0.0;
          const double sigma = z * omega0, wd = omega0 * std::sqrt(1 - z * z);
          for (const Impulse& q : p)
            w += q.amplitude * std::pow(q.time, k) *
                 std::exp(std::complex<double>(sigma * (q.time - t_ref), wd * q.time));
          note(std::abs(w) / kZeroTolerance, fmt::format("zero vibration at mode {} (derivative {})", c + 1, k));
        }
      }
      continue;
    }
    // Dense grid, then golden-section refinement of each local maximum.
    BandReport band{vc.band_lo_hz, vc.band_hi_hz, vc.mode.damping(), vc.mode.damping(), vc.vtol, 0.0};
    const std::vector<double> zetas = damping_values(vc, kDampingGrid);
    band.damping_lo = zetas.front(), band.damping_hi = zetas.back();
    const double w_lo = 2 * std::numbers::pi * vc.band_lo_hz * ctx.tau_ref;
    const double w_hi = 2 * std::numbers::pi * vc.band_hi_hz * ctx.tau_ref;
    std::vector<double> v;
    for (double z : zetas) {
      band_grid(p, w_lo, (w_hi - w_lo) / kBandGrid, z, kBandGrid, v);
      for (int i = 0; i <= kBandGrid; ++i) {
        const std::size_t ui = static_cast<std::size_t>(i);
        const bool peak = (i == 0 || v[ui] >= v[ui - 1]) && (i == kBandGrid || v[ui] >= v[ui + 1]);
        if (!peak) continue;
        double best_w = w_lo + (w_hi - w_lo) * i / kBandGrid, best_v = v[ui];
        if (i > 0 && i < kBandGrid) {  // golden section on the bracketing cells
          double a = w_lo + (w_hi - w_lo) * (i - 1) / kBandGrid, b = w_lo + (w_hi - w_lo) * (i + 1) / kBandGrid;
          const double g = (std::sqrt(5.0) - 1) / 2;
          double x1 = b - g * (b - a), x2 = a + g * (b - a);
          double f1 = band_vibration(p, x1, z), f2 = band_vibration(p, x2, z);
          for (int it = 0; it < 60; ++it) {
            if (f1 > f2) b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = band_vibration(p, x1, z);
            else a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = band_vibration(p, x2, z);
          }
          if (std::max(f1, f2) > best_v) best_v = std::max(f1, f2), best_w = f1 > f2 ? x1 : x2;
        }
        band.max_vibration = std::max(band.max_vibration, best_v);
        cert.peaks.push_back({best_w, z, vc.vtol});
        if (best_v > vc.vtol * (1 + kBandTolerance / 4)) cert.worst_samples.push_back({best_w, z, vc.vtol});
      }
    }
    note((band.max_vibration - vc.vtol) / (kBandTolerance * vc.vtol), fmt::format("band of mode {} (V <= {})", c + 1, vc.vtol));
    cert.bands.push_back(band);
  }
  return cert;
}

DesignResult finish(const Context& ctx, const Attempt& a, const Counters& counters, double seconds,
                    std::vector<ImpulseCountRow> table, const char* path) {
  // Zero-amplitude impulses are not reported (issue 27): the shaper is the impulses that act. The
  // first stays (it is t = 0); the sum is restored (what is dropped is below kZeroAmplitude each).
  std::vector<Impulse> p;
  for (std::size_t i = 0; i < a.impulses.size(); ++i)
    if (i == 0 || std::abs(a.impulses[i].amplitude) > kZeroAmplitude) p.push_back(a.impulses[i]);
  if (p.size() < a.impulses.size() && ctx.spec.amplitudes != AmplitudeClass::kUnityMagnitude) {
    double sum = 0.0;
    for (const Impulse& q : p) sum += q.amplitude;
    for (Impulse& q : p) q.amplitude /= sum;
  }
  for (Impulse& q : p) q.time *= ctx.tau_ref;
  p.front().time = 0.0;
  Shaper shaper(std::move(p));
  const VibrationConstraint& first = ctx.spec.constraints.front();
  const double vtol = first.kind == VibrationConstraint::Kind::kSpecifiedInsensitivity ? first.vtol : 0.05;
  return DesignResult{
      .shaper = shaper,
      .impulses = static_cast<int>(shaper.size()),
      .duration_s = shaper.duration(),
      .normalized_overtravel = shaper.normalized_overtravel(ctx.tau_ref),
      .reference_period_s = ctx.tau_ref,
      .sum = shaper.sum(),
      .vibration_at_modes = a.certificate.vibration_at_modes,
      .bands = a.certificate.bands,
      .insensitivity = insensitivity(shaper, first.mode, vtol),
      .max_constraint_violation = a.certificate.violation,
      .solver_status = a.status,
      .algorithm = "NLopt LD_SLSQP",
      .starts_run = counters.runs,
      .certified_starts = counters.certified,
      .exchange_rounds = a.rounds,
      .evaluations = counters.evaluations,
      .solve_time_s = seconds,
      .impulse_table = std::move(table),
      .solver_path = path,
  };
}

}  // namespace inshape::design_detail
