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
// prepare()), bad configuration throws InvalidArgument (error.hpp) naming the FilterConfig field
// (filter_config.hpp validate_filter_config, then each shaper digitized once).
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
#include <memory>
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
  // Throws InvalidArgument on a bad config (its field: the FilterConfig member), also when the rings
  // would exceed kMaxRingEntries (field sample_period: a sample period far below the shapers' duration).
  explicit OperatorFilter(const FilterConfig& config);
  // A copy is a snapshot (from the control thread while no retune() runs): its own rings.
  OperatorFilter(const OperatorFilter& other);
  OperatorFilter& operator=(const OperatorFilter& other);
  OperatorFilter(OperatorFilter&&) noexcept;
  OperatorFilter& operator=(OperatorFilter&&) noexcept;
  ~OperatorFilter();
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
  // Off the real-time path: digitize shapers for retune(). Throws InvalidArgument (field accel_shaper
  // or decel_shaper), also when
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
  // holds: the command has not changed for longer than every tap's delay (which ends a retune's
  // switch in flight: every tap then reads the held command) and no held sample's shaped pulse (the
  // maneuver guard's last resort) is still in the acceleration shaper's reach, which can add up to
  // one more capacity after the last change. A caller shaping a finite trace
  // (inshape shape) runs on until this turns true, so its last row is the settled command, not a
  // sample of the shapers' tail.
  bool settled() const noexcept { return settled_; }
  double sample_period() const { return ts_; }
  std::size_t capacity_samples() const { return capacity_; }
  bool dual() const { return dual_; }
  bool estop() const { return estop_; }
  ChangePolicy policy() const { return policy_; }
  // The shapers the constructor digitized (each once), as retune() would take them: what an export
  // writes out, without digitizing again.
  const Prepared& initial_shapers() const { return initial_; }

 private:
  // The step itself (state layout, update, split, guard, predicted stop, retune) is written once in
  // src/core/step/ (filter_step.h and its parts) and compiled here; the exported C and ST are printed from the same text.
  struct Core;
  void take_handoff() noexcept;
  static bool valid_for(const DigitalShaper& s, std::size_t capacity) noexcept;

  std::unique_ptr<Core> core_;
  double ts_;
  bool dual_;
  bool estop_;
  ChangePolicy policy_;
  bool predict_;
  std::size_t capacity_;
  bool settled_ = false;
  Prepared initial_;
  // SPSC triple buffer for retune(): the producer writes slots_[back], then swaps it with the
  // shared middle index (kFresh set); the consumer swaps a fresh middle with its own front.
  static constexpr unsigned kFresh = 4;
  std::array<Prepared, 3> slots_;
  unsigned back_ = 0, front_ = 1;
  detail::CopyableAtomic<unsigned> middle_{2};
  detail::CopyableAtomic<bool> busy_{false};  // a switch in flight or pending, for retune()'s answer
};

}  // namespace inshape
