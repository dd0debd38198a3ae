// The real-time operator filter: streaming against batch, zero allocations, the paper's claims.
#include <cmath>
#include <complex>
#include <cstdlib>
#include <new>
#include <optional>
#include <random>

#include <gtest/gtest.h>

#include "inshape/command.hpp"
#include "inshape/families.hpp"
#include "inshape/filter.hpp"

using namespace inshape;

#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
// Counting allocator: update() must never reach it.
static std::size_t g_allocations = 0;
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

const Mode kCrane = Mode::from_cable_length(5.0);
constexpr double kTs = 0.01;

std::vector<FilterOutput> run(OperatorFilter& f, const std::vector<double>& u) {
  std::vector<FilterOutput> out(u.size());
  for (std::size_t k = 0; k < u.size(); ++k) f.update(u[k], out[k]);
  return out;
}

// A random operator trace: holds, ramps, reversals and sudden stops.
std::vector<double> operator_trace(unsigned seed, std::size_t n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> level(-0.35, 0.35), hold(0.5, 8.0);
  std::vector<double> u;
  double v = 0.0;
  while (u.size() < n) {
    const double target = rng() % 4 == 0 ? 0.0 : level(rng);
    const int ramp = static_cast<int>(rng() % 120);
    for (int i = 1; i <= ramp; ++i) u.push_back(v + (target - v) * i / ramp);
    v = target;
    for (int i = 0; i < static_cast<int>(hold(rng) / kTs); ++i) u.push_back(v);
  }
  u.resize(n);
  for (int i = 0; i < 3000; ++i) u.push_back(0.0);  // let everything finish
  return u;
}

// Residual swing of the mode after a zero-order-hold velocity sequence: the trolley acceleration is
// the impulse train sum (y_k - y_{k-1}) delta(t - k Ts), so the residual is |sum dy_k e^{s t_k}|.
double residual(const std::vector<double>& y, const Mode& m) {
  const std::complex<double> s(m.damping() * m.omega(), m.damped_omega());
  std::complex<double> z = 0.0;
  double prev = 0.0;
  const double t_end = kTs * static_cast<double>(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) {
    z += (y[k] - prev) * std::exp(s * (kTs * static_cast<double>(k) - t_end));
    prev = y[k];
  }
  return std::abs(z);
}

// The seed's literal policy: these tests compare with the batch dual convolution (command.hpp), which
// implements it. test_operator_input.cpp covers the default policy.
FilterConfig dual_config(const Shaper& accel, const Shaper& decel, ChangePolicy policy = ChangePolicy::kPaper) {
  FilterConfig c;
  c.policy = policy;
  c.sample_period = kTs;
  c.mode = kCrane;
  c.accel_shaper = accel;
  c.decel_shaper = decel;
  return c;
}

}  // namespace

TEST(Filter, StreamingEqualsBatchSingleMode) {
  const std::vector<double> u = operator_trace(1, 20000);  // many times the ring size
  for (const Shaper& s : {zv(kCrane), ei(kCrane), zv_zo(kCrane), um_zvd(kCrane)}) {
    FilterConfig c;
    c.sample_period = kTs;
    c.mode = kCrane;
    c.accel_shaper = s;
    OperatorFilter f(c);
    const std::vector<FilterOutput> out = run(f, u);
    const std::vector<double> batch = convolve_samples(u, s.digitized(kTs, kCrane), kTs);
    double err = 0.0;
    for (std::size_t k = 0; k < u.size(); ++k) err = std::max(err, std::abs(out[k].velocity - batch[k]));
    EXPECT_LT(err, 1e-12);
  }
}

TEST(Filter, UpdateNeverAllocates) {
  OperatorFilter f(dual_config(ei(kCrane), zv_zo(kCrane)));
  const std::vector<double> u = operator_trace(3, 5000);
  std::vector<FilterOutput> out(u.size());
  const OperatorFilter::Prepared retuned = f.prepare(zv(kCrane.with_frequency(0.25)), zv_zo(kCrane.with_frequency(0.25)), kCrane.with_frequency(0.25));
  const std::size_t before = g_allocations;
  for (std::size_t k = 0; k < u.size(); ++k) {
    if (k == 2000) f.retune(retuned);
    f.update(u[k], out[k]);
  }
  f.update(std::span<const double>(u).subspan(0, 100), std::span<FilterOutput>(out).subspan(0, 100));
  EXPECT_EQ(g_allocations, before);
}

