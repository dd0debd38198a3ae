// The CSV readers of inshape::io (trace_csv.hpp): velocity profiles and operator traces read back
// with line numbers, duplicate-time policies and quoting. An io test: it links inshape::io only.
#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "inshape/command.hpp"
#include "inshape/trace_csv.hpp"

using namespace inshape;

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

