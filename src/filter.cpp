#include "inshape/filter.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "detail/check.hpp"

// The filter needs IEEE floating point: update() holds the previous command on a NaN / inf one
// (std::isfinite) and keeps the position as a Neumaier-compensated sum; -ffast-math
// (-ffinite-math-only, -fassociative-math) lets the compiler delete both (the exported C showed it:
// status 0 instead of 4 on a NaN command, then a NaN position for good). Refuse such a build.
#if defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__)
#error "src/filter.cpp needs IEEE floating point: build inshape without -ffast-math / -ffinite-math-only (they remove the NaN guard and the compensated position sum)"
#endif

namespace inshape {

// ---- DigitalShaper -------------------------------------------------------------------------------

DigitalShaper::DigitalShaper(std::span<const double> amplitudes, std::span<const std::uint32_t> delays) {
  if (amplitudes.size() != delays.size())
    detail::invalid(fmt::format("digital shaper: {} amplitudes but {} delays", amplitudes.size(), delays.size()));
  if (amplitudes.empty() || amplitudes.size() > kMaxTaps)
    detail::invalid(fmt::format("digital shaper: {} taps; allowed 1 to {}", amplitudes.size(), kMaxTaps));
  taps_ = amplitudes.size();
  std::copy(amplitudes.begin(), amplitudes.end(), amplitude_.begin());
  std::copy(delays.begin(), delays.end(), delay_.begin());
  finish();
}

void DigitalShaper::finish() {
  gain_ = moment_ = abs_sum_ = 0.0;
  max_delay_ = 0;
  std::array<std::size_t, kMaxTaps> order{};
  for (std::size_t i = 0; i < taps_; ++i) {
    if (!std::isfinite(amplitude_[i]))
      detail::invalid(fmt::format("digital shaper: amplitude {} is {}", i + 1, amplitude_[i]));
    gain_ += amplitude_[i];
    moment_ += amplitude_[i] * delay_[i];
    abs_sum_ += std::abs(amplitude_[i]);
    max_delay_ = std::max(max_delay_, delay_[i]);
    order[i] = i;
  }
  if (std::abs(gain_ - 1.0) > kGainTolerance)
    detail::invalid(fmt::format("digital shaper: the amplitudes sum to {:.17g}; they must sum to 1 (within {:g}), "
                                "or the shaped command settles at {:.6g} x the command",
                                gain_, kGainTolerance, gain_));
  std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(taps_),
            [&](std::size_t a, std::size_t b) { return delay_[a] < delay_[b]; });
  double partial = 0.0;
  max_partial_ = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < taps_; ++i) {
    partial += amplitude_[order[i]];
    // Taps at the same delay act as one impulse.
    if (i + 1 == taps_ || delay_[order[i + 1]] != delay_[order[i]]) max_partial_ = std::max(max_partial_, partial);
  }
}

DigitalShaper DigitalShaper::from(const Shaper& shaper, double sample_period, const Mode& mode) {
  if (std::abs(shaper.sum() - 1.0) > kGainTolerance)
    detail::invalid(fmt::format("filter: the shaper's amplitudes sum to {:.17g}; a filter shaper must sum to 1 "
                                "(within {:g}), or the output settles at that multiple of the command "
                                "(Shaper::normalized() divides by the sum)",
                                shaper.sum(), kGainTolerance));
  const Shaper d = shaper.digitized(sample_period, mode, DigitizeMethod::kSplitKeepMode);
  if (d.size() > kMaxTaps)
    detail::invalid(fmt::format("filter: the digitized shaper has {} taps, more than the {} a DigitalShaper holds",
                                d.size(), kMaxTaps));
  DigitalShaper out;
  out.taps_ = d.size();
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double k = std::round(d[i].time / sample_period);
    if (k > 4e9) detail::invalid("filter: shaper longer than 4e9 samples");
    out.amplitude_[i] = d[i].amplitude;
    out.delay_[i] = static_cast<std::uint32_t>(k);
  }
  out.finish();
  return out;
}

