#include "inshape/filter.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include <fmt/format.h>

#include "detail/check.hpp"

#include "core/step/native.hpp"
#include "core/step/sizes.hpp"

// The filter needs IEEE floating point: update() holds the previous command on a NaN / inf one
// (std::isfinite) and keeps the position as a Neumaier-compensated sum; -ffast-math
// (-ffinite-math-only, -fassociative-math) lets the compiler delete both (the exported C showed it:
// status 0 instead of 4 on a NaN command, then a NaN position for good). Refuse such a build.
#if defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__)
#error "src/core/filter.cpp needs IEEE floating point: build inshape without -ffast-math / -ffinite-math-only (they remove the NaN guard and the compensated position sum)"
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

struct OperatorFilter::Core {
  step::isf_config cfg{};
  step::isf_state st{};
  // accel U, accel P, decel U, decel P, the guard's future: 5 x ring size; then the guard's blocks:
  // fut_add, fut_lo, fut_hi, 3 x blocks.
  std::vector<double> rings;
  std::size_t ring_size = 0;
  std::size_t blocks = 0;
  void point() {
    st.accel.u = rings.data();
    st.accel.p = rings.data() + ring_size;
    st.decel.u = rings.data() + 2 * ring_size;
    st.decel.p = rings.data() + 3 * ring_size;
    st.fut = rings.data() + 4 * ring_size;
    st.fut_add = rings.data() + 5 * ring_size;
    st.fut_lo = st.fut_add + blocks;
    st.fut_hi = st.fut_lo + blocks;
  }
};

using step::to_step;

