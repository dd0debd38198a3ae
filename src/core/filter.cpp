#include "inshape/filter.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include <fmt/format.h>

#include "detail/check.hpp"
#include "inshape/error.hpp"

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
    detail::invalid("delays", std::to_string(delays.size()), fmt::format("{} delays, one per amplitude", amplitudes.size()),
                    fmt::format("{} amplitudes but {} delays", amplitudes.size(), delays.size()));
  if (amplitudes.empty() || amplitudes.size() > kMaxTaps)
    detail::invalid("amplitudes", std::to_string(amplitudes.size()), fmt::format("1 to {} taps", kMaxTaps),
                    fmt::format("{} taps; allowed 1 to {}", amplitudes.size(), kMaxTaps));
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
      detail::invalid("amplitudes", detail::value_text(amplitude_[i]), "finite amplitudes",
                      fmt::format("amplitude {} is {}", i + 1, amplitude_[i]));
    gain_ += amplitude_[i];
    moment_ += amplitude_[i] * delay_[i];
    abs_sum_ += std::abs(amplitude_[i]);
    max_delay_ = std::max(max_delay_, delay_[i]);
    order[i] = i;
  }
  if (std::abs(gain_ - 1.0) > kGainTolerance)
    detail::invalid("amplitudes", fmt::format("{:.17g}", gain_), fmt::format("amplitudes summing to 1 (within {:g})", kGainTolerance),
                    fmt::format("the amplitudes sum to {:.17g}; they must sum to 1 (within {:g}), "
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
    detail::invalid("shaper", fmt::format("{:.17g}", shaper.sum()), fmt::format("amplitudes summing to 1 (within {:g})", kGainTolerance),
                    fmt::format("the shaper's amplitudes sum to {:.17g}; a filter shaper must sum to 1 "
                                "(within {:g}), or the output settles at that multiple of the command "
                                "(Shaper::normalized() divides by the sum)",
                                shaper.sum(), kGainTolerance));
  const Shaper d = shaper.digitized(sample_period, mode, DigitizeMethod::kSplitKeepMode);
  if (d.size() > kMaxTaps)
    detail::invalid("shaper", std::to_string(d.size()), fmt::format("at most {} taps once digitized", kMaxTaps),
                    fmt::format("the digitized shaper has {} taps, more than the {} a DigitalShaper holds (the "
                                "real-time filter's limit; an impulse between samples takes two taps, so at most "
                                "about 32 impulses: e.g. zvdn with a lower n)",
                                d.size(), kMaxTaps));
  DigitalShaper out;
  out.taps_ = d.size();
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double k = std::round(d[i].time / sample_period);
    if (k > 4e9)
      detail::invalid("shaper", detail::value_text(d[i].time), "a duration of at most 4e9 samples",
                      "the shaper is longer than 4e9 samples");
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

// ---- the configuration's schema ------------------------------------------------------------------

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The one table of FilterConfig's fields (filter_config.hpp). The ranges are the filter's: beyond
// them the step's arithmetic is not meaningful (a window or duration in samples past 2^53, a
// fraction above 1) or a limit is not a limit.
constexpr FilterConfigKey kKeys[] = {
    // name, kind, range, default, required (what each field is: filter_config.hpp, FilterConfig)
    {"sample_period", FilterFieldKind::kNumber, 0, kInf, true, true, 0.001},
    {"mode", FilterFieldKind::kMode, 0, 0, false, false, std::numeric_limits<double>::quiet_NaN(), true},
    {"accel_shaper", FilterFieldKind::kShaper, 0, 0, false, false,
     std::numeric_limits<double>::quiet_NaN(), true},
    {"decel_shaper", FilterFieldKind::kShaper},
    {"estop", FilterFieldKind::kFlag, 0, 1, false, false, 0},
    {"policy", FilterFieldKind::kPolicy},
    {"jitter_window_s", FilterFieldKind::kNumber, 0, 1e4, false, false, 0.25},
    {"dip_return_fraction", FilterFieldKind::kNumber, 0, 1, false, false, 0.25},
    {"guard", FilterFieldKind::kFlag, 0, 1, false, false, 1},
    {"guard_reserve", FilterFieldKind::kNumber, 0, 1, false, false, 0},
    {"predict", FilterFieldKind::kFlag, 0, 1, false, false, 1},
    {"max_shaper_duration_s", FilterFieldKind::kNumber, 0, 1e7, false, false, 0},
    {"max_command", FilterFieldKind::kNumber, 0, 1e100, false, false, 0},  // 0: command_limit()
    {"max_velocity", FilterFieldKind::kNumber, 0, kInf, true, false, kInf},
    {"max_acceleration", FilterFieldKind::kNumber, 0, kInf, true, false, kInf},
    {"clamp", FilterFieldKind::kFlag, 0, 1, false, false, 0},
};

std::string number_text(double v) { return fmt::format("{}", v); }

double* number_slot(FilterConfig& c, std::string_view name) {
  if (name == "sample_period") return &c.sample_period;
  if (name == "jitter_window_s") return &c.jitter_window_s;
  if (name == "dip_return_fraction") return &c.dip_return_fraction;
  if (name == "guard_reserve") return &c.guard_reserve;
  if (name == "max_shaper_duration_s") return &c.max_shaper_duration_s;
  if (name == "max_command") return &c.max_command;
  if (name == "max_velocity") return &c.limits.max_velocity;
  if (name == "max_acceleration") return &c.limits.max_acceleration;
  return nullptr;
}
bool* flag_slot(FilterConfig& c, std::string_view name) {
  if (name == "estop") return &c.estop;
  if (name == "guard") return &c.guard;
  if (name == "predict") return &c.predict;
  if (name == "clamp") return &c.limits.clamp;
  return nullptr;
}

bool in_range(const FilterConfigKey& k, double v) {
  // An infinite end is open and unbounded; infinity itself is a value only where it means "none".
  const bool finite_ok = std::isfinite(v) || (std::isinf(k.max) && !k.max_open && v == kInf);
  return finite_ok && (k.min_open ? v > k.min : v >= k.min) && (k.max_open ? v < k.max : v <= k.max);
}

}  // namespace

std::span<const FilterConfigKey> filter_config_keys() { return kKeys; }

double command_limit(const FilterConfig& config) {
  if (config.max_command > 0) return config.max_command;
  const double v = config.limits.max_velocity;
  return std::isfinite(v) && v > 0 ? std::min(v, kCommandBound) : kCommandBound;
}

const FilterConfigKey& filter_config_key(std::string_view name) {
  for (const FilterConfigKey& k : kKeys)
    if (k.name == name) return k;
  throw InvalidArgument("filter_config_key", std::string(name), "a FilterConfig field",
                        fmt::format("'{}' is not a FilterConfig field", name));
}

std::string allowed_values(const FilterConfigKey& k) {
  switch (k.kind) {
    case FilterFieldKind::kFlag: return "true or false";
    case FilterFieldKind::kPolicy: return "balanced or paper";
    case FilterFieldKind::kMode: return "a mode (frequency in [1e-12, 1e12] Hz, damping in [0, 1))";
    case FilterFieldKind::kShaper: return "a shaper with amplitudes summing to 1";
    case FilterFieldKind::kNumber: break;
  }
  if (std::isinf(k.max) && !k.max_open)
    return fmt::format("a number {} {:g} (infinity: no limit)", k.min_open ? ">" : ">=", k.min);
  if (std::isinf(k.max)) return fmt::format("a finite number {} {:g}", k.min_open ? ">" : ">=", k.min);
  return fmt::format("a number in {}{:g}, {:g}{}", k.min_open ? "(" : "[", k.min, k.max, k.max_open ? ")" : "]");
}

double filter_field(const FilterConfig& config, std::string_view name) {
  FilterConfig& c = const_cast<FilterConfig&>(config);  // the slots are only read here
  if (const double* d = number_slot(c, name)) return *d;
  if (const bool* b = flag_slot(c, name)) return *b ? 1.0 : 0.0;
  throw InvalidArgument(std::string(filter_config_key(name).name), "", "a number or flag field",
                        "is not a number or flag field; set it as a member");
}

void set_filter_field(FilterConfig& config, std::string_view name, double value) {
  if (double* d = number_slot(config, name)) {
    *d = value;
    return;
  }
  if (bool* b = flag_slot(config, name)) {
    *b = value != 0.0;
    return;
  }
  throw InvalidArgument(std::string(filter_config_key(name).name), number_text(value), "a number or flag field",
                        "is not a number or flag field; set it as a member");
}

ChangePolicy change_policy_from_name(std::string_view name) {
  if (name == "balanced") return ChangePolicy::kBalanced;
  if (name == "paper") return ChangePolicy::kPaper;
  throw InvalidArgument("policy", std::string(name), "balanced or paper",
                        fmt::format("'{}' is not balanced or paper", name));
}

std::string_view change_policy_name(ChangePolicy policy) {
  return policy == ChangePolicy::kPaper ? "paper" : "balanced";
}

void validate_filter_config(const FilterConfig& config) {
  FilterConfig& c = const_cast<FilterConfig&>(config);  // number_slot only reads here
  for (const FilterConfigKey& k : kKeys)
    if (k.kind == FilterFieldKind::kNumber) {
      const double v = *number_slot(c, k.name);
      if (!in_range(k, v)) throw InvalidArgument(std::string(k.name), number_text(v), allowed_values(k));
    }
  if (!config.mode)
    throw InvalidArgument("mode", "", allowed_values(filter_config_key("mode")),
                          "is required: the mode the shapers are digitized for");
  if (config.policy != ChangePolicy::kPaper && config.policy != ChangePolicy::kBalanced)
    throw InvalidArgument("policy", std::to_string(static_cast<int>(config.policy)), "balanced or paper",
                          "is not a ChangePolicy");
  if (config.estop && config.decel_shaper)
    throw InvalidArgument("decel_shaper", "a shaper", "none with estop",
                          "E-stop mode leaves the deceleration unshaped; give no deceleration shaper with it");
  if (config.limits.clamp && std::isinf(config.limits.max_velocity) && std::isinf(config.limits.max_acceleration))
    throw InvalidArgument("clamp", "true", "true only with a finite max_velocity and/or max_acceleration",
                          "needs a drive limit to clamp to (a finite maximum velocity and/or acceleration)");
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
    throw InvalidArgument("decel_shaper", "a shaper", "none for this filter",
                          estop_ ? "an E-stop filter keeps its deceleration unshaped; give none"
                                 : "a single-mode filter has none; give none");
  if (!decel && dual_ && !estop_)
    throw InvalidArgument("decel_shaper", "", "a shaper", "a dual-mode filter needs one for the retune");
  // Each shaper digitized once; a failure names the shaper it is about.
  const auto digitize = [&](const Shaper& s, const char* field) {
    try {
      return DigitalShaper::from(s, ts_, mode);
    } catch (const InvalidArgument& e) {
      // DigitalShaper's own checks are about the shaper given: named as this filter's field.
      if (e.field == "shaper" || e.field == "amplitudes" || e.field == "delays")
        throw InvalidArgument(field, e.value, e.allowed, e.problem);
      throw;
    }
  };
  Prepared p{digitize(accel, "accel_shaper"), DigitalShaper::identity()};
  if (decel) p.decel = digitize(*decel, "decel_shaper");
  return p;
}

OperatorFilter::OperatorFilter(const FilterConfig& config)
    : core_(std::make_unique<Core>()),
      ts_(config.sample_period),
      dual_(config.decel_shaper.has_value() || config.estop),
      estop_(config.estop),
      policy_(config.policy),
      predict_(config.predict) {
  validate_filter_config(config);  // the one check of every field (filter_config.hpp's schema)
  const DriveLimits& limits = config.limits;
  initial_ = prepare(config.accel_shaper, config.decel_shaper, *config.mode);
  const Prepared& shapers = initial_;
  // The rings hold (shaper delay / Ts) samples: bound them before allocating, as the exported filters
  // are (src/export/describe.cpp), so a tiny sample period is a clear error, not a multi-GB
  // allocation (std::bad_alloc) or the OOM killer. 2^20 entries: 32 MiB for a dual filter.
  const auto ring_for = [](std::size_t capacity) { return step::ring_for(capacity, kMaxRingEntries); };
  const std::size_t shaper_span = std::max<std::size_t>(shapers.accel.max_delay(), shapers.decel.max_delay());
  if (ring_for(shaper_span) > kMaxRingEntries)
    throw InvalidArgument("sample_period", number_text(ts_), "a sample period the shapers span at most 2^20 samples of",
                          fmt::format("the shapers span {} samples of {:g} s, more than a ring of at most {} entries "
                                      "holds (use a longer sample period)",
                                      shaper_span, ts_, kMaxRingEntries));
  const double wanted = std::ceil(config.max_shaper_duration_s / ts_) + 4;
  if (wanted + 2 > static_cast<double>(kMaxRingEntries))
    throw InvalidArgument("max_shaper_duration_s", number_text(config.max_shaper_duration_s),
                          fmt::format("at most {} samples", kMaxRingEntries - 2),
                          fmt::format("{:g} s is {:.0f} samples of {:g} s; filters allow at most {} (a shorter "
                                      "duration or a longer sample period)",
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
  c.max_command = command_limit(config);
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
      initial_(o.initial_),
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
