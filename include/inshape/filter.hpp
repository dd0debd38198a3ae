// inshape/filter.hpp - the real-time operator filter (seed Section IV-A, used as a crane PLC would).
//
// Every sample the operator's velocity command goes in and the shaped command comes out. In dual
// mode each change of the command is split into its accelerating part (|v| grows), shaped by the
// acceleration shaper (ZV, EI, ...), and its decelerating part (|v| shrinks), shaped by the
// deceleration shaper (ZV-ZO, SI-ZO, ...); a change that reverses the direction is split at zero
// into both. Because each part is shaped by a shaper with zero vibration at the mode, so is their
// sum; with a Zero Overtravel deceleration shaper a stop travels exactly as far as the unshaped one.
//
// Real time: memory is allocated in the constructor only; update() is noexcept, allocates nothing,
// costs O(taps) and reports problems in its Status. Off the real-time path (constructor,
// prepare()), bad configuration throws std::invalid_argument.
//
// Discrete-time conventions: the command is a zero-order-hold sequence u[k] at t = k Ts, u[-1] = 0;
// shapers are put on the sample grid with Shaper::digitized (DigitizeMethod::kSplitKeepMode), so
// the output is exactly the batch convolution of the sampled command (command.hpp
// convolve_samples[_dual]); position[k] = position[k-1] + Ts velocity[k].
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "inshape/mode.hpp"
#include "inshape/shaper.hpp"

namespace inshape {

// Bit flags; kOk is no flag.
enum class Status : std::uint32_t {
  kOk = 0,
  kVelocityLimit = 1u << 0,      // |shaped velocity| > max_velocity (clamped when limits.clamp)
  kAccelerationLimit = 1u << 1,  // |change| / Ts > max_acceleration (clamped when limits.clamp)
  kInvalidCommand = 1u << 2,     // NaN/inf command: the previous command is held instead
  kRetunePending = 1u << 3,      // a retune waits for the switch in flight to finish
  kRetuneRejected = 1u << 4,     // the new shapers do not fit the capacity: ignored
  kSizeMismatch = 1u << 5,       // block update with input and output of different sizes
};
constexpr Status operator|(Status a, Status b) { return Status(std::uint32_t(a) | std::uint32_t(b)); }
constexpr Status& operator|=(Status& a, Status b) { return a = a | b; }
constexpr bool has(Status s, Status flag) { return (std::uint32_t(s) & std::uint32_t(flag)) != 0; }

struct DriveLimits {
  double max_velocity = std::numeric_limits<double>::infinity();
  double max_acceleration = std::numeric_limits<double>::infinity();
  // Clamp the output to the limits. The internal (ideal) shaped command is unchanged, so the output
  // rejoins it once it is within limits again; while clamped, the command no longer cancels the
  // vibration and the position falls behind the ideal one.
  bool clamp = false;
};

// A shaper on the sample grid, in fixed storage (no allocation when applied).
struct DigitalShaper {
  static constexpr std::size_t kMaxTaps = 64;
  std::array<double, kMaxTaps> amplitude{};
  std::array<std::uint32_t, kMaxTaps> delay{};  // samples
  std::size_t taps = 0;
  std::uint32_t max_delay = 0;
  double gain = 0.0;    // sum of amplitudes, for the predicted stop
  double moment = 0.0;  // sum amplitude * delay [samples], for the predicted stop
  // Digitizes `shaper` for `mode` (kSplitKeepMode). Throws std::invalid_argument when it needs more
  // than kMaxTaps taps or the sampling is too coarse. Allocates: not for the real-time path.
  static DigitalShaper from(const Shaper& shaper, double sample_period, const Mode& mode);
  // The identity (one tap of 1 at delay 0): an unshaped pipeline, e.g. the E-stop deceleration.
  static DigitalShaper identity();
};

struct FilterConfig {
  double sample_period = 0.001;  // Ts [s]
  Mode mode{1.0};                // the design mode, for digitizing
  Shaper accel_shaper = Shaper({{1.0, 0.0}});
  // Dual mode when set: this shaper for the decelerating changes. Unset: single mode, the
  // acceleration shaper shapes every change.
  std::optional<Shaper> decel_shaper;
  bool estop = false;                  // dual mode with an unshaped deceleration (E-stop)
  double max_shaper_duration_s = 0.0;  // capacity for retuning; 0: the given shapers' duration
  DriveLimits limits;
};

struct FilterOutput {
  double velocity = 0.0;        // shaped command (after clamping, if enabled)
  double ideal_velocity = 0.0;  // shaped command before clamping
  double position = 0.0;        // integral of velocity
  double predicted_stop = 0.0;  // where the command comes to rest if the operator releases now
  Status status = Status::kOk;
};

class OperatorFilter {
 public:
  explicit OperatorFilter(const FilterConfig& config);

  // One sample. noexcept, allocation-free, O(taps).
  Status update(double command, FilterOutput& out) noexcept;
  // A block of samples; the Status is the union of the samples' flags.
  Status update(std::span<const double> commands, std::span<FilterOutput> out) noexcept;

  // Live retuning (the cable hoists): new shapers for changes from now on. Changes already made
  // keep being shaped by the shapers they entered with until those finish (impulses in flight
  // complete on their old timing), so the command has no step in velocity or position. A retune
  // while a previous switch is still in flight is held (latest wins) and applied when it ends.
  struct Prepared {
    DigitalShaper accel, decel;
  };
  // Off the real-time path: digitize shapers for retune(). Throws std::invalid_argument.
  Prepared prepare(const Shaper& accel, const std::optional<Shaper>& decel, const Mode& mode) const;
  Status retune(const Prepared& shapers) noexcept;

  void reset() noexcept;  // back to rest at position 0
  double sample_period() const { return ts_; }
  std::size_t capacity_samples() const { return capacity_; }
  bool dual() const { return dual_; }

 private:
  struct Pipeline {
    DigitalShaper active, retiring;
    bool switching = false;
    std::int64_t switch_index = 0;
    double u_at_switch = 0.0, p_at_switch = 0.0;
    double level = 0.0;  // accumulated changes U[k]
  };
  double value(const std::vector<double>& ring, std::int64_t index) const noexcept;
  double shaped(const Pipeline& p, const std::vector<double>& u_ring, std::int64_t k) const noexcept;
  double future_sum(const Pipeline& p, const std::vector<double>& p_ring, std::int64_t k,
                    double final_level) const noexcept;
  void start_switch(Pipeline& p, const DigitalShaper& next, std::int64_t k, const std::vector<double>& p_ring) noexcept;

  double ts_;
  bool dual_;
  DriveLimits limits_;
  std::size_t capacity_;
  std::size_t ring_size_;  // a power of two > capacity + 1, so ring indices are masks
  std::uint64_t ring_mask_;
  Pipeline accel_, decel_;
  std::vector<double> accel_u_, decel_u_, accel_p_, decel_p_;  // U and prefix sums of U, rings
  std::int64_t k_ = -1;
  double last_command_ = 0.0, last_output_ = 0.0, position_ = 0.0;
  bool pending_ = false;
  Prepared pending_shapers_;
};

}  // namespace inshape
