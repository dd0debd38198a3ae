#include <cmath>
#include <complex>
#include <sstream>

#include <gtest/gtest.h>

#include "inshape/command.hpp"
#include "inshape/design.hpp"
#include "inshape/families.hpp"
#include "inshape/trace_csv.hpp"

using namespace inshape;

TEST(Command, TrapezoidValuesAndExactPosition) {
  const VelocityProfile p = VelocityProfile::trapezoid(1.0, 0.35, 2.0, 30.0);
  EXPECT_DOUBLE_EQ(p.velocity(0.5), 0.0);
  EXPECT_DOUBLE_EQ(p.velocity(2.0), 0.175);
  EXPECT_DOUBLE_EQ(p.velocity(10.0), 0.35);
  EXPECT_DOUBLE_EQ(p.velocity(31.0), 0.175);
  EXPECT_DOUBLE_EQ(p.velocity(40.0), 0.0);
  EXPECT_NEAR(p.position(100.0), 0.35 * 29.0, 1e-12);
  EXPECT_NEAR(p.position(100.0) - p.position(30.0), 0.35 * 2.0 / 2, 1e-12);  // unshaped overtravel V Tr / 2
  EXPECT_NEAR(VelocityProfile::trapezoid_accel(0.0, 0.35, 0.7, 10.0).points()[1].time, 0.5, 1e-15);
  const VelocityProfile s = VelocityProfile::step(2.0, 1.0);
  EXPECT_DOUBLE_EQ(s.velocity(1.999), 0.0);
  EXPECT_DOUBLE_EQ(s.velocity(2.0), 1.0);
}

TEST(Command, ShapedOvertravelIsSeedEquation1) {
  const Mode crane = Mode::from_cable_length(5.0);
  const double v = 0.35;
  for (double ramp : {0.0, 0.5, 1.5, 3.0}) {
    const VelocityProfile cmd = VelocityProfile::trapezoid(0.0, v, ramp, 30.0);
    for (const Shaper& s : {zv(crane), ei(crane), zvd(crane)}) {
      const VelocityProfile shaped = shape(cmd, s);
      const double overtravel = shaped.position(200.0) - shaped.position(30.0);
      EXPECT_NEAR(overtravel, v * ramp / 2 + s.overtravel(v), 1e-12) << "ramp " << ramp;
    }
  }
}

TEST(Command, DualShapingWithZoStopsWhereUnshapedDoes) {
  const Mode crane = Mode::from_cable_length(5.0);
  const Shaper accel = zv(crane), decel = design_zv_zo(crane).shaper;
  for (double ramp : {0.0, 0.7, 2.0}) {
    const VelocityProfile cmd = VelocityProfile::trapezoid(0.0, 0.35, ramp, 30.0);
    const VelocityProfile shaped = shape_dual(cmd, accel, decel);
    EXPECT_NEAR(shaped.position(200.0) - shaped.position(30.0), 0.35 * ramp / 2, 1e-12);
    // In absolute terms it ends short of the unshaped command by the lag of the shaped acceleration.
    EXPECT_NEAR(shaped.position(200.0), cmd.position(200.0) - accel.overtravel(0.35), 1e-12);
    // The shaped deceleration briefly reverses (seed IV-A).
    double lowest = 0.0;
    for (double t = 30.0; t < 36.0; t += 0.001) lowest = std::min(lowest, shaped.velocity(t));
    EXPECT_LT(lowest, ramp == 0.0 ? -0.8 * 0.35 : -0.01) << ramp;  // a step stop reverses to -0.8164 V
  }
}

TEST(Command, DualShapingSplitsReversals) {
  // +1 -> -1 in one ramp: the half to zero is decelerating, the rest accelerating.
  const VelocityProfile cmd({{0.0, 0.0}, {0.0, 1.0}, {5.0, 1.0}, {7.0, -1.0}});
  const Shaper delay_accel({{1.0, 0.0}});
  const Shaper delay_decel({{0.5, 0.0}, {0.5, 1.0}});
  const VelocityProfile out = shape_dual(cmd, delay_accel, delay_decel);
  // Only the decelerating half (5..6 s) is averaged with its 1 s delayed copy.
  EXPECT_NEAR(out.velocity(5.5), 0.5 * (0.5 + 1.0), 1e-12);
  // At 6.5 s: accelerating part A = 1 - 0.5, decelerating part D(6.5) = -1 and D(5.5) = -0.5.
  EXPECT_NEAR(out.velocity(6.5), 0.5 + 0.5 * -1.0 + 0.5 * -0.5, 1e-12);
  EXPECT_NEAR(out.velocity(20.0), -1.0, 1e-12);
}

