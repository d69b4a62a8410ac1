#include "gnep/vil/obd/obd_csv.h"

#include <gtest/gtest.h>

#include <sstream>

namespace gnep::vil::obd {
namespace {

CsvReadResult parse(const std::string& text) {
  std::istringstream in(text);
  return parse_obd_csv(in, "drive.csv");
}

TEST(ObdCsv, ReadsReadingsSkippingCommentsAndBlankLines) {
  const auto r = parse(
      "# logged by gnep-cosim\n"
      "time_s,pid,value\r\n"
      "\n"
      "0.500000,0x10,5.23\n"
      "0.54,44,0.99\r\n"
      " 0.6 , 0x0d , 60 \n"
      "0.7,0x05,80\n");  // coolant temperature: kept, the meter ignores it
  ASSERT_FALSE(r.error) << r.error->to_string();
  ASSERT_EQ(r.readings.size(), 4u);
  EXPECT_DOUBLE_EQ(r.readings[0].t_s, 0.5);
  EXPECT_EQ(r.readings[0].pid, 0x10);
  EXPECT_DOUBLE_EQ(r.readings[0].value, 5.23);
  EXPECT_EQ(r.readings[1].pid, 0x44);
  EXPECT_EQ(r.readings[2].pid, 0x0D);
  EXPECT_DOUBLE_EQ(r.readings[2].value, 60.0);
  EXPECT_EQ(r.readings[3].pid, 0x05);
}

TEST(ObdCsv, BadRowsAreSkippedCountedAndTheFirstNamed) {
  const std::pair<std::string, std::string> cases[] = {
      {"time_s,pid,value\n1.0,0x10\n", "drive.csv:2: field 'row': expected 3 fields (time_s,pid,value), got 2"},
      {"time_s,pid,value\n1.0,0x10,5\nabc,0x10,5\n",
       "drive.csv:3: field 'time_s': expected a number of seconds, got 'abc'"},
      {"time_s,pid,value\n2.0,0x10,5\n1.0,0x10,5\n", "drive.csv:3: field 'time_s': time goes backwards (1.0 after 2)"},
      {"time_s,pid,value\n1.0,0x1G,5\n", "drive.csv:2: field 'pid': expected a PID in hex (0x10 or 10), got '0x1G'"},
      {"time_s,pid,value\n1.0,0x104,5\n", "drive.csv:2: field 'pid': expected a PID in hex (0x10 or 10), got '0x104'"},
      {"time_s,pid,value\n1.0,0x10,five\n", "drive.csv:2: field 'value': expected a number, got 'five'"},
      {"time_s,pid,value\n1.0,0x10,nan\n", "drive.csv:2: field 'value': expected a number, got 'nan'"},
      {"time_s,pid,value\n1.0,0x10,-1\n",
       "drive.csv:2: field 'value': maf -1 is outside what PID 0x10 can carry [0, 655.35]"},
  };
  for (const auto& [text, message] : cases) {
    const auto r = parse(text);
    ASSERT_FALSE(r.error) << text;
    EXPECT_EQ(r.bad_rows, 1u) << text;
    ASSERT_TRUE(r.first_bad_row) << text;
    EXPECT_EQ(r.first_bad_row->to_string(), message);
  }
  // The good rows around bad ones are kept; a half-written last line (a
  // killed run) is one more bad row; a row going back in time is judged
  // against the last good row.
  const auto r = parse("time_s,pid,value\n1.0,0x10,5\n1.5,0x10\n2.0,0x10,6\n0.5,0x10,7\n3.0,0x10,7\n3.5,0x");
  ASSERT_FALSE(r.error);
  EXPECT_EQ(r.bad_rows, 3u);
  ASSERT_EQ(r.readings.size(), 3u);
  EXPECT_DOUBLE_EQ(r.readings[2].t_s, 3.0);
  EXPECT_EQ(r.first_bad_row->line, 3u);
}

TEST(ObdCsv, ABadFileIsAnError) {
  const std::pair<std::string, std::string> cases[] = {
      {"time,pid,value\n1.0,0x10,5\n",
       "drive.csv:1: field 'header': expected 'time_s,pid,value', got 'time,pid,value'"},
      {"# only a comment\n", "drive.csv:2: field 'header': no header line 'time_s,pid,value' (empty file?)"},
  };
  for (const auto& [text, message] : cases) {
    const auto r = parse(text);
    ASSERT_TRUE(r.error) << text;
    EXPECT_EQ(r.error->to_string(), message);
    EXPECT_TRUE(r.readings.empty());
  }
}

TEST(ObdCsv, MissingFileIsAnError) {
  const auto r = read_obd_csv("/nonexistent/drive.csv");
  ASSERT_TRUE(r.error);
  EXPECT_EQ(r.error->field, "file");
  EXPECT_NE(r.error->to_string().find("/nonexistent/drive.csv: field 'file': cannot open"), std::string::npos);
}

TEST(ObdCsv, WhatTheWriterWritesTheReaderReads) {
  std::ostringstream out;
  ObdCsvWriter w(out);
  const std::vector<ObdReading> readings{
      {12.345678, 0x10, 5.23}, {12.4, 0x44, 31129.0 / 32768.0}, {12.5, 0x0C, 1726.25}};
  for (const auto& r : readings) w.write(r);
  const auto back = parse(out.str());
  ASSERT_FALSE(back.error) << back.error->to_string();
  ASSERT_EQ(back.readings.size(), readings.size());
  for (std::size_t i = 0; i < readings.size(); ++i) {
    EXPECT_NEAR(back.readings[i].t_s, readings[i].t_s, 1e-6);
    EXPECT_EQ(back.readings[i].pid, readings[i].pid);
    EXPECT_NEAR(back.readings[i].value, readings[i].value, 1e-8);
  }
  EXPECT_EQ(format_obd_csv_row({1.5, 0x0D, 60.0}), "1.500000,0x0D,60");
}

}  // namespace
}  // namespace gnep::vil::obd
