// _identify: the identification and recommendation of issue 13 for Python (numpy in, dicts out in
// the CLI's JSON schema). A module of its own so FFTW stays out of _inshape; inshape/identify.py
// wraps it.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>

#include "arrays.hpp"
#include "field_names.hpp"
#include "inshape/error.hpp"
#include "inshape/identify.hpp"
#include "inshape/recommend.hpp"

namespace py = pybind11;
using namespace inshape;
using inshape::python::Array;
using inshape::python::to_array;
using inshape::python::to_vector;

namespace {

py::dict to_dict(const Identification& id) {
  py::list modes;
  for (const IdentifiedMode& m : id.modes) {
    py::dict d;
    d["frequency_hz"] = m.frequency_hz;
    d["damping"] = m.damping;
    d["frequency_hz_ci"] = py::make_tuple(m.frequency_ci_lo, m.frequency_ci_hi);
    d["damping_ci"] = py::make_tuple(m.damping_ci_lo, m.damping_ci_hi);
    d["amplitude"] = m.amplitude;
    d["axis"] = m.axis;
    modes.append(d);
  }
  py::list curves;
  for (const Identification::Curve& c : id.curves) {
    py::dict d;
    d["axis"] = c.axis;
    d["x"] = to_array(c.x);
    d["data"] = to_array(c.data);
    d["model"] = to_array(c.model);
    curves.append(d);
  }
  py::dict out;
  out["modes"] = modes;
  out["method"] = id.method;
  out["samples"] = id.samples;
  out["rows"] = id.rows;
  out["sample_rate_hz"] = id.sample_rate_hz;
  out["warnings"] = inshape::python::python_texts(id.warnings);
  out["details"] = inshape::python::python_text(id.details);
  out["curves"] = curves;
  return out;
}

Identification from_dict(const py::dict& d) {
  Identification id;
  id.method = d["method"].cast<std::string>();
  for (const py::handle h : d["modes"]) {
    const py::dict m = h.cast<py::dict>();
    IdentifiedMode im{};
    im.frequency_hz = m["frequency_hz"].cast<double>();
    im.damping = m["damping"].cast<double>();
    const auto fci = m["frequency_hz_ci"].cast<std::pair<double, double>>();
    const auto zci = m["damping_ci"].cast<std::pair<double, double>>();
    im.frequency_ci_lo = fci.first, im.frequency_ci_hi = fci.second;
    im.damping_ci_lo = zci.first, im.damping_ci_hi = zci.second;
    im.amplitude = m.contains("amplitude") ? m["amplitude"].cast<double>() : 0.0;
    im.axis = m.contains("axis") ? m["axis"].cast<std::string>() : "x";
    id.modes.push_back(im);
  }
  return id;
}

}  // namespace

