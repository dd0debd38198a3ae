// inshape/filter.hpp - the real-time operator filter (seed Section IV-A, used as a crane PLC would).
//
// Every sample the operator's velocity command goes in and the shaped command comes out. In dual
// mode each change of the command goes through the acceleration shaper (ZV, EI, ...) or the
// deceleration shaper (ZV-ZO, SI-ZO, ...); FilterConfig::policy decides which (filter_config.hpp:
// the seed's literal rule, or the default that stays safe on jittery, quantized and short commands).
// Because every part goes through a shaper with zero vibration at the mode, so does their sum; with
// a Zero Overtravel deceleration shaper a stop travels exactly as far as the unshaped one.
//
// Real time: memory is allocated in the constructor only; update() is noexcept, allocates nothing,
// costs O(taps) and reports problems in its Status. Off the real-time path (constructor,
// prepare()), bad configuration throws std::invalid_argument.
//
// Threading: one control thread calls update(), predicted_stop() and reset(). retune() may be called
// from one other thread (a planner that redesigns when the cable hoists) at the same time: it hands
// the shapers over through a lock-free single-producer/single-consumer triple buffer, and update()
// picks up the latest one. prepare() is const and may run on any thread. Nothing else is
// thread-safe.
//
// Discrete-time conventions: the command is a zero-order-hold sequence u[k] at t = k Ts, u[-1] = 0;
// shapers are put on the sample grid with Shaper::digitized (DigitizeMethod::kSplitKeepMode), so
// with ChangePolicy::kPaper the output is exactly the batch convolution of the sampled command
// (command.hpp convolve_samples[_dual]); position[k] = position[k-1] + Ts velocity[k].
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "inshape/digital_shaper.hpp"
#include "inshape/export.hpp"
#include "inshape/filter_config.hpp"
#include "inshape/filter_output.hpp"
#include "inshape/mode.hpp"
#include "inshape/shaper.hpp"
#include "inshape/status.hpp"

namespace inshape {

namespace detail {
// An atomic that copies its value: an OperatorFilter may be copied (a snapshot, from the control
// thread while no retune() runs), e.g. to ask "what if the operator lets go now".
template <class T>
struct CopyableAtomic : std::atomic<T> {
  using std::atomic<T>::atomic;
  CopyableAtomic(const CopyableAtomic& o) : std::atomic<T>(o.load()) {}
  CopyableAtomic& operator=(const CopyableAtomic& o) {
    this->store(o.load());
    return *this;
  }
};
}  // namespace detail

class INSHAPE_API OperatorFilter {
 public:
  // Throws std::invalid_argument on a bad config, also when the rings would exceed
  // kMaxRingEntries (a sample period far below the shapers' duration).
  explicit OperatorFilter(const FilterConfig& config);
  static constexpr std::size_t kMaxRingEntries = std::size_t(1) << 20;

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
  // Off the real-time path: digitize shapers for retune(). Throws std::invalid_argument, also when
  // decel does not fit the filter: a dual-mode (ZO) filter needs one (without it every later stop
  // would be unshaped), a single-mode or E-stop filter takes none (as the C API's retune).
  Prepared prepare(const Shaper& accel, const std::optional<Shaper>& decel, const Mode& mode) const;
  // Checks the shapers (taps, unit gain, delays within the capacity: kRetuneRejected otherwise) and
  // hands them to the control thread; kRetunePending when a switch is still in flight. noexcept,
  // allocation-free; callable from one planning thread concurrently with update().
  Status retune(const Prepared& shapers) noexcept;

  // Where the output comes to rest if the command is 0 from the next sample on, counting a retune
  // handed over since the last update. Control thread only (it takes the handoff). O(taps).
  double predicted_stop() noexcept;
  Status prediction_status() const noexcept;  // kPredictionEstimate or kOk, for the last update

  void reset() noexcept;  // back to rest at position 0 (a pending retune stays pending)
  // True when the last update's output is exactly its command and stays so while the command
  // holds: the command has not changed for longer than every tap's delay and no retune is in
  // flight. A caller shaping a finite trace (inshape shape) runs on until this turns true, so its
  // last row is the settled command, not a sample of the shapers' tail.
  bool settled() const noexcept { return settled_; }
  double sample_period() const { return ts_; }
  std::size_t capacity_samples() const { return capacity_; }
  bool dual() const { return dual_; }
  bool estop() const { return estop_; }
  ChangePolicy policy() const { return policy_; }

