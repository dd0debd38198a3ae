// TypeScript declarations of the inshape WebAssembly module (build/web/inshape.js), docs/web.md.
// All numbers are plain JS numbers, arrays plain JS arrays (copies). Every function and method
// throws a JS Error carrying the library's message on bad input (it names the input and the range).

/** A vibration mode: exactly one of frequency_hz, period_s, cable_length_m (+ gravity), and damping. */
export type ModeInput =
  | { frequency_hz: number; damping?: number }
  | { period_s: number; damping?: number }
  | { cable_length_m: number; gravity?: number; damping?: number };

/** A shaper: impulse amplitudes and times in seconds (t_1 = 0, non-decreasing). */
export interface ShaperInput { amplitudes: number[]; times: number[] }

export interface VocabularyKey {
  key: string; help: string; /** aliases of key and help, as `design --list --json` names them */ name: string; summary: string;
  range: string; default: number | null;
  min: number; max: number; min_open: boolean; max_open: boolean; integer: boolean; flag: boolean;
  /** the key may be left to the library: `KEY=auto`, or absent when default is null (e.g. the impulse
   *  count n of the numerical designs: null/undefined/absent = automatic) */
  automatic: boolean;
}
export interface VocabularyEntry { name: string; title: string; kind: "family" | "design"; keys: VocabularyKey[] }

export interface Insensitivity { vtol: number; lower_hz: number; upper_hz: number; width: number; upper_capped: boolean }

/** The object `inshape design SPEC --json` prints (same keys, same values). */
export interface DesignResult {
  spec: string; family: string; title: string; times_unit: "s"; source?: string;
  amplitudes: number[]; times: number[]; impulses: number;
  duration: number; duration_periods: number; sum: number;
  normalized_overtravel: number; residual_vibration_at_design: number;
  max_partial_sum: number; min_partial_sum: number;
  insensitivity: Insensitivity; insensitivity_5pct: Insensitivity;
  frequency_hz: number; period_s: number; damping: number;
  /** numerical designs only: */
  n?: number; solve_time_s?: number;
  certification?: { certified: boolean; max_constraint_violation: number; vibration_at_modes: number; reference_period_s: number };
  solver?: { path: string; algorithm: string; status: string; starts: number; certified_starts: number;
             exchange_rounds: number; evaluations: number };
  bands?: { frequency_lo_hz: number; frequency_hi_hz: number; damping_lo: number; damping_hi: number; vtol: number; max_vibration: number }[];
  impulse_table?: { impulses: number; feasible: boolean; duration: number | null }[];
}

export interface Trajectory { t: number[]; commanded_velocity: number[]; trolley_x: number[]; payload_x: number[]; angle: number[] }

export interface TrapezoidOptions {
  max_velocity: number; ramp_time?: number; /** unshaped travel [m]: stop-now at distance / max_velocity */ distance: number;
  cable_length_m?: number; damping?: number; gravity?: number; /** default: the move + shaper + 3 periods */ end_time?: number;
  /** output period [s], default 0.01 */ dt?: number;
}

/** The C++ Scenario (metrics.hpp); shapers as {amplitudes, times} or spec strings designed for the crane's pendulum. */
export interface ScenarioInput {
  crane?: { cable_length?: number; gravity?: number; damping?: number; max_velocity?: number;
            hook_mass?: number; payload_mass?: number; rigging_length?: number };
  model?: "linear" | "nonlinear" | "double_pendulum";
  ramp_time?: number; stop_time?: number; settle_time?: number; output_period?: number;
  accel?: ShaperInput | Shaper | string; decel?: ShaperInput | Shaper | string; keep_trajectory?: boolean;
}
export interface Metrics {
  trolley_overtravel_final: number; trolley_overtravel_max: number; payload_overshoot_max: number;
  payload_offset_final: number; residual_amplitude: number; max_swing_angle: number; command_end_time: number;
  trajectory?: Trajectory;
}

/** The library's filter configuration (filter_config.hpp), every field; unset fields take the
 * library's defaults. A bad field throws an Error naming this key ("max_command: must be ..."). */
export interface FilterFields {
  accel_spec: string;
  /** unset: single mode (the acceleration shaper shapes every change); "estop": unshaped deceleration */
  decel_spec?: string; estop?: boolean;
  mode: ModeInput; sample_time_s: number; policy?: "balanced" | "paper";
  jitter_window_s?: number; dip_return_fraction?: number; guard?: boolean; guard_reserve?: number;
  predict?: boolean; max_command?: number;
  /** drive limits (unset: none); clamp needs at least one */
  max_velocity?: number; max_acceleration?: number; clamp?: boolean;
}

