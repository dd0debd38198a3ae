#include "plot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <cairo.h>
#include <fontconfig/fontconfig.h>
#include <fmt/format.h>

#include "output.hpp"

namespace inshape::cli {

namespace {

constexpr int kWidth = 900, kPanelHeight = 360;
constexpr double kLeft = 80, kRight = 20, kTop = 34, kBottom = 48;

// "Nice" tick step (1, 2, 5 x 10^k) for about `count` ticks over span.
double nice_step(double span, int count) {
  const double raw = span / count, mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag;
}

void text(cairo_t* cr, double x, double y, const std::string& s, double align_x, double size = 12) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - align_x * e.width - e.x_bearing, y);
  cairo_show_text(cr, s.c_str());
}

void draw_panel(cairo_t* cr, const PlotPanel& p, double y0) {
  const double w = kWidth - kLeft - kRight, h = kPanelHeight - kTop - kBottom;
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  for (const PlotSeries& s : p.series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i]) || (p.log_y && s.y[i] <= 0)) continue;
      const double y = p.log_y ? std::log10(s.y[i]) : s.y[i];
      xmin = std::min(xmin, s.x[i]), xmax = std::max(xmax, s.x[i]);
      ymin = std::min(ymin, y), ymax = std::max(ymax, y);
    }
  if (p.hline >= 0 && !p.log_y) ymin = std::min(ymin, p.hline), ymax = std::max(ymax, p.hline);
  if (!(xmax > xmin)) xmax = xmin + 1;
  if (!(ymax > ymin)) ymax = ymin + 1;
  if (p.y_max > 0 && !p.log_y) ymax = std::min(ymax, p.y_max), ymin = std::min(ymin, 0.0);
  const double pad = 0.05 * (ymax - ymin);
  ymin -= pad, ymax += pad;
  const auto X = [&](double x) { return kLeft + (x - xmin) / (xmax - xmin) * w; };
  const auto Y = [&](double y) { return y0 + kTop + (1 - (y - ymin) / (ymax - ymin)) * h; };
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_source_rgb(cr, 0, 0, 0);
  text(cr, kWidth / 2.0, y0 + 22, p.title, 0.5, 14);
  if (p.band_hi > p.band_lo) {
    cairo_set_source_rgba(cr, 0.2, 0.6, 0.2, 0.15);
    const double a = X(std::max(p.band_lo, xmin)), b = X(std::min(p.band_hi, xmax));
    cairo_rectangle(cr, a, y0 + kTop, b - a, h);
    cairo_fill(cr);
  }
  // Ticks and grid.
  cairo_set_line_width(cr, 1);
  const double xs = nice_step(xmax - xmin, 8), ys = nice_step(ymax - ymin, 6);
  for (double v = std::ceil(xmin / xs) * xs; v <= xmax + 1e-9 * xs; v += xs) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, X(v), y0 + kTop);
    cairo_line_to(cr, X(v), y0 + kTop + h);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, X(v), y0 + kTop + h + 16, fmt::format("{:g}", std::abs(v) < 1e-12 * xs ? 0.0 : v), 0.5, 11);
  }
  for (double v = std::ceil(ymin / ys) * ys; v <= ymax + 1e-9 * ys; v += ys) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, kLeft, Y(v));
    cairo_line_to(cr, kLeft + w, Y(v));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    const double shown = std::abs(v) < 1e-12 * ys ? 0.0 : v;
    text(cr, kLeft - 6, Y(v) + 4, p.log_y ? fmt::format("1e{:g}", shown) : fmt::format("{:g}", shown), 1.0, 11);
  }
  text(cr, kLeft + w / 2, y0 + kTop + h + 36, p.x_label, 0.5);
  cairo_save(cr);
  cairo_translate(cr, 16, y0 + kTop + h / 2);
  cairo_rotate(cr, -std::numbers::pi / 2);
  text(cr, 0, 0, p.y_label, 0.5);
  cairo_restore(cr);
  cairo_rectangle(cr, kLeft, y0 + kTop, w, h);
  cairo_stroke(cr);
  // Data, clipped to the frame.
  cairo_save(cr);
  cairo_rectangle(cr, kLeft, y0 + kTop, w, h);
  cairo_clip(cr);
  const double dashes[] = {6, 4};
  if (p.hline >= 0 && !p.log_y) {
    cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
    cairo_set_dash(cr, dashes, 2, 0);
    cairo_move_to(cr, kLeft, Y(p.hline));
    cairo_line_to(cr, kLeft + w, Y(p.hline));
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
  for (const PlotSeries& s : p.series) {
    cairo_set_source_rgb(cr, s.r, s.g, s.b);
    cairo_set_line_width(cr, s.width);
    bool pen = false;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i]) || (p.log_y && s.y[i] <= 0)) {
        pen = false;
        continue;
      }
      const double px = X(s.x[i]), py = Y(p.log_y ? std::log10(s.y[i]) : s.y[i]);
      if (pen) cairo_line_to(cr, px, py);
      else cairo_move_to(cr, px, py);
      pen = true;
    }
    cairo_stroke(cr);
  }
  cairo_set_source_rgb(cr, 0.8, 0.1, 0.1);
  cairo_set_line_width(cr, 1);
  cairo_set_dash(cr, dashes, 2, 0);
  for (double m : p.markers) {
    cairo_move_to(cr, X(m), y0 + kTop);
    cairo_line_to(cr, X(m), y0 + kTop + h);
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_restore(cr);
  // Legend.
  double ly = y0 + kTop + 16;
  for (const PlotSeries& s : p.series) {
    if (s.label.empty()) continue;
    cairo_set_source_rgb(cr, s.r, s.g, s.b);
    cairo_set_line_width(cr, 2.5);
    cairo_move_to(cr, kLeft + w - 290, ly - 4);
    cairo_line_to(cr, kLeft + w - 266, ly - 4);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, kLeft + w - 260, ly, s.label, 0.0, 11);
    ly += 16;
  }
}

}  // namespace

void write_png(const std::string& path, const std::vector<PlotPanel>& panels) {
  const int height = kPanelHeight * static_cast<int>(std::max<std::size_t>(panels.size(), 1));
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, kWidth, height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  for (std::size_t i = 0; i < panels.size(); ++i) draw_panel(cr, panels[i], static_cast<double>(i) * kPanelHeight);
  cairo_destroy(cr);
  // Encoded in memory and written through the one output helper (output.hpp), as every other file
  // the command writes: a regular file gets an unpredictable temporary beside it (O_EXCL, so a
  // symlink planted at a guessable name is never followed) renamed over it with its mode kept;
  // /dev/null, a FIFO or a device is written in place, never replaced; a failed write is exit 1.
  std::string png;
  const cairo_status_t status = cairo_surface_write_to_png_stream(
      surface,
      [](void* closure, const unsigned char* data, unsigned int length) {
        static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
        return CAIRO_STATUS_SUCCESS;
      },
      &png);
  cairo_surface_destroy(surface);
  // Cairo's font cache holds fontconfig patterns for the life of the process; free both so leak
  // checkers (valgrind, LeakSanitizer in `make sanitize`) see nothing. The CLI draws one PNG per run.
  cairo_debug_reset_static_data();
  FcFini();
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(fmt::format("--plot: cannot encode the PNG for '{}': {}", path, cairo_status_to_string(status)));
  write_output(path, "--plot", png);
}

}  // namespace inshape::cli