 private:
  struct Pipeline {
    DigitalShaper active, retiring;
    bool switching = false;
    std::int64_t switch_index = 0;
    double u_at_switch = 0.0, p_at_switch = 0.0;
    double level = 0.0;  // accumulated changes U[k]
    // Re-anchoring (long runs): for i < anchor_index, U[i] reads anchor_level and the prefix sum
    // P[i] reads (i - anchor_index + 1) anchor_level, so that P[anchor_index - 1] = 0. Set when the
    // pipeline has been constant longer than the capacity; keeps P small and the levels exact.
    std::int64_t anchor_index = 0;
    double anchor_level = 0.0;
    std::vector<double> u, p;  // rings: U and prefix sums of U
  };
  // A view of a pipeline's shapers as they will be for the next change (with a virtual switch when
  // a retune starts at the next update).
  struct View {
    const DigitalShaper* active;
    const DigitalShaper* retiring;
    bool switching;
    std::int64_t switch_index;
    double u_at_switch, p_at_switch;
  };
  double u_at(const Pipeline& p, std::int64_t i) const noexcept;
  double p_at(const Pipeline& p, std::int64_t i) const noexcept;
  double shaped(const Pipeline& p, std::int64_t k) const noexcept;
  // sum_{m > k} (y_p[m] - final_level) when U stays at final_level after sample k.
  double future_sum(const Pipeline& p, const View& v, std::int64_t k, double final_level) const noexcept;
  View view(const Pipeline& p) const noexcept;
  View next_view(const Pipeline& p, const DigitalShaper* next) const noexcept;
  void start_switch(Pipeline& p, const DigitalShaper& next, std::int64_t k) noexcept;
  void take_handoff() noexcept;
  bool switch_starts_next() const noexcept;
  double stop_from(double command) const noexcept;  // predicted stop for the current state
  double owed_back(double s) const noexcept;  // kBalanced: accel lag still owed / moment difference
  void split_balanced(double prev, double command, double shrink, double grow, double& d_accel,
                      double& d_decel) noexcept;
  void update_prediction_status(double command, double ideal) noexcept;
  static bool valid_for(const DigitalShaper& s, std::size_t capacity) noexcept;

  double ts_;
  bool dual_;
  bool estop_;  // dual with an unshaped (identity) deceleration: prepare() takes no decel shaper
  ChangePolicy policy_;
  DriveLimits limits_;
  double max_command_;
  double dip_return_fraction_;
  double peak_ = 0.0;    // kBalanced: the move's largest |command|
  double excess_ = 0.0;  // kBalanced: acceleration level above what the move's peaks put there
  double zero_sign_ = 0.0;       // kBalanced: direction of the move that last reached 0 (0: none)
  std::int64_t zero_since_ = 0;  // kBalanced: the sample (k_ at the split) it reached 0
  std::size_t capacity_;
  std::int64_t jitter_window_;  // samples
  std::size_t ring_size_;       // a power of two > capacity + 1, so ring indices are masks
  std::uint64_t ring_mask_;
  Pipeline accel_, decel_;
  std::int64_t k_ = -1;
  std::int64_t steady_ = 0;  // samples since the command last changed
  bool settled_ = false;     // the last update's output is the held command (settled())
  double last_command_ = 0.0, last_output_ = 0.0;
  double position_ = 0.0, position_comp_ = 0.0;  // Neumaier-compensated sum of Ts y
  std::int64_t last_clamp_ = -(std::int64_t(1) << 62);  // sample of the last clamping
  Status prediction_status_ = Status::kOk;
  bool pending_ = false;
  Prepared pending_shapers_;
  // SPSC triple buffer for retune(): the producer writes slots_[back], then swaps it with the
  // shared middle index (kFresh set); the consumer swaps a fresh middle with its own front.
  static constexpr unsigned kFresh = 4;
  std::array<Prepared, 3> slots_;
  unsigned back_ = 0, front_ = 1;
  detail::CopyableAtomic<unsigned> middle_{2};
  detail::CopyableAtomic<bool> busy_{false};  // a switch in flight or pending, for retune()'s answer
};

}  // namespace inshape