DigitalShaper DigitalShaper::identity() {
  const double a = 1.0;
  const std::uint32_t d = 0;
  return DigitalShaper(std::span<const double>(&a, 1), std::span<const std::uint32_t>(&d, 1));
}

// ---- construction --------------------------------------------------------------------------------

OperatorFilter::Prepared OperatorFilter::prepare(const Shaper& accel, const std::optional<Shaper>& decel,
                                                 const Mode& mode) const {
  // The same refusals as inshape_filter_retune (src/c_api.cpp): a dual filter given no deceleration
  // shaper would put the identity in the ZO pipeline and silently make every later stop unshaped.
  if (decel && (!dual_ || estop_))
    detail::invalid(estop_ ? "decel shaper: an E-stop filter keeps its deceleration unshaped; give none"
                           : "decel shaper: a single-mode filter has none; give none");
  if (!decel && dual_ && !estop_) detail::invalid("decel shaper: a dual-mode filter needs one for the retune");
  Prepared p{DigitalShaper::from(accel, ts_, mode), DigitalShaper::identity()};
  if (decel) p.decel = DigitalShaper::from(*decel, ts_, mode);
  return p;
}

OperatorFilter::OperatorFilter(const FilterConfig& config)
    : ts_(config.sample_period),
      dual_(config.decel_shaper.has_value() || config.estop),
      estop_(config.estop),
      policy_(config.policy),
      limits_(config.limits),
      max_command_(config.max_command),
      dip_return_fraction_(config.dip_return_fraction) {
  detail::require_positive(config.sample_period, "filter: sample period [s]");
  if (config.estop && config.decel_shaper)
    detail::invalid("filter: E-stop mode leaves the deceleration unshaped; give no deceleration shaper with it");
  if (!(limits_.max_velocity > 0) || std::isnan(limits_.max_velocity))
    detail::invalid(fmt::format("filter: max velocity must be > 0, got {}", limits_.max_velocity));
  if (!(limits_.max_acceleration > 0) || std::isnan(limits_.max_acceleration))
    detail::invalid(fmt::format("filter: max acceleration must be > 0, got {}", limits_.max_acceleration));
  detail::require_range(config.max_shaper_duration_s, "filter: max shaper duration [s]", 0.0, 1e7);
  detail::require_range(config.max_command, "filter: max command", 0.0, 1e100, true);
  detail::require_range(config.jitter_window_s, "filter: jitter window [s]", 0.0, 1e4);
  detail::require_range(config.dip_return_fraction, "filter: dip return fraction", 0.0, 1.0);
  if (config.policy != ChangePolicy::kPaper && config.policy != ChangePolicy::kBalanced)
    detail::invalid("filter: unknown change policy");
  const Prepared shapers = prepare(config.accel_shaper, config.decel_shaper, config.mode);
  // The rings hold (shaper delay / Ts) samples: bound them before allocating, as the exported filters
  // are (src/export/describe.cpp), so a tiny sample period is a clear error, not a multi-GB
  // allocation (std::bad_alloc) or the OOM killer. 2^20 entries: 32 MiB for a dual filter.
  const auto ring_for = [](std::size_t capacity) {
    // Beyond the bound the exact power of two does not matter, and on a 32-bit size_t (wasm32) the
    // doubling below would wrap to 0 and never end for a span of 2^31 samples or more.
    if (capacity > kMaxRingEntries) return capacity;
    std::size_t r = 1;
    while (r < capacity + 2) r *= 2;
    return r;
  };
  const std::size_t shaper_span = std::max<std::size_t>(shapers.accel.max_delay(), shapers.decel.max_delay());
  if (ring_for(shaper_span) > kMaxRingEntries)
    detail::invalid(fmt::format("sample period: the shapers span {} samples of {:g} s, more than a ring of "
                                "at most {} entries holds (use a longer sample period)",
                                shaper_span, ts_, kMaxRingEntries));
  const double wanted = std::ceil(config.max_shaper_duration_s / ts_) + 4;
  if (wanted + 2 > static_cast<double>(kMaxRingEntries))
    detail::invalid(fmt::format("filter: max shaper duration {:g} s is {:.0f} samples of {:g} s; filters allow at "
                                "most {} (a shorter duration or a longer sample period)",
                                config.max_shaper_duration_s, wanted, ts_, kMaxRingEntries - 2));
  capacity_ = std::max<std::size_t>({shaper_span, static_cast<std::size_t>(wanted)});
  // The jitter window looks back in the ring: at most the capacity.
  jitter_window_ = std::min<std::int64_t>(static_cast<std::int64_t>(std::llround(config.jitter_window_s / ts_)),
                                          static_cast<std::int64_t>(capacity_));
  ring_size_ = 1;
  while (ring_size_ < capacity_ + 2) ring_size_ *= 2;
  ring_mask_ = ring_size_ - 1;
  for (Pipeline* p : {&accel_, &decel_}) {
    p->u.assign(ring_size_, 0.0);
    p->p.assign(ring_size_, 0.0);
  }
  accel_.active = shapers.accel;
  decel_.active = shapers.decel;
  reset();
}

