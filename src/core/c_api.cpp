// The C API (include/inshape/inshape.h) over the C++ library: every entry point that can throw
// catches at the boundary and turns the exception into an error code and a thread-local message.
// Built into inshape::core: the filter needs no solver. Shaper names go through a registry
// (detail/c_api_registry.hpp): the core families, or the full vocabulary once the umbrella library
// is loaded.
#include "inshape/inshape.h"

#include <atomic>
#include <cmath>
#include <cstring>
#include <exception>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "inshape/analysis.hpp"
#include "inshape/error.hpp"
#include "core/detail/c_api_registry.hpp"
#include "inshape/registry.hpp"
#include "inshape/filter.hpp"

// The C status bits are the C++ ones.
static_assert(INSHAPE_STATUS_VELOCITY_LIMIT == unsigned(inshape::Status::kVelocityLimit));
static_assert(INSHAPE_STATUS_ACCELERATION_LIMIT == unsigned(inshape::Status::kAccelerationLimit));
static_assert(INSHAPE_STATUS_INVALID_COMMAND == unsigned(inshape::Status::kInvalidCommand));
static_assert(INSHAPE_STATUS_RETUNE_PENDING == unsigned(inshape::Status::kRetunePending));
static_assert(INSHAPE_STATUS_RETUNE_REJECTED == unsigned(inshape::Status::kRetuneRejected));
static_assert(INSHAPE_STATUS_SIZE_MISMATCH == unsigned(inshape::Status::kSizeMismatch));
static_assert(INSHAPE_STATUS_COMMAND_OUT_OF_RANGE == unsigned(inshape::Status::kCommandOutOfRange));
static_assert(INSHAPE_STATUS_PREDICTION_ESTIMATE == unsigned(inshape::Status::kPredictionEstimate));
static_assert(INSHAPE_STATUS_DIRECTION_HELD == unsigned(inshape::Status::kDirectionHeld));
static_assert(sizeof(inshape_output) >= 4 * sizeof(double) + sizeof(uint32_t));

struct inshape_filter {
  inshape::OperatorFilter filter;
  bool estop;
};

namespace {

thread_local std::string g_error;

// The C API's one table of field names: the library's FilterConfig field (filter_config.hpp) ->
// the inshape_filter_config member (inshape.h) that sets it. An InvalidArgument about a field is
// reported under the C name (a field without a row is its own member name); tests/test_c_api.c
// checks a bad value of each.
struct CName {
  const char* field;
  const char* c_name;
};
constexpr CName kCNames[] = {
    {"mode", "frequency_hz"},
    {"accel_shaper", "accel"},
    {"decel_shaper", "decel"},
};

std::string c_message(const inshape::InvalidArgument& e) {
  for (const CName& n : kCNames)
    if (e.field == n.field) return e.renamed(n.c_name);
  return e.what();
}

std::atomic<inshape::detail::RegistryGetter> g_registry{nullptr};

const inshape::ShaperRegistry& c_api_registry() {
  const auto get = g_registry.load(std::memory_order_acquire);
  return get ? get() : inshape::family_registry();
}

inshape_error fail(inshape_error code, const std::string& message) {
  g_error = message;
  return code;
}

// Runs f, mapping exceptions to codes (the same split as the CLI's exit codes).
template <class F>
inshape_error guarded(F&& f) noexcept {
  try {
    g_error.clear();
    return f();
  } catch (const inshape::InvalidArgument& e) {
    return fail(INSHAPE_ERROR_INVALID_ARGUMENT, c_message(e));
  } catch (const std::invalid_argument& e) {
    return fail(INSHAPE_ERROR_INVALID_ARGUMENT, e.what());
  } catch (const inshape::DesignError& e) {
    return fail(INSHAPE_ERROR_DESIGN_FAILED, e.what());
  } catch (const std::bad_alloc&) {
    return fail(INSHAPE_ERROR_INTERNAL, "out of memory");
  } catch (const std::exception& e) {
    return fail(INSHAPE_ERROR_INTERNAL, e.what());
  } catch (...) {
    return fail(INSHAPE_ERROR_INTERNAL, "unknown error");
  }
}

// `field`: the library's name of the shaper (accel_shaper, decel_shaper; "shaper" elsewhere).
inshape::Shaper to_shaper(const inshape_impulses& s, const char* field) {
  const std::string count = std::to_string(s.count);
  if (s.count == 0 || s.amplitudes == nullptr || s.times == nullptr)
    throw inshape::InvalidArgument(field, count, "1 to 100000 impulses",
                                   fmt::format("no impulses (count {}, amplitudes and times must be non-NULL)", s.count));
  if (s.count > 100000)
    throw inshape::InvalidArgument(field, count, "1 to 100000 impulses", fmt::format("{} impulses; at most 100000", s.count));
  try {
    return inshape::Shaper(std::span<const double>(s.amplitudes, s.count), std::span<const double>(s.times, s.count));
  } catch (const std::invalid_argument& e) {
    throw inshape::InvalidArgument(field, count, "impulses with finite amplitudes and non-decreasing times", e.what());
  }
}

void convert(const inshape::FilterOutput& o, inshape_output& out) {
  out.velocity = o.velocity;
  out.ideal_velocity = o.ideal_velocity;
  out.position = o.position;
  out.predicted_stop = o.predicted_stop;
  out.status = static_cast<uint32_t>(o.status);
}

}  // namespace

