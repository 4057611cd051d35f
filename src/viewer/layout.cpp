#include "viewer/layout.hpp"

#include <algorithm>
#include <sstream>

namespace srse::viewer {

std::string elide(const std::string& s, int width) {
  if (width <= 0) return "";
  if (static_cast<int>(s.size()) <= width) return s;
  return s.substr(0, width - 1) + kElided;
}

std::string elide_middle(const std::string& s, int width) {
  if (width <= 0) return "";
  if (static_cast<int>(s.size()) <= width) return s;
  const std::size_t tail = static_cast<std::size_t>(width - 1) / 2, head = static_cast<std::size_t>(width - 1) - tail;
  return s.substr(0, head) + kElided + s.substr(s.size() - tail);
}

bool Table::joined(std::size_t c, const std::vector<int>& widths) const {
  return columns_[c].tight && c > 0 && widths[c - 1] > 0;  // the column it goes on from is shown
}

std::vector<std::string> wrap(const std::string& s, int width) {
  std::vector<std::string> lines;
  std::string line, word;
  std::istringstream in(s);
  while (in >> word) {
    if (!line.empty() && static_cast<int>(line.size() + 1 + word.size()) > width) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : " ") + elide(word, width);
  }
  if (!line.empty() || lines.empty()) lines.push_back(line);
  return lines;
}

void Table::fit(int width) {
  const std::size_t n = columns_.size();
  auto natural = [&](bool use_short) {
    std::vector<int> w(n);
    for (std::size_t c = 0; c < n; ++c) {
      const Column& col = columns_[c];
      w[c] = static_cast<int>((use_short && !col.short_header.empty() ? col.short_header : col.header).size());
      for (const auto& r : rows_) w[c] = std::max(w[c], static_cast<int>(cell(r, c).size()));
      w[c] = std::max(w[c], 1);
    }
    return w;
  };
  const int gap = static_cast<int>(separator_.size());
  auto total = [&](const std::vector<int>& w) {
    int sum = 0;
    bool first = true;
    for (std::size_t c = 0; c < n; ++c) {
      if (w[c] == 0) continue;
      sum += w[c] + (first || joined(c, w) ? 0 : gap);
      first = false;
    }
    return sum;
  };
  short_ = false;
  abbreviate_ = false;
  width_ = natural(false);
  if (total(width_) <= width) return;
  short_ = true;
  width_ = natural(true);
  while (total(width_) > width) {  // drop the least important column still shown
    std::size_t worst = n;
    for (std::size_t c = 0; c < n; ++c)
      if (width_[c] > 0 && columns_[c].drop > 0 && (worst == n || columns_[c].drop > columns_[worst].drop))
        worst = c;
    if (worst == n) break;
    width_[worst] = 0;
  }
  // Abbreviate (a response name by its shortest unique prefix) before cutting any text.
  if (total(width_) > width && !abbreviations_.empty()) {
    const std::vector<int> before = width_;
    abbreviate_ = true;
    width_ = natural(true);
    for (std::size_t c = 0; c < n; ++c)
      if (before[c] == 0) width_[c] = 0;
  }
  // Shorten the text columns, the widest first, down to their minimum.
  for (int excess = total(width_) - width; excess > 0; --excess) {
    std::size_t widest = n;
    for (std::size_t c = 0; c < n; ++c)
      if (columns_[c].min_width > 0 && width_[c] > columns_[c].min_width &&
          (widest == n || width_[c] > width_[widest]))
        widest = c;
    if (widest == n) break;
    --width_[widest];
  }
}

std::string Table::line(const std::vector<std::string>& cells, bool header) const {
  std::string out;
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    const int w = width_[c];
    if (w == 0) continue;
    if (!out.empty() && !joined(c, width_)) out += separator_;
    const std::string text = header ? cells[c] : cell(cells, c);
    const std::string shown = columns_[c].min_width > 0 && !header ? elide_middle(text, w) : elide(text, w);
    const std::string pad(w - shown.size(), ' ');
    out += columns_[c].right ? pad + shown : shown + pad;
  }
  out.erase(out.find_last_not_of(' ') + 1);
  return out;
}

std::string Table::cell(const std::vector<std::string>& cells, std::size_t c) const {
  if (c >= cells.size()) return "";
  if (abbreviate_ && columns_[c].abbreviated)
    for (const auto& [full, abbreviation] : abbreviations_)
      if (cells[c] == full) return abbreviation;
  return cells[c];
}

std::string Table::header() const {
  std::vector<std::string> cells;
  for (const Column& c : columns_)
    cells.push_back(short_ && !c.short_header.empty() ? c.short_header : c.header);
  return line(cells, true);
}

std::string Table::row(std::size_t i) const { return line(rows_[i], false); }

}  // namespace srse::viewer
