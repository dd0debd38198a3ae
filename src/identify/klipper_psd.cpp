// Klipper's processed PSD files (resonances_*.csv, calibration_data_*.csv) and Klipper's PSD of raw
// accelerometer records (its shaper_calibrate.py, reimplemented; see recommend.hpp).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <complex>
#include <fstream>
#include <istream>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "detail.hpp"
#include "core/detail/from_chars.hpp"
#include "inshape/error.hpp"
#include "inshape/identify.hpp"
#include "inshape/recommend.hpp"
#include "inshape/trace_csv.hpp"

namespace inshape {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr const char* kPsdFormat =
    "Klipper's processed PSD file (freq,psd_x,psd_y,psd_z,psd_xyz[,shaper columns]: resonances_*.csv from TEST_RESONANCES, "
    "calibration_data_*.csv from SHAPER_CALIBRATE)";

std::string_view trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool number(std::string_view f, double& v) {
  if (f.empty()) return false;
  const char* first = f.data() + (f[0] == '+' ? 1 : 0);
  const auto [end, ec] = detail::from_chars_double(first, f.data() + f.size(), v);
  return ec == std::errc() && end == f.data() + f.size() && std::isfinite(v);
}

// Bounded line read (no getline on a file without line ends), '\r' dropped.
bool read_line(std::istream& in, std::string& line) {
  line.clear();
  std::streambuf* sb = in.rdbuf();
  if (!in.good() || sb == nullptr) return false;
  for (;;) {
    const int c = sb->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in.setstate(std::ios::eofbit);
      break;
    }
    if (c == '\n') break;
    if (line.size() == TraceCsvReader::kMaxLine) throw InvalidArgument("line", "", "lines of at most 65536 bytes", "a line is longer than the reader's bound (not a CSV file?)");
    line.push_back(static_cast<char>(c));
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

}  // namespace

bool is_klipper_psd_header(std::string_view line) {
  const std::vector<std::string_view> f = split(trim(line));
  return f.size() >= 2 && lower(f[0]) == "freq" && lower(f[1]).rfind("psd_", 0) == 0;
}

std::string first_header_line(std::istream& in) {
  std::string line;
  bool first = true;
  while (read_line(in, line)) {
    if (first && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    first = false;
    const std::string_view t = trim(line);
    if (t.empty() || t.rfind("##", 0) == 0) continue;
    return std::string(t);
  }
  return {};
}

KlipperPsd read_klipper_psd(std::istream& in, const std::string& source) {
  KlipperPsd out;
  out.source = source;
  std::string line;
  std::size_t line_no = 0, width = 0, marker = std::string::npos;
  bool header = false;
  std::vector<std::size_t> psd_col(4, std::string::npos);  // x, y, z, xyz
  std::vector<std::size_t> shaper_col;
  while (read_line(in, line)) {
    ++line_no;
    if (line_no == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    const std::string_view t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string_view> f = split(t);
    if (!header) {
      if (!is_klipper_psd_header(t))
        throw InvalidArgument(std::string(source), "", "Klipper's PSD CSV (freq,psd_x,psd_y,psd_z,psd_xyz)", fmt::format("line {}: not {}: the header is '{}'", line_no, kPsdFormat,
                                                escape_for_message(std::string(t.substr(0, 80)))));
      width = f.size();
      for (std::size_t c = 1; c < f.size(); ++c) {
        const std::string name = lower(f[c]);
        if (name == "psd_x") psd_col[0] = c;
        else if (name == "psd_y") psd_col[1] = c;
        else if (name == "psd_z") psd_col[2] = c;
        else if (name == "psd_xyz") psd_col[3] = c;
        else if (name == "shapers:") marker = c;
        else {
          // "mzv(55.2)": a fitted shaper's response column.
          const std::size_t open = f[c].find('('), close = f[c].rfind(')');
          double freq = NAN;
          if (open == std::string_view::npos || close != f[c].size() - 1 || !number(f[c].substr(open + 1, close - open - 1), freq))
            throw InvalidArgument(std::string(source), "", "Klipper's PSD CSV (freq,psd_x,psd_y,psd_z,psd_xyz)", fmt::format("line {}: {}: column {} '{}' is neither psd_x/psd_y/psd_z/psd_xyz, "
                                                    "'shapers:' nor a shaper column NAME(FREQ)", line_no, kPsdFormat, c + 1, escape_for_message(std::string(f[c]))));
          out.shaper_names.emplace_back(f[c].substr(0, open));
          out.shaper_frequencies_hz.push_back(freq);
          shaper_col.push_back(c);
        }
      }
      if (psd_col[3] == std::string::npos && (psd_col[0] == std::string::npos || psd_col[1] == std::string::npos ||
                                              psd_col[2] == std::string::npos))
        throw InvalidArgument(std::string(source), "", "Klipper's PSD CSV (freq,psd_x,psd_y,psd_z,psd_xyz)", fmt::format("line {}: {}: the header has neither psd_xyz nor all of psd_x, psd_y, psd_z", line_no, kPsdFormat));
      out.shaper_response.assign(shaper_col.size(), {});
      header = true;
      continue;
    }
    // Older Klipper wrote the "shapers:" marker in the header only: rows then have one field fewer.
    std::size_t skip = std::string::npos;
    if (marker != std::string::npos && f.size() == width - 1) skip = marker;
    else if (f.size() != width)
      throw InvalidArgument(std::string(source), "", "Klipper's PSD CSV (freq,psd_x,psd_y,psd_z,psd_xyz)", fmt::format("line {}: {}: the row has {} fields, the header {}{}", line_no,
                                              kPsdFormat, f.size(), width,
                                              marker != std::string::npos ? fmt::format(" (or {} without the 'shapers:' field)", width - 1) : ""));
    const auto field = [&](std::size_t c) {
      const std::size_t at = skip != std::string::npos && c > skip ? c - 1 : c;
      double v = NAN;
      if (!number(f[at], v))
        throw InvalidArgument(std::string(source), "", "Klipper's PSD CSV (freq,psd_x,psd_y,psd_z,psd_xyz)", fmt::format("line {}: {}: column {} is not a finite number ('{}')", line_no,
                                                kPsdFormat, c + 1, escape_for_message(std::string(f[at]))));
      return v;
    };
    const double freq = field(0);
    if (!out.frequency_hz.empty() && !(freq > out.frequency_hz.back()))
      throw InvalidArgument(std::string(source), "", "Klipper's PSD CSV (freq,psd_x,psd_y,psd_z,psd_xyz)", fmt::format("line {}: {}: frequency {} does not increase (previous {})", line_no,
                                              kPsdFormat, freq, out.frequency_hz.back()));
    if (freq < 0) throw InvalidArgument(std::string(source), "", "Klipper's PSD CSV (freq,psd_x,psd_y,psd_z,psd_xyz)", fmt::format("line {}: {}: frequency {} < 0", line_no, kPsdFormat, freq));
    double v[4] = {0, 0, 0, 0};
    for (int k = 0; k < 4; ++k) {
      if (psd_col[static_cast<std::size_t>(k)] == std::string::npos) continue;
      v[k] = field(psd_col[static_cast<std::size_t>(k)]);
      if (v[k] < 0)
        throw InvalidArgument(std::string(source), "", "Klipper's PSD CSV (freq,psd_x,psd_y,psd_z,psd_xyz)", fmt::format("line {}: {}: a PSD value {} < 0 (a PSD is a power)", line_no, kPsdFormat, v[k]));
    }
    if (psd_col[3] == std::string::npos) v[3] = v[0] + v[1] + v[2];
    out.frequency_hz.push_back(freq);
    out.psd_x.push_back(v[0]);
    out.psd_y.push_back(v[1]);
    out.psd_z.push_back(v[2]);
    out.psd_xyz.push_back(v[3]);
    for (std::size_t s = 0; s < shaper_col.size(); ++s) out.shaper_response[s].push_back(field(shaper_col[s]));
  }
  if (!header) throw InvalidArgument(std::string(source), "", "Klipper's PSD CSV (freq,psd_x,psd_y,psd_z,psd_xyz)", fmt::format("no header line: not {}", kPsdFormat));
  if (out.frequency_hz.size() < 8)
    throw InvalidArgument(std::string(source), "", "Klipper's PSD CSV (freq,psd_x,psd_y,psd_z,psd_xyz)", fmt::format("{}: {} rows, at least 8 are needed", kPsdFormat, out.frequency_hz.size()));
  out.format = shaper_col.empty() ? "resonances" : "calibration_data";
  bool any_low = false, all_zero = true;
  for (std::size_t i = 0; i < out.frequency_hz.size() && out.frequency_hz[i] < 5.0; ++i) {
    any_low = true;
    all_zero = all_zero && out.psd_xyz[i] == 0.0 && out.psd_x[i] == 0.0 && out.psd_y[i] == 0.0 && out.psd_z[i] == 0.0;
  }
  out.normalized = any_low && all_zero;
  return out;
}

KlipperPsd read_klipper_psd_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidArgument(path, "", "a readable file", fmt::format("cannot read '{}'", path));
  return read_klipper_psd(in, path);
}

KlipperPsd klipper_psd(const std::vector<Trace>& traces) {
  if (traces.empty()) throw InvalidArgument("traces", "none", "at least one record", "klipper_psd: no records");
  KlipperPsd out;
  out.source = traces.front().source;
  out.format = "raw";
  int sets = 0;
  for (const Trace& tr : traces) {
    const double n = static_cast<double>(tr.time.size());
    const double fs = n / (tr.time.back() - tr.time.front());  // Klipper: SAMPLING_FREQ = N / T
    // M = 1 << int(fs * WINDOW_T_SEC - 1).bit_length()
    const auto m0 = static_cast<long>(fs * 0.5 - 1);
    std::size_t m = 1;
    while (m0 > 0 && static_cast<long>(m) <= m0) m <<= 1;
    if (tr.time.size() <= m)
      throw InvalidArgument(std::string(tr.source), "", "Klipper's PSD CSV (freq,psd_x,psd_y,psd_z,psd_xyz)", fmt::format("{} samples at {:.6g} Hz: Klipper's PSD needs more than one {}-sample window",
                                              tr.time.size(), fs, m));
    std::vector<double> w(m);
    const double beta = 6.0, i0b = std::cyl_bessel_i(0.0, beta);
    for (std::size_t i = 0; i < m; ++i) {  // numpy.kaiser(M, 6)
      const double r = 2.0 * static_cast<double>(i) / static_cast<double>(m - 1) - 1.0;
      w[i] = std::cyl_bessel_i(0.0, beta * std::sqrt(std::max(0.0, 1.0 - r * r))) / i0b;
    }
    double w2 = 0;
    for (double x : w) w2 += x * x;
    const std::size_t bins = m / 2 + 1, step = m - m / 2;
    std::vector<double> freq(bins);
    for (std::size_t k = 0; k < bins; ++k) freq[k] = static_cast<double>(k) * fs / static_cast<double>(m);
    std::vector<double> px(bins, 0), py(bins, 0), pz(bins, 0), buf(m), p;
    identify_detail::PowerSpectrum fft(m);
    for (std::size_t c = 0; c < tr.columns.size(); ++c) {
      const std::string& name = tr.names[c];
      std::vector<double>* dst = name.back() == 'x' ? &px : name.back() == 'y' ? &py : name.back() == 'z' ? &pz : &px;
      const std::vector<double>& x = tr.columns[c];
      const std::size_t windows = (x.size() - m / 2) / step;
      std::vector<double> acc(bins, 0);
      for (std::size_t j = 0; j < windows; ++j) {
        double mean = 0;
        for (std::size_t i = 0; i < m; ++i) mean += x[j * step + i];
        mean /= static_cast<double>(m);
        for (std::size_t i = 0; i < m; ++i) buf[i] = (x[j * step + i] - mean) * w[i];
        fft(buf, p);
        for (std::size_t k = 0; k < bins; ++k) acc[k] += p[k] * (k == 0 || k == bins - 1 ? 1.0 : 2.0) / (w2 * fs);
      }
      for (std::size_t k = 0; k < bins; ++k) (*dst)[k] += acc[k] / static_cast<double>(windows);
    }
    // Bins below MAX_FREQ (200 Hz), as save_calibration_data writes them.
    std::size_t keep = 0;
    while (keep < bins && freq[keep] < 200.0) ++keep;
    freq.resize(keep), px.resize(keep), py.resize(keep), pz.resize(keep);
    if (sets == 0) {
      out.frequency_hz = freq, out.psd_x = px, out.psd_y = py, out.psd_z = pz;
    } else {
      // Klipper's CalibrationData.join: the other record interpolated to the first one's bins.
      const auto interp = [&](double f, const std::vector<double>& v) {
        if (f <= freq.front()) return v.front();
        if (f >= freq.back()) return v.back();
        const auto it = std::upper_bound(freq.begin(), freq.end(), f);
        const std::size_t k = static_cast<std::size_t>(it - freq.begin());
        const double u = (f - freq[k - 1]) / (freq[k] - freq[k - 1]);
        return v[k - 1] + u * (v[k] - v[k - 1]);
      };
      for (std::size_t k = 0; k < out.frequency_hz.size(); ++k) {
        const double f = out.frequency_hz[k];
        out.psd_x[k] = (out.psd_x[k] * sets + interp(f, px)) / (sets + 1);
        out.psd_y[k] = (out.psd_y[k] * sets + interp(f, py)) / (sets + 1);
        out.psd_z[k] = (out.psd_z[k] * sets + interp(f, pz)) / (sets + 1);
      }
    }
    ++sets;
  }
  out.psd_xyz.resize(out.frequency_hz.size());
  for (std::size_t k = 0; k < out.psd_xyz.size(); ++k) out.psd_xyz[k] = out.psd_x[k] + out.psd_y[k] + out.psd_z[k];
  return out;
}

}  // namespace inshape