TEST(Filter, DualModeLeavesNoResidualVibration) {
  for (unsigned seed : {4u, 5u, 6u}) {
    const std::vector<double> u = operator_trace(seed, 8000);
    OperatorFilter shaped(dual_config(zv(kCrane), zv_zo(kCrane)));
    std::vector<double> y;
    for (const FilterOutput& o : run(shaped, u)) y.push_back(o.velocity);
    // zv_zo is the Table I fit (V ~ 1e-8); the ZV at 10 ms keeps the plain split (its corrected
    // digitization had a negative tap, finding 27), V ~ 1e-5 of the unshaped trace's swing.
    EXPECT_LT(residual(y, kCrane), 3e-5 * residual(u, kCrane)) << seed;
    EXPECT_GT(residual(u, kCrane), 1e-3) << seed;   // the unshaped trace does swing
  }
}

TEST(Filter, RetuneSwitchesWithoutAStep) {
  const Mode slow = kCrane, fast = kCrane.with_frequency(0.3);
  std::vector<double> u;
  for (int i = 0; i < 100; ++i) u.push_back(0.35 * (i + 1) / 100.0);
  u.resize(4000, 0.35);
  for (int i = 0; i < 100; ++i) u.push_back(0.35 * (99 - i) / 100.0);
  u.resize(8000, 0.0);
  FilterConfig c = dual_config(zv(slow), zv_zo(slow));
  c.max_shaper_duration_s = 10.0;
  OperatorFilter f(c);
  const OperatorFilter::Prepared next = f.prepare(zv(fast), zv_zo(fast), fast);
  std::vector<double> y;
  const std::size_t at = 150;  // in the middle of shaping the acceleration
  FilterOutput o;
  for (std::size_t k = 0; k < u.size(); ++k) {
    if (k == at) {
      EXPECT_EQ(f.retune(next), Status::kOk);
    }
    if (k == at + 1) {
      EXPECT_EQ(f.retune(next), Status::kRetunePending);  // one switch at a time
    }
    f.update(u[k], o);
    y.push_back(o.velocity);
  }
  // Batch: changes up to sample at-1 through the old shapers, the rest through the new ones.
  std::vector<double> early(u.begin(), u.begin() + at), late_changes(u.size(), 0.0);
  early.resize(u.size(), u[at - 1]);
  const std::vector<double> y_old = convolve_samples_dual(early, zv(slow).digitized(kTs, slow), zv_zo(slow).digitized(kTs, slow), kTs);
  // The later changes are all accelerations up to the hold and decelerations after: shape them
  // separately and add.
  std::vector<double> accel_rest(u.size(), 0.0), decel_rest(u.size(), 0.0);
  for (std::size_t k = at; k < u.size(); ++k) {
    accel_rest[k] = std::min(u[k], 0.35) - u[at - 1];
    decel_rest[k] = 0.0;
  }
  for (std::size_t k = 4000; k < u.size(); ++k) accel_rest[k] = 0.35 - u[at - 1], decel_rest[k] = u[k] - 0.35;
  const std::vector<double> ya = convolve_samples(accel_rest, zv(fast).digitized(kTs, fast), kTs);
  const std::vector<double> yd = convolve_samples(decel_rest, zv_zo(fast).digitized(kTs, fast), kTs);
  double err = 0.0, largest_step = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    err = std::max(err, std::abs(y[k] - (y_old[k] + ya[k] + yd[k])));
    if (k > 0) largest_step = std::max(largest_step, std::abs(y[k] - y[k - 1]));
  }
  EXPECT_LT(err, 1e-12);
  EXPECT_LT(largest_step, 0.35 / 100 * 1.9);  // never more than the ramp's own change times max partial sum
  // Total travel: the command's own, less the lag of the shaped acceleration (seed eq 1: each change
  // travels its shaper's first moment later; the ZO deceleration adds none). All acceleration
  // happened before the switch, through the old ZV.
  double area = 0.0;
  for (double v : u) area += kTs * v;
  EXPECT_NEAR(o.position, area - 0.35 * zv(slow).first_moment(), 1e-9);
}

TEST(Filter, DriveLimitsReportAndClamp) {
  // ZV-ZO on the acceleration overshoots the commanded speed (seed IV-A): that is reported.
  FilterConfig c;
  c.sample_period = kTs;
  c.mode = kCrane;
  c.accel_shaper = zv_zo(kCrane);
  c.limits.max_velocity = 0.35;
  c.limits.max_acceleration = 1.0;
  std::vector<double> u(2000, 0.35);
  OperatorFilter report_only(c);
  bool velocity_flag = false, accel_flag = false;
  double peak = 0.0;
  for (const FilterOutput& o : run(report_only, u)) {
    velocity_flag |= has(o.status, Status::kVelocityLimit);
    accel_flag |= has(o.status, Status::kAccelerationLimit);
    peak = std::max(peak, o.velocity);
  }
  EXPECT_TRUE(velocity_flag);
  EXPECT_TRUE(accel_flag);
  EXPECT_NEAR(peak, 0.35 * zv_zo(kCrane).max_partial_sum(), 1e-3);
  c.limits.clamp = true;
  OperatorFilter clamped(c);
  double prev = 0.0;
  for (const FilterOutput& o : run(clamped, u)) {
    EXPECT_LE(o.velocity, 0.35 + 1e-12);
    EXPECT_LE(std::abs(o.velocity - prev), 1.0 * kTs + 1e-12);
    prev = o.velocity;
  }
}

