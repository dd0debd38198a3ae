// The operator-input study (docs/operator-input.md): realistic operator traces through each
// change policy of the dual-mode filter, on simulated 5 m and 12 m cranes. Writes the study's tables
// between the markers in docs/operator-input.md (or prints them with --print).
//   inshape_operator_study [--doc docs/operator-input.md] [--print]
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "inshape/design.hpp"
#include "inshape/families.hpp"
#include "inshape/filter.hpp"
#include "support/operator_metrics.hpp"
#include "support/operator_traces.hpp"

using namespace inshape;
using namespace inshape::traces;

namespace {

struct Option {
  std::string name;
  std::function<void(FilterConfig&)> set;
};

std::vector<Trace> study_traces() {
  std::vector<Trace> t;
  for (double ts : {0.01, 0.001})
    for (double sigma : {0.002, 0.005, 0.02}) t.push_back(jitter(sigma, ts, 11));
  for (int steps : {5, 32}) t.push_back(quantized(steps, 0.01, 3, 0.5, 0.6, 8.0, 100.0));
  for (double length : {0.2, 0.5, 1.0, 2.0, 3.0}) t.push_back(jog(length, 0.01));
  t.push_back(inching(0.01));
  // Trains of taps closer than the ZV's duration (finding 38) and a joystick chattering to 0 at its
  // deadband edge (finding 40).
  t.push_back(inching(0.01, 0.7, 0.1, 0.2, 20));
  t.push_back(inching(0.01, 0.7, 0.1, 1.0, 20));
  for (double duty : {0.2, 0.8}) t.push_back(chatter_to_zero(0.01, 4, duty));
  t.push_back(reversal(0.01));
  t.push_back(estop_mid_ramp(0.01));
  t.push_back(trapezoid(0.01, 1.0));
  // Issue 21's maneuvers: slow to creep (step, ramped), stop and go, deadband chatter at 2-20/s.
  t.push_back(slow_to_creep(0.01));
  t.push_back(slow_to_creep(0.01, 0.5, 0.1, 1.0));
  t.push_back(slow_to_creep(0.01, 0.5, 0.02));
  for (double pause : {0.3, 1.0, 2.5}) t.push_back(stop_and_go(0.01, 0.4, pause));
  for (double rate : {2.0, 5.0, 10.0, 20.0}) t.push_back(chatter_rate(0.01, rate));
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  std::string doc = "docs/operator-input.md";
  bool print = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--print") print = true;
    else if (a == "--doc" && i + 1 < argc) doc = argv[++i];
    else {
      std::fprintf(stderr, "inshape_operator_study: unknown option '%s' (allowed: --doc FILE, --print)\n", argv[i]);
      return 2;
    }
  }
  const std::vector<Option> options = {
      {"paper (seed IV-A)", [](FilterConfig& c) { c.policy = ChangePolicy::kPaper; }},
      {"single ZV", [](FilterConfig& c) { c.decel_shaper.reset(); }},
      {"balanced, owed lag only", [](FilterConfig& c) { c.jitter_window_s = 0; c.dip_return_fraction = 0; }},
      {"balanced, no dip return", [](FilterConfig& c) { c.dip_return_fraction = 0; }},
      {"balanced, no guard (before issue 21)", [](FilterConfig& c) { c.guard = false; }},
      {"**balanced (default)**", [](FilterConfig&) {}},
  };
  const std::vector<Trace> traces = study_traces();
  std::ostringstream out;
  out << "<!-- study:begin (written by `make operator-study`; do not edit by hand) -->\n";
  for (double cable : {5.0, 12.0}) {
    const Mode m = Mode::from_cable_length(cable);
    const double zo_return = DigitalShaper::from(zv_zo(m), 0.01, m).max_partial_sum() - 1.0;
    out << fmt::format("\n### {:g} m cable ({:.3f} Hz, period {:.2f} s): ZV acceleration, ZV-ZO deceleration\n\n", cable,
                       m.frequency_hz(), m.period());
    out << "Worst case over the traces (targets for the default in the last row of the header):\n\n";
    out << "| policy | hold bias [% Vmax] | reverse in a hold [m/s] | stop return / (ZO return x V) | moves behind start "
           "| residual sway [% unshaped] | stop error [m] (worst jog) |\n";
    out << "|---|---|---|---|---|---|---|\n";
    out << "| *target* | <= 0.5 | 0 | <= 1 | 0 | <= 10 | - |\n";
    std::ostringstream maneuver;
    maneuver << "\nIssue 21's maneuvers (slow to creep, stop and go, deadband chatter at 2-20 changes/s): worst over them\n\n"
                "| policy | against a held command [m/s] | chatter distance / commanded (worst) | held samples | "
                "residual sway [% unshaped] |\n|---|---|---|---|---|\n| *target* | 0 | >= 0.90 | - | <= 10 |\n";
    std::ostringstream detail;
    for (const Option& opt : options) {
      double bias = 0, hold_rev = 0, ret = 0, resid = 0, stop_err = 0, chatter = 1.0, against = 0, m_resid = 0;
      int behind = 0;
      std::size_t held = 0;
      detail << fmt::format("\n{}, {:g} m\n\n| trace | hold bias [%] | hold reverse [m/s] | stop reverse [m/s] | "
                            "final / commanded [m] | stop error [m] | residual [%] | stop lasts [s] | held |\n"
                            "|---|---|---|---|---|---|---|---|---|\n",
                            opt.name, cable);
      for (const Trace& t : traces) {
        FilterConfig c;
        c.sample_period = t.ts;
        c.mode = m;
        c.accel_shaper = zv(m);
        c.decel_shaper = zv_zo(m);
        opt.set(c);
        OperatorFilter f(c);
        std::size_t trace_held = 0;
        {
          OperatorFilter g(c);
          FilterOutput o;
          for (double u : t.u) trace_held += has(g.update(u, o), Status::kDirectionHeld);
        }
        held += trace_held;
        const FilterRun run = run_filter(f, t.u);
        const Metrics r = measure(t, run, m, std::max(zv(m).duration(), zv_zo(m).duration()));
        const bool is_maneuver = t.name.rfind("slow to creep", 0) == 0 || t.name.rfind("stop and go", 0) == 0 ||
                                 t.name.rfind("chatter to 0 at", 0) == 0;
        if (t.name.rfind("chatter to 0 at", 0) == 0) chatter = std::min(chatter, r.final_position / r.commanded);
        if (is_maneuver) {
          for (std::size_t k = 0; k < t.u.size(); ++k)
            if (t.u[k] != 0.0) against = std::max(against, -(t.u[k] > 0 ? 1.0 : -1.0) * run.y[k]);
          m_resid = std::max(m_resid, r.residual * 100);
        }
        if (!is_maneuver) bias = std::max(bias, std::abs(r.hold_bias) * 100);
        if (!is_maneuver) {
          hold_rev = std::max(hold_rev, r.hold_reverse);
          if (r.stop_speed > 0) ret = std::max(ret, r.stop_reverse / (zo_return * r.stop_speed));
          resid = std::max(resid, r.residual * 100);
        }
        behind += r.final_position * r.motion_sign < 0;
        if (t.name.rfind("jog", 0) == 0) stop_err = std::max(stop_err, std::abs(r.stop_error));
        detail << fmt::format("| {} | {:.3f} | {:.4f} | {:.4f} | {:.3f} / {:.3f} | {:+.4f} | {:.2g} | {:.2f} | {} |\n", t.name,
                              r.hold_bias * 100, r.hold_reverse, r.stop_reverse, r.final_position, r.commanded,
                              r.stop_error, r.residual * 100, r.stop_duration, trace_held);
      }
      out << fmt::format("| {} | {:.3f} | {:.4f} | {:.3f} | {} | {:.2g} | {:.3f} |\n", opt.name, bias, hold_rev, ret, behind,
                         resid, stop_err);
      maneuver << fmt::format("| {} | {:.4f} | {:.3f} | {} | {:.2g} |\n", opt.name, against, chatter, held, m_resid);
    }
    out << maneuver.str();
    out << "\nPer trace:\n" << detail.str();
  }
  out << "<!-- study:end -->\n";
  if (print) {
    std::cout << out.str();
    return 0;
  }
  std::ifstream in(doc);
  if (!in) {
    std::fprintf(stderr, "inshape_operator_study: cannot read '%s'\n", doc.c_str());
    return 1;
  }
  std::stringstream buf;
  buf << in.rdbuf();
  std::string text = buf.str();
  const auto b = text.find("<!-- study:begin"), e = text.find("<!-- study:end -->");
  if (b == std::string::npos || e == std::string::npos) {
    std::fprintf(stderr, "inshape_operator_study: '%s' has no <!-- study:begin --> ... <!-- study:end --> markers\n", doc.c_str());
    return 1;
  }
  text = text.substr(0, b) + out.str() + text.substr(e + std::string("<!-- study:end -->\n").size());
  const std::string tmp = doc + ".tmp";
  {
    std::ofstream o(tmp, std::ios::trunc);
    o << text;
    if (!o.flush()) {
      std::fprintf(stderr, "inshape_operator_study: writing '%s' failed\n", tmp.c_str());
      return 1;
    }
  }
  if (std::rename(tmp.c_str(), doc.c_str()) != 0) {
    std::fprintf(stderr, "inshape_operator_study: cannot replace '%s'\n", doc.c_str());
    return 1;
  }
  std::printf("inshape_operator_study: wrote the study into %s\n", doc.c_str());
  return 0;
}
