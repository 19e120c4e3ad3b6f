// Strict text input: whole-field finite numbers, integers, BOM / CRLF, CSV locations.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include <uam_vehicle_models/text_input.h>

namespace uvm = uam_vehicle_models;

TEST(TextInput, NumbersMustFillTheFieldAndBeFinite) {
  double v = -1.0;
  EXPECT_EQ(uvm::parseNumber(" 12.5 ", v), uvm::NumberParse::Ok);
  EXPECT_DOUBLE_EQ(v, 12.5);
  EXPECT_EQ(uvm::parseNumber("+1e3", v), uvm::NumberParse::Ok);
  EXPECT_DOUBLE_EQ(v, 1000.0);
  EXPECT_EQ(uvm::parseNumber("-0.25", v), uvm::NumberParse::Ok);
  EXPECT_DOUBLE_EQ(v, -0.25);
  v = 7.0;
  for (const char* bad : {"12abc", "0x10", "1,5", "--1", "+-1", "1 2", "e5"}) {
    EXPECT_EQ(uvm::parseNumber(bad, v), uvm::NumberParse::NotANumber) << bad;
  }
  for (const char* inf : {"inf", "-inf", "nan", "1e999"}) {
    EXPECT_EQ(uvm::parseNumber(inf, v), uvm::NumberParse::NotFinite) << inf;
  }
  EXPECT_EQ(uvm::parseNumber("  ", v), uvm::NumberParse::Empty);
  EXPECT_DOUBLE_EQ(v, 7.0);  // unchanged by a failed parse
}

TEST(TextInput, IntegersRejectFractions) {
  long long i = 0;
  EXPECT_TRUE(uvm::parseInteger("42", i));
  EXPECT_EQ(i, 42);
  EXPECT_TRUE(uvm::parseInteger("-3", i));
  EXPECT_EQ(i, -3);
  EXPECT_FALSE(uvm::parseInteger("2.7", i));
  EXPECT_FALSE(uvm::parseInteger("2e3", i));
  EXPECT_FALSE(uvm::parseInteger("99999999999999999999", i));
  EXPECT_EQ(i, -3);
}

TEST(TextInput, CsvReaderStripsBomAndCrAndLocatesCells) {
  std::istringstream in("\xEF\xBB\xBFname,value\r\n# comment\r\n\r\nx, 1.5\r\ny,abc\r\n");
  uvm::CsvReader csv(in, "f.csv");
  EXPECT_EQ(csv.header(), (std::vector<std::string>{"name", "value"}));
  ASSERT_TRUE(csv.next());
  EXPECT_EQ(csv.line(), 4);
  EXPECT_EQ(csv.cell("name"), "x");
  EXPECT_DOUBLE_EQ(csv.number("value", true), 1.5);
  ASSERT_TRUE(csv.next());
  try {
    csv.number("value", true);
    ADD_FAILURE() << "abc accepted";
  } catch (const uvm::TextInputError& e) {
    EXPECT_EQ(std::string(e.what()), "f.csv line 5: column 'value' is not a number ('abc', column 2)");
  }
  EXPECT_TRUE(std::isnan(csv.number("absent", false)));
  EXPECT_FALSE(csv.next());
}
