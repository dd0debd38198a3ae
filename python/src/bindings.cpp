// pybind11 bindings: the native module inshape._inshape. Pythonic wrappers live in
// python/inshape/__init__.py; type hints in python/inshape/_inshape.pyi.
#include <cmath>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "inshape/analysis.hpp"
#include "inshape/command.hpp"
#include "inshape/crane.hpp"
#include "inshape/design.hpp"
#include "inshape/error.hpp"
#include "inshape/families.hpp"
#include "inshape/filter.hpp"
#include "inshape/metrics.hpp"
#include "inshape/spec.hpp"

namespace py = pybind11;
using namespace inshape;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

Array to_array(const std::vector<double>& v) {
  Array a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

std::vector<double> to_vector(const Array& a) {
  if (a.ndim() != 1) throw std::invalid_argument("expected a one-dimensional array");
  return std::vector<double>(a.data(), a.data() + a.size());
}

py::dict insensitivity_dict(const Insensitivity& i) {
  py::dict d;
  d["vtol"] = i.vtol, d["width"] = i.width, d["lower_hz"] = i.lower_hz, d["upper_hz"] = i.upper_hz;
  d["upper_capped"] = i.upper_capped;
  return d;
}

py::dict metrics_dict(const Metrics& m) {
  py::dict d;
  d["trolley_overtravel_final"] = m.trolley_overtravel_final;
  d["trolley_overtravel_max"] = m.trolley_overtravel_max;
  d["payload_overshoot_max"] = m.payload_overshoot_max;
  d["payload_offset_final"] = m.payload_offset_final;
  d["residual_amplitude"] = m.residual_amplitude;
  d["max_swing_angle"] = m.max_swing_angle;
  d["command_end_time"] = m.command_end_time;
  return d;
}

py::dict samples_dict(const std::vector<Sample>& s) {
  std::vector<double> t, v, x, p, a;
  for (const Sample& q : s) t.push_back(q.t), v.push_back(q.commanded_velocity), x.push_back(q.trolley_x),
      p.push_back(q.payload_x), a.push_back(q.angle);
  py::dict d;
  d["t"] = to_array(t), d["v"] = to_array(v), d["trolley_x"] = to_array(x), d["payload_x"] = to_array(p);
  d["angle"] = to_array(a);
  return d;
}

CraneModel model_of(const std::string& name) {
  if (name == "linear") return CraneModel::kLinear;
  if (name == "nonlinear") return CraneModel::kNonlinear;
  if (name == "double") return CraneModel::kDoublePendulum;
  throw std::invalid_argument("model must be 'linear', 'nonlinear' or 'double', got '" + name + "'");
}

DigitizeMethod method_of(const std::string& name) {
  if (name == "nearest") return DigitizeMethod::kNearest;
  if (name == "split") return DigitizeMethod::kSplit;
  if (name == "split-keep-mode") return DigitizeMethod::kSplitKeepMode;
  throw std::invalid_argument("method must be 'nearest', 'split' or 'split-keep-mode', got '" + name + "'");
}

}  // namespace