void OperatorFilter::reset() noexcept {
  for (Pipeline* p : {&accel_, &decel_}) {
    p->switching = false;
    p->level = 0.0;
    p->anchor_index = 0;  // everything before sample 0 reads 0
    p->anchor_level = 0.0;
  }
  k_ = -1;
  steady_ = 0;
  settled_ = false;
  last_command_ = last_output_ = position_ = position_comp_ = peak_ = excess_ = zero_sign_ = 0.0;
  zero_since_ = 0;
  last_clamp_ = -(std::int64_t(1) << 62);
  prediction_status_ = Status::kOk;
  busy_.store(pending_, std::memory_order_relaxed);
}

bool OperatorFilter::valid_for(const DigitalShaper& s, std::size_t capacity) noexcept {
  return s.taps() >= 1 && s.taps() <= DigitalShaper::kMaxTaps && s.max_delay() <= capacity &&
         std::abs(s.gain() - 1.0) <= DigitalShaper::kGainTolerance;
}

// ---- ring access ---------------------------------------------------------------------------------

namespace {
// Ring slot of sample i: the mask is below the ring size, so the slot fits size_t also where that is
// 32 bits (wasm32).
std::size_t ring_index(std::int64_t i, std::uint64_t mask) noexcept {
  return static_cast<std::size_t>(static_cast<std::uint64_t>(i) & mask);
}
}  // namespace

double OperatorFilter::u_at(const Pipeline& p, std::int64_t i) const noexcept {
  return i < p.anchor_index ? p.anchor_level : p.u[ring_index(i, ring_mask_)];
}

double OperatorFilter::p_at(const Pipeline& p, std::int64_t i) const noexcept {
  return i < p.anchor_index ? static_cast<double>(i - p.anchor_index + 1) * p.anchor_level
                            : p.p[ring_index(i, ring_mask_)];
}

double OperatorFilter::shaped(const Pipeline& p, std::int64_t k) const noexcept {
  double y = 0.0;
  const DigitalShaper& a = p.active;
  if (!p.switching) {
    for (std::size_t j = 0; j < a.taps(); ++j) y += a.amplitude(j) * u_at(p, k - a.delay(j));
    return y;
  }
  // Changes up to the switch (U frozen at switch_index) finish through the retiring shaper; later
  // changes (U minus its frozen part) go through the active one.
  const std::int64_t ks = p.switch_index;
  const DigitalShaper& r = p.retiring;
  for (std::size_t j = 0; j < r.taps(); ++j) {
    const std::int64_t i = k - r.delay(j);
    y += r.amplitude(j) * (i >= ks ? p.u_at_switch : u_at(p, i));
  }
  for (std::size_t j = 0; j < a.taps(); ++j) {
    const std::int64_t i = k - a.delay(j);
    if (i >= ks) y += a.amplitude(j) * (u_at(p, i) - p.u_at_switch);
  }
  return y;
}

OperatorFilter::View OperatorFilter::view(const Pipeline& p) const noexcept {
  return {&p.active, &p.retiring, p.switching, p.switch_index, p.u_at_switch, p.p_at_switch};
}