TEST(Filter, BadInputGetsAStatusOrAnError) {
  OperatorFilter f(dual_config(zv(kCrane), zv_zo(kCrane)));
  FilterOutput o;
  f.update(0.2, o);
  const double held = o.velocity;
  EXPECT_TRUE(has(f.update(NAN, o), Status::kInvalidCommand));
  EXPECT_TRUE(std::isfinite(o.velocity));
  EXPECT_TRUE(has(f.update(INFINITY, o), Status::kInvalidCommand));
  EXPECT_GE(o.velocity, held);  // the command 0.2 is held
  std::vector<double> in(3, 0.0);
  std::vector<FilterOutput> out(2);
  EXPECT_EQ(f.update(in, out), Status::kSizeMismatch);
  // A shaper longer than the capacity is rejected, not applied.
  const Mode slow = kCrane.with_frequency(0.05);
  EXPECT_EQ(f.retune(f.prepare(zvdd(slow), zv_zo(slow), slow)), Status::kRetuneRejected);

  FilterConfig bad = dual_config(zv(kCrane), zv_zo(kCrane));
  bad.sample_period = 0.0;
  EXPECT_THROW(OperatorFilter{bad}, std::invalid_argument);
  bad.sample_period = 2.0;  // coarser than a quarter period
  EXPECT_THROW(OperatorFilter{bad}, std::invalid_argument);
  bad = dual_config(zv(kCrane), zv_zo(kCrane));
  bad.limits.max_velocity = -1.0;
  EXPECT_THROW(OperatorFilter{bad}, std::invalid_argument);
  bad = dual_config(zv(kCrane), zv_zo(kCrane));
  bad.estop = true;
  EXPECT_THROW(OperatorFilter{bad}, std::invalid_argument);
}

// Finding 30: the rings hold (shaper delay / Ts) samples; a tiny sample period used to allocate
// them unbounded (1e-8 s: 2.2e8-entry rings, std::bad_alloc; 1e-9 s: 36 GB). Now the same bound as
// the exported filters (2^20 entries), checked before anything is allocated, with a clear message.
TEST(Filter, RingsAreBoundedBeforeAllocating) {
  for (double ts : {1e-6, 1e-7, 1e-8, 1e-9}) {
    FilterConfig c = dual_config(zv(kCrane), zv_zo(kCrane));
    c.sample_period = ts;
    const std::size_t before = g_allocations;
    try {
      OperatorFilter f(c);
      ADD_FAILURE() << ts << " accepted";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("sample_period: the shapers span"), std::string::npos) << what;
      EXPECT_NE(what.find("at most 1048576"), std::string::npos) << what;
    }
    EXPECT_LT(g_allocations - before, 100u);  // the digitizing's few vectors, no ring
  }
  // 1e-5 s: the 5 m ZV-ZO spans about 355000 samples, within the bound.
  FilterConfig ok = dual_config(zv(kCrane), zv_zo(kCrane));
  ok.sample_period = 1e-5;
  EXPECT_NO_THROW(OperatorFilter{ok});
  ok.max_shaper_duration_s = 1e2;  // 1e7 samples of retune capacity
  EXPECT_THROW(OperatorFilter{ok}, std::invalid_argument);
}

// Finding 28: prepare() (hence Python's retune) refuses what the C API refuses.
TEST(Filter, PrepareRefusesAMissingOrExtraDecelShaper) {
  OperatorFilter dual(dual_config(zv(kCrane), zv_zo(kCrane)));
  EXPECT_THROW(dual.prepare(zv(kCrane), std::nullopt, kCrane), std::invalid_argument);
  EXPECT_NO_THROW(dual.prepare(zv(kCrane), zv_zo(kCrane), kCrane));
  FilterConfig single = dual_config(zv(kCrane), zv_zo(kCrane));
  single.decel_shaper.reset();
  EXPECT_THROW(OperatorFilter(single).prepare(zv(kCrane), zv(kCrane), kCrane), std::invalid_argument);
  single.estop = true;
  OperatorFilter estop(single);
  EXPECT_THROW(estop.prepare(zv(kCrane), zv(kCrane), kCrane), std::invalid_argument);
  EXPECT_NO_THROW(estop.prepare(zv(kCrane), std::nullopt, kCrane));
}
