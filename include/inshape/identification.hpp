// inshape/identification.hpp - what an identification finds (modes with confidence intervals) and how a record was excited (inshape::identify).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "inshape/recorded_trace.hpp"

namespace inshape {

// ---------------------------------------------------------------------------------------------
// Identification
// ---------------------------------------------------------------------------------------------

// How a record was excited, as told from the data (method auto): a resonance sweep (the dominant
// frequency climbs through the record: Klipper's TEST_RESONANCES), a pluck or tap (short bursts that
// die out: a belt plucked for its tension), a free decay after a stop, or a steady shake (neither).
enum class Excitation { kUnknown, kSweep, kPluck, kFreeDecay, kShake };
const char* excitation_name(Excitation e);

// Method auto's reading of a Klipper accelerometer record (windows of ~0.25 s: energy and dominant
// frequency): a sweep when the dominant frequency climbs (rank correlation >= 0.7, across a factor 2),
// else plucks when the energy comes in bursts (the largest window >= 30x the median), else a shake.
struct ExcitationReading {
  Excitation excitation = Excitation::kUnknown;
  double sweep_correlation = 0, burstiness = 0;
  // Plucks: the strongest burst, from its window to the next burst (or the end) [s, record's times].
  double pluck_start = 0, pluck_end = 0;
  std::string why;
};
ExcitationReading classify_excitation(const Trace& trace);

struct IdentifiedMode {
  double frequency_hz;                  // undamped natural frequency
  double damping;                       // zeta
  double frequency_ci_lo, frequency_ci_hi;  // 95 % confidence interval [Hz]
  double damping_ci_lo, damping_ci_hi;      // 95 % confidence interval
  double amplitude;                     // free decay: initial amplitude; spectrum: peak PSD
  std::string axis;                     // signal column name
};

struct Identification {
  std::vector<IdentifiedMode> modes;
  std::string method;                   // "free-decay" or "spectrum"
  std::size_t samples = 0;              // samples fitted, summed over the records and axes (a free
                                        // decay's from its start on): 2 axes of 400 rows, up to 800
  std::size_t rows = 0;                 // data rows read, summed over the records (each row holds every axis)
  double sample_rate_hz = 0.0;          // median of the records
  std::vector<std::string> warnings;    // uneven sampling, unresolved peaks, poor fits, ...
  std::string details;                  // how it was computed (window, overlap, fit), one line
  Excitation excitation = Excitation::kUnknown;  // method auto's reading of the record
  bool klipper = false;                 // the records were Klipper accelerometer files

  // For plots: the data analysed and what the method made of it (first record/axis for free
  // decay; every axis for the spectrum).
  struct Curve {
    std::string axis;
    std::vector<double> x, data, model;  // free decay: t, signal, fit; spectrum: f, PSD, (empty)
  };
  std::vector<Curve> curves;
};

}  // namespace inshape