// The pipeline as it will be when a retune starts at the next update (start_switch at k_).
OperatorFilter::View OperatorFilter::next_view(const Pipeline& p, const DigitalShaper* next) const noexcept {
  return {next, &p.active, true, k_, p.level, p_at(p, k_)};
}

// sum_{m > k} (y_p[m] - U_f) when U stays at U_f after k: for a tap of delay d this is the window sum
// of (U[i] - U_f) over i in (k - d, k], from prefix sums (differences first, for precision).
double OperatorFilter::future_sum(const Pipeline& p, const View& v, std::int64_t k, double final_level) const noexcept {
  const double pk = p_at(p, k);
  double s = 0.0;
  const DigitalShaper& a = *v.active;
  if (!v.switching) {
    for (std::size_t j = 0; j < a.taps(); ++j) s += a.amplitude(j) * (pk - p_at(p, k - a.delay(j)));
    return s - a.moment() * final_level;
  }
  const std::int64_t ks = v.switch_index;
  const double us = v.u_at_switch;
  auto frozen_window = [&](std::uint32_t d) {  // sum of U[min(i, ks)] over i in (k - d, k]
    const std::int64_t lo = k + 1 - d;
    if (lo > ks) return d * us;
    return (v.p_at_switch - p_at(p, lo - 1)) + static_cast<double>(k - ks) * us;
  };
  const DigitalShaper& r = *v.retiring;
  for (std::size_t j = 0; j < r.taps(); ++j) {
    const std::uint32_t d = r.delay(j);
    s += r.amplitude(j) * (frozen_window(d) - d * us);
  }
  for (std::size_t j = 0; j < a.taps(); ++j) {
    const std::uint32_t d = a.delay(j);
    const double window = (pk - p_at(p, k - d)) - frozen_window(d);
    s += a.amplitude(j) * (window - d * (final_level - us));
  }
  return s;
}

void OperatorFilter::start_switch(Pipeline& p, const DigitalShaper& next, std::int64_t k) noexcept {
  // A switch in flight has ended before a new one starts (update() holds pending retunes), so the
  // pipeline is the active shaper alone on U and the retiring one can be dropped.
  p.retiring = p.active;
  p.active = next;
  p.switching = true;
  p.switch_index = k;
  p.u_at_switch = p.level;
  p.p_at_switch = p_at(p, k);
}

// ---- retuning handoff (SPSC triple buffer) -------------------------------------------------------

Status OperatorFilter::retune(const Prepared& shapers) noexcept {
  if (!valid_for(shapers.accel, capacity_) || !valid_for(shapers.decel, capacity_)) return Status::kRetuneRejected;
  slots_[back_] = shapers;
  back_ = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel) & ~kFresh;
  return busy_.load(std::memory_order_relaxed) ? Status::kRetunePending : Status::kOk;
}

void OperatorFilter::take_handoff() noexcept {
  if (!(middle_.load(std::memory_order_acquire) & kFresh)) return;
  front_ = middle_.exchange(front_, std::memory_order_acq_rel) & ~kFresh;
  pending_shapers_ = slots_[front_];
  pending_ = true;
}

static std::uint32_t reach(bool switching, const DigitalShaper& retiring, const DigitalShaper& active) {
  return switching ? std::max(retiring.max_delay(), active.max_delay()) : 0;
}

bool OperatorFilter::switch_starts_next() const noexcept {
  if (!pending_) return false;
  for (const Pipeline* p : {&accel_, &decel_})
    if (p->switching && k_ - p->switch_index <= static_cast<std::int64_t>(reach(true, p->retiring, p->active)))
      return false;
  return true;
}

// ---- the update ----------------------------------------------------------------------------------

namespace {
double sign_of(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }
}  // namespace

