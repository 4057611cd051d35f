// viewer/layout.hpp — fitting text into panels so that nothing is cut silently: a line longer
// than its room ends in '~', and a table drops its least important columns, abbreviates its
// response names and shortens its text columns (a '~' in the middle of the text) before it
// would cut a number.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace srse::viewer {

inline constexpr char kElided = '~';

/// `s` if it fits in `width`, else its first width-1 characters and '~'.
std::string elide(const std::string& s, int width);
/// `s` if it fits in `width`, else its first and last characters with a '~' between them (a
/// shortened text cell: sign names differ at both ends, "u3:a~:1/E" and "u3:a~:1/W").
std::string elide_middle(const std::string& s, int width);

/// `s` in lines of at most `width`, broken between words (a word longer than a line is elided).
std::vector<std::string> wrap(const std::string& s, int width);

struct Column {
  std::string header = {};
  std::string short_header = {};  ///< used when the table is too wide ("" : the header)
  bool right = false;        ///< right-aligned (numbers)
  int drop = 0;              ///< 0: always shown; others are dropped, highest first, when narrow
  int min_width = 0;         ///< > 0: text that may be shortened to this width, with a '~'
  bool tight = false;        ///< no separator after the column before it, when that is shown
  bool abbreviated = false;  ///< its cells may be replaced by their abbreviations (responses)
};

/// Columns of cells, `separator` apart, laid out to a width: first with the short headers, then
/// without the droppable columns (highest drop first), then with the abbreviations of the
/// abbreviated columns' cells, then with the text columns shortened.
/// Only a table of numbers too wide for its panel is left longer than the width (and elide()
/// then marks the line). A table without rows lays out its headers: a line of fields.
class Table {
 public:
  explicit Table(std::vector<Column> columns, std::string separator = " ")
      : columns_(std::move(columns)), separator_(std::move(separator)) {}
  void add_row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  /// The short forms of the cells of abbreviated columns (full text, abbreviation).
  void set_abbreviations(std::vector<std::pair<std::string, std::string>> a) { abbreviations_ = std::move(a); }
  std::size_t rows() const { return rows_.size(); }
  /// Lays the table out in `width`; then header(), row() and shown() describe that layout.
  void fit(int width);
  bool shown(std::size_t column) const { return width_[column] > 0; }
  std::string header() const;
  std::string row(std::size_t i) const;

 private:
  std::string line(const std::vector<std::string>& cells, bool header) const;
  std::string cell(const std::vector<std::string>& cells, std::size_t c) const;
  bool joined(std::size_t column, const std::vector<int>& widths) const;

  std::vector<Column> columns_;
  std::string separator_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<std::pair<std::string, std::string>> abbreviations_;
  std::vector<int> width_;  // per column after fit(); 0: dropped
  bool short_ = false;
  bool abbreviate_ = false;  // fit() uses the abbreviations
};

}  // namespace srse::viewer
