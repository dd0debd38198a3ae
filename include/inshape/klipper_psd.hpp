// inshape/klipper_psd.hpp - Klipper's processed PSD files and Klipper's PSD of raw accelerometer records (inshape::identify).
#pragma once

#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "inshape/recorded_trace.hpp"

namespace inshape {

// ---------------------------------------------------------------------------------------------
// Klipper's processed files: resonances_<axis>_*.csv (TEST_RESONANCES) and
// calibration_data_<axis>_*.csv (SHAPER_CALIBRATE, Klipper's scripts/calibrate_shaper.py --csv), written by
// Klipper's shaper_calibrate.py save_calibration_data: "freq,psd_x,psd_y,psd_z,psd_xyz" and, when
// shapers were fitted, their response columns "zv(61.6),mzv(55.2),..." (older versions put a
// "shapers:" marker column before them). The PSD is of the accelerometer's acceleration.
// ---------------------------------------------------------------------------------------------

struct KlipperPsd {
  std::string source;
  std::string format;                          // "resonances" (no shaper columns) or "calibration_data"
  std::vector<double> frequency_hz, psd_x, psd_y, psd_z, psd_xyz;
  std::vector<std::string> shaper_names;       // "zv", ...: the shaper columns, in order
  std::vector<double> shaper_frequencies_hz;   // the frequency each was fitted at
  std::vector<std::vector<double>> shaper_response;  // [shaper][bin]
  // Klipper's normalize_to_frequencies already applied (psd / (f + 0.1), 0 below 5 Hz): every PSD
  // value below 5 Hz is exactly 0 (SHAPER_CALIBRATE's files); TEST_RESONANCES' are raw.
  bool normalized = false;
};

// True for a header line "freq,psd_x,..." (case-insensitive, spaces allowed).
bool is_klipper_psd_header(std::string_view line);
// The first line that is not blank and not a '##' preamble line (the header), or "" if none.
std::string first_header_line(std::istream& in);
// Throws std::invalid_argument naming `source`, the format, the line and the problem (a field that
// is not a number, a wrong number of fields, a frequency that does not increase, a negative PSD,
// fewer than 8 rows).
KlipperPsd read_klipper_psd(std::istream& in, const std::string& source);
KlipperPsd read_klipper_psd_file(const std::string& path);

// Klipper's PSD of raw accelerometer records, as shaper_calibrate.py calc_freq_response computes it:
// rate N / T, window 2^ceil(log2(rate / 2)) samples (about 0.5 s), Kaiser (beta 6), 50 % overlap,
// each window's mean removed, one-sided density. Columns go to psd_x / psd_y / psd_z by their name's
// last letter (accel_x ...), psd_xyz is their sum; several records are averaged (Klipper's join,
// interpolated to the first record's bins). Bins below 200 Hz (Klipper's MAX_FREQ) are kept.
KlipperPsd klipper_psd(const std::vector<Trace>& traces);

}  // namespace inshape
