// One SLSQP run of the designer from one start, with the band exchange loop (designer_detail.hpp).

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>
#include <nlopt.hpp>

#include "design/designer_detail.hpp"

namespace inshape::design_detail {

namespace {

std::string status_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval reached";
    case nlopt::FTOL_REACHED: return "ftol reached";
    case nlopt::XTOL_REACHED: return "xtol reached";
    case nlopt::MAXEVAL_REACHED: return "maxeval reached";
    case nlopt::MAXTIME_REACHED: return "maxtime reached";
    default: return fmt::format("nlopt result {}", static_cast<int>(r));
  }
}

// Did the solver meet the constraints it was given (equalities and the current band samples)?
bool meets_samples(const Problem& problem, const std::vector<double>& x) {
  std::vector<double> eq(static_cast<std::size_t>(problem.equality_count()) + 1),
      in(static_cast<std::size_t>(problem.inequality_count()) + 1);
  problem.equalities(x.data(), eq.data(), nullptr);
  problem.inequalities(x.data(), in.data(), nullptr);
  for (int i = 0; i < problem.equality_count(); ++i)
    if (std::abs(eq[static_cast<std::size_t>(i)]) > 1e-7) return false;
  for (int i = 0; i < problem.inequality_count(); ++i)
    if (in[static_cast<std::size_t>(i)] > 1e-5) return false;
  return true;
}

// A solve that is not getting feasible. Measured on the design-grid bench (docs/performance.md,
// issue 12, fifth pass): most map-path SI-ZO polishes that fail do not stop by themselves. SLSQP
// zigzags next to the constraint set, the zero-overtravel equality (seed eq 4) or the band,
// violated by 1e-6 to 1e-3 for all 250 evaluations, and a third of SI-ZO's evaluations went to
// such polishes. A polish that certifies is feasible to 1e-6 after a median of 10 evaluations.
// Rule: after `window` x 2 evaluations, a solve whose smallest constraint violation so far is
// above kStallViolation and is not below half of what it was `window` evaluations earlier is
// stopped (NLopt's forced stop), as failed.
constexpr double kStallViolation = 1e-6;
struct Stall {
  int window = 0;  // 0: off
  double equality = 0.0, inequality = 0.0;  // the current point's worst rows (NLopt evaluates f, then the constraints)
  bool evaluated = false;
  std::vector<double> best;  // smallest violation up to each evaluated point
  // Called at the start of each objective evaluation: records the previous point; true to stop.
  bool next() {
    if (window <= 0) return false;
    if (evaluated) best.push_back(std::min(best.empty() ? INFINITY : best.back(), std::max(equality, inequality)));
    evaluated = false, equality = 0.0, inequality = 0.0;
    const std::size_t k = best.size();
    return k > 2 * static_cast<std::size_t>(window) && best[k - 1] > kStallViolation &&
           best[k - 1] > 0.5 * best[k - 1 - static_cast<std::size_t>(window)];
  }
};
struct Callback {
  Problem* problem;
  Stall stall;
  std::optional<std::chrono::steady_clock::time_point> deadline;
  bool timed_out = false;
};

}  // namespace