PYBIND11_MODULE(_identify, m) {
  inshape::python::register_field_names();
  m.doc() = "inshape identification (free decay, Welch spectrum) and shaper recommendation";
  m.def(
      "identify",
      [](Array t, Array x,
         const std::string& method, int modes, double band_lo, double band_hi, double start, std::size_t segment,
         double input_exponent, const std::string& axis) {
        const std::vector<double> tv = to_vector(t, "t"), xv = to_vector(x, "x");
        if (tv.size() != xv.size()) throw std::invalid_argument("identify: t and x must have the same length");
        for (std::size_t i = 0; i < tv.size(); ++i) {
          if (!std::isfinite(tv[i]) || !std::isfinite(xv[i]))
            throw std::invalid_argument("identify: sample " + std::to_string(i) + " is not finite");
          if (i > 0 && !(tv[i] > tv[i - 1])) throw std::invalid_argument("identify: t[" + std::to_string(i) + "] does not increase");
        }
        if (tv.size() < 16) throw std::invalid_argument("identify: at least 16 samples are needed");
        IdentifyOptions o;
        o.method = parse_identify_method(method);
        o.modes = modes;
        o.band_lo_hz = band_lo;
        o.band_hi_hz = band_hi;
        o.start_time = start;
        o.segment = segment;
        o.input_exponent = input_exponent;
        Identification id;
        {
          py::gil_scoped_release release;
          id = identify({Trace{"array", tv, {axis}, {xv}, 0, false}}, o);
        }
        return to_dict(id);
      },
      py::arg("t"), py::arg("x"), py::arg("method") = "auto", py::arg("modes") = 1, py::arg("band_lo") = 0.0,
      py::arg("band_hi") = 0.0, py::arg("start") = std::nan(""), py::arg("segment") = 0, py::arg("input_exponent") = std::nan(""),
      py::arg("axis") = "x");
  m.def(
      "read_csv",
      [](const std::string& path, bool skip_bad_rows) {
        TraceReadOptions ro;
        ro.skip_bad_rows = skip_bad_rows;
        Trace tr;
        try {
          tr = read_trace_file(path, ro);
        } catch (const BadTraceRowError& e) {
          throw std::invalid_argument(std::string(e.what()) + " (skip_bad_rows=True drops such rows)");
        }
        // The time is the dict's "t": a signal column of that name would replace it.
        for (std::size_t c = 0; c < tr.names.size(); ++c)
          if (tr.names[c] == "t")
            throw std::invalid_argument(path + ": signal column " + std::to_string(c + 2) +
                                        " is named 't', the key read_csv gives the time column; rename it");
        py::dict d;
        d["t"] = to_array(tr.time);
        for (std::size_t c = 0; c < tr.names.size(); ++c)
          d[py::str(tr.names[c])] = to_array(tr.columns[c]);
        return d;
      },
      py::arg("path"), py::arg("skip_bad_rows") = false);
  m.def(
      "recommend",
      [](double frequency, double band_lo, double band_hi, double damping, double damping_lo, double damping_hi, double vtol,
         double max_overtravel, std::vector<std::string> candidates) {
        RecommendOptions o;
        o.frequency_hz = frequency;
        o.band_lo_hz = band_lo;
        o.band_hi_hz = band_hi;
        o.damping = damping;
        o.damping_lo = damping_lo;
        o.damping_hi = damping_hi;
        o.vtol = vtol;
        o.max_overtravel = max_overtravel;
        if (!candidates.empty()) o.candidates = std::move(candidates);
        Recommendation r;
        {
          py::gil_scoped_release release;
          r = recommend(o);
        }
        py::list cands;
        for (const CandidateResult& c : r.candidates) {
          py::dict d;
          d["candidate"] = c.candidate;
          d["spec"] = c.spec;
          d["ok"] = c.meets_vtol && c.meets_overtravel;
          if (c.shaper) {
            d["duration_s"] = c.duration_s;
            d["worst_vibration"] = c.worst_vibration;
            d["worst_at_hz"] = c.worst_at_hz;
            d["normalized_overtravel"] = c.normalized_overtravel;
            d["design_frequency_hz"] = c.design_frequency_hz;
            d["amplitudes"] = c.shaper->amplitudes();
            d["times"] = c.shaper->times();
          } else {
            d["error"] = c.error;
          }
          cands.append(d);
        }
        py::dict out;
        out["recommended"] = r.best >= 0 ? py::object(py::str(r.candidates[static_cast<std::size_t>(r.best)].spec)) : py::none();
        out["line"] = r.line;
        out["band_hz"] = py::make_tuple(band_lo, band_hi);
        out["damping_range"] = py::make_tuple(damping_lo, damping_hi);
        out["vtol"] = vtol;
        out["candidates"] = cands;
        return out;
      },
      py::arg("frequency"), py::arg("band_lo"), py::arg("band_hi"), py::arg("damping") = 0.0, py::arg("damping_lo") = 0.0,
      py::arg("damping_hi") = 0.0, py::arg("vtol") = 0.05, py::arg("max_overtravel") = std::nan(""),
      py::arg("candidates") = std::vector<std::string>{});
  m.def(
      "read_klipper_psd",
      [](const std::string& path) {
        const KlipperPsd k = read_klipper_psd_file(path);
        py::dict d;
        d["source"] = k.source;
        d["format"] = k.format;
        d["normalized"] = k.normalized;
        d["freq"] = to_array(k.frequency_hz);
        d["psd_x"] = to_array(k.psd_x);
        d["psd_y"] = to_array(k.psd_y);
        d["psd_z"] = to_array(k.psd_z);
        d["psd_xyz"] = to_array(k.psd_xyz);
        py::list shapers;
        for (std::size_t i = 0; i < k.shaper_names.size(); ++i)
          shapers.append(py::make_tuple(k.shaper_names[i], k.shaper_frequencies_hz[i], to_array(k.shaper_response[i])));
        d["shapers"] = shapers;
        return d;
      },
      py::arg("path"));
  m.def(
      "recommend_psd",
      [](Array freq, Array psd, bool normalized, std::vector<std::string> shapers, std::vector<double> design_dampings,
         double max_smoothing, double scv) {
        const std::vector<double> f = to_vector(freq, "freq"), p = to_vector(psd, "psd");
        if (f.size() != p.size()) throw std::invalid_argument("recommend_psd: freq and psd must have the same length");
        for (std::size_t i = 0; i < f.size(); ++i) {
          if (!std::isfinite(f[i]) || !std::isfinite(p[i]) || p[i] < 0)
            throw std::invalid_argument("recommend_psd: bin " + std::to_string(i) + " is not a finite frequency and PSD >= 0");
          if (i > 0 && !(f[i] > f[i - 1])) throw std::invalid_argument("recommend_psd: freq[" + std::to_string(i) + "] does not increase");
        }
        PsdRecommendOptions o;
        if (!shapers.empty()) o.shapers = std::move(shapers);
        if (!design_dampings.empty()) o.design_dampings = std::move(design_dampings);
        o.max_smoothing = max_smoothing;
        o.scv = scv;
        PsdRecommendation r;
        {
          py::gil_scoped_release release;
          r = recommend_psd(klipper_scored_psd(f, p, normalized), o);
        }
        const auto cand = [](const PsdCandidate& c) {
          py::dict d;
          d["shaper"] = c.shaper;
          d["frequency_hz"] = c.frequency_hz;
          d["damping_ratio"] = c.damping_ratio;
          d["vibration"] = c.vibration;
          d["smoothing"] = c.smoothing;
          d["max_accel"] = c.max_accel;
          return d;
        };
        py::dict out;
        out["recommended"] = cand(r.chosen);
        out["klipper_pick"] = cand(r.klipper_pick);
        out["dominates_klipper"] = r.dominates_klipper;
        py::list per, front;
        for (const PsdCandidate& c : r.best_per_shaper) per.append(cand(c));
        for (const PsdCandidate& c : r.front) front.append(cand(c));
        out["shapers"] = per;
        out["pareto_front"] = front;
        out["freq"] = to_array(r.psd.frequency_hz);
        out["psd"] = to_array(r.psd.psd);
        out["response"] = to_array(r.response(r.chosen));
        out["warnings"] = inshape::python::python_texts(r.warnings);
        return out;
      },
      py::arg("freq"), py::arg("psd"), py::arg("normalized") = false, py::arg("shapers") = std::vector<std::string>{},
      py::arg("design_dampings") = std::vector<double>{}, py::arg("max_smoothing") = 0.0, py::arg("scv") = 5.0);
  m.def(
      "band_from_identification",
      [](const py::dict& id, double uncertainty) {
        const RecommendOptions o = recommend_options_from(from_dict(id), uncertainty);
        py::dict d;
        d["frequency"] = o.frequency_hz;
        d["band_lo"] = o.band_lo_hz;
        d["band_hi"] = o.band_hi_hz;
        d["damping"] = o.damping;
        d["damping_lo"] = o.damping_lo;
        d["damping_hi"] = o.damping_hi;
        return d;
      },
      py::arg("identification"), py::arg("uncertainty") = 0.0);
}
