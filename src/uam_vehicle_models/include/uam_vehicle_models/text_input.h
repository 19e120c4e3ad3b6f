/**
 * @file text_input.h
 * @brief Strict reading of text inputs shared by every package: numbers parsed in full, UTF-8
 *        byte order marks and CRLF line ends accepted, CSV rows located by file, line and column.
 *
 * ROS-free. Numbers are decimal (optionally with exponent), locale-independent and finite.
 */
#pragma once

#include <istream>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace uam_vehicle_models {

/// A malformed text input; the message names the file, line and column where known.
class TextInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Removes a leading UTF-8 byte order mark (EF BB BF); returns true if there was one.
bool stripUtf8Bom(std::string& text);

/// Outcome of parseNumber().
enum class NumberParse {
  Ok,
  Empty,       ///< nothing but blanks
  NotANumber,  ///< not a decimal number in full (trailing characters, hexadecimal, "2,5", ...)
  NotFinite    ///< inf, nan, or beyond the range of double
};

/// Parses the whole of @p text (blanks around it allowed) as a decimal number; @p value is set
/// only on Ok.
NumberParse parseNumber(const std::string& text, double& value);

/// True if the whole of @p text is a finite decimal number (parseNumber() gives Ok).
bool parseFiniteNumber(const std::string& text, double& value);

/// Parses the whole of @p text (blanks around it allowed) as a decimal integer ("2.7" fails).
bool parseInteger(const std::string& text, long long& value);

/// Options of CsvReader.
struct CsvOptions {
  bool skip_comment_lines = true;  ///< lines whose first non-blank character is '#' are skipped
  bool lower_case_header = false;  ///< header names compared case-insensitively
  std::string line_word = "line";      ///< messages say "FILE line 3: ..."
  std::string column_word = "column";  ///< messages say "... column 'eta' is not a number ('x', column 3)"
};

/**
 * Reads a CSV file with a header row, one data row at a time (comma separated, no quoting; blanks
 * around each cell are trimmed; blank lines skipped; a UTF-8 byte order mark and CRLF accepted).
 * Every error is a TextInputError naming the source, line and column (and the column's name).
 */
class CsvReader {
 public:
  /// Reads the header. Throws if the input is empty or a column name repeats.
  CsvReader(std::istream& in, std::string source, CsvOptions options = CsvOptions());

  const std::vector<std::string>& header() const { return header_; }
  bool hasColumn(const std::string& name) const { return column_.count(name) > 0; }
  /// Throws unless every named column is in the header ("FILE: header lacks the column 'x'").
  void requireColumns(const std::vector<std::string>& names) const;

  /// Advances to the next data row; false at the end of the input.
  bool next();
  /// 1-based line number of the current row.
  int line() const { return line_; }
  /// "FILE line L" of the current row.
  std::string where() const;
  /// 1-based position of a column in the header (0 if absent).
  int columnNumber(const std::string& name) const;

  /// Cell of the current row; "" if the column is absent or the row is short.
  std::string cell(const std::string& name) const;
  /// Finite number in the cell; an empty cell is NaN unless @p required (then an error:
  /// "FILE line L: column 'name' is empty").
  /// Errors: "FILE line L: column 'name' is not a number ('text', column C)" or
  /// "... is not a finite number ('text', column C)".
  double number(const std::string& name, bool required) const;
  /// Integer in the cell ("2.7" is an error); an empty cell gives @p fallback.
  long long integer(const std::string& name, long long fallback) const;

 private:
  bool readLine(std::string& line);

  std::istream& in_;
  std::string source_;
  CsvOptions options_;
  std::vector<std::string> header_;
  std::map<std::string, std::size_t> column_;
  std::vector<std::string> cells_;
  int line_ = 0;
};

}  // namespace uam_vehicle_models
