// Internal: a small damped Newton solver for square nonlinear systems F(x) = 0, used to solve the
// defining equations of shaper families whose published form is only a curve fit (the fit is the
// starting point). Finite-difference Jacobian (central), LU solve, backtracking on |F|.
#pragma once

#include <cmath>

#include <Eigen/Dense>

namespace inshape::detail {

template <class F>
bool newton_solve(F&& f, Eigen::VectorXd& x, double tolerance = 1e-13, int max_iterations = 60) {
  const Eigen::Index n = x.size();
  Eigen::VectorXd fx = f(x);
  for (int it = 0; it < max_iterations; ++it) {
    if (!fx.allFinite()) return false;
    if (fx.cwiseAbs().maxCoeff() < tolerance) return true;
    Eigen::MatrixXd jacobian(fx.size(), n);
    for (Eigen::Index j = 0; j < n; ++j) {
      const double h = 1e-7 * (1.0 + std::abs(x(j)));
      Eigen::VectorXd xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      jacobian.col(j) = (f(xp) - f(xm)) / (2.0 * h);
    }
    const Eigen::VectorXd step = jacobian.fullPivLu().solve(-fx);
    if (!step.allFinite()) return false;
    const double norm = fx.norm();
    double lambda = 1.0;
    bool improved = false;
    for (int k = 0; k < 40; ++k, lambda *= 0.5) {
      Eigen::VectorXd trial = x + lambda * step;
      Eigen::VectorXd ft = f(trial);
      if (ft.allFinite() && ft.norm() < norm) {
        x = trial;
        fx = ft;
        improved = true;
        break;
      }
    }
    if (!improved) return fx.cwiseAbs().maxCoeff() < tolerance;
  }
  return fx.cwiseAbs().maxCoeff() < tolerance;
}

}  // namespace inshape::detail
