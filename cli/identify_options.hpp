// Options shared by `identify` and `recommend --input`: the files, axis, method and band.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "inshape/identify.hpp"
#include "plot.hpp"

namespace inshape::cli {

struct IdentifyArgs {
  std::vector<std::string> inputs;
  std::string signal = "auto", axis = "all", method = "auto", band;
  int modes = 1;
  std::optional<double> start_time, input_exponent;
  std::size_t segment = 0;
  bool skip_bad_rows = false;

  void add_to(CLI::App& app, bool inputs_required);
  // Reads every file, keeps the columns of --axis, runs the identification.
  Identification run() const;
  std::vector<Trace> read() const;                       // the files, columns of --axis kept
  Identification run(const std::vector<Trace>& traces) const;
  IdentifyOptions options() const;                       // --method, --band, ... checked
  // Klipper's processed PSD files among --input (recognized by the header, not the name): all or none.
  std::vector<KlipperPsd> read_psd_files() const;
  // --signal auto: acceleration for Klipper accelerometer files, else angle.
  std::string signal_for(const Identification& id) const;
};

// Does column `name` belong to axis `axis` ("x" matches "x", "accel_x", "ax"...)?
bool on_axis(const std::string& name, const std::string& axis);
// The text of --input '-' (standard input, read once and kept: it is looked at before it is read).
const std::string& stdin_text();

nlohmann::json identification_json(const Identification& id);
std::string identification_text(const Identification& id);
// The signal and its fit (free decay) or the PSD with the peaks marked (spectrum), per axis.
std::vector<PlotPanel> identification_panels(const Identification& id, const std::string& signal);

// `recommend` for a printer: shapers scored over the measured PSD as Klipper does (recommend_printer.cpp).
struct PrinterRecommendArgs {
  double max_smoothing = 0.0, scv = 5.0;
  std::vector<std::string> candidates;  // empty: Klipper's six
  std::string axis_name;                // "x" / "y" for the [input_shaper] lines ("" : unknown)
  std::string plot;
  bool json = false;
};
std::string printer_recommendation(const KlipperPsd& psd, const std::string& what, const std::optional<Identification>& id,
                                   const PrinterRecommendArgs& args, nlohmann::json* json);
// "x" or "y" from a Klipper file name (resonances_x_..., calibration_data_y_..., raw_data_x_...), else "".
std::string klipper_axis_from_name(const std::string& path);

}  // namespace inshape::cli