Status OperatorFilter::update(double command, FilterOutput& out) noexcept {
  Status status = Status::kOk;
  if (!std::isfinite(command)) {
    status |= Status::kInvalidCommand;
    command = last_command_;
  } else if (std::abs(command) > max_command_) {
    status |= Status::kCommandOutOfRange;
    command = last_command_;
  }
  take_handoff();
  // Switches in flight end once no tap can still see the frozen history.
  for (Pipeline* p : {&accel_, &decel_})
    if (p->switching && k_ - p->switch_index > static_cast<std::int64_t>(reach(true, p->retiring, p->active)))
      p->switching = false;
  if (pending_) {
    if (accel_.switching || decel_.switching) {
      status |= Status::kRetunePending;
    } else {
      start_switch(accel_, pending_shapers_.accel, k_);
      if (dual_) start_switch(decel_, pending_shapers_.decel, k_);
      pending_ = false;
      steady_ = 0;
    }
  }
  busy_.store(pending_ || accel_.switching || decel_.switching, std::memory_order_relaxed);

  // Split the change between the pipelines (filter_config.hpp, ChangePolicy).
  const double prev = last_command_;
  double d_accel = 0.0, d_decel = 0.0;
  if (!dual_) {
    d_accel = command - prev;
  } else {
    double shrink = 0.0, grow = 0.0;  // the part of the change towards 0, and the part away from it
    if (prev * command < 0.0) shrink = -prev, grow = command;
    else if (std::abs(command) >= std::abs(prev)) grow = command - prev;
    else shrink = command - prev;
    d_accel = grow;
    if (policy_ == ChangePolicy::kBalanced) {
      split_balanced(prev, command, shrink, grow, d_accel, d_decel);
    } else {
      d_decel = shrink;
    }
  }
  last_command_ = command;
  ++k_;
  steady_ = command == prev ? steady_ + 1 : 0;

  const bool settled = steady_ > static_cast<std::int64_t>(capacity_) && !accel_.switching && !decel_.switching;
  settled_ = settled;
  if (settled) {
    // Every U in reach of a tap equals the current level: re-anchor both pipelines so the levels
    // and prefix sums cannot drift over long runs, and the output is exactly the command. The
    // anchor moves with k, so nothing is written while the command holds.
    accel_.level = command;
    decel_.level = 0.0;
    for (Pipeline* p : {&accel_, &decel_}) {
      p->anchor_index = k_ + 1;
      p->anchor_level = p->level;
    }
  } else {
    if (estop_ && (prev * command < 0.0 || std::abs(command) < std::abs(prev))) {
      // E-stop mode, a fall: the deceleration is unshaped, so the acceleration still in flight
      // must not finish on top of it (a stop 0.2 s into a ZV acceleration was driven backwards at
      // 45 % of the speed; finding 32). Drop it: the acceleration pipeline holds, from now on,
      // the value it outputs now (a), and the fall goes straight to the command (to 0 first
      // through a reversal, whose new direction then accelerates through the shaper). If the
      // command is still above the output (a slow-down while accelerating), the output instead
      // accelerates from where it is to the command. The output never passes the command.
      const std::size_t slot = ring_index(k_, ring_mask_);
      accel_.u[slot] = accel_.level;
      accel_.p[slot] = p_at(accel_, k_ - 1) + accel_.level;
      const double a = shaped(accel_, k_);
      accel_.switching = false;  // every tap now reads a: the retiring shaper has nothing left
      accel_.anchor_index = k_;
      accel_.anchor_level = a;
      const double s = sign_of(prev), held = a + decel_.level;  // the output now
      const double to = prev * command < 0.0 ? 0.0 : command;
      if (s * to <= s * held) {
        decel_.level = to - a;
        accel_.level = a + (command - to);
      } else {
        accel_.level = command - decel_.level;
      }
      excess_ = 0.0;
      d_accel = d_decel = 0.0;
    }
    accel_.level += d_accel;
    decel_.level += d_decel;
    for (Pipeline* p : {&accel_, &decel_}) {
      const std::size_t slot = ring_index(k_, ring_mask_);
      p->u[slot] = p->level;
      p->p[slot] = p_at(*p, k_ - 1) + p->level;
    }
  }

  const double ideal = settled ? command : shaped(accel_, k_) + (dual_ ? shaped(decel_, k_) : 0.0);
  double y = ideal;
  const double max_step = limits_.max_acceleration * ts_;
  if (std::abs(y - last_output_) > max_step * (1 + 1e-12)) {
    status |= Status::kAccelerationLimit;
    if (limits_.clamp) y = last_output_ + std::copysign(max_step, y - last_output_);
  }
  if (std::abs(y) > limits_.max_velocity * (1 + 1e-12)) {
    status |= Status::kVelocityLimit;
    if (limits_.clamp) y = std::copysign(limits_.max_velocity, y);
  }
  if (y != ideal) last_clamp_ = k_;
  last_output_ = y;
  // Neumaier-compensated position: 1e9 samples of Ts y keep ~1e-15 relative error.
  const double step = ts_ * y;
  const double t = position_ + step;
  position_comp_ += std::abs(position_) >= std::abs(step) ? (position_ - t) + step : (step - t) + position_;
  position_ = t;

  out.velocity = y;
  out.ideal_velocity = ideal;
  out.position = position_ + position_comp_;
  update_prediction_status(command, ideal);
  out.predicted_stop = stop_from(command);
  status |= prediction_status_;
  out.status = status;
  return status;
}

