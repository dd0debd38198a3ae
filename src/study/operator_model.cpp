// Virtual operators (operator_model.hpp).
#include "inshape/error.hpp"
#include "inshape/operator_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace inshape::study {

std::string_view operator_kind_name(OperatorKind kind) {
  switch (kind) {
    case OperatorKind::kRelease: return "release";
    case OperatorKind::kCreep: return "creep";
    case OperatorKind::kCorrector: return "corrector";
    case OperatorKind::kCrossover: return "crossover";
  }
  return "?";
}

OperatorKind operator_kind_from_name(std::string_view name) {
  for (OperatorKind k : {OperatorKind::kRelease, OperatorKind::kCreep, OperatorKind::kCorrector, OperatorKind::kCrossover})
    if (operator_kind_name(k) == name) return k;
  throw InvalidArgument("operator_model", std::string(name), "release, creep, corrector or crossover",
                        fmt::format("unknown operator model '{}'; known: release, creep, corrector, crossover", name));
}

namespace {
std::uint64_t splitmix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

// xoshiro256** (Blackman & Vigna), seeded through splitmix64: a fixed, portable sequence (the
// standard's distributions are implementation-defined, so the transforms are ours too).
Random::Random(std::uint64_t seed) {
  for (auto& s : state_) s = splitmix(seed);
}
std::uint64_t Random::next() {
  const std::uint64_t result = rotl(state_[1] * 5, 7) * 9, t = state_[1] << 17;
  state_[2] ^= state_[0], state_[3] ^= state_[1], state_[1] ^= state_[2], state_[0] ^= state_[3];
  state_[2] ^= t, state_[3] = rotl(state_[3], 45);
  return result;
}
double Random::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
double Random::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
double Random::normal() {
  const double u1 = 1.0 - uniform(), u2 = uniform();  // u1 in (0, 1]
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

OperatorTraits random_operator(OperatorKind kind, std::uint64_t seed, std::uint64_t index, double max_speed) {
  if (!(max_speed > 0) || !std::isfinite(max_speed))
    throw InvalidArgument("max_speed", fmt::format("{}", max_speed), "a finite number > 0 [m/s]");
  // One stream per (seed, kind, index): an operator does not change when N or the kinds do.
  Random r(seed * 0x100000001B3ull ^ (static_cast<std::uint64_t>(kind) + 1) * 0xC2B2AE3D27D4EB4Full ^ (index + 1) * 0x165667B19E3779F9ull);
  OperatorTraits t;
  t.kind = kind;
  t.reaction_time_s = r.uniform(0.15, 0.4);  // simple visual reaction times (issue 23's range)
  t.noise_m = r.uniform(0.0, 0.02);
  t.speed_mps = max_speed * r.uniform(0.6, 1.0);
  t.watches_payload = r.uniform() < 0.5;
  t.creep_distance_m = r.uniform(0.3, 0.8);
  t.creep_speed_mps = t.speed_mps * r.uniform(0.2, 0.4);
  t.patience_s = r.uniform(1.5, 4.0);
  // Below the pendulum's w_n (1.4 rad/s at 5 m): operators of a swinging load keep their loop slow.
  t.crossover_rad_s = r.uniform(0.3, 0.8);
  t.noise_seed = splitmix(seed) ^ (index * 0x9E3779B97F4A7C15ull) ^ static_cast<std::uint64_t>(kind);
  return t;
}

VirtualOperator::VirtualOperator(const OperatorTraits& traits, double start, double target, double sample_time,
                                 double tolerance, double settle_sway)
    : t_(traits), target_(target), ts_(sample_time), tol_(tolerance), sway_(settle_sway),
      dir_(target >= start ? 1.0 : -1.0), rng_(traits.noise_seed), last_seen_x_(start) {
  if (!(sample_time > 0)) throw InvalidArgument("sample_time", fmt::format("{}", sample_time), "a number > 0 [s]");
  if (!(traits.reaction_time_s >= 0) || traits.reaction_time_s > 10)
    throw InvalidArgument("reaction_time_s", fmt::format("{}", traits.reaction_time_s), "in [0, 10] s");
  const auto delay = static_cast<std::size_t>(std::lround(traits.reaction_time_s / sample_time));
  seen_x_.assign(delay + 1, start);
  seen_p_.assign(delay + 1, start);
  // Ornstein-Uhlenbeck noise sampled exactly: n' = a n + sigma sqrt(1 - a^2) xi keeps variance sigma^2.
  noise_a_ = std::exp(-sample_time / std::max(traits.noise_time_s, 1e-9));
  noise_b_ = traits.noise_m * std::sqrt(1.0 - noise_a_ * noise_a_);
  nx_ = traits.noise_m * rng_.normal();
  np_ = traits.noise_m * rng_.normal();
  if (t_.kind == OperatorKind::kCrossover) phase_ = Phase::kTrack;
}

double VirtualOperator::update(double trolley, double payload) {
  if (done_) return 0.0;
  // The delay line: what the operator sees now is the crane of reaction_time ago.
  seen_x_[head_] = trolley, seen_p_[head_] = payload;
  head_ = (head_ + 1) % seen_x_.size();
  nx_ = noise_a_ * nx_ + noise_b_ * rng_.normal();
  np_ = noise_a_ * np_ + noise_b_ * rng_.normal();
  // Motion is seen without the position noise (people see that a thing moves far better than where
  // it is): the trolley counts as still below 5 mm/s.
  const double moved = std::abs(seen_x_[head_] - last_seen_x_);
  last_seen_x_ = seen_x_[head_];
  still_for_ = moved < 0.005 * ts_ ? still_for_ + ts_ : 0.0;
  const double x = seen_x_[head_] + nx_, p = seen_p_[head_] + np_;
  const double watched = t_.watches_payload ? p : x;
  const double to_go = dir_ * (target_ - watched);  // > 0 before the target
  phase_time_ += ts_;
  auto enter = [this](Phase ph) { phase_ = ph, phase_time_ = 0; };
  switch (phase_) {
    case Phase::kDrive:
      if (t_.kind == OperatorKind::kCreep && to_go <= t_.creep_distance_m) {
        enter(Phase::kCreep);
        return dir_ * t_.creep_speed_mps;
      }
      if (to_go <= 0) {
        // The seed's operator: the command stops when the load (or trolley) is seen at the target.
        if (t_.kind == OperatorKind::kCorrector) {
          enter(Phase::kWait);
        } else {
          enter(Phase::kDone);
          done_ = true;
        }
        return 0.0;
      }
      return dir_ * t_.speed_mps;
    case Phase::kCreep:
      if (to_go <= 0) {
        enter(Phase::kDone);
        done_ = true;
        return 0.0;
      }
      return dir_ * t_.creep_speed_mps;
    case Phase::kWait: {
      // First the crane must be seen to stop (a shaped stop coasts on for the shaper's duration; what
      // is seen lags the reaction time behind, so the wait is at least that), then the sway to
      // settle, or the patience to run out.
      if (still_for_ < 0.2 || phase_time_ < t_.reaction_time_s + 0.2) return 0.0;
      const bool calm = std::abs(p - x) <= sway_;
      if (!calm && still_for_ < 0.2 + t_.patience_s) return 0.0;
      // A swinging load is judged by the trolley (the centre of the swing), a calm one by itself.
      const double err = target_ - (calm ? p : x);
      if (std::abs(err) <= tol_ || taps_ >= t_.max_taps) {
        // "Done" once it has looked placed and still for 1.5 s: a ZV-shaped tap shorter than half a
        // period stops and then moves again by itself (its second impulse).
        if (still_for_ >= 1.5 || taps_ >= t_.max_taps) {
          enter(Phase::kDone);
          done_ = true;
        }
        return 0.0;
      }
      // The press an unshaped crane would need: the operator's model of the machine.
      tap_dir_ = err > 0 ? 1.0 : -1.0;
      tap_left_ = std::clamp(std::abs(err) / t_.speed_mps, 0.1, 3.0);
      ++taps_;
      enter(Phase::kTap);
      return tap_dir_ * t_.speed_mps;
    }
    case Phase::kTap:
      tap_left_ -= ts_;
      if (tap_left_ <= 0) {
        enter(Phase::kWait);
        return 0.0;
      }
      return tap_dir_ * t_.speed_mps;
    case Phase::kTrack: {
      const double err = target_ - p;
      // Dead band with hysteresis: lets go inside tol/2, acts again outside tol.
      if (acting_ && std::abs(err) <= 0.5 * tol_) acting_ = false;
      if (!acting_ && std::abs(err) > tol_) acting_ = true;
      if (!acting_) {
        settled_for_ = std::abs(p - x) <= sway_ ? settled_for_ + ts_ : 0.0;
        if (settled_for_ >= 1.0) {
          enter(Phase::kDone);
          done_ = true;
        }
        return 0.0;
      }
      settled_for_ = 0;
      return std::clamp(t_.crossover_rad_s * err, -t_.speed_mps, t_.speed_mps);
    }
    case Phase::kDone: break;
  }
  return 0.0;
}

}  // namespace inshape::study
