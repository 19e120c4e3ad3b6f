// One-line JSON helpers of the command-line tools: rounding, null for non-finite numbers, escaping.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include <uam_vehicle_models/json_util.h>

namespace json = uam_vehicle_models::json;

TEST(JsonUtil, NumbersKeepTheirSignificantDigitsAndNonFiniteBecomesNull) {
  EXPECT_EQ(json::number(1807.94).dump(), "1807.94");
  EXPECT_EQ(json::number(1.0 / 3.0).dump(), "0.3333333333");  // 10 significant digits by default
  EXPECT_EQ(json::number(1.23456e-7, 3).dump(), "1.23e-07");
  EXPECT_EQ(json::number(156.0).dump(), "156.0");
  EXPECT_TRUE(json::number(std::nan("")).is_null());
  EXPECT_TRUE(json::number(std::numeric_limits<double>::infinity()).is_null());
  EXPECT_TRUE(json::number(-std::numeric_limits<double>::infinity()).is_null());
}

TEST(JsonUtil, LineEscapesQuoteBackslashAndControlCharactersAndKeepsKeyOrder) {
  json::Object o;
  o["z"] = "say \"hi\"\\ \n\t";
  o["a"] = json::number(std::nan(""));
  const std::string text = json::line(o);
  EXPECT_EQ(text, R"({"z":"say \"hi\"\\ \n\t","a":null})");
  EXPECT_EQ(nlohmann::json::parse(text).at("z").get<std::string>(), "say \"hi\"\\ \n\t");
}

TEST(JsonUtil, InvalidUtf8BecomesTheReplacementCharacterInsteadOfThrowing) {
  json::Object o;
  o["file"] = std::string("bad\xff.csv");
  std::string text;
  ASSERT_NO_THROW(text = json::line(o));
  EXPECT_EQ(nlohmann::json::parse(text).at("file").get<std::string>(), "bad\xEF\xBF\xBD.csv");
}
