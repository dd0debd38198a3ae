/* NLopt for the WebAssembly module, trimmed to the one algorithm the library uses (LD_SLSQP,
 * src/design/designer.cpp): scripts/build-web drops the other algorithms' objects from the wasm
 * libnlopt.a and links these stubs in their place, so nlopt_optimize()'s dispatch still resolves.
 * About 300 KB of wasm less (docs/performance.md, "Web app on every screen"). Every stub refuses
 * with NLOPT_INVALID_ARGS, which nlopt::opt::optimize turns into std::invalid_argument: a library
 * change that picks another algorithm fails loudly in the node tests, never silently.
 * The prototypes come from NLopt's own headers, so a signature drift is a compile error. */
#include "nlopt.h"
#include "nlopt-util.h"
#include "auglag.h"
#include "bobyqa.h"
#include "cdirect.h"
#include "cobyla.h"
#include "crs.h"
#include "direct.h"
#include "esch.h"
#include "isres.h"
#include "luksan.h"
#include "mlsl.h"
#include "mma.h"
#include "neldermead.h"
#include "newuoa.h"
#include "praxis.h"

#define REFUSE return NLOPT_INVALID_ARGS

nlopt_result auglag_minimize(int n, nlopt_func f, void *f_data, int m, nlopt_constraint *fc, int p,
                             nlopt_constraint *h, const double *lb, const double *ub, double *x, double *minf,
                             nlopt_stopping *stop, nlopt_opt sub_opt, int sub_has_fc) { REFUSE; }
nlopt_result bobyqa(int n, int npt, double *x, const double *lb, const double *ub, const double *dx,
                    nlopt_stopping *stop, double *minf, nlopt_func f, void *f_data) { REFUSE; }
nlopt_result cdirect_unscaled(int n, nlopt_func f, void *f_data, const double *lb, const double *ub, double *x,
                              double *minf, nlopt_stopping *stop, double magic_eps, int which_alg) { REFUSE; }
nlopt_result cdirect(int n, nlopt_func f, void *f_data, const double *lb, const double *ub, double *x,
                     double *minf, nlopt_stopping *stop, double magic_eps, int which_alg) { REFUSE; }
nlopt_result cobyla_minimize(unsigned n, nlopt_func f, void *f_data, unsigned m, nlopt_constraint *fc,
                             unsigned p, nlopt_constraint *h, const double *lb, const double *ub, double *x,
                             double *minf, nlopt_stopping *stop, const double *dx) { REFUSE; }
nlopt_result crs_minimize(int n, nlopt_func f, void *f_data, const double *lb, const double *ub, double *x,
                          double *minf, nlopt_stopping *stop, int population, int random) { REFUSE; }
direct_return_code direct_optimize(direct_objective_func f, void *f_data, int dimension, const double *lower_bounds,
                                   const double *upper_bounds, double *x, double *minf, int max_feval, int max_iter,
                                   double start, double maxtime, double magic_eps, double magic_eps_abs,
                                   double volume_reltol, double sigma_reltol, int *force_stop, double fglobal,
                                   double fglobal_reltol, FILE *logfile, direct_algorithm algorithm) {
  return DIRECT_INVALID_ARGS;
}
nlopt_result chevolutionarystrategy(unsigned n, nlopt_func f, void *f_data, const double *lb, const double *ub,
                                    double *x, double *minf, nlopt_stopping *stop, unsigned np, unsigned no) { REFUSE; }
nlopt_result isres_minimize(int n, nlopt_func f, void *f_data, int m, nlopt_constraint *fc, int p,
                            nlopt_constraint *h, const double *lb, const double *ub, double *x, double *minf,
                            nlopt_stopping *stop, int population) { REFUSE; }
nlopt_result luksan_plis(int n, nlopt_func f, void *f_data, const double *lb, const double *ub, double *x,
                         double *minf, nlopt_stopping *stop, int mf) { REFUSE; }
nlopt_result luksan_plip(int n, nlopt_func f, void *f_data, const double *lb, const double *ub, double *x,
                         double *minf, nlopt_stopping *stop, int mf, int method) { REFUSE; }
nlopt_result luksan_pnet(int n, nlopt_func f, void *f_data, const double *lb, const double *ub, double *x,
                         double *minf, nlopt_stopping *stop, int mf, int mos1, int mos2) { REFUSE; }
nlopt_result mlsl_minimize(int n, nlopt_func f, void *f_data, const double *lb, const double *ub, double *x,
                           double *minf, nlopt_stopping *stop, nlopt_opt local_opt, int Nsamples, int lds) { REFUSE; }
nlopt_result mma_minimize(unsigned n, nlopt_func f, void *f_data, unsigned m, nlopt_constraint *fc,
                          const double *lb, const double *ub, double *x, double *minf, nlopt_stopping *stop,
                          nlopt_opt dual_opt, int inner_maxeval, unsigned verbose) { REFUSE; }
nlopt_result ccsa_quadratic_minimize(unsigned n, nlopt_func f, void *f_data, unsigned m, nlopt_constraint *fc,
                                     nlopt_precond pre, const double *lb, const double *ub, double *x, double *minf,
                                     nlopt_stopping *stop, nlopt_opt dual_opt, int inner_maxeval,
                                     unsigned verbose) { REFUSE; }
nlopt_result nldrmd_minimize(int n, nlopt_func f, void *f_data, const double *lb, const double *ub, double *x,
                             double *minf, const double *xstep, nlopt_stopping *stop) { REFUSE; }
nlopt_result sbplx_minimize(int n, nlopt_func f, void *f_data, const double *lb, const double *ub, double *x,
                            double *minf, const double *xstep0, nlopt_stopping *stop) { REFUSE; }
nlopt_result newuoa(int n, int npt, double *x, const double *lb, const double *ub, double rhobeg,
                    nlopt_stopping *stop, double *minf, newuoa_func calfun, void *calfun_data) { REFUSE; }
nlopt_result praxis_(double t0, double machep, double h0, int n, double *x, praxis_func f, void *f_data,
                     nlopt_stopping *stop, double *minf) { REFUSE; }
