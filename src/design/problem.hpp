// Internal: the shaper design problem as NLopt sees it.
//
// Unknowns x = [free amplitudes..., d_1, ..., d_{n-1}] with t_0 = 0 and t_k = d_1 + ... + d_k
// (increments keep the times ordered and carry the minimum spacing as a bound). Times are in units
// of the reference period tau_ref, so frequencies are w = 2 pi f tau_ref.
#pragma once

#include <cmath>
#include <complex>
#include <vector>

#include "inshape/design.hpp"

namespace inshape::design_detail {

struct ZeroCondition {
  double omega, zeta;
  int derivatives;
};

struct BandSample {
  double omega, zeta, vtol;
};

struct Problem {
  int n = 0;
  std::vector<int> amplitude_variable;  // per impulse: index into x, or -1 when fixed
  std::vector<double> fixed_amplitude;  // per impulse (used when fixed)
  int free_amplitudes = 0;
  std::vector<double> lower, upper;     // bounds of x
  bool sum_constraint = false;
  std::vector<ZeroCondition> zeros;
  std::vector<BandSample> samples;      // grows during the exchange loop
  OvertravelConstraint overtravel = OvertravelConstraint::kNone;
  double max_overtravel = 0.0;
  DesignObjective objective = DesignObjective::kMinimumDuration;
  double max_duration = 0.0;            // normalized
  double max_partial_sum = NAN, min_partial_sum = NAN;  // NaN: unbounded
  // Clusters (problem_setup.cpp, cluster_window): for every run of consecutive impulses i..j,
  // |A_i + ... + A_j| <= cluster_bound + (t_j - t_i) / cluster_window. 0: no such rows.
  double cluster_window = 0.0;  // normalized
  double cluster_bound = 1.0;

  int dimension() const { return free_amplitudes + n - 1; }
  int equality_count() const;
  int inequality_count() const;

  void decode(const double* x, std::vector<double>& a, std::vector<double>& t) const;
  double objective_value(const double* x, double* gradient) const;
  // Rows of values and (row-major) gradients, as NLopt's mconstraint wants them.
  void equalities(const double* x, double* values, double* gradient) const;
  void inequalities(const double* x, double* values, double* gradient) const;

  // Gradient with respect to (A_i, t_i) -> gradient with respect to x.
  void chain(const std::vector<double>& d_a, const std::vector<double>& d_t, double* row) const;
};

}  // namespace inshape::design_detail