// The prediction assumes the output follows the ideal shaped command. Without clamping it does; with
// clamping it is exact only if nothing clamps between now and the stop: flag it as an estimate when
// something clamped within the shapers' reach, or when the release itself could clamp (bounded by the
// sum of |amplitudes| of the shapers it enters).
void OperatorFilter::update_prediction_status(double command, double ideal) noexcept {
  prediction_status_ = Status::kOk;
  if (!limits_.clamp) return;
  const double gain = std::max(accel_.active.abs_sum(), decel_.active.abs_sum());
  const bool recent = k_ - last_clamp_ <= static_cast<std::int64_t>(capacity_) + 1;
  const bool release_may_clamp = std::abs(command) * gain > limits_.max_acceleration * ts_ ||
                                 std::abs(ideal) + std::abs(command) * gain > limits_.max_velocity;
  if (recent || release_may_clamp) prediction_status_ = Status::kPredictionEstimate;
}

double OperatorFilter::predicted_stop() noexcept {
  take_handoff();
  return stop_from(last_command_);
}

Status OperatorFilter::prediction_status() const noexcept { return prediction_status_; }

// kBalanced (filter_config.hpp): the move's peak |u| P and the acceleration pipeline's excess e (its
// level above what the move's peaks put there, along the direction of motion) decide.
//  - A rise above P is a new acceleration: accelerate (the seed's rule).
//  - A rise below P undoes a dip: back through the deceleration shaper the dip went through (a dip
//    and its recovery are a pulse through one shaper: no lag, hence no bias) if the dip is younger
//    than the jitter window and within dip_return_fraction x P; otherwise accelerate, and count it in
//    e (a ZO shaper on a large rise would overshoot: seed IV-A).
//  - A fall goes back through the acceleration shaper as far as e, and at least as far as the lag
//    the acceleration pipeline still owes over the moment difference (the move's acceleration is still
//    in flight: a stop then lands no short of "here + the unshaped stop", so a short jog never ends
//    behind its start); the rest decelerates through the ZO shaper.
// e and P are relative to fixed references (not sliding windows), so A stays within the jitter's
// range of its reference: no ratchet, no drift. With no jitter e = 0 and the stop is the seed's.
double OperatorFilter::owed_back(double s) const noexcept {
  const bool next = switch_starts_next();
  const View va = next ? next_view(accel_, &pending_shapers_.accel) : view(accel_);
  const DigitalShaper& decel = next ? pending_shapers_.decel : decel_.active;
  const double dm = va.active->moment() - decel.moment();
  if (!(dm > 0.0)) return 0.0;
  // Only the acceleration pipeline's lag counts: what the deceleration (ZO) pipeline has in flight
  // is its own stop, which by design travels as far as the unshaped one.
  return -s * future_sum(accel_, va, k_, accel_.level) / dm;
}

