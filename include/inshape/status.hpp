// inshape/status.hpp - the real-time path's result: bit flags, never an exception.
#pragma once

#include <cstdint>
#include <string>

namespace inshape {

// Bit flags; kOk is no flag. update() and retune() return them; FilterOutput carries them.
enum class Status : std::uint32_t {
  kOk = 0,
  kVelocityLimit = 1u << 0,       // |shaped velocity| > max_velocity (clamped when limits.clamp)
  kAccelerationLimit = 1u << 1,   // |change| / Ts > max_acceleration (clamped when limits.clamp)
  kInvalidCommand = 1u << 2,      // NaN/inf command: the previous command is held instead
  kRetunePending = 1u << 3,       // a retune waits for the switch in flight to finish
  kRetuneRejected = 1u << 4,      // the new shapers do not fit the capacity or are not unit gain: ignored
  kSizeMismatch = 1u << 5,        // block update with input and output of different sizes
  kCommandOutOfRange = 1u << 6,   // |command| > max_command (would overflow the state): previous held
  kPredictionEstimate = 1u << 7,  // predicted_stop is an estimate (clamping may change the real stop)
  // The maneuver invariant's last resort (docs/operator-input.md): no split of the changes could keep
  // the output on the held command's side (a re-engage smaller than a stop's return still in
  // flight), so the output was held at 0 (or at the stop's return bound) instead of the shaped value.
  // The hold is shaped: the difference goes through the acceleration shaper as a pulse, so it
  // leaves no residual sway of its own (unless that shaper has a negative tap).
  kDirectionHeld = 1u << 8,
};
constexpr Status operator|(Status a, Status b) { return Status(std::uint32_t(a) | std::uint32_t(b)); }
constexpr Status& operator|=(Status& a, Status b) { return a = a | b; }
constexpr bool has(Status s, Status flag) { return (std::uint32_t(s) & std::uint32_t(flag)) != 0; }

// The flags' names joined by '|' ("ok" for none): the words the CLI's notes and the web module use.
inline std::string status_names(Status s) {
  if (s == Status::kOk) return "ok";
  static constexpr struct {
    Status flag;
    const char* name;
  } names[] = {{Status::kVelocityLimit, "velocity_limit"},         {Status::kAccelerationLimit, "acceleration_limit"},
               {Status::kInvalidCommand, "invalid_command"},       {Status::kRetunePending, "retune_pending"},
               {Status::kRetuneRejected, "retune_rejected"},       {Status::kSizeMismatch, "size_mismatch"},
               {Status::kCommandOutOfRange, "command_out_of_range"}, {Status::kPredictionEstimate, "prediction_estimate"},
               {Status::kDirectionHeld, "direction_held"}};
  std::string out;
  for (const auto& n : names)
    if (has(s, n.flag)) out += (out.empty() ? "" : "|") + std::string(n.name);
  return out;
}

}  // namespace inshape
