#include "design/problem.hpp"

#include <cmath>

namespace inshape::design_detail {

int Problem::equality_count() const {
  int m = sum_constraint ? 1 : 0;
  for (const ZeroCondition& z : zeros) m += 2 * (z.derivatives + 1);
  if (overtravel == OvertravelConstraint::kZero) m += 1;
  return m;
}

int Problem::inequality_count() const {
  int m = static_cast<int>(samples.size());
  if (overtravel == OvertravelConstraint::kAtMost) m += 1;
  if (objective == DesignObjective::kMinimumOvertravel) m += 1;
  if (!std::isnan(max_partial_sum)) m += n;
  if (!std::isnan(min_partial_sum)) m += n;
  if (cluster_window > 0) m += n * (n - 1);  // two rows per run i < j
  return m;
}

void Problem::decode(const double* x, std::vector<double>& a, std::vector<double>& t) const {
  a.resize(static_cast<std::size_t>(n));
  t.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const int v = amplitude_variable[static_cast<std::size_t>(i)];
    a[static_cast<std::size_t>(i)] = v >= 0 ? x[v] : fixed_amplitude[static_cast<std::size_t>(i)];
  }
  t[0] = 0.0;
  for (int k = 1; k < n; ++k) t[static_cast<std::size_t>(k)] = t[static_cast<std::size_t>(k) - 1] + x[free_amplitudes + k - 1];
}

void Problem::chain(const std::vector<double>& d_a, const std::vector<double>& d_t, double* row) const {
  for (int i = 0; i < n; ++i) {
    const int v = amplitude_variable[static_cast<std::size_t>(i)];
    if (v >= 0) row[v] = d_a[static_cast<std::size_t>(i)];
  }
  // d/d(d_j) = sum_{k >= j} d/dt_k
  double suffix = 0.0;
  for (int k = n - 1; k >= 1; --k) {
    suffix += d_t[static_cast<std::size_t>(k)];
    row[free_amplitudes + k - 1] = suffix;
  }
}

double Problem::objective_value(const double* x, double* gradient) const {
  const int dim = dimension();
  if (objective == DesignObjective::kMinimumDuration) {
    double tn = 0.0;
    for (int k = 1; k < n; ++k) tn += x[free_amplitudes + k - 1];
    if (gradient) {
      for (int j = 0; j < dim; ++j) gradient[j] = j >= free_amplitudes ? 1.0 : 0.0;
    }
    return tn;
  }
  std::vector<double> a, t;
  decode(x, a, t);
  double moment = 0.0;
  for (int i = 0; i < n; ++i) moment += a[static_cast<std::size_t>(i)] * t[static_cast<std::size_t>(i)];
  if (gradient) {
    std::vector<double> d_a(static_cast<std::size_t>(n)), d_t(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      d_a[static_cast<std::size_t>(i)] = 2 * moment * t[static_cast<std::size_t>(i)];
      d_t[static_cast<std::size_t>(i)] = 2 * moment * a[static_cast<std::size_t>(i)];
    }
    for (int j = 0; j < dim; ++j) gradient[j] = 0.0;
    chain(d_a, d_t, gradient);
  }
  return moment * moment;
}

namespace {

// Writes constraint rows: the value, and the gradient from d/dA_i (d_a) and d/dt_i (d_t).
struct Rows {
  const Problem& problem;
  double* values;
  double* gradient;
  std::vector<double> a, t, d_a, d_t;
  int row = 0;
  Rows(const Problem& p, const double* x, double* v, double* g) : problem(p), values(v), gradient(g) {
    p.decode(x, a, t);
    d_a.resize(a.size());
    d_t.resize(a.size());
  }
  void emit(double value) {
    values[row] = value;
    if (gradient) {
      const int dim = problem.dimension();
      double* g = gradient + static_cast<std::ptrdiff_t>(row) * dim;
      for (int j = 0; j < dim; ++j) g[j] = 0.0;
      problem.chain(d_a, d_t, g);
    }
    ++row;
  }
};

}  // namespace

