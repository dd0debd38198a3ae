#include "inshape/filter.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "detail/check.hpp"

namespace inshape {

DigitalShaper DigitalShaper::from(const Shaper& shaper, double sample_period, const Mode& mode) {
  const Shaper d = shaper.digitized(sample_period, mode, DigitizeMethod::kSplitKeepMode);
  if (d.size() > kMaxTaps)
    detail::invalid(fmt::format("filter: the digitized shaper has {} taps, more than the {} a DigitalShaper holds",
                                d.size(), kMaxTaps));
  DigitalShaper out;
  out.taps = d.size();
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double k = std::round(d[i].time / sample_period);
    if (k > 4e9) detail::invalid("filter: shaper longer than 4e9 samples");
    out.amplitude[i] = d[i].amplitude;
    out.delay[i] = static_cast<std::uint32_t>(k);
    out.max_delay = std::max(out.max_delay, out.delay[i]);
    out.gain += out.amplitude[i];
    out.moment += out.amplitude[i] * k;
  }
  return out;
}

DigitalShaper DigitalShaper::identity() {
  DigitalShaper out;
  out.taps = 1;
  out.amplitude[0] = 1.0;
  out.gain = 1.0;
  return out;
}

OperatorFilter::Prepared OperatorFilter::prepare(const Shaper& accel, const std::optional<Shaper>& decel,
                                                 const Mode& mode) const {
  Prepared p{DigitalShaper::from(accel, ts_, mode), DigitalShaper::identity()};
  if (decel) p.decel = DigitalShaper::from(*decel, ts_, mode);
  return p;
}

OperatorFilter::OperatorFilter(const FilterConfig& config)
    : ts_(config.sample_period), dual_(config.decel_shaper.has_value() || config.estop), limits_(config.limits) {
  detail::require_positive(config.sample_period, "filter: sample period [s]");
  if (config.estop && config.decel_shaper)
    detail::invalid("filter: E-stop mode leaves the deceleration unshaped; give no deceleration shaper with it");
  if (!(limits_.max_velocity > 0) || std::isnan(limits_.max_velocity))
    detail::invalid(fmt::format("filter: max velocity must be > 0, got {}", limits_.max_velocity));
  if (!(limits_.max_acceleration > 0) || std::isnan(limits_.max_acceleration))
    detail::invalid(fmt::format("filter: max acceleration must be > 0, got {}", limits_.max_acceleration));
  detail::require_range(config.max_shaper_duration_s, "filter: max shaper duration [s]", 0.0, 1e7);
  const Prepared shapers = prepare(config.accel_shaper, config.decel_shaper, config.mode);
  const double wanted = std::ceil(config.max_shaper_duration_s / ts_) + 4;
  if (wanted > 5e7) detail::invalid(fmt::format("filter: capacity of {} samples is too large", wanted));
  capacity_ = std::max<std::size_t>({shapers.accel.max_delay, shapers.decel.max_delay, static_cast<std::size_t>(wanted)});
  ring_size_ = 1;
  while (ring_size_ < capacity_ + 2) ring_size_ *= 2;
  ring_mask_ = ring_size_ - 1;
  accel_u_.assign(ring_size_, 0.0);
  decel_u_.assign(ring_size_, 0.0);
  accel_p_.assign(ring_size_, 0.0);
  decel_p_.assign(ring_size_, 0.0);
  accel_.active = shapers.accel;
  decel_.active = shapers.decel;
}

void OperatorFilter::reset() noexcept {
  std::fill(accel_u_.begin(), accel_u_.end(), 0.0);
  std::fill(decel_u_.begin(), decel_u_.end(), 0.0);
  std::fill(accel_p_.begin(), accel_p_.end(), 0.0);
  std::fill(decel_p_.begin(), decel_p_.end(), 0.0);
  accel_.switching = decel_.switching = false;
  accel_.level = decel_.level = 0.0;
  k_ = -1;
  last_command_ = last_output_ = position_ = 0.0;
  pending_ = false;
}

// Ring access by absolute sample index. The ring is longer than any delay, so an index before the
// start (negative: two's complement under the mask) lands on a slot not yet written, still zero.
double OperatorFilter::value(const std::vector<double>& ring, std::int64_t index) const noexcept {
  return ring[static_cast<std::uint64_t>(index) & ring_mask_];
}

double OperatorFilter::shaped(const Pipeline& p, const std::vector<double>& u, std::int64_t k) const noexcept {
  double y = 0.0;
  if (!p.switching) {
    for (std::size_t j = 0; j < p.active.taps; ++j) y += p.active.amplitude[j] * value(u, k - p.active.delay[j]);
    return y;
  }
  // Changes up to the switch (U frozen at switch_index) finish through the retiring shaper; later
  // changes (U minus its frozen part) go through the active one.
  const std::int64_t ks = p.switch_index;
  for (std::size_t j = 0; j < p.retiring.taps; ++j) {
    const std::int64_t i = k - p.retiring.delay[j];
    y += p.retiring.amplitude[j] * (i >= ks ? p.u_at_switch : value(u, i));
  }
  for (std::size_t j = 0; j < p.active.taps; ++j) {
    const std::int64_t i = k - p.active.delay[j];
    const double ui = value(u, i);
    y += p.active.amplitude[j] * (ui - (i >= ks ? p.u_at_switch : ui));
  }
  return y;
}

