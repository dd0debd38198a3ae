// pybind11 bindings: the native module inshape._inshape. Pythonic wrappers live in
// python/inshape/__init__.py; type hints in python/inshape/_inshape.pyi (tests/python/test_stubs.py
// keeps the two in step).
//
// Rules every binding here follows (issue 11):
// - results are classes (the C++ structs bound read-only), never dicts;
// - a scalar is accepted where an array is, and gives a scalar back;
// - anything that can run for more than a few microseconds (designs, simulations, sweeps, block
//   filtering, analysis over a grid) releases the GIL while the C++ code runs;
// - every public function and class has a docstring saying what it returns and in which units.
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <span>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "field_names.hpp"
#include "inshape/analysis.hpp"
#include "inshape/command.hpp"
#include "inshape/crane.hpp"
#include "inshape/design.hpp"
#include "inshape/error.hpp"
#include "inshape/families.hpp"
#include "inshape/filter.hpp"
#include "inshape/metrics.hpp"
#include "inshape/spec.hpp"
#include "inshape/study.hpp"

namespace py = pybind11;
using namespace inshape;
using inshape::python::Array;
using inshape::python::to_array;
using inshape::python::to_vector;

namespace {

using Release = py::call_guard<py::gil_scoped_release>;

std::string repr_double(double x) { return py::repr(py::float_(x)).cast<std::string>(); }

// `f` applied to a number gives a float; applied to anything array-like, an array of the same length.
template <typename F>
py::object scalar_or_array(const py::object& x, const char* what, F&& f) {
  const Array a = Array::ensure(x);
  if (!a) {
    PyErr_Clear();
    throw std::invalid_argument(std::string(what) + " must be a number or a one-dimensional array of numbers");
  }
  if (a.ndim() == 0) {
    const double v = *a.data();
    double out = 0.0;
    {
      py::gil_scoped_release release;
      out = f(std::vector<double>{v}).front();
    }
    return py::float_(out);
  }
  const std::vector<double> in = to_vector(a, what);
  std::vector<double> out;
  {
    py::gil_scoped_release release;
    out = f(in);
  }
  return to_array(out);
}

// Findings C11: numpy's forcecast read residual_vibration(s, "1") as 1.0 and None as NaN ("got
// nan"). A number argument is an int or float (a numpy number too), an array one holds numbers;
// anything else is a TypeError that names the argument and what it got.
std::string got(const py::handle& h) {
  return std::string(py::str(py::type::handle_of(h).attr("__name__"))) + " " + std::string(py::repr(h));
}
bool numeric_kind(const py::handle& h) {
  if (h.is_none() || py::isinstance<py::str>(h) || py::isinstance<py::bytes>(h) || py::isinstance<py::bool_>(h))
    return false;
  const py::object a = py::module_::import("numpy").attr("asarray")(h);
  const std::string kind = py::str(a.attr("dtype").attr("kind"));
  return kind == "i" || kind == "u" || kind == "f";
}
void require_numbers(const py::handle& h, const char* what) {
  if (!numeric_kind(h))
    throw py::type_error(std::string(what) + " needs a number or a one-dimensional array of numbers, got " + got(h));
}
double require_number(const py::handle& h, const char* what) {
  if (!numeric_kind(h) || py::module_::import("numpy").attr("ndim")(h).cast<int>() != 0)
    throw py::type_error(std::string(what) + " needs a number, got " + got(h));
  return py::reinterpret_borrow<py::object>(h).attr("__float__")().cast<double>();
}

// The mode a shaper was made for (design(), shaper(), family()), kept on the Python object as
// Shaper.design_mode: residual_vibration's damping defaults to it (finding E26).
py::object with_design_mode(Shaper s, const Mode& mode) {
  py::object o = py::cast(std::move(s));
  o.attr("__dict__")["_design_mode"] = py::cast(mode);
  return o;
}
py::object design_mode_of(const py::object& shaper) {
  const py::dict d = shaper.attr("__dict__");
  return d.contains("_design_mode") ? py::object(d["_design_mode"]) : py::object(py::none());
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

// A simulated trajectory as arrays (built once, with the GIL held).
struct Trajectory {
  py::array_t<double> t, v, trolley_x, payload_x, angle;
  std::size_t size = 0;
  explicit Trajectory(const std::vector<Sample>& s) : size(s.size()) {
    std::vector<double> tt, vv, x, p, a;
    for (const Sample& q : s)
      tt.push_back(q.t), vv.push_back(q.commanded_velocity), x.push_back(q.trolley_x), p.push_back(q.payload_x),
          a.push_back(q.angle);
    t = to_array(tt), v = to_array(vv), trolley_x = to_array(x), payload_x = to_array(p), angle = to_array(a);
  }
};

// OperatorFilter.update_block's result: one array per FilterOutput field, status as uint32 flags.
struct FilterBlock {
  py::array_t<double> velocity, ideal_velocity, position, predicted_stop;
  py::array_t<std::uint32_t> status;
};

std::uint32_t status_int(Status s) { return static_cast<std::uint32_t>(s); }

// OperatorFilter as Python holds it. The C++ filter has one control thread (update, predicted_stop,
// reset) and at most one planning thread calling retune() concurrently (filter.hpp); update_block
// releases the GIL, so two Python threads could otherwise run update() on one filter at once and
// corrupt its state silently. `control` serializes the control-thread calls, `planner` the retunes;
// a retune still runs while another thread's block is being filtered (the C++ handoff is lock free).
struct PyOperatorFilter {
  explicit PyOperatorFilter(const FilterConfig& config) : filter(config) {}
  OperatorFilter filter;
  std::mutex control, planner;
};

// Locks `m` without ever blocking on it while holding the GIL: the holder of `m` may be a thread
// that released the GIL (update_block) and needs it back only after unlocking, so waiting with the
// GIL held would stall every Python thread for the block, and would deadlock anyone who locks `m`
// and then waits for the GIL.
std::unique_lock<std::mutex> lock_releasing_gil(std::mutex& m) {
  std::unique_lock<std::mutex> lock(m, std::try_to_lock);
  if (!lock.owns_lock()) {
    py::gil_scoped_release release;
    lock.lock();
  }
  return lock;
}

void bind_mode_and_shaper(py::module_& m) {
  py::class_<Mode>(m, "Mode", "A vibration mode: natural (undamped) frequency [Hz] and damping ratio 0 <= zeta < 1.")
      .def(py::init<double, double>(), py::arg("frequency_hz"), py::arg("damping") = 0.0,
           "Mode(frequency_hz, damping=0). Raises ValueError for a frequency outside [1e-12, 1e12] Hz (<= 0, NaN, "
           "denormal or huge: the range every shaper's times stay finite in) or damping outside [0, 1).")
      .def_static("from_period", &Mode::from_period, py::arg("period_s"), py::arg("damping") = 0.0,
                  "The mode of undamped period tau [s] (frequency 1/tau).")
      .def_static("from_cable_length", &Mode::from_cable_length, py::arg("cable_length_m"), py::arg("damping") = 0.0,
                  py::arg("gravity") = kStandardGravity, "Pendulum of cable length L [m]: f = sqrt(g/L)/(2 pi).")
      .def_property_readonly("frequency_hz", &Mode::frequency_hz, "Natural (undamped) frequency [Hz].")
      .def_property_readonly("damping", &Mode::damping, "Damping ratio zeta.")
      .def_property_readonly("omega", &Mode::omega, "Natural angular frequency [rad/s].")
      .def_property_readonly("period", &Mode::period, "Undamped period tau [s].")
      .def_property_readonly("damped_period", &Mode::damped_period, "Damped period [s]: tau / sqrt(1 - zeta^2).")
      .def("__eq__", [](const Mode& a, const Mode& b) {
        return a.frequency_hz() == b.frequency_hz() && a.damping() == b.damping();
      }, py::is_operator())
      .def("__hash__", [](const Mode& x) { return py::hash(py::make_tuple(x.frequency_hz(), x.damping())); })
      .def("__repr__", [](const Mode& x) {
        // Full precision (shortest round-trip form): eval(repr(m)) == m.
        return "Mode(frequency_hz=" + repr_double(x.frequency_hz()) + ", damping=" + repr_double(x.damping()) + ")";
      });

  py::class_<Shaper>(m, "Shaper", py::dynamic_attr(),
                     "An input shaper: impulses (amplitude, time [s]), time-sorted, the first at t = 0.")
      .def(py::init([](const Array& a, const Array& t) {
             const std::vector<double> av = to_vector(a, "amplitudes"), tv = to_vector(t, "times");
             return Shaper(av, tv);
           }),
           py::arg("amplitudes"), py::arg("times"),
           "Shaper(amplitudes, times [s]). Raises ValueError for unequal lengths, non-finite values or times that "
           "decrease.")
      .def_property_readonly("amplitudes", [](const Shaper& s) { return to_array(s.amplitudes()); }, "Amplitudes (numpy array).")
      .def_property_readonly("times", [](const Shaper& s) { return to_array(s.times()); }, "Impulse times [s] (numpy array).")
      .def_property(
          "design_mode", [](const py::object& self) { return design_mode_of(self); },
          [](const py::object& self, const py::object& mode) {
            if (!mode.is_none() && !py::isinstance<Mode>(mode))
              throw py::type_error("design_mode must be a Mode or None, got " + got(mode));
            self.attr("__dict__")["_design_mode"] = mode;
          },
          "The Mode the shaper was made for (design(), shaper(), family() set it), or None (a Shaper built from "
          "impulses, or derived by retuned/time_scaled/convolve/...): residual_vibration's default damping.")
      .def("__len__", &Shaper::size)
      .def_property_readonly("duration", &Shaper::duration, "Time of the last impulse [s].")
      .def_property_readonly("sum", &Shaper::sum, "Sum of the amplitudes (1 for unit gain).")
      .def_property_readonly("first_moment", &Shaper::first_moment, "sum A_i t_i [s]: the shaper's delay of a ramp.")
      .def_property_readonly("max_partial_sum", &Shaper::max_partial_sum, "Largest partial sum A_1 + ... + A_k.")
      .def_property_readonly("min_partial_sum", &Shaper::min_partial_sum, "Smallest partial sum A_1 + ... + A_k.")
      .def("normalized_overtravel", &Shaper::normalized_overtravel, py::arg("design_period"),
           "Normalized overtravel xbar+ of seed eq 2 for the design period tau [s].")
      .def("overtravel", &Shaper::overtravel, py::arg("v_stop"), "Overtravel x+ [m] of seed eq 1 at stop velocity v_stop [m/s].")
      .def("convolve", &Shaper::convolve, py::arg("other"), "The convolution of two shapers (a multi-mode shaper).")
      .def("merged", &Shaper::merged, py::arg("tolerance"), "Impulses closer than `tolerance` [s] merged into one.")
      .def("time_scaled", &Shaper::time_scaled, py::arg("factor"), "Every time multiplied by `factor`.")
      .def("retuned", &Shaper::retuned, py::arg("from_hz"), py::arg("to_hz"),
           "The shaper moved from a mode at from_hz to one at to_hz (times scaled by from/to).")
      .def("digitized", [](const Shaper& s, double ts, const Mode& mode, const std::string& method) {
             return s.digitized(ts, mode, method_of(method));
           }, py::arg("sample_period"), py::arg("mode"), py::arg("method") = "split-keep-mode",
           "Impulses on the sample grid: 'nearest', 'split' (keeps sum and first moment) or 'split-keep-mode' "
           "(also keeps the mode's vibration vector).")
      .def("__eq__", [](const Shaper& a, const Shaper& b) { return a == b; }, py::is_operator())
      .def("__repr__", [](const Shaper& s) {
        std::string out = "Shaper(amplitudes=[";
        for (std::size_t i = 0; i < s.size(); ++i) out += (i ? ", " : "") + repr_double(s[i].amplitude);
        out += "], times=[";
        for (std::size_t i = 0; i < s.size(); ++i) out += (i ? ", " : "") + repr_double(s[i].time);
        return out + "])";
      });
}

void bind_analysis(py::module_& m) {
  py::class_<Insensitivity>(m, "Insensitivity", "The band around the mode in which V <= vtol (Insensitivity I(vtol)).")
      .def_readonly("vtol", &Insensitivity::vtol, "The vibration tolerance (fraction).")
      .def_readonly("lower_hz", &Insensitivity::lower_hz, "Lower band edge [Hz].")
      .def_readonly("upper_hz", &Insensitivity::upper_hz, "Upper band edge [Hz].")
      .def_readonly("width", &Insensitivity::width, "(upper - lower) / design frequency.")
      .def_readonly("upper_capped", &Insensitivity::upper_capped,
                    "True when V stayed below vtol up to the search limit (10x the mode): the width is a lower bound.")
      .def("__repr__", [](const Insensitivity& i) {
        return "Insensitivity(vtol=" + repr_double(i.vtol) + ", width=" + repr_double(i.width) + ", lower_hz=" +
               repr_double(i.lower_hz) + ", upper_hz=" + repr_double(i.upper_hz) +
               ", upper_capped=" + (i.upper_capped ? "True" : "False") + ")";
      });

  py::class_<ShaperReport>(m, "ShaperReport", "The figures of a shaper at a design mode (report()).")
      .def_readonly("shaper", &ShaperReport::shaper)
      .def_readonly("design", &ShaperReport::design, "The design mode.")
      .def_readonly("duration_s", &ShaperReport::duration_s, "Duration [s].")
      .def_readonly("duration_periods", &ShaperReport::duration_periods, "Duration in undamped periods t_n / tau.")
      .def_readonly("sum", &ShaperReport::sum, "Sum of amplitudes.")
      .def_readonly("normalized_overtravel", &ShaperReport::normalized_overtravel, "xbar+ of seed eq 2.")
      .def_readonly("residual_vibration_at_design", &ShaperReport::residual_vibration_at_design, "V at the mode (fraction).")
      .def_readonly("max_partial_sum", &ShaperReport::max_partial_sum)
      .def_readonly("min_partial_sum", &ShaperReport::min_partial_sum)
      .def_readonly("insensitivity_5pct", &ShaperReport::insensitivity_5pct, "I(5 %).")
      .def_readonly("insensitivity", &ShaperReport::insensitivity, "I at the requested vtol.");

  m.def("residual_vibration", [](const py::object& shaper, const py::object& f, const py::object& damping) {
    if (!py::isinstance<Shaper>(shaper)) throw py::type_error("shaper needs a Shaper, got " + got(shaper));
    const Shaper& s = shaper.cast<const Shaper&>();
    require_numbers(f, "frequencies_hz");
    double zeta = 0.0;
    if (!damping.is_none()) zeta = require_number(damping, "damping");
    else if (const py::object m = design_mode_of(shaper); !m.is_none()) zeta = m.cast<const Mode&>().damping();
    return scalar_or_array(f, "frequencies_hz", [&](const std::vector<double>& hz) { return residual_vibration(s, hz, zeta); });
  }, py::arg("shaper"), py::arg("frequencies_hz"), py::arg("damping") = py::none(),
     "Residual vibration V (fraction of the unshaped) at each frequency [Hz] for damping zeta: a float for a number, "
     "an array for an array. damping=None (the default) is the shaper's design_mode damping when it has one "
     "(design(), shaper(), family()), else 0. A frequency or damping that is not a number raises TypeError.");
  m.def("insensitivity", &insensitivity, py::arg("shaper"), py::arg("mode"), py::arg("vtol") = 0.05, Release(),
        "The Insensitivity band of `shaper` around `mode` at tolerance vtol (bracketed on a fine grid, then bisected).");
  m.def("report", &report, py::arg("shaper"), py::arg("mode"), py::arg("vtol") = 0.05, Release(),
        "A ShaperReport: duration, sum, overtravel, V at the mode and Insensitivity.");
}

void bind_registry(py::module_& m) {
  py::class_<ShaperSpecKey>(m, "ShaperSpecKey", "One key of a shaper spec (NAME:key=value) and its range.")
      .def_readonly("name", &ShaperSpecKey::name)
      .def_readonly("summary", &ShaperSpecKey::summary)
      .def_readonly("min", &ShaperSpecKey::min)
      .def_readonly("max", &ShaperSpecKey::max)
      .def_readonly("min_open", &ShaperSpecKey::min_open, "True when min itself is not allowed.")
      .def_readonly("max_open", &ShaperSpecKey::max_open, "True when max itself is not allowed.")
      .def_readonly("integer", &ShaperSpecKey::integer)
      .def_readonly("flag", &ShaperSpecKey::flag, "A key given without a value (e.g. zv-zo:fit).")
      .def_readonly("automatic", &ShaperSpecKey::automatic,
                    "True when the key may be left to the library (KEY=auto, or absent without a default).")
      .def_readonly("default", &ShaperSpecKey::default_value, "The default, or None when the key is required.")
      .def("__repr__", [](const ShaperSpecKey& k) { return "ShaperSpecKey(name='" + k.name + "')"; });
  py::class_<ShaperSpecInfo>(m, "ShaperSpecInfo", "One shaper name of the spec vocabulary with its keys.")
      .def_readonly("name", &ShaperSpecInfo::name)
      .def_readonly("summary", &ShaperSpecInfo::summary)
      .def_readonly("keys", &ShaperSpecInfo::keys, "list[ShaperSpecKey]")
      .def("__repr__", [](const ShaperSpecInfo& i) { return "ShaperSpecInfo(name='" + i.name + "')"; });

  m.def("family_names", [] {
    std::vector<std::string> names;
    for (const FamilyInfo& f : families()) names.emplace_back(f.name);
    return names;
  }, "The names of the closed-form shaper families (zv, zvd, ei, ...).");
  m.def("family", [](const std::string& name, const Mode& mode, std::optional<double> vtol, std::optional<int> n,
                     std::optional<double> negative) {
    // An option the family does not take raises instead of being ignored.
    const FamilyInfo& info = family_info(name);
    const auto reject = [&](const char* option, const char* who) {
      throw std::invalid_argument(std::string("family '") + name + "' takes no " + option + " (only " + who + " do)");
    };
    if (vtol && !info.uses_vtol) reject("vtol", "the EI types");
    if (n && !info.uses_n) reject("n", "zvdn");
    if (negative && !info.uses_negative) reject("negative", "sna");
    FamilyOptions o;
    if (vtol) o.vtol = *vtol;
    if (n) o.n = *n;
    if (negative) o.negative = *negative;
    return with_design_mode(design_family(name, mode, o), mode);
  }, py::arg("name"), py::arg("mode"), py::arg("vtol") = py::none(), py::arg("n") = py::none(),
     py::arg("negative") = py::none(),
     "A closed-form family at `mode` with its spec keys: vtol (EI types, default 0.05), n (zvdn: zero derivatives, "
     "default 2), negative (sna, default 0.5); a key the family does not take raises ValueError. shaper(spec, mode) "
     "takes the same keys.");
  m.def("shaper", [](const std::string& spec, const Mode& mode) {
    std::optional<Shaper> s;
    {
      py::gil_scoped_release release;  // a numerical design may take seconds
      s.emplace(parse_shaper(spec, mode));
    }
    return with_design_mode(std::move(*s), mode);
  }, py::arg("spec"), py::arg("mode"),
        "The shaper a spec string names at `mode`: NAME[:key=value,...] or @FILE (see shaper_vocabulary()). Raises "
        "ValueError for unknown names or keys, DesignError when a design cannot be met.");
  m.def("shaper_vocabulary", &shaper_vocabulary, "Every shaper spec name (list[ShaperSpecInfo]) with its keys and ranges.");
}

void bind_design(py::module_& m) {
  py::class_<BandReport>(m, "BandReport", "One certified band of a design: the largest V over frequency x damping.")
      .def_readonly("frequency_lo_hz", &BandReport::frequency_lo_hz)
      .def_readonly("frequency_hi_hz", &BandReport::frequency_hi_hz)
      .def_readonly("damping_lo", &BandReport::damping_lo)
      .def_readonly("damping_hi", &BandReport::damping_hi)
      .def_readonly("vtol", &BandReport::vtol)
      .def_readonly("max_vibration", &BandReport::max_vibration, "Certified largest V over the band (dense grid + refinement).");
  py::class_<ImpulseCountRow>(m, "ImpulseCountRow", "One impulse count the automatic search tried.")
      .def_readonly("impulses", &ImpulseCountRow::impulses)
      .def_readonly("feasible", &ImpulseCountRow::feasible)
      .def_readonly("duration_s", &ImpulseCountRow::duration_s, "Duration [s], NaN when infeasible.");

  py::class_<DesignResult>(m, "DesignResult", "A certified numerical design and its figures.")
      .def_readonly("shaper", &DesignResult::shaper)
      .def_readonly("impulses", &DesignResult::impulses)
      .def_readonly("duration_s", &DesignResult::duration_s, "Duration [s].")
      .def_readonly("normalized_overtravel", &DesignResult::normalized_overtravel, "xbar+ (seed eq 2) with the reference period.")
      .def_readonly("reference_period_s", &DesignResult::reference_period_s)
      .def_readonly("vibration_at_modes", &DesignResult::vibration_at_modes, "V at each constrained mode.")
      .def_readonly("bands", &DesignResult::bands, "list[BandReport]")
      .def_readonly("insensitivity", &DesignResult::insensitivity, "Insensitivity around the first mode.")
      .def_readonly("max_constraint_violation", &DesignResult::max_constraint_violation)
      .def_readonly("solver_status", &DesignResult::solver_status)
      .def_readonly("starts_run", &DesignResult::starts_run)
      .def_readonly("solver_path", &DesignResult::solver_path, "'map' (shipped solution maps) or 'multistart'.")
      .def_readonly("solve_time_s", &DesignResult::solve_time_s)
      .def_readonly("impulse_table", &DesignResult::impulse_table, "list[ImpulseCountRow] of the automatic search.");

  m.def("design_result_spec", [](const std::string& spec, const Mode& mode) {
    std::optional<DesignResult> d;
    {
      py::gil_scoped_release release;
      d = parse_shaper_detailed(spec, mode).design;
    }
    if (!d) throw std::invalid_argument("'" + spec + "' is not a numerical design (zv-zo, si-zo, ro, si, um-si); use shaper()");
    return *d;
  }, py::arg("spec"), py::arg("mode"), "The certified DesignResult of a numerical-design spec (use inshape.design_result).");
  m.def("design_zv_zo", &design_zv_zo, py::arg("mode"), Release(), "ZV-ZO (seed eq 6) solved at `mode`.");
  m.def("zv_zo_fit", &zv_zo, py::arg("mode"), "The closed-form ZV-ZO of our Table I fit (damping <= its fitted range).");
  m.def("design_si_zo", &design_si_zo, py::arg("mode"), py::arg("insensitivity"), py::arg("vtol") = 0.05,
        py::arg("n") = py::none(), Release(),
        "SI-ZO: zero overtravel, V <= vtol over the band I (n: the impulse count, None: automatic; a count in [2, 40]).");
  m.def("design_reduced_overtravel", &design_reduced_overtravel, py::arg("mode"), py::arg("max_overtravel"),
        py::arg("n") = 3, Release(),
        "RO: zero vibration with xbar+ <= max_overtravel (seed Section II-C); n: the impulse count, None: automatic.");
  m.def("design_si", &design_si, py::arg("mode"), py::arg("insensitivity"), py::arg("vtol") = 0.05,
        py::arg("n") = py::none(), Release(),
        "Specified-insensitivity shaper with positive amplitudes (n: the impulse count, None: automatic; a count in [2, 40]).");
  m.def("design_um_si", &design_um_si, py::arg("mode"), py::arg("insensitivity"), py::arg("vtol") = 0.05,
        py::arg("n") = py::none(), Release(),
        "Unity-magnitude SI shaper (amplitudes +-1; n: the impulse count, None: automatic; an odd count in [3, 39]).");
  m.def("design_sna", &design_sna, py::arg("mode"), py::arg("negative"), py::arg("n") = 3, Release(),
        "Specified-negative-amplitude shaper: zero vibration, amplitudes >= -negative (n: the impulse count, None: automatic).");
  m.def("design_spec_json", [](const std::string& text) {
          // Keys under their old names ("impulses", "derivatives") are read, with a FutureWarning
          // (a warning for the user of a file, shown by default).
          std::vector<std::string> warnings;
          const DesignSpec spec = design_spec_from_json(text, &warnings);
          for (const std::string& w : warnings)
            if (PyErr_WarnEx(PyExc_FutureWarning, w.c_str(), 1) < 0) throw py::error_already_set();
          py::gil_scoped_release release;
          return design(spec);
        }, py::arg("json_text"), "Design from a JSON spec (docs/design-spec.md); use inshape.design_spec.");
}

void bind_command(py::module_& m) {
  py::class_<VelocityProfile>(m, "VelocityProfile", "Piecewise-linear velocity command [m/s] (0 before, held after).")
      .def(py::init([](const Array& t, const Array& v) {
             const std::vector<double> tv = to_vector(t, "times"), vv = to_vector(v, "velocities");
             if (tv.size() != vv.size()) throw std::invalid_argument("times and velocities differ in length");
             std::vector<VelocityPoint> p;
             for (std::size_t i = 0; i < tv.size(); ++i) p.push_back({tv[i], vv[i]});
             return VelocityProfile(std::move(p));
           }), py::arg("times"), py::arg("velocities"), "VelocityProfile(times [s], velocities [m/s]): the corner points.")
      .def_static("trapezoid", &VelocityProfile::trapezoid, py::arg("t0"), py::arg("velocity"), py::arg("ramp_time"),
                  py::arg("stop_time"), "Ramp from t0 to `velocity` over ramp_time, hold, ramp down at stop_time.")
      .def_static("step", &VelocityProfile::step, py::arg("t0"), py::arg("velocity"), "A step to `velocity` at t0.")
      .def("velocity", [](const VelocityProfile& p, const py::object& t) {
        return scalar_or_array(t, "t", [&](const std::vector<double>& ts) {
          std::vector<double> out;
          for (double x : ts) out.push_back(p.velocity(x));
          return out;
        });
      }, py::arg("t"), "Velocity [m/s] at t [s]: a float for a number, an array for an array.")
      .def("position", [](const VelocityProfile& p, const py::object& t) {
        return scalar_or_array(t, "t", [&](const std::vector<double>& ts) {
          std::vector<double> out;
          for (double x : ts) out.push_back(p.position(x));
          return out;
        });
      }, py::arg("t"), "Position [m] (integral from 0) at t [s]: a float for a number, an array for an array.")
      .def_property_readonly("times", [](const VelocityProfile& p) { std::vector<double> t; for (auto& q : p.points()) t.push_back(q.time); return to_array(t); })
      .def_property_readonly("velocities", [](const VelocityProfile& p) { std::vector<double> v; for (auto& q : p.points()) v.push_back(q.velocity); return to_array(v); })
      .def_property_readonly("end_time", &VelocityProfile::end_time, "Time of the last corner [s].");
  m.def("shape", &shape, py::arg("command"), py::arg("shaper"), Release(),
        "The command convolved with the shaper (exact, continuous time).");
  m.def("shape_dual", &shape_dual, py::arg("command"), py::arg("accel"), py::arg("decel"), Release(),
        "Acceleration parts through `accel`, deceleration parts through `decel` (seed IV-A).");
}

void bind_filter(py::module_& m) {
  m.def("status_flags", [] {
    // The bits of OperatorFilter status values (status.hpp); inshape.Status is built from this.
    py::dict d;
    d["OK"] = status_int(Status::kOk);
    d["VELOCITY_LIMIT"] = status_int(Status::kVelocityLimit);
    d["ACCELERATION_LIMIT"] = status_int(Status::kAccelerationLimit);
    d["INVALID_COMMAND"] = status_int(Status::kInvalidCommand);
    d["RETUNE_PENDING"] = status_int(Status::kRetunePending);
    d["RETUNE_REJECTED"] = status_int(Status::kRetuneRejected);
    d["SIZE_MISMATCH"] = status_int(Status::kSizeMismatch);
    d["COMMAND_OUT_OF_RANGE"] = status_int(Status::kCommandOutOfRange);
    d["PREDICTION_ESTIMATE"] = status_int(Status::kPredictionEstimate);
    d["DIRECTION_HELD"] = status_int(Status::kDirectionHeld);
    return d;
  }, "The status bits of the operator filter, name -> int (use inshape.Status).");

  py::class_<FilterOutput>(m, "FilterOutput",
                           "One sample of OperatorFilter.update. Unpacks as the old tuple "
                           "(velocity, position, predicted_stop, status).")
      .def_readonly("velocity", &FilterOutput::velocity, "Shaped command [m/s] (after clamping, if enabled).")
      .def_readonly("ideal_velocity", &FilterOutput::ideal_velocity, "Shaped command before clamping.")
      .def_readonly("position", &FilterOutput::position, "Integral of velocity [m].")
      .def_readonly("predicted_stop", &FilterOutput::predicted_stop, "Where the output rests if the command is 0 from the next sample.")
      .def_property_readonly("status", [](const FilterOutput& o) { return status_int(o.status); }, "Status bits (int, see inshape.Status).")
      .def("__len__", [](const FilterOutput&) { return 4; })
      .def("__getitem__", [](const FilterOutput& o, int i) -> py::object {
        switch (i < 0 ? i + 4 : i) {
          case 0: return py::float_(o.velocity);
          case 1: return py::float_(o.position);
          case 2: return py::float_(o.predicted_stop);
          case 3: return py::int_(status_int(o.status));
          default: throw py::index_error("FilterOutput index out of range (0..3)");
        }
      })
      .def("__repr__", [](const FilterOutput& o) {
        return "FilterOutput(velocity=" + repr_double(o.velocity) + ", ideal_velocity=" + repr_double(o.ideal_velocity) +
               ", position=" + repr_double(o.position) + ", predicted_stop=" + repr_double(o.predicted_stop) +
               ", status=" + std::to_string(status_int(o.status)) + ")";
      });
  py::class_<FilterBlock>(m, "FilterBlock", "OperatorFilter.update_block's result: one array per FilterOutput field.")
      .def_readonly("velocity", &FilterBlock::velocity)
      .def_readonly("ideal_velocity", &FilterBlock::ideal_velocity)
      .def_readonly("position", &FilterBlock::position)
      .def_readonly("predicted_stop", &FilterBlock::predicted_stop)
      .def_readonly("status", &FilterBlock::status, "Status bits per sample (uint32 array, see inshape.Status).")
      .def("__len__", [](const FilterBlock& b) { return b.velocity.size(); });

  py::class_<PyOperatorFilter>(m, "OperatorFilter",
                             "The real-time operator filter: shapes a sampled velocity command, accelerations through "
                             "`accel`, decelerations through `decel` (seed IV-A), with limits and retuning.")
      .def(py::init([](double ts, const Mode& mode, const Shaper& accel, std::optional<Shaper> decel, bool estop,
                       double max_duration, double vmax, double amax, bool clamp, const std::string& policy,
                       double jitter_window, double dip_return_fraction, double max_command, bool guard,
                       double guard_reserve, bool predict) {
             // Every field of the library's schema (filter_config.hpp); the library checks them all and
             // a bad one is a ValueError naming its keyword (field_names.hpp).
             FilterConfig c;
             c.sample_period = ts, c.mode = mode, c.accel_shaper = accel, c.decel_shaper = decel, c.estop = estop;
             c.max_shaper_duration_s = max_duration;
             c.limits = {vmax, amax, clamp};
             c.policy = change_policy_from_name(policy);
             c.jitter_window_s = jitter_window;
             c.dip_return_fraction = dip_return_fraction;
             c.max_command = max_command;
             c.guard = guard;
             c.guard_reserve = guard_reserve;
             c.predict = predict;
             return std::make_unique<PyOperatorFilter>(c);
           }), py::arg("sample_period"), py::arg("mode"), py::arg("accel"), py::arg("decel") = std::nullopt,
           py::arg("estop") = false, py::arg("max_shaper_duration") = 0.0,
           py::arg("max_velocity") = std::numeric_limits<double>::infinity(),
           py::arg("max_acceleration") = std::numeric_limits<double>::infinity(), py::arg("clamp") = false,
           py::arg("policy") = "balanced", py::arg("jitter_window") = FilterConfig{}.jitter_window_s,
           py::arg("dip_return_fraction") = FilterConfig{}.dip_return_fraction,
           py::arg("max_command") = FilterConfig{}.max_command, py::arg("guard") = FilterConfig{}.guard,
           py::arg("guard_reserve") = FilterConfig{}.guard_reserve, py::arg("predict") = FilterConfig{}.predict,
           "OperatorFilter(sample_period [s], mode, accel, decel=None, ...). decel None: accel for both; "
           "max_shaper_duration 0: the shapers' own; policy 'balanced' (default) or 'paper' (the seed's rule); "
           "max_command: |command| above it is rejected (0: max_velocity if finite, else 1e12); guard, guard_reserve: the balanced policy's maneuver "
           "invariant; predict False: update() leaves predicted_stop NaN. A bad value raises ValueError naming "
           "the keyword.")
      .def("predicted_stop", [](PyOperatorFilter& f) {
        const auto lock = lock_releasing_gil(f.control);
        return f.filter.predicted_stop();
      }, "Where the output comes to rest if the command is 0 from the next sample (counts a pending retune).")
      .def_property_readonly("policy", [](const PyOperatorFilter& f) {  // fixed at construction: no lock
        return std::string(change_policy_name(f.filter.policy()));
      }, "'balanced' or 'paper'.")
      .def("update", [](PyOperatorFilter& f, double u) {
        FilterOutput o;
        const auto lock = lock_releasing_gil(f.control);
        f.filter.update(u, o);
        return o;
      }, py::arg("command"), "One sample: a FilterOutput (velocity, ideal_velocity, position, predicted_stop, status).")
      .def("update_block", [](PyOperatorFilter& f, const Array& u) {
        const std::vector<double> in = to_vector(u, "commands");
        const auto n = static_cast<py::ssize_t>(in.size());
        FilterBlock b{py::array_t<double>(n), py::array_t<double>(n), py::array_t<double>(n), py::array_t<double>(n),
                      py::array_t<std::uint32_t>(n)};
        double *v = b.velocity.mutable_data(), *vi = b.ideal_velocity.mutable_data(), *x = b.position.mutable_data(),
               *p = b.predicted_stop.mutable_data();
        std::uint32_t* st = b.status.mutable_data();
        {
          // The new arrays are not visible to other threads yet: filled without the GIL, in chunks
          // (the filter streams, so chunks equal one block) to keep the scratch small.
          // The lock is taken after the GIL is released and dropped before it is taken back.
          py::gil_scoped_release release;
          const std::lock_guard<std::mutex> lock(f.control);
          std::vector<FilterOutput> out(std::min<std::size_t>(in.size(), 4096));
          for (std::size_t k = 0; k < in.size(); k += out.size()) {
            const std::size_t m = std::min(out.size(), in.size() - k);
            f.filter.update(std::span<const double>(in.data() + k, m), std::span<FilterOutput>(out.data(), m));
            for (std::size_t i = 0; i < m; ++i)
              v[k + i] = out[i].velocity, vi[k + i] = out[i].ideal_velocity, x[k + i] = out[i].position,
                  p[k + i] = out[i].predicted_stop, st[k + i] = status_int(out[i].status);
          }
        }
        return b;
      }, py::arg("commands"),
         "A block of samples (the GIL released): a FilterBlock of arrays. Calls on one filter from several threads "
         "run one after another (a per-filter lock), never interleaved.")
      .def("retune", [](PyOperatorFilter& f, const Shaper& accel, std::optional<Shaper> decel, const Mode& mode) {
        const auto lock = lock_releasing_gil(f.planner);  // one retune at a time; concurrent with update
        return status_int(f.filter.retune(f.filter.prepare(accel, decel, mode)));
      }, py::arg("accel"), py::arg("decel"), py::arg("mode"),
         "Switch to new shapers (without a jump in the output); returns the status bits (RETUNE_PENDING/REJECTED). "
         "May run while another thread filters a block.")
      .def("reset", [](PyOperatorFilter& f) {
        const auto lock = lock_releasing_gil(f.control);
        f.filter.reset();
      }, "Back to rest at position 0.");
}

void bind_crane(py::module_& m) {
  const auto crane_field = [](double CraneParameters::*field) {
    // Setters validate the whole crane, so an attribute cannot make it invalid (e.g. cable length 0).
    return [field](CraneParameters& c, double value) {
      CraneParameters next = c;
      next.*field = value;
      pendulum_mode(next);  // validates every field (crane.cpp)
      c = next;
    };
  };
  py::class_<CraneParameters>(m, "CraneParameters",
                              "The crane of the seed's Section III (defaults: 5 m cable, 0.35 m/s); double-pendulum "
                              "fields for model='double'.")
      .def(py::init([](double l, double g, double z, double vmax, double m1, double m2, double rig) {
             const CraneParameters c{l, g, z, vmax, m1, m2, rig};
             pendulum_mode(c);  // validates every field (crane.cpp), e.g. cable length > 0
             return c;
           }), py::arg("cable_length") = 5.0, py::arg("gravity") = kStandardGravity, py::arg("damping") = 0.0,
           py::arg("max_velocity") = 0.35, py::arg("hook_mass") = 1.0, py::arg("payload_mass") = 1.0,
           py::arg("rigging_length") = 0.5, "Every field checked: raises ValueError naming the field and its range.")
      .def_property("cable_length", [](const CraneParameters& c) { return c.cable_length; },
                    crane_field(&CraneParameters::cable_length), "Cable length L [m] (to the hook for the double pendulum).")
      .def_property("gravity", [](const CraneParameters& c) { return c.gravity; }, crane_field(&CraneParameters::gravity), "[m/s^2]")
      .def_property("damping", [](const CraneParameters& c) { return c.damping; }, crane_field(&CraneParameters::damping),
                    "Damping ratio of the swing.")
      .def_property("max_velocity", [](const CraneParameters& c) { return c.max_velocity; },
                    crane_field(&CraneParameters::max_velocity), "Vmax [m/s].")
      .def_property("hook_mass", [](const CraneParameters& c) { return c.hook_mass; }, crane_field(&CraneParameters::hook_mass), "[kg]")
      .def_property("payload_mass", [](const CraneParameters& c) { return c.payload_mass; },
                    crane_field(&CraneParameters::payload_mass), "[kg]")
      .def_property("rigging_length", [](const CraneParameters& c) { return c.rigging_length; },
                    crane_field(&CraneParameters::rigging_length), "Hook to payload [m] (double pendulum).")
      .def("__repr__", [](const CraneParameters& c) {
        return "CraneParameters(cable_length=" + repr_double(c.cable_length) + ", gravity=" + repr_double(c.gravity) +
               ", damping=" + repr_double(c.damping) + ", max_velocity=" + repr_double(c.max_velocity) +
               ", hook_mass=" + repr_double(c.hook_mass) + ", payload_mass=" + repr_double(c.payload_mass) +
               ", rigging_length=" + repr_double(c.rigging_length) + ")";
      });
  m.def("pendulum_mode", &pendulum_mode, py::arg("crane"), "The swing mode f = sqrt(g/L)/(2 pi) with the crane's damping.");
  m.def("double_pendulum_modes", &double_pendulum_modes, py::arg("crane"),
        "The two modes (low, high) of the linearized double pendulum.");

  py::class_<Trajectory>(m, "Trajectory", "A simulated run: arrays t [s], v (commanded) [m/s], trolley_x, payload_x [m], angle [rad].")
      .def_readonly("t", &Trajectory::t)
      .def_readonly("v", &Trajectory::v)
      .def_readonly("trolley_x", &Trajectory::trolley_x)
      .def_readonly("payload_x", &Trajectory::payload_x)
      .def_readonly("angle", &Trajectory::angle, "Cable angle from vertical [rad] (the hook's cable for the double pendulum).")
      .def("__len__", [](const Trajectory& t) { return t.size; });
  py::class_<Metrics>(m, "Metrics", "The seed's figures of one stop (run_scenario).")
      .def_readonly("trolley_overtravel_final", &Metrics::trolley_overtravel_final, "Trolley at the end - trolley at stop-now [m].")
      .def_readonly("trolley_overtravel_max", &Metrics::trolley_overtravel_max, "Largest trolley excursion beyond stop-now [m].")
      .def_readonly("payload_overshoot_max", &Metrics::payload_overshoot_max, "Largest payload excursion beyond stop-now [m].")
      .def_readonly("payload_offset_final", &Metrics::payload_offset_final, "Payload at the end - trolley at stop-now [m].")
      .def_readonly("residual_amplitude", &Metrics::residual_amplitude, "Largest sway after the command ends [m].")
      .def_readonly("max_swing_angle", &Metrics::max_swing_angle, "[rad]")
      .def_readonly("command_end_time", &Metrics::command_end_time, "When the shaped command reaches zero for good [s].")
      .def_property_readonly("trajectory", [](const Metrics& x) -> std::optional<Trajectory> {
        if (x.trajectory.empty()) return std::nullopt;
        return Trajectory(x.trajectory);
      }, "The Trajectory when keep_trajectory, else None.");
  py::class_<SweepRow>(m, "SweepRow", "One (ramp time, shaper) case of sweep(): its Metrics, also as attributes.")
      .def_readonly("ramp_time", &SweepRow::ramp_time, "[s]")
      .def_readonly("shaper", &SweepRow::shaper, "The spec string of the case.")
      .def_readonly("metrics", &SweepRow::metrics)
      .def_property_readonly("trolley_overtravel_final", [](const SweepRow& r) { return r.metrics.trolley_overtravel_final; })
      .def_property_readonly("trolley_overtravel_max", [](const SweepRow& r) { return r.metrics.trolley_overtravel_max; })
      .def_property_readonly("payload_overshoot_max", [](const SweepRow& r) { return r.metrics.payload_overshoot_max; })
      .def_property_readonly("payload_offset_final", [](const SweepRow& r) { return r.metrics.payload_offset_final; })
      .def_property_readonly("residual_amplitude", [](const SweepRow& r) { return r.metrics.residual_amplitude; })
      .def_property_readonly("max_swing_angle", [](const SweepRow& r) { return r.metrics.max_swing_angle; })
      .def_property_readonly("command_end_time", [](const SweepRow& r) { return r.metrics.command_end_time; });

  m.def("simulate", [](const CraneParameters& c, const VelocityProfile& cmd, const std::string& model, double end_time,
                       double output_period) {
    SimulationOptions o;
    o.end_time = end_time, o.output_period = output_period;
    const CraneModel which = model_of(model);
    std::vector<Sample> s;
    {
      py::gil_scoped_release release;
      s = simulate(c, which, cmd, o);
    }
    return Trajectory(s);
  }, py::arg("crane"), py::arg("command"), py::arg("model") = "linear", py::arg("end_time") = 80.0,
     py::arg("output_period") = 0.001,
     "Simulate the crane under a velocity command: model 'linear', 'nonlinear' or 'double'; a Trajectory.");
  m.def("run_scenario", [](const CraneParameters& c, double ramp, std::optional<Shaper> accel, std::optional<Shaper> decel,
                           const std::string& model, double stop_time, double settle, double output_period, bool keep) {
    Scenario s;
    s.crane = c, s.ramp_time = ramp, s.accel = accel, s.decel = decel, s.model = model_of(model);
    s.stop_time = stop_time, s.settle_time = settle, s.output_period = output_period, s.keep_trajectory = keep;
    py::gil_scoped_release release;
    return run_scenario(s);
  }, py::arg("crane"), py::arg("ramp_time"), py::arg("accel") = std::nullopt, py::arg("decel") = std::nullopt,
     py::arg("model") = "linear", py::arg("stop_time") = 30.0, py::arg("settle_time") = 50.0,
     py::arg("output_period") = 0.001, py::arg("keep_trajectory") = false,
     "The seed's stop: ramp to Vmax over ramp_time, stop-now at stop_time, shaped by accel/decel (None: unshaped); "
     "its Metrics.");
  m.def("sweep", [](const CraneParameters& c, const std::vector<double>& ramps, const std::vector<std::string>& shapers,
                    const std::string& model, double stop_time, double settle) {
    Scenario base;
    base.crane = c, base.model = model_of(model), base.stop_time = stop_time, base.settle_time = settle;
    py::gil_scoped_release release;
    const Mode mode = base.model == CraneModel::kDoublePendulum ? double_pendulum_modes(c).first : pendulum_mode(c);
    std::vector<SweepCase> cases;
    for (const std::string& spec : shapers) cases.push_back(sweep_case(spec, mode));
    return sweep(base, ramps, cases);
  }, py::arg("crane"), py::arg("ramp_times"), py::arg("shapers"), py::arg("model") = "linear",
     py::arg("stop_time") = 30.0, py::arg("settle_time") = 50.0,
     "run_scenario for every ramp time x shaper spec (on all cores); list[SweepRow] ordered by ramp time then shaper.");
}

// Issue 23: the placement study, as `inshape study --json` prints it (the report reads it with json.loads).
void bind_study(py::module_& m) {
  m.def("study_json", [](int operators, const std::vector<std::string>& models, const std::vector<std::string>& shapers,
                         const std::vector<double>& cable_lengths, std::uint64_t seed, unsigned threads) {
    study::StudyConfig c;
    c.operators = operators, c.seed = seed, c.threads = threads, c.cable_lengths = cable_lengths;
    c.kinds.clear();
    for (const std::string& k : models) c.kinds.push_back(study::operator_kind_from_name(k));
    if (!shapers.empty()) {
      c.shapers.clear();
      for (const std::string& s : shapers) c.shapers.push_back(study::shaper_case_from_text(s));
    }
    py::gil_scoped_release release;
    const auto t0 = std::chrono::steady_clock::now();
    const study::StudyResult r = study::run_study(c);
    return study::study_json(r, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }, py::arg("operators") = 50, py::arg("models") = std::vector<std::string>{"release", "creep", "corrector", "crossover"},
     py::arg("shapers") = std::vector<std::string>{}, py::arg("cable_lengths") = std::vector<double>{5.0},
     py::arg("seed") = 1, py::arg("threads") = 0,
     "The virtual-operator placement study (issue 23) on all cores: the JSON text of `inshape study --json` "
     "(shapers: case labels or ACCEL[/DECEL][@paper]; empty: the default cases).");
}

}  // namespace

PYBIND11_MODULE(_inshape, m) {
  m.doc() = "inshape native module: input shapers with Zero Overtravel (Vaughan & Singhose)";
  py::register_exception<DesignError>(m, "DesignError", PyExc_RuntimeError);
  inshape::python::register_field_names();
  bind_mode_and_shaper(m);
  bind_analysis(m);
  bind_registry(m);
  bind_design(m);
  bind_command(m);
  bind_filter(m);
  bind_crane(m);
  bind_study(m);
}