Attempt run_start(const Context& ctx, Problem& problem, std::vector<double> x, Counters& counters,
                  StartLimits limits, std::optional<Clock::time_point> deadline) {
  Attempt attempt;
  const int dim = problem.dimension();
  for (int round = 0; round <= limits.rounds; ++round) {
    nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(dim));
    opt.set_lower_bounds(problem.lower);
    opt.set_upper_bounds(problem.upper);
    Callback callback{&problem, Stall{}, deadline};
    callback.stall.window = limits.stall;
    opt.set_min_objective(
        [](unsigned, const double* xv, double* grad, void* data) {
          Callback* c = static_cast<Callback*>(data);
          if (c->stall.next()) throw nlopt::forced_stop();
          if (c->deadline && std::chrono::steady_clock::now() > *c->deadline) {
            c->timed_out = true;
            throw nlopt::forced_stop();
          }
          return c->problem->objective_value(xv, grad);
        },
        &callback);
    const int me = problem.equality_count(), mi = problem.inequality_count();
    if (me > 0)
      opt.add_equality_mconstraint(
          [](unsigned m, double* result, unsigned, const double* xv, double* grad, void* data) {
            Callback* c = static_cast<Callback*>(data);
            c->problem->equalities(xv, result, grad);
            for (unsigned i = 0; i < m; ++i) c->stall.equality = std::max(c->stall.equality, std::abs(result[i]));
            c->stall.evaluated = true;
          },
          &callback, std::vector<double>(static_cast<std::size_t>(me), 1e-13));
    if (mi > 0)
      opt.add_inequality_mconstraint(
          [](unsigned m, double* result, unsigned, const double* xv, double* grad, void* data) {
            Callback* c = static_cast<Callback*>(data);
            c->problem->inequalities(xv, result, grad);
            for (unsigned i = 0; i < m; ++i) c->stall.inequality = std::max(c->stall.inequality, result[i]);
            c->stall.evaluated = true;
          },
          &callback, std::vector<double>(static_cast<std::size_t>(mi), 1e-12));
    opt.set_xtol_rel(1e-10);
    opt.set_ftol_rel(1e-11);
    opt.set_maxeval(limits.evaluations);
    for (std::size_t j = 0; j < x.size(); ++j) x[j] = std::clamp(x[j], problem.lower[j], problem.upper[j]);
    double f = 0.0;
    nlopt::result r = nlopt::FAILURE;
    try {
      r = opt.optimize(x, f);
      attempt.status = status_name(r);
    } catch (const nlopt::roundoff_limited&) {
      attempt.status = "roundoff limited";
    } catch (const nlopt::forced_stop&) {
      attempt.status = kStalled;
    } catch (const std::exception& e) {
      attempt.status = e.what();
    }
    counters.evaluations += opt.get_numevals();
    ++counters.runs;
    if (callback.timed_out) {
      attempt.timed_out = true;
      attempt.impulses.clear();
      return attempt;
    }
    std::vector<double> a, t;
    problem.decode(x.data(), a, t);
    if (!std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); })) break;
    double s = 0.0;
    for (double ai : a) s += ai;
    if (!(std::abs(s) > 0.5)) break;
    attempt.impulses.clear();
    for (std::size_t i = 0; i < a.size(); ++i)
      attempt.impulses.push_back({problem.sum_constraint ? a[i] / s : a[i], t[i]});
    attempt.certificate = certify(ctx, attempt.impulses);
    // The division by the sum above would hide a solver that stopped short of the sum constraint
    // and push a bounded amplitude past its bound (seed eq 5: |A_i| <= 1), which the certificate's
    // checks on the normalized impulses cannot see: such a start has not met its constraints.
    if (problem.sum_constraint && !(std::abs(s - 1.0) <= 1e-9)) {
      attempt.certificate.violation = std::max(attempt.certificate.violation, std::abs(s - 1.0) / 1e-9);
      attempt.certificate.worst = "sum of amplitudes = 1 (before normalization; eq 5 bounds)";
    }
    attempt.rounds = round;
    attempt.objective = problem.objective_value(x.data(), nullptr);
    if (attempt.certificate.violation <= 1.0) {
      ++counters.certified;
      return attempt;
    }
    // Only band violations between the samples are repaired by the exchange: if the solver did not
    // even meet the constraints it was given, this start has failed.
    if (attempt.certificate.worst.rfind("band", 0) != 0 || attempt.certificate.worst_samples.empty()) break;
    if (!meets_samples(problem, x)) break;
    // Add the (at most two) worst band points not already sampled.
    std::vector<BandSample> worst = attempt.certificate.worst_samples;
    std::sort(worst.begin(), worst.end(), [&](const BandSample& lhs, const BandSample& rhs) {
      return band_vibration(attempt.impulses, lhs.omega, lhs.zeta) / lhs.vtol > band_vibration(attempt.impulses, rhs.omega, rhs.zeta) / rhs.vtol;
    });
    int added = 0;
    for (const BandSample& b : worst) {
      const bool known = std::any_of(problem.samples.begin(), problem.samples.end(), [&](const BandSample& q) {
        return std::abs(q.omega - b.omega) < 1e-9 * b.omega && q.zeta == b.zeta;
      });
      if (known) continue;
      problem.samples.push_back(b);
      if (++added == 2) break;
    }
    if (added == 0) break;
  }
  return attempt;
}

}  // namespace inshape::design_detail