// sum_{m > k} (y_p[m] - U_final) when U stays at final_level after k: for a tap of delay d this is
// the window sum of (U[i] - U_final) over i in (k - d, k], from prefix sums.
double OperatorFilter::future_sum(const Pipeline& p, const std::vector<double>& ps, std::int64_t k,
                                  double final_level) const noexcept {
  const double pk = value(ps, k);
  double s = 0.0;
  if (!p.switching) {
    // sum_j a_j ((P[k] - P[k - d_j]) - d_j U_f) = gain P[k] - sum_j a_j P[k - d_j] - moment U_f.
    double lagged = 0.0;
    for (std::size_t j = 0; j < p.active.taps; ++j) lagged += p.active.amplitude[j] * value(ps, k - p.active.delay[j]);
    return p.active.gain * pk - lagged - p.active.moment * final_level;
  }
  const std::int64_t ks = p.switch_index;
  const double us = p.u_at_switch;
  auto frozen_window = [&](std::uint32_t d) {  // sum of U[min(i, ks)] over i in (k - d, k]
    const std::int64_t lo = k + 1 - d;
    if (lo > ks) return d * us;
    return (p.p_at_switch - value(ps, lo - 1)) + static_cast<double>(k - ks) * us;
  };
  for (std::size_t j = 0; j < p.retiring.taps; ++j) {
    const std::uint32_t d = p.retiring.delay[j];
    s += p.retiring.amplitude[j] * (frozen_window(d) - d * us);
  }
  for (std::size_t j = 0; j < p.active.taps; ++j) {
    const std::uint32_t d = p.active.delay[j];
    const double window = (pk - value(ps, k - d)) - frozen_window(d);
    s += p.active.amplitude[j] * (window - d * (final_level - us));
  }
  return s;
}

void OperatorFilter::start_switch(Pipeline& p, const DigitalShaper& next, std::int64_t k,
                                  const std::vector<double>& ps) noexcept {
  p.retiring = p.active;
  p.active = next;
  p.switching = true;
  p.switch_index = k;
  p.u_at_switch = p.level;
  p.p_at_switch = value(ps, k);
}

Status OperatorFilter::retune(const Prepared& shapers) noexcept {
  if (shapers.accel.max_delay > capacity_ || shapers.decel.max_delay > capacity_ || shapers.accel.taps == 0 ||
      shapers.decel.taps == 0)
    return Status::kRetuneRejected;
  pending_shapers_ = shapers;
  pending_ = true;
  return accel_.switching || decel_.switching ? Status::kRetunePending : Status::kOk;
}

Status OperatorFilter::update(double command, FilterOutput& out) noexcept {
  Status status = Status::kOk;
  if (!std::isfinite(command)) {
    status |= Status::kInvalidCommand;
    command = last_command_;
  }
  // Switches in flight end once no tap can still see the frozen history.
  for (Pipeline* p : {&accel_, &decel_})
    if (p->switching && k_ - p->switch_index > static_cast<std::int64_t>(std::max(p->retiring.max_delay, p->active.max_delay)))
      p->switching = false;
  if (pending_) {
    if (accel_.switching || decel_.switching) {
      status |= Status::kRetunePending;
    } else {
      start_switch(accel_, pending_shapers_.accel, k_, accel_p_);
      if (dual_) start_switch(decel_, pending_shapers_.decel, k_, decel_p_);
      pending_ = false;
    }
  }

  // Split the change: growing |v| accelerates, shrinking decelerates, a reversal does both.
  const double prev = last_command_;
  double d_accel = 0.0, d_decel = 0.0;
  if (!dual_) d_accel = command - prev;
  else if (prev * command < 0.0) d_decel = -prev, d_accel = command;
  else if (std::abs(command) >= std::abs(prev)) d_accel = command - prev;
  else d_decel = command - prev;
  last_command_ = command;

  ++k_;
  const std::size_t slot = static_cast<std::uint64_t>(k_) & ring_mask_;
  accel_.level += d_accel;
  decel_.level += d_decel;
  accel_u_[slot] = accel_.level;
  decel_u_[slot] = decel_.level;
  accel_p_[slot] = value(accel_p_, k_ - 1) + accel_.level;
  decel_p_[slot] = value(decel_p_, k_ - 1) + decel_.level;

  const double ideal = shaped(accel_, accel_u_, k_) + (dual_ ? shaped(decel_, decel_u_, k_) : 0.0);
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
  last_output_ = y;
  position_ += ts_ * y;

  // Release now: the command goes to 0 at the next sample, a decelerating change of -command.
  double future = 0.0;
  if (dual_) {
    future = future_sum(accel_, accel_p_, k_, accel_.level) + future_sum(decel_, decel_p_, k_, decel_.level - command);
  } else {
    future = future_sum(accel_, accel_p_, k_, accel_.level - command);
  }
  out.velocity = y;
  out.ideal_velocity = ideal;
  out.position = position_;
  out.predicted_stop = position_ + ts_ * future;
  out.status = status;
  return status;
}

Status OperatorFilter::update(std::span<const double> commands, std::span<FilterOutput> out) noexcept {
  if (commands.size() != out.size()) return Status::kSizeMismatch;
  Status all = Status::kOk;
  for (std::size_t i = 0; i < commands.size(); ++i) all |= update(commands[i], out[i]);
  return all;
}

}  // namespace inshape