namespace inshape::detail {
void set_c_api_registry(RegistryGetter get) noexcept { g_registry.store(get, std::memory_order_release); }
}  // namespace inshape::detail

extern "C" {

const char* inshape_last_error(void) { return g_error.c_str(); }

void inshape_filter_config_init(inshape_filter_config* c) {
  if (c == nullptr) return;
  const inshape::FilterConfig d;
  std::memset(c, 0, sizeof *c);
  c->sample_period = d.sample_period;
  c->frequency_hz = NAN;  // required (FilterConfig::mode has no default): create refuses it unset
  c->damping = 0.0;
  c->estop = 0;
  c->policy = INSHAPE_POLICY_BALANCED;
  c->guard = d.guard ? 1 : 0;
  c->guard_reserve = d.guard_reserve;
  c->predict = d.predict ? 1 : 0;
  c->jitter_window_s = d.jitter_window_s;
  c->dip_return_fraction = d.dip_return_fraction;
  c->max_shaper_duration_s = d.max_shaper_duration_s;
  c->max_command = d.max_command;
  c->max_velocity = d.limits.max_velocity;
  c->max_acceleration = d.limits.max_acceleration;
  c->clamp = d.limits.clamp ? 1 : 0;
}

inshape_error inshape_filter_create(const inshape_filter_config* c, inshape_filter** out) {
  if (out != nullptr) *out = nullptr;
  return guarded([&] {
    if (c == nullptr || out == nullptr) return fail(INSHAPE_ERROR_INVALID_ARGUMENT, "inshape_filter_create: config and out must be non-NULL");
    // A C caller may store any int in the enum; reading it as the C++ enum type would be undefined
    // for values outside its range (UBSan: "not a valid value"), so read the int it holds.
    int policy = 0;
    static_assert(sizeof(policy) == sizeof(c->policy));
    std::memcpy(&policy, &c->policy, sizeof policy);
    if (policy != INSHAPE_POLICY_BALANCED && policy != INSHAPE_POLICY_PAPER)
      return fail(INSHAPE_ERROR_INVALID_ARGUMENT, fmt::format("policy: {} is not INSHAPE_POLICY_BALANCED (0) or INSHAPE_POLICY_PAPER (1)", policy));
    // Every field of the schema (filter_config.hpp); the library validates them all.
    inshape::FilterConfig config;
    config.sample_period = c->sample_period;
    if (!std::isnan(c->frequency_hz)) {
      try {
        config.mode = inshape::Mode(c->frequency_hz, c->damping);
      } catch (const std::invalid_argument& e) {
        throw inshape::InvalidArgument("mode", fmt::format("{} Hz, damping {}", c->frequency_hz, c->damping),
                                       "a frequency in [1e-12, 1e12] Hz and a damping in [0, 1)", e.what());
      }
    }
    config.accel_shaper = to_shaper(c->accel, "accel_shaper");
    if (c->decel.count > 0) config.decel_shaper = to_shaper(c->decel, "decel_shaper");
    config.estop = c->estop != 0;
    config.policy = policy == INSHAPE_POLICY_PAPER ? inshape::ChangePolicy::kPaper : inshape::ChangePolicy::kBalanced;
    config.jitter_window_s = c->jitter_window_s;
    config.dip_return_fraction = c->dip_return_fraction;
    config.guard = c->guard != 0;
    config.guard_reserve = c->guard_reserve;
    config.predict = c->predict != 0;
    config.max_shaper_duration_s = c->max_shaper_duration_s;
    config.max_command = c->max_command;
    config.limits.max_velocity = c->max_velocity;
    config.limits.max_acceleration = c->max_acceleration;
    config.limits.clamp = c->clamp != 0;
    *out = new inshape_filter{inshape::OperatorFilter(config), config.estop};
    return INSHAPE_OK;
  });
}

void inshape_filter_destroy(inshape_filter* f) { delete f; }

uint32_t inshape_filter_update(inshape_filter* f, double command, inshape_output* out) {
  if (f == nullptr || out == nullptr) return INSHAPE_STATUS_SIZE_MISMATCH;
  inshape::FilterOutput o;
  const inshape::Status s = f->filter.update(command, o);
  convert(o, *out);
  return static_cast<uint32_t>(s);
}

uint32_t inshape_filter_update_block(inshape_filter* f, const double* commands, inshape_output* out, size_t n) {
  if (f == nullptr || ((commands == nullptr || out == nullptr) && n > 0)) return INSHAPE_STATUS_SIZE_MISMATCH;
  uint32_t all = 0;
  for (size_t i = 0; i < n; ++i) all |= inshape_filter_update(f, commands[i], &out[i]);
  return all;
}

double inshape_filter_predicted_stop(inshape_filter* f) { return f == nullptr ? NAN : f->filter.predicted_stop(); }

uint32_t inshape_filter_prediction_status(const inshape_filter* f) {
  return f == nullptr ? 0u : static_cast<uint32_t>(f->filter.prediction_status());
}

void inshape_filter_reset(inshape_filter* f) {
  if (f != nullptr) f->filter.reset();
}

double inshape_filter_sample_period(const inshape_filter* f) { return f == nullptr ? NAN : f->filter.sample_period(); }

size_t inshape_filter_capacity(const inshape_filter* f) { return f == nullptr ? 0 : f->filter.capacity_samples(); }

inshape_error inshape_filter_retune(inshape_filter* f, inshape_impulses accel, inshape_impulses decel, double frequency_hz,
                                    double damping, uint32_t* status) {
  if (status != nullptr) *status = 0;
  return guarded([&] {
    if (f == nullptr) return fail(INSHAPE_ERROR_INVALID_ARGUMENT, "inshape_filter_retune: filter is NULL");
    const inshape::Mode mode(frequency_hz, damping);
    std::optional<inshape::Shaper> d;
    if (decel.count > 0) {
      d = to_shaper(decel, "decel_shaper");  // prepare() refuses one an E-stop or single-mode filter has none of
    }
    const auto prepared = f->filter.prepare(to_shaper(accel, "accel_shaper"), d, mode);
    const inshape::Status s = f->filter.retune(prepared);
    if (status != nullptr) *status = static_cast<uint32_t>(s);
    if (inshape::has(s, inshape::Status::kRetuneRejected))
      return fail(INSHAPE_ERROR_INVALID_ARGUMENT,
                  fmt::format("retune: the new shapers need {} samples of delay, more than the filter's capacity of {} "
                              "(set max_shaper_duration_s at creation)",
                              std::max(prepared.accel.max_delay(), prepared.decel.max_delay()), f->filter.capacity_samples()));
    return INSHAPE_OK;
  });
}

inshape_error inshape_residual_vibration(inshape_impulses shaper, double frequency_hz, double damping, double* out) {
  return guarded([&] {
    if (out == nullptr) return fail(INSHAPE_ERROR_INVALID_ARGUMENT, "inshape_residual_vibration: out is NULL");
    *out = inshape::residual_vibration(to_shaper(shaper, "shaper"), inshape::Mode(frequency_hz, damping));
    return INSHAPE_OK;
  });
}

inshape_error inshape_design_named(const char* name, double frequency_hz, double damping, double* amplitudes, double* times,
                                   size_t capacity, size_t* count) {
  return guarded([&] {
    if (name == nullptr || count == nullptr)
      return fail(INSHAPE_ERROR_INVALID_ARGUMENT, "inshape_design_named: name and count must be non-NULL");
    *count = 0;
    // NULL arrays with capacity 0 ask for the count (BUFFER_TOO_SMALL below); with a capacity they
    // are a caller's bug, not a small buffer (second tester's finding 35).
    if (capacity > 0 && (amplitudes == nullptr || times == nullptr))
      return fail(INSHAPE_ERROR_INVALID_ARGUMENT,
                  fmt::format("inshape_design_named: amplitudes and times must be non-NULL when capacity > 0 (got capacity "
                              "{}; capacity 0 with NULL arrays asks for the count)", capacity));
    const inshape::Shaper s = c_api_registry().parse(name, inshape::Mode(frequency_hz, damping));
    *count = s.size();
    if (capacity < s.size() || amplitudes == nullptr || times == nullptr)
      return fail(INSHAPE_ERROR_BUFFER_TOO_SMALL,
                  fmt::format("inshape_design_named: '{}' has {} impulses; the arrays hold {}", name, s.size(), capacity));
    for (std::size_t i = 0; i < s.size(); ++i) {
      amplitudes[i] = s[i].amplitude;
      times[i] = s[i].time;
    }
    return INSHAPE_OK;
  });
}

}  // extern "C"
