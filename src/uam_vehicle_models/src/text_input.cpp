#include <uam_vehicle_models/text_input.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

namespace uam_vehicle_models {
namespace {

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  const std::size_t b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

template <class T>
bool parseWhole(const std::string& text, T& value) {
  const std::string t = trim(text);
  const char* first = t.data();
  const char* last = t.data() + t.size();
  if (first != last && *first == '+' && ++first != last && (*first == '+' || *first == '-')) return false;
  if (first == last) return false;
  T parsed{};
  const auto result = std::from_chars(first, last, parsed);
  if (result.ec != std::errc() || result.ptr != last) return false;
  value = parsed;
  return true;
}

}  // namespace

bool stripUtf8Bom(std::string& text) {
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) {
    text.erase(0, 3);
    return true;
  }
  return false;
}

NumberParse parseNumber(const std::string& text, double& value) {
  const std::string t = trim(text);
  if (t.empty()) return NumberParse::Empty;
  const char* first = t.data();
  const char* last = t.data() + t.size();
  if (*first == '+' && ++first != last && (*first == '+' || *first == '-')) return NumberParse::NotANumber;
  if (first == last) return NumberParse::NotANumber;
  double parsed = 0.0;
  const auto result = std::from_chars(first, last, parsed);
  if (result.ptr != last) return NumberParse::NotANumber;
  if (result.ec == std::errc::result_out_of_range) return NumberParse::NotFinite;
  if (result.ec != std::errc()) return NumberParse::NotANumber;
  if (!std::isfinite(parsed)) return NumberParse::NotFinite;
  value = parsed;
  return NumberParse::Ok;
}

bool parseFiniteNumber(const std::string& text, double& value) { return parseNumber(text, value) == NumberParse::Ok; }

bool parseInteger(const std::string& text, long long& value) { return parseWhole(text, value); }


CsvReader::CsvReader(std::istream& in, std::string source, CsvOptions options)
    : in_(in), source_(std::move(source)), options_(options) {
  std::string line;
  if (!readLine(line)) throw TextInputError(source_ + ": empty file (expected a header line)");
  header_ = splitCsv(line);
  for (std::size_t c = 0; c < header_.size(); ++c) {
    std::string& h = header_[c];
    if (options_.lower_case_header)
      std::transform(h.begin(), h.end(), h.begin(), [](unsigned char ch) { return std::tolower(ch); });
    if (h.empty()) continue;
    if (!column_.emplace(h, c).second)
      throw TextInputError(where() + ": " + options_.column_word + " '" + h + "' appears twice in the header");
  }
}

void CsvReader::requireColumns(const std::vector<std::string>& names) const {
  for (const std::string& name : names)
    if (!hasColumn(name)) throw TextInputError(source_ + ": header lacks the column '" + name + "'");
}

bool CsvReader::readLine(std::string& line) {
  while (std::getline(in_, line)) {
    ++line_;
    if (line_ == 1) stripUtf8Bom(line);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string t = trim(line);
    if (t.empty() || (options_.skip_comment_lines && t[0] == '#')) continue;
    return true;
  }
  return false;
}

bool CsvReader::next() {
  std::string line;
  if (!readLine(line)) return false;
  cells_ = splitCsv(line);
  return true;
}

std::string CsvReader::where() const { return source_ + " " + options_.line_word + " " + std::to_string(line_); }

int CsvReader::columnNumber(const std::string& name) const {
  const auto it = column_.find(name);
  return it == column_.end() ? 0 : static_cast<int>(it->second) + 1;
}

std::string CsvReader::cell(const std::string& name) const {
  const auto it = column_.find(name);
  if (it == column_.end() || it->second >= cells_.size()) return "";
  return cells_[it->second];
}

double CsvReader::number(const std::string& name, bool required) const {
  const std::string text = cell(name);
  const std::string what = where() + ": " + options_.column_word + " '" + name + "' ";
  const std::string shown = " ('" + text + "', " + options_.column_word + " " + std::to_string(columnNumber(name)) + ")";
  double v = std::numeric_limits<double>::quiet_NaN();
  switch (parseNumber(text, v)) {
    case NumberParse::Ok:
      return v;
    case NumberParse::Empty:
      if (required) throw TextInputError(what + "is empty");
      return v;
    case NumberParse::NotFinite:
      throw TextInputError(what + "is not a finite number" + shown);
    default:
      throw TextInputError(what + "is not a number" + shown);
  }
}

long long CsvReader::integer(const std::string& name, long long fallback) const {
  const std::string text = cell(name);
  long long v = 0;
  if (trim(text).empty()) return fallback;
  if (!parseInteger(text, v))
    throw TextInputError(where() + ": " + options_.column_word + " '" + name + "' is not an integer ('" + text +
                         "', " + options_.column_word + " " + std::to_string(columnNumber(name)) + ")");
  return v;
}

}  // namespace uam_vehicle_models