OperatorFilter::Prepared OperatorFilter::prepare(const Shaper& accel, const std::optional<Shaper>& decel,
                                                 const Mode& mode) const {
  // The same refusals as inshape_filter_retune (src/core/c_api.cpp): a dual filter given no deceleration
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
    : core_(std::make_unique<Core>()),
      ts_(config.sample_period),
      dual_(config.decel_shaper.has_value() || config.estop),
      estop_(config.estop),
      policy_(config.policy),
      predict_(config.predict) {
  detail::require_positive(config.sample_period, "filter: sample period [s]");
  if (config.estop && config.decel_shaper)
    detail::invalid("filter: E-stop mode leaves the deceleration unshaped; give no deceleration shaper with it");
  const DriveLimits& limits = config.limits;
  if (!(limits.max_velocity > 0) || std::isnan(limits.max_velocity))
    detail::invalid(fmt::format("filter: max velocity must be > 0, got {}", limits.max_velocity));
  if (!(limits.max_acceleration > 0) || std::isnan(limits.max_acceleration))
    detail::invalid(fmt::format("filter: max acceleration must be > 0, got {}", limits.max_acceleration));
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
  const auto ring_for = [](std::size_t capacity) { return step::ring_for(capacity, kMaxRingEntries); };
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
  const std::size_t ring_size = ring_for(capacity_);
  const std::size_t block = step::block_for(ring_size);

  step::isf_config& c = core_->cfg;
  c.ts = ts_;
  c.dual = dual_;
  c.estop = estop_;
  c.balanced = policy_ == ChangePolicy::kBalanced;
  // The maneuver invariant needs a ZO pipeline to steer; the seed's literal rule stays literal.
  c.guard = dual_ && !estop_ && c.balanced && config.guard;
  c.max_command = config.max_command;
  c.capacity = static_cast<std::int64_t>(capacity_);
  c.ring_mask = static_cast<std::int64_t>(ring_size - 1);
  c.block = static_cast<std::int32_t>(block);
  c.blocks = static_cast<std::int32_t>(ring_size / block);
  // The jitter window looks back in the ring: at most the capacity.
  c.jitter_window = std::min<std::int64_t>(static_cast<std::int64_t>(std::llround(config.jitter_window_s / ts_)),
                                           static_cast<std::int64_t>(capacity_));
  c.dip_return_fraction = config.dip_return_fraction;
  c.reserve = config.guard_reserve;
  c.limit_velocity = std::isfinite(limits.max_velocity);
  c.limit_acceleration = std::isfinite(limits.max_acceleration);
  c.clamp = limits.clamp;
  c.max_velocity = limits.max_velocity;
  c.max_acceleration = limits.max_acceleration;

  core_->ring_size = ring_size;
  core_->blocks = ring_size / block;
  core_->rings.assign(5 * ring_size + 3 * core_->blocks, 0.0);
  core_->point();
  core_->st.accel.active = to_step(shapers.accel);
  core_->st.decel.active = to_step(shapers.decel);
  reset();
}

OperatorFilter::OperatorFilter(const OperatorFilter& o)
    : core_(std::make_unique<Core>(*o.core_)),
      ts_(o.ts_),
      dual_(o.dual_),
      estop_(o.estop_),
      policy_(o.policy_),
      predict_(o.predict_),
      capacity_(o.capacity_),
      settled_(o.settled_),
      slots_(o.slots_),
      back_(o.back_),
      front_(o.front_),
      middle_(o.middle_),
      busy_(o.busy_) {
  core_->point();
}

OperatorFilter& OperatorFilter::operator=(const OperatorFilter& o) {
  if (this != &o) *this = OperatorFilter(o);
  return *this;
}

OperatorFilter::OperatorFilter(OperatorFilter&&) noexcept = default;
OperatorFilter& OperatorFilter::operator=(OperatorFilter&&) noexcept = default;
OperatorFilter::~OperatorFilter() = default;

void OperatorFilter::reset() noexcept {
  step::isf_reset(&core_->st, &core_->cfg);
  settled_ = false;
  busy_.store(core_->st.pending, std::memory_order_relaxed);
}

bool OperatorFilter::valid_for(const DigitalShaper& s, std::size_t capacity) noexcept {
  return s.taps() >= 1 && s.taps() <= DigitalShaper::kMaxTaps && s.max_delay() <= capacity &&
         std::abs(s.gain() - 1.0) <= DigitalShaper::kGainTolerance;
}

// ---- retuning handoff (SPSC triple buffer) -------------------------------------------------------

Status OperatorFilter::retune(const Prepared& shapers) noexcept {
  if (!valid_for(shapers.accel, capacity_) || !valid_for(shapers.decel, capacity_)) return Status::kRetuneRejected;
  slots_[back_] = shapers;
  back_ = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel) & ~kFresh;
  return busy_.load(std::memory_order_relaxed) ? Status::kRetunePending : Status::kOk;
}

// The latest retune becomes the step's pending one (held until the switch in flight ends).
void OperatorFilter::take_handoff() noexcept {
  if (!(middle_.load(std::memory_order_acquire) & kFresh)) return;
  front_ = middle_.exchange(front_, std::memory_order_acq_rel) & ~kFresh;
  step::isf_state& st = core_->st;
  st.pending_accel = to_step(slots_[front_].accel);
  st.pending_decel = to_step(slots_[front_].decel);
  st.pending = true;
}

// ---- the update ----------------------------------------------------------------------------------

Status OperatorFilter::update(double command, FilterOutput& out) noexcept {
  take_handoff();
  step::isf_state& st = core_->st;
  const step::isf_config& c = core_->cfg;
  out.velocity = step::isf_step(&st, &c, command);
  busy_.store(st.busy, std::memory_order_relaxed);
  settled_ = st.settled;
  out.ideal_velocity = st.last_ideal;
  out.position = st.position + st.position_comp;
  out.predicted_stop = predict_ ? step::isf_predicted_stop(&st, &c) : std::numeric_limits<double>::quiet_NaN();
  // The prediction may flag itself an estimate (a release the guard cannot split within its bound).
  out.status = static_cast<Status>(st.status | st.prediction_status);
  return out.status;
}

double OperatorFilter::predicted_stop() noexcept {
  take_handoff();
  return step::isf_predicted_stop(&core_->st, &core_->cfg);
}

Status OperatorFilter::prediction_status() const noexcept {
  return static_cast<Status>(core_->st.prediction_status);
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
