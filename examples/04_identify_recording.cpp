// 04: identify the swing mode of a crane from a recording (the cable angle logged by an inclinometer
// after an unshaped stop, data/sway_recording.csv) and let inshape recommend a Zero Overtravel
// shaper that covers the identified band. 04_identify_recording.py is its Python twin (the same
// numbers). Usage: 04_identify_recording [recording.csv]
#include <cmath>
#include <cstdio>
#include <string>

#include <inshape/identify.hpp>
#include <inshape/mode.hpp>
#include <inshape/recommend.hpp>

int main(int argc, char** argv) {
  using namespace inshape;
  const std::string path = argc > 1 ? argv[1] : "examples/data/sway_recording.csv";
  const Trace trace = read_trace_file(path);
  // Method auto: a free decay here (damped-sinusoid least squares started from a matrix pencil).
  const Identification id = identify({trace});
  std::printf("%zu rows of %s at %.2f Hz, method %s\n", id.rows, trace.names.at(0).c_str(), id.sample_rate_hz,
              id.method.c_str());
  for (const IdentifiedMode& m : id.modes) {
    // A pendulum's length from its frequency: f = sqrt(g / L) / (2 pi).
    const double length = kStandardGravity / std::pow(2.0 * 3.141592653589793 * m.frequency_hz, 2);
    std::printf("mode: f = %.5f Hz [%.5f, %.5f], zeta = %.5f [%.5f, %.5f], a pendulum of %.3f m\n", m.frequency_hz,
                m.frequency_ci_lo, m.frequency_ci_hi, m.damping, m.damping_ci_lo, m.damping_ci_hi, length);
  }

  // The band: the 95 % interval of the mode widened to +-5 % (a real crane's spread, e.g. payloads
  // of different height); a Zero Overtravel shaper asked for (xbar+ = 0, seed eq 4).
  RecommendOptions options = recommend_options_from(id, 0.05);
  options.candidates = {"zv", "zvd", "ei", "zv-zo", "si-zo"};
  options.max_overtravel = 0.0;
  const Recommendation r = recommend(options);
  std::printf("band %.5f..%.5f Hz, damping %.5f..%.5f, V <= %.2f\n", options.band_lo_hz, options.band_hi_hz,
              options.damping_lo, options.damping_hi, options.vtol);
  std::printf("%-50s %10s %10s %8s %s\n", "candidate", "worst V", "duration", "xbar+", "ok");
  for (const CandidateResult& c : r.candidates)
    std::printf("%-50s %10.5f %8.3f s %8.4f %s\n", c.spec.c_str(), c.worst_vibration, c.duration_s,
                c.normalized_overtravel, c.meets_vtol && c.meets_overtravel ? "yes" : "no");
  if (r.best < 0) {
    std::printf("no candidate meets the tolerances\n");
    return 0;
  }
  const CandidateResult& best = r.candidates[static_cast<std::size_t>(r.best)];
  std::printf("recommended: %s\nimpulses (amplitude @ time):", best.spec.c_str());
  for (const Impulse& p : best.shaper->impulses()) std::printf("  %.4f @ %.3f s", p.amplitude, p.time);
  std::printf("\n");
}