export interface ExportOptions extends FilterFields {
  name?: string;
}

export interface FilterOptions extends FilterFields {
  /** room for retune(): default 3x the first shapers' total duration (a cable up to 9x longer) */
  max_shaper_duration_s?: number;
}
export interface FilterSample {
  velocity: number; position: number; predicted_stop: number;
  /** "ok", "estop", or flags joined by "|": velocity_limit, acceleration_limit, invalid_command,
   *  retune_pending, retune_rejected, command_out_of_range, prediction_estimate, direction_held */
  status: string; status_code: number;
}
export declare class OperatorFilter {
  constructor(options: FilterOptions);
  /** one sample: the operator's velocity command in, the shaped command out */
  update(command: number): FilterSample;
  /** live retuning (hoisting): specs not given keep the previous ones; bumpless (filter.hpp) */
  retune(options: { accel_spec?: string; decel_spec?: string; mode: ModeInput }): { status: string; status_code: number };
  /** E-stop: the drive brakes at once; output 0, position held, status "estop" until reset() */
  estop(): void;
  /** back to rest at position 0 */
  reset(): void;
  predicted_stop(): number;
  sample_time_s(): number;
  capacity_samples(): number;
  /** frees the wasm object */
  delete(): void;
}

export interface CraneState {
  t: number; trolley_x: number; trolley_v: number; payload_x: number;
  /** -L cos(angle): payload height relative to the trolley [m] */ payload_y: number;
  angle: number; angular_velocity: number; cable_length_m: number; hoist_rate: number;
}
/** The nonlinear pendulum crane stepped in real time (crane_stepper.hpp). Both hoisting forms exist:
 *  hoist(rate) winds the cable at rate [m/s] (negative: up) from the next step on, with the 2 L' th'
 *  term, stopping at min/max_cable_length_m; set_cable_length(L) jumps the length at once. */
export declare class Crane {
  constructor(options: { cable_length_m: number; damping?: number; gravity?: number; max_step?: number;
                         min_cable_length_m?: number; max_cable_length_m?: number });
  /** advance dt (0, 10] s with the trolley at trolley_velocity throughout */
  step(trolley_velocity: number, dt: number): CraneState;
  hoist(rate_m_s: number): void;
  set_cable_length(length_m: number): void;
  state(): CraneState;
  reset(): void;
  delete(): void;
}

/** A shaper converted to C++ once (the module functions convert their shaper argument on every
 *  call, ~5-40 us; a handle's scalar call costs ~0.1-1 us). Accepted wherever a ShaperInput is. */
export declare class Shaper {
  /** from {amplitudes, times} [s] (a DesignResult works too), or a spec string designed for mode */
  constructor(shaper: ShaperInput);
  constructor(spec: string, mode: ModeInput);
  /** as the module's residual_vibration(shaper, frequencies_hz, damping) */
  residual_vibration(frequencies_hz: number[], damping: number): number[];
  /** V at one frequency: numbers in and out, no arrays (the fast path for per-frame loops) */
  residual_vibration_at(frequency_hz: number, damping: number): number;
  damping_sensitivity(frequency_hz: number, dampings: number[]): number[];
  /** seed eq 1, as the module's overtravel(shaper, speed_m_s) */
  overtravel(speed_m_s: number): number;
  amplitudes(): number[];
  times(): number[];
  duration(): number;
  size(): number;
  /** {amplitudes, times} as a plain object */
  to_object(): ShaperInput;
  /** frees the wasm object */
  delete(): void;
}

export interface InshapeModule {
  version: string;
  vocabulary(): VocabularyEntry[];
  design(spec: string, mode: ModeInput): DesignResult;
  /** residual vibration V (fraction, 1 = unshaped) at each frequency */
  residual_vibration(shaper: ShaperInput | Shaper, frequencies_hz: number[], damping: number): number[];
  damping_sensitivity(shaper: ShaperInput | Shaper, frequency_hz: number, dampings: number[]): number[];
  /** seed eq 1: the travel beyond the unshaped stop for a stop from speed_m_s [m] */
  overtravel(shaper: ShaperInput | Shaper, speed_m_s: number): number;
  shaped_trapezoid(shaper: ShaperInput | Shaper, options: TrapezoidOptions): Trajectory;
  run_scenario(scenario: ScenarioInput): Metrics;
  export_filter(format: "c" | "st" | "json", options: ExportOptions): { files: { name: string; text: string }[] };
  Shaper: typeof Shaper;
  OperatorFilter: typeof OperatorFilter;
  Crane: typeof Crane;
}

declare function createInshape(moduleOverrides?: object): Promise<InshapeModule>;
export default createInshape;