void OperatorFilter::split_balanced(double prev, double command, double shrink, double grow, double& d_accel,
                                    double& d_decel) noexcept {
  d_accel = d_decel = 0.0;
  if (shrink != 0.0) {
    const double s = sign_of(prev);
    const double back = std::clamp(std::max(excess_, owed_back(s)), 0.0, std::abs(shrink));
    excess_ = std::max(0.0, excess_ - back);
    d_accel -= s * back;
    d_decel += shrink + s * back;
  }
  // Through zero a new move starts. A move that reaches zero keeps P and e until the command
  // leaves zero: back within the jitter window and the same way, the move resumes (a joystick
  // chattering at its deadband edge reads 0 now and then); else a new move starts.
  bool resume = false;
  if (prev * command < 0.0) {
    excess_ = peak_ = zero_sign_ = 0.0;
  } else if (command == 0.0) {
    if (prev != 0.0) zero_since_ = k_, zero_sign_ = sign_of(prev);
  } else if (prev == 0.0) {
    resume = sign_of(command) == zero_sign_ && k_ - zero_since_ <= jitter_window_;
    if (!resume) excess_ = peak_ = 0.0;
    zero_sign_ = 0.0;
  }
  if (grow != 0.0) {
    const double s = sign_of(command);
    const double from = std::abs(command) - std::abs(grow);  // |u| where the rise starts
    const double above = std::max(0.0, std::abs(command) - std::max(from, peak_));
    const double below = std::abs(grow) - above;
    double back = 0.0;
    if (below > 0.0) {
      // A resumed move's rise goes through the acceleration shaper and counts in e, so the next
      // fall goes back through it too: the chatter stays in the positive shaper (no ZO pulses of
      // the full speed, whose negative tap drove the trolley backwards; finding 40).
      if (!resume) {
        const double young_dip = s * (u_at(decel_, k_ - jitter_window_) - decel_.level);
        const double dip = excess_ + peak_ - from;  // how far D is below its level at the peak
        back = std::clamp(std::min({young_dip, dip, dip_return_fraction_ * peak_}), 0.0, below);
      }
      excess_ += below - back;
    }
    d_accel += s * (std::abs(grow) - back);
    d_decel += s * back;
  }
  peak_ = std::max(peak_, std::abs(command));
}

// Release now: the command goes to 0 at the next sample. future_sum is linear in the final level
// with slope -moment of the shaper new changes enter, so the split of the release only moves it.
double OperatorFilter::stop_from(double command) const noexcept {
  const bool next = switch_starts_next();
  const View va = next ? next_view(accel_, &pending_shapers_.accel) : view(accel_);
  const View vd = next ? next_view(decel_, &pending_shapers_.decel) : view(decel_);
  const double accel_future = future_sum(accel_, va, k_, accel_.level);
  double future = accel_future;
  double to_accel = -command, to_decel = 0.0;
  if (dual_) {
    future += future_sum(decel_, vd, k_, decel_.level);
    double back = 0.0;
    if (policy_ == ChangePolicy::kBalanced && command != 0.0) {
      // owed_back() for the release, from the acceleration pipeline's future sum just computed (the
      // same view, so the same value: no second pass over the taps on the real-time path).
      const double dm = va.active->moment() - vd.active->moment();
      const double owed = dm > 0.0 ? -sign_of(command) * accel_future / dm : 0.0;
      back = std::clamp(std::max(excess_, owed), 0.0, std::abs(command));
    }
    to_accel = -sign_of(command) * back;
    to_decel = -command - to_accel;
  }
  future -= va.active->moment() * to_accel + (dual_ ? vd.active->moment() * to_decel : 0.0);
  // E-stop mode: a release drops what is in flight and stops the output at once (update()).
  if (estop_ && command != 0.0) future = 0.0;
  return position_ + position_comp_ + ts_ * future;
}

}  // namespace inshape

namespace inshape {

Status OperatorFilter::update(std::span<const double> commands, std::span<FilterOutput> out) noexcept {
  if (commands.size() != out.size()) return Status::kSizeMismatch;
  Status all = Status::kOk;
  for (std::size_t i = 0; i < commands.size(); ++i) all |= update(commands[i], out[i]);
  return all;
}

}  // namespace inshape