void Problem::equalities(const double* x, double* values, double* gradient) const {
  const std::size_t un = static_cast<std::size_t>(n);
  Rows rows(*this, x, values, gradient);
  const std::vector<double>& a = rows.a;
  const std::vector<double>& t = rows.t;
  std::vector<double>& d_a = rows.d_a;
  std::vector<double>& d_t = rows.d_t;
  auto emit = [&](double value) { rows.emit(value); };
  const double tn = t[un - 1];

  if (sum_constraint) {
    double s = 0.0;
    for (std::size_t i = 0; i < un; ++i) s += a[i], d_a[i] = 1.0, d_t[i] = 0.0;
    emit(s - 1.0);
  }
  // W_k = sum A_i t_i^k exp(sigma (t_i - t_n)) exp(j wd t_i) = 0, k = 0..derivatives.
  std::vector<std::complex<double>> e(un);
  for (const ZeroCondition& z : zeros) {
    const double sigma = z.zeta * z.omega, wd = z.omega * std::sqrt(1 - z.zeta * z.zeta);
    const std::complex<double> s(sigma, wd);
    for (std::size_t i = 0; i < un; ++i) e[i] = std::exp(std::complex<double>(sigma * (t[i] - tn), wd * t[i]));
    for (int k = 0; k <= z.derivatives; ++k) {
      std::complex<double> w = 0.0;
      std::vector<std::complex<double>> dw_dt(un);
      std::vector<std::complex<double>> dw_da(un);
      for (std::size_t i = 0; i < un; ++i) {
        const double tk = k == 0 ? 1.0 : std::pow(t[i], k);
        const double dtk = k == 0 ? 0.0 : k * std::pow(t[i], k - 1);
        dw_da[i] = tk * e[i];
        w += a[i] * dw_da[i];
        dw_dt[i] = a[i] * (dtk + tk * s) * e[i];
      }
      dw_dt[un - 1] += -sigma * w;  // the exp(-sigma t_n) reference
      for (int part = 0; part < 2; ++part) {
        for (std::size_t i = 0; i < un; ++i) {
          d_a[i] = part == 0 ? dw_da[i].real() : dw_da[i].imag();
          d_t[i] = part == 0 ? dw_dt[i].real() : dw_dt[i].imag();
        }
        emit(part == 0 ? w.real() : w.imag());
      }
    }
  }
  if (overtravel == OvertravelConstraint::kZero) {  // seed eq 4
    double m = 0.0;
    for (std::size_t i = 0; i < un; ++i) m += a[i] * t[i], d_a[i] = t[i], d_t[i] = a[i];
    emit(m);
  }
}

void Problem::inequalities(const double* x, double* values, double* gradient) const {
  const std::size_t un = static_cast<std::size_t>(n);
  Rows rows(*this, x, values, gradient);
  const std::vector<double>& a = rows.a;
  const std::vector<double>& t = rows.t;
  std::vector<double>& d_a = rows.d_a;
  std::vector<double>& d_t = rows.d_t;
  auto emit = [&](double value) { rows.emit(value); };
  const double tn = t[un - 1];
  // V^2 / vtol^2 - 1 <= 0 at each band sample, V = |sum A_i exp(sigma (t_i - t_n)) exp(j wd t_i)|.
  for (const BandSample& b : samples) {
    const double sigma = b.zeta * b.omega, wd = b.omega * std::sqrt(1 - b.zeta * b.zeta);
    const std::complex<double> s(sigma, wd);
    std::complex<double> w = 0.0;
    std::vector<std::complex<double>> e(un);
    for (std::size_t i = 0; i < un; ++i) {
      e[i] = std::exp(std::complex<double>(sigma * (t[i] - tn), wd * t[i]));
      w += a[i] * e[i];
    }
    const double scale = 1.0 / (b.vtol * b.vtol);
    for (std::size_t i = 0; i < un; ++i) {
      d_a[i] = scale * 2.0 * std::real(std::conj(w) * e[i]);
      d_t[i] = scale * 2.0 * std::real(std::conj(w) * a[i] * s * e[i]);
    }
    d_t[un - 1] += scale * (-2.0 * sigma * std::norm(w));
    emit(scale * std::norm(w) - 1.0);
  }
  if (overtravel == OvertravelConstraint::kAtMost) {  // seed eq 3
    double m = 0.0;
    for (std::size_t i = 0; i < un; ++i) m += a[i] * t[i], d_a[i] = t[i], d_t[i] = a[i];
    emit(m - max_overtravel);
  }
  if (objective == DesignObjective::kMinimumOvertravel) {
    for (std::size_t i = 0; i < un; ++i) d_a[i] = 0.0, d_t[i] = 0.0;
    d_t[un - 1] = 1.0;
    emit(tn - max_duration);
  }
  // Partial sums S_k = A_1 + ... + A_k: S_k - max <= 0 and min - S_k <= 0.
  for (int bound = 0; bound < 2; ++bound) {
    const double limit = bound == 0 ? max_partial_sum : min_partial_sum;
    if (std::isnan(limit)) continue;
    const double sign = bound == 0 ? 1.0 : -1.0;
    double partial = 0.0;
    for (std::size_t k = 0; k < un; ++k) {
      partial += a[k];
      for (std::size_t i = 0; i < un; ++i) d_a[i] = i <= k ? sign : 0.0, d_t[i] = 0.0;
      emit(sign * (partial - limit));
    }
  }
  // Runs of consecutive impulses act as one impulse when they are close (see problem_setup.cpp, cluster_window):
  // +-(A_i + ... + A_j) - bound - (t_j - t_i) / window <= 0, linear in x.
  if (cluster_window > 0) {
    for (std::size_t i = 0; i + 1 < un; ++i)
      for (std::size_t j = i + 1; j < un; ++j) {
        double run = 0.0;
        for (std::size_t k = i; k <= j; ++k) run += a[k];
        for (int side = 0; side < 2; ++side) {
          const double sign = side == 0 ? 1.0 : -1.0;
          for (std::size_t k = 0; k < un; ++k) d_a[k] = i <= k && k <= j ? sign : 0.0, d_t[k] = 0.0;
          d_t[i] = 1.0 / cluster_window;
          d_t[j] = -1.0 / cluster_window;
          emit(sign * run - cluster_bound - (t[j] - t[i]) / cluster_window);
        }
      }
  }
}

}  // namespace inshape::design_detail