PYBIND11_MODULE(_inshape, m) {
  m.doc() = "inshape native module: input shapers with Zero Overtravel (Vaughan & Singhose)";
  py::register_exception<DesignError>(m, "DesignError", PyExc_RuntimeError);

  py::class_<Mode>(m, "Mode", "A vibration mode: frequency [Hz] and damping ratio 0 <= zeta < 1.")
      .def(py::init<double, double>(), py::arg("frequency_hz"), py::arg("damping") = 0.0)
      .def_static("from_period", &Mode::from_period, py::arg("period_s"), py::arg("damping") = 0.0)
      .def_static("from_cable_length", &Mode::from_cable_length, py::arg("cable_length_m"), py::arg("damping") = 0.0,
                  py::arg("gravity") = kStandardGravity, "Pendulum: f = sqrt(g/L)/(2 pi).")
      .def_property_readonly("frequency_hz", &Mode::frequency_hz)
      .def_property_readonly("damping", &Mode::damping)
      .def_property_readonly("omega", &Mode::omega)
      .def_property_readonly("period", &Mode::period, "Undamped period tau [s].")
      .def_property_readonly("damped_period", &Mode::damped_period)
      .def("__eq__", [](const Mode& a, const Mode& b) {
        return a.frequency_hz() == b.frequency_hz() && a.damping() == b.damping();
      })
      .def("__hash__", [](const Mode& x) { return py::hash(py::make_tuple(x.frequency_hz(), x.damping())); })
      .def("__repr__", [](const Mode& x) {
        // Full precision (shortest round-trip form): eval(repr(m)) == m.
        return "Mode(frequency_hz=" + py::repr(py::float_(x.frequency_hz())).cast<std::string>() +
               ", damping=" + py::repr(py::float_(x.damping())).cast<std::string>() + ")";
      });

  py::class_<Shaper>(m, "Shaper", "Impulses (amplitude, time [s]), time-sorted, t1 = 0.")
      .def(py::init([](const Array& a, const Array& t) {
             const std::vector<double> av = to_vector(a), tv = to_vector(t);
             return Shaper(av, tv);
           }),
           py::arg("amplitudes"), py::arg("times"))
      .def_property_readonly("amplitudes", [](const Shaper& s) { return to_array(s.amplitudes()); })
      .def_property_readonly("times", [](const Shaper& s) { return to_array(s.times()); })
      .def("__len__", &Shaper::size)
      .def_property_readonly("duration", &Shaper::duration)
      .def_property_readonly("sum", &Shaper::sum)
      .def_property_readonly("first_moment", &Shaper::first_moment)
      .def_property_readonly("max_partial_sum", &Shaper::max_partial_sum)
      .def_property_readonly("min_partial_sum", &Shaper::min_partial_sum)
      .def("normalized_overtravel", &Shaper::normalized_overtravel, py::arg("design_period"), "Seed eq 2.")
      .def("overtravel", &Shaper::overtravel, py::arg("v_stop"), "Seed eq 1 [m].")
      .def("convolve", &Shaper::convolve, py::arg("other"))
      .def("merged", &Shaper::merged, py::arg("tolerance"))
      .def("time_scaled", &Shaper::time_scaled, py::arg("factor"))
      .def("retuned", &Shaper::retuned, py::arg("from_hz"), py::arg("to_hz"))
      .def("digitized", [](const Shaper& s, double ts, const Mode& mode, const std::string& method) {
             return s.digitized(ts, mode, method_of(method));
           }, py::arg("sample_period"), py::arg("mode"), py::arg("method") = "split-keep-mode")
      .def("__eq__", [](const Shaper& a, const Shaper& b) { return a == b; })
      .def("__repr__", [](const Shaper& s) { return "Shaper(" + std::to_string(s.size()) + " impulses, duration " + std::to_string(s.duration()) + " s)"; });

  m.def("family_names", [] {
    std::vector<std::string> names;
    for (const FamilyInfo& f : families()) names.emplace_back(f.name);
    return names;
  });
  m.def("family", [](const std::string& name, const Mode& mode, double vtol, int derivatives, double negative) {
    return design_family(name, mode, {vtol, derivatives, negative});
  }, py::arg("name"), py::arg("mode"), py::arg("vtol") = 0.05, py::arg("derivatives") = 2, py::arg("negative") = 0.5);

  m.def("shaper", [](const std::string& spec, const Mode& mode) {
    py::gil_scoped_release release;  // a spec may name a numerical design
    return parse_shaper(spec, mode);
  }, py::arg("spec"), py::arg("mode"),
     "The shaper a spec string names at `mode`: NAME[:key=value,...] or @FILE (see shaper_vocabulary()).");
  m.def("shaper_vocabulary", [] {
    py::list out;
    for (const ShaperSpecInfo& info : shaper_vocabulary()) {
      py::list keys;
      for (const ShaperSpecKey& k : info.keys) {
        py::dict d;
        d["name"] = k.name, d["summary"] = k.summary, d["min"] = k.min, d["max"] = k.max;
        d["min_open"] = k.min_open, d["max_open"] = k.max_open, d["integer"] = k.integer, d["flag"] = k.flag;
        d["default"] = k.default_value ? py::cast(*k.default_value) : py::none();
        keys.append(d);
      }
      py::dict e;
      e["name"] = info.name, e["summary"] = info.summary, e["keys"] = keys;
      out.append(e);
    }
    return out;
  }, "Every shaper spec name with its keys (name, summary, min, max, default, ...).");

  py::class_<DesignResult>(m, "DesignResult", "A certified numerical design and its figures.")
      .def_readonly("shaper", &DesignResult::shaper)
      .def_readonly("impulses", &DesignResult::impulses)
      .def_readonly("duration_s", &DesignResult::duration_s)
      .def_readonly("normalized_overtravel", &DesignResult::normalized_overtravel)
      .def_readonly("reference_period_s", &DesignResult::reference_period_s)
      .def_readonly("vibration_at_modes", &DesignResult::vibration_at_modes)
      .def_property_readonly("bands", [](const DesignResult& r) {
        py::list out;
        for (const BandReport& b : r.bands) {
          py::dict d;
          d["frequency_lo_hz"] = b.frequency_lo_hz, d["frequency_hi_hz"] = b.frequency_hi_hz, d["vtol"] = b.vtol;
          d["max_vibration"] = b.max_vibration, d["damping_lo"] = b.damping_lo, d["damping_hi"] = b.damping_hi;
          out.append(d);
        }
        return out;
      })
      .def_property_readonly("insensitivity", [](const DesignResult& r) { return insensitivity_dict(r.insensitivity); })
      .def_readonly("max_constraint_violation", &DesignResult::max_constraint_violation)
      .def_readonly("solver_status", &DesignResult::solver_status)
      .def_readonly("starts_run", &DesignResult::starts_run)
      .def_readonly("solver_path", &DesignResult::solver_path)
      .def_readonly("solve_time_s", &DesignResult::solve_time_s)
      .def_property_readonly("impulse_table", [](const DesignResult& r) {
        py::list out;
        for (const ImpulseCountRow& row : r.impulse_table) out.append(py::make_tuple(row.impulses, row.feasible, row.duration_s));
        return out;
      });
  m.def("design_result_spec", [](const std::string& spec, const Mode& mode) {
    ParsedShaper p = [&] {
      py::gil_scoped_release release;
      return parse_shaper_detailed(spec, mode);
    }();
    if (!p.design) throw std::invalid_argument("'" + spec + "' is not a numerical design (zv-zo, si-zo, ro, si, um-si); use shaper()");
    return *p.design;
  }, py::arg("spec"), py::arg("mode"), "The certified DesignResult of a numerical-design spec.");
  m.def("design_zv_zo", &design_zv_zo, py::arg("mode"));
  m.def("zv_zo_fit", &zv_zo, py::arg("mode"), "The closed-form ZV-ZO of our Table I.");
  m.def("design_si_zo", &design_si_zo, py::arg("mode"), py::arg("insensitivity"), py::arg("vtol") = 0.05, py::arg("impulses") = 0);
  m.def("design_reduced_overtravel", &design_reduced_overtravel, py::arg("mode"), py::arg("max_overtravel"), py::arg("impulses") = 3);
  m.def("design_si", &design_si, py::arg("mode"), py::arg("insensitivity"), py::arg("vtol") = 0.05, py::arg("impulses") = 0);
  m.def("design_um_si", &design_um_si, py::arg("mode"), py::arg("insensitivity"), py::arg("vtol") = 0.05, py::arg("impulses") = 0);
  m.def("design_sna", &design_sna, py::arg("mode"), py::arg("negative"), py::arg("impulses") = 3);
  m.def("design_spec_json", [](const std::string& text) { return design(design_spec_from_json(text)); }, py::arg("json_text"));

  m.def("residual_vibration", [](const Shaper& s, py::object f, double zeta) -> py::object {
    // A scalar frequency gives a float, anything array-like an array of the same length.
    if (py::isinstance<py::float_>(f) || py::isinstance<py::int_>(f)) {
      const double hz = f.cast<double>();
      return py::float_(residual_vibration(s, std::vector<double>{hz}, zeta).front());
    }
    const Array a = Array::ensure(f);
    if (!a) throw std::invalid_argument("frequencies_hz must be a number or a one-dimensional array of numbers");
    return to_array(residual_vibration(s, to_vector(a), zeta));
  }, py::arg("shaper"), py::arg("frequencies_hz"), py::arg("damping") = 0.0,
     "V (fraction) at each frequency [Hz]: a float for a scalar, an array for an array.");
  m.def("insensitivity", [](const Shaper& s, const Mode& mode, double vtol) { return insensitivity_dict(insensitivity(s, mode, vtol)); },
        py::arg("shaper"), py::arg("mode"), py::arg("vtol") = 0.05);
  m.def("report", [](const Shaper& s, const Mode& mode, double vtol) {
    const ShaperReport r = report(s, mode, vtol);
    py::dict d;
    d["duration_s"] = r.duration_s, d["duration_periods"] = r.duration_periods, d["sum"] = r.sum;
    d["normalized_overtravel"] = r.normalized_overtravel, d["residual_vibration_at_design"] = r.residual_vibration_at_design;
    d["max_partial_sum"] = r.max_partial_sum, d["min_partial_sum"] = r.min_partial_sum;
    d["insensitivity_5pct"] = insensitivity_dict(r.insensitivity_5pct), d["insensitivity"] = insensitivity_dict(r.insensitivity);
    return d;
  }, py::arg("shaper"), py::arg("mode"), py::arg("vtol") = 0.05);

  py::class_<VelocityProfile>(m, "VelocityProfile", "Piecewise-linear velocity command (0 before, held after).")
      .def(py::init([](const Array& t, const Array& v) {
             const std::vector<double> tv = to_vector(t), vv = to_vector(v);
             if (tv.size() != vv.size()) throw std::invalid_argument("times and velocities differ in length");
             std::vector<VelocityPoint> p;
             for (std::size_t i = 0; i < tv.size(); ++i) p.push_back({tv[i], vv[i]});
             return VelocityProfile(std::move(p));
           }), py::arg("times"), py::arg("velocities"))
      .def_static("trapezoid", &VelocityProfile::trapezoid, py::arg("t0"), py::arg("velocity"), py::arg("ramp_time"), py::arg("stop_time"))
      .def_static("step", &VelocityProfile::step, py::arg("t0"), py::arg("velocity"))
      .def("velocity", [](const VelocityProfile& p, const Array& t) {
        std::vector<double> out;
        for (double x : to_vector(t)) out.push_back(p.velocity(x));
        return to_array(out);
      }, py::arg("t"))
      .def("position", [](const VelocityProfile& p, const Array& t) {
        std::vector<double> out;
        for (double x : to_vector(t)) out.push_back(p.position(x));
        return to_array(out);
      }, py::arg("t"))
      .def_property_readonly("times", [](const VelocityProfile& p) { std::vector<double> t; for (auto& q : p.points()) t.push_back(q.time); return to_array(t); })
      .def_property_readonly("velocities", [](const VelocityProfile& p) { std::vector<double> v; for (auto& q : p.points()) v.push_back(q.velocity); return to_array(v); })
      .def_property_readonly("end_time", &VelocityProfile::end_time);
  m.def("shape", &shape, py::arg("command"), py::arg("shaper"), "Exact continuous-time shaping.");
  m.def("shape_dual", &shape_dual, py::arg("command"), py::arg("accel"), py::arg("decel"),
        "Acceleration parts through `accel`, deceleration parts through `decel` (seed IV-A).");

  py::class_<OperatorFilter>(m, "OperatorFilter", "The real-time operator filter (filter.hpp).")
      .def(py::init([](double ts, const Mode& mode, const Shaper& accel, std::optional<Shaper> decel, bool estop,
                       double max_duration, double vmax, double amax, bool clamp, const std::string& policy,
                       double jitter_window, double dip_return_fraction) {
             FilterConfig c;
             c.sample_period = ts, c.mode = mode, c.accel_shaper = accel, c.decel_shaper = decel, c.estop = estop;
             c.max_shaper_duration_s = max_duration;
             c.limits = {vmax, amax, clamp};
             if (policy == "balanced") c.policy = ChangePolicy::kBalanced;
             else if (policy == "paper") c.policy = ChangePolicy::kPaper;
             else throw std::invalid_argument("policy must be 'balanced' or 'paper', got '" + policy + "'");
             c.jitter_window_s = jitter_window;
             c.dip_return_fraction = dip_return_fraction;
             return OperatorFilter(c);
           }), py::arg("sample_period"), py::arg("mode"), py::arg("accel"), py::arg("decel") = std::nullopt,
           py::arg("estop") = false, py::arg("max_shaper_duration") = 0.0,
           py::arg("max_velocity") = std::numeric_limits<double>::infinity(),
           py::arg("max_acceleration") = std::numeric_limits<double>::infinity(), py::arg("clamp") = false,
           py::arg("policy") = "balanced", py::arg("jitter_window") = FilterConfig{}.jitter_window_s,
           py::arg("dip_return_fraction") = FilterConfig{}.dip_return_fraction)
      .def("predicted_stop", &OperatorFilter::predicted_stop,
           "Where the output comes to rest if the command is 0 from the next sample (counts a pending retune).")
      .def_property_readonly("policy", [](const OperatorFilter& f) {
        return std::string(f.policy() == ChangePolicy::kBalanced ? "balanced" : "paper");
      })
      .def("update", [](OperatorFilter& f, double u) {
        FilterOutput o;
        f.update(u, o);
        return py::make_tuple(o.velocity, o.position, o.predicted_stop, static_cast<std::uint32_t>(o.status));
      }, py::arg("command"), "One sample: (velocity, position, predicted_stop, status flags).")
      .def("update_block", [](OperatorFilter& f, const Array& u) {
        const std::vector<double> in = to_vector(u);
        std::vector<FilterOutput> out(in.size());
        f.update(in, out);
        std::vector<double> v, x, p, s;
        for (const FilterOutput& o : out) v.push_back(o.velocity), x.push_back(o.position), p.push_back(o.predicted_stop),
            s.push_back(static_cast<double>(static_cast<std::uint32_t>(o.status)));
        py::dict d;
        d["velocity"] = to_array(v), d["position"] = to_array(x), d["predicted_stop"] = to_array(p), d["status"] = to_array(s);
        return d;
      }, py::arg("commands"))
      .def("retune", [](OperatorFilter& f, const Shaper& accel, std::optional<Shaper> decel, const Mode& mode) {
        return static_cast<std::uint32_t>(f.retune(f.prepare(accel, decel, mode)));
      }, py::arg("accel"), py::arg("decel"), py::arg("mode"))
      .def("reset", &OperatorFilter::reset);

  py::class_<CraneParameters>(m, "CraneParameters", "The crane of the seed's Section III (defaults: 5 m, 0.35 m/s).")
      .def(py::init([](double l, double g, double z, double vmax, double m1, double m2, double rig) {
             const CraneParameters c{l, g, z, vmax, m1, m2, rig};
             pendulum_mode(c);  // validates every field (crane.cpp), e.g. cable length > 0
             return c;
           }), py::arg("cable_length") = 5.0, py::arg("gravity") = kStandardGravity, py::arg("damping") = 0.0,
           py::arg("max_velocity") = 0.35, py::arg("hook_mass") = 1.0, py::arg("payload_mass") = 1.0,
           py::arg("rigging_length") = 0.5)
      .def_readwrite("cable_length", &CraneParameters::cable_length)
      .def_readwrite("damping", &CraneParameters::damping)
      .def_readwrite("max_velocity", &CraneParameters::max_velocity)
      .def_readwrite("gravity", &CraneParameters::gravity)
      .def_readwrite("hook_mass", &CraneParameters::hook_mass)
      .def_readwrite("payload_mass", &CraneParameters::payload_mass)
      .def_readwrite("rigging_length", &CraneParameters::rigging_length)
      .def("__repr__", [](const CraneParameters& c) {
        const auto f = [](double x) { return py::repr(py::float_(x)).cast<std::string>(); };
        return "CraneParameters(cable_length=" + f(c.cable_length) + ", gravity=" + f(c.gravity) + ", damping=" +
               f(c.damping) + ", max_velocity=" + f(c.max_velocity) + ", hook_mass=" + f(c.hook_mass) +
               ", payload_mass=" + f(c.payload_mass) + ", rigging_length=" + f(c.rigging_length) + ")";
      });
  m.def("pendulum_mode", &pendulum_mode, py::arg("crane"));
  m.def("double_pendulum_modes", &double_pendulum_modes, py::arg("crane"));
  m.def("simulate", [](const CraneParameters& c, const VelocityProfile& cmd, const std::string& model, double end_time,
                       double output_period) {
    SimulationOptions o;
    o.end_time = end_time, o.output_period = output_period;
    return samples_dict(simulate(c, model_of(model), cmd, o));
  }, py::arg("crane"), py::arg("command"), py::arg("model") = "linear", py::arg("end_time") = 80.0, py::arg("output_period") = 0.001);
  m.def("run_scenario", [](const CraneParameters& c, double ramp, std::optional<Shaper> accel, std::optional<Shaper> decel,
                           const std::string& model, double stop_time, double settle, double output_period, bool keep) {
    Scenario s;
    s.crane = c, s.ramp_time = ramp, s.accel = accel, s.decel = decel, s.model = model_of(model);
    s.stop_time = stop_time, s.settle_time = settle, s.output_period = output_period, s.keep_trajectory = keep;
    const Metrics mt = run_scenario(s);
    py::dict d = metrics_dict(mt);
    if (keep) d["trajectory"] = samples_dict(mt.trajectory);
    return d;
  }, py::arg("crane"), py::arg("ramp_time"), py::arg("accel") = std::nullopt, py::arg("decel") = std::nullopt,
     py::arg("model") = "linear", py::arg("stop_time") = 30.0, py::arg("settle_time") = 50.0,
     py::arg("output_period") = 0.001, py::arg("keep_trajectory") = false);
  m.def("sweep", [](const CraneParameters& c, const std::vector<double>& ramps, const std::vector<std::string>& shapers,
                    const std::string& model, double stop_time, double settle) {
    Scenario base;
    base.crane = c, base.model = model_of(model), base.stop_time = stop_time, base.settle_time = settle;
    std::vector<SweepRow> result;
    {
      py::gil_scoped_release release;
      const Mode mode = base.model == CraneModel::kDoublePendulum ? double_pendulum_modes(c).first : pendulum_mode(c);
      std::vector<SweepCase> cases;
      for (const std::string& spec : shapers) cases.push_back(sweep_case(spec, mode));
      result = sweep(base, ramps, cases);
    }
    py::list rows;
    for (const SweepRow& r : result) {
      py::dict d = metrics_dict(r.metrics);
      d["ramp_time"] = r.ramp_time, d["shaper"] = r.shaper;
      rows.append(d);
    }
    return rows;
  }, py::arg("crane"), py::arg("ramp_times"), py::arg("shapers"), py::arg("model") = "linear",
     py::arg("stop_time") = 30.0, py::arg("settle_time") = 50.0);
}