TEST(Command, CsvReaderAndItsErrors) {
  std::istringstream ok("t,v\n0,0\n0.5, 0.2\n1.0,0.35\r\n\n");
  const VelocityProfile p = read_velocity_csv(ok, "cmd.csv");
  ASSERT_EQ(p.points().size(), 3u);
  EXPECT_DOUBLE_EQ(p.points()[1].velocity, 0.2);
  auto message = [](const std::string& text) {
    std::istringstream in(text);
    try {
      read_velocity_csv(in, "cmd.csv");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("<accepted>");
  };
  EXPECT_EQ(message(""), "cmd.csv: empty input; expected a header line 't,v'");
  EXPECT_EQ(message("time,vel\n0,0\n"), "cmd.csv:1: expected the header 't,v' (further columns allowed), got 'time,vel'");
  EXPECT_EQ(message("t,v\n0,0\n1,x\n"), "cmd.csv:3: velocity 'x' is not a finite number");
  EXPECT_EQ(message("t,v\n0,0\n1,nan\n"), "cmd.csv:3: velocity 'nan' is not a finite number");
  EXPECT_EQ(message("t,v\n0,0\n0,1\n"), "cmd.csv:3: duplicate time 0 (line 2 has the same time)");
  EXPECT_EQ(message("t,v\n0,0\n# c\n-1,1\n"), "cmd.csv:4: time -1 must be greater than the previous time 0 (line 2)");
  EXPECT_EQ(message("t,v\n0,0,1\n"), "cmd.csv:2: expected 2 values as in the header, got 3: '0,0,1'");
  EXPECT_EQ(message("t;v\n0;1\n"), "cmd.csv:1: expected the header 't,v' (further columns allowed), got 't;v' "
                                    "(the separator is ',', not ';')");
  EXPECT_EQ(message(std::string("\xFF\xFEt\0,\0v\0\n\0", 10)),
            "cmd.csv:1: expected the header 't,v' (further columns allowed), got '\\xff\\xfet\\x00,\\x00v\\x00' "
            "(UTF-16 text? save it as UTF-8)");
  EXPECT_EQ(message("t,v\n0,\x01\n"), "cmd.csv:2: velocity '\\x01' is not a finite number");
  EXPECT_EQ(message("t,v\n"), "cmd.csv: no data rows after the header");
}

TEST(TraceCsv, StreamsRowsWithLineNumbers) {
  // A BOM, comments, blank lines, CRLF, extra columns (the CLI's own t,v,x output).
  std::istringstream in("\xEF\xBB\xBFt,v,x\r\n# header comment\r\n\r\n1765000000.123, 0.5 ,9\r\n  # indented\n"
                        "1765000000.133,+0.25,1e3\n1765000000.143,-1e-3,0");
  TraceCsvReader reader(in, "log.csv");
  EXPECT_EQ(reader.columns(), 3u);
  TraceRow row;
  std::vector<TraceRow> rows;
  while (reader.next(row)) rows.push_back(row);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].time, 1765000000.123);
  EXPECT_EQ(rows[0].velocity, 0.5);
  EXPECT_EQ(rows[0].line, 4u);
  EXPECT_EQ(rows[1].velocity, 0.25);
  EXPECT_EQ(rows[1].line, 6u);
  EXPECT_EQ(rows[2].velocity, -1e-3);
  EXPECT_EQ(rows[2].line, 7u);
  EXPECT_FALSE(reader.next(row));
}

TEST(TraceCsv, DuplicatePolicies) {
  const std::string text = "t,v\n0,1\n1,2\n1,3\n1,4\n2,5\n2,6\n";
  auto read = [&](DuplicateTimes policy) {
    std::istringstream in(text);
    TraceCsvReader reader(in, "d.csv", policy);
    std::vector<double> v;
    TraceRow row;
    while (reader.next(row)) v.push_back(row.velocity);
    EXPECT_EQ(reader.duplicates(), 3u);
    return v;
  };
  EXPECT_EQ(read(DuplicateTimes::kKeepLast), (std::vector<double>{1, 4, 6}));
  EXPECT_EQ(read(DuplicateTimes::kDrop), (std::vector<double>{1, 2, 5}));
  std::istringstream in(text);
  TraceCsvReader reader(in, "d.csv");
  TraceRow row;
  EXPECT_TRUE(reader.next(row));
  EXPECT_THROW(reader.next(row), DuplicateTimeError);
  // read_velocity_csv takes the policy too.
  std::istringstream again(text);
  EXPECT_EQ(read_velocity_csv(again, "d.csv", DuplicateTimes::kKeepLast).points().size(), 3u);
}

TEST(TraceCsv, EscapesWhatItQuotes) {
  EXPECT_EQ(escape_for_message("a\x01\x7f\xc3\xa9\r\n\t\\z"), "a\\x01\\x7f\\xc3\\xa9\\r\\n\\t\\\\z");
  EXPECT_EQ(escape_for_message(std::string(100, 'a'), 10), "aaaaaaaaaa...");
  EXPECT_EQ(escape_for_message(std::string_view("\0x", 2)), "\\x00x");
}

TEST(Command, ProfileRejectsBadPoints) {
  EXPECT_THROW(VelocityProfile({}), std::invalid_argument);
  EXPECT_THROW(VelocityProfile({{0.0, NAN}}), std::invalid_argument);
  EXPECT_THROW(VelocityProfile({{1.0, 0.0}, {0.5, 1.0}}), std::invalid_argument);
  EXPECT_THROW(VelocityProfile::trapezoid(0.0, 1.0, 2.0, 1.0), std::invalid_argument);
  EXPECT_THROW(VelocityProfile::trapezoid(0.0, 1.0, -1.0, 10.0), std::invalid_argument);
  EXPECT_THROW(convolve_samples(std::vector<double>{1.0}, zv(Mode(1.0)), 0.3), std::invalid_argument);
}
