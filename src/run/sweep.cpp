#include "run/sweep.hpp"

#include <algorithm>
#include <cstdio>
#include <map>

namespace srse {

std::string trim_blanks(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

namespace {

bool option_name(const std::string& s) {
  if (s.empty() || s[0] == '-') return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-';
  });
}

}  // namespace

std::vector<std::pair<int, std::string>> setting_lines(const std::string& text) {
  std::vector<std::pair<int, std::string>> out;
  int number = 0;
  for (std::string line : text_lines(text)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    line = trim_blanks(line);
    if (!line.empty() && line[0] != '#' && line[0] != ';') out.emplace_back(number, std::move(line));
  }
  return out;
}

std::vector<std::string> text_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    auto end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

namespace {

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace

std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

namespace {

// The options srse sweep sets itself, or that would make a point print help instead of run.
const char* reserved_reason(const std::string& name) {
  if (name == "out") return "set by srse sweep --out";
  if (name == "no-plot") return "set by srse sweep (each point writes its CSV only)";
  if (name == "per-animat") return "not an option of a sweep (every point would write the same file)";
  if (name == "help" || name == "h") return "not an option of a run";
  return nullptr;
}

}  // namespace

SweepSpec parse_sweep_spec(const std::string& text, const std::string& file) {
  SweepSpec spec;
  spec.file = file;
  enum { kTop, kOptions, kAxes } section = kTop;
  int number = 0;
  auto error = [&](const std::string& why) {
    return SweepSpecError(file + ":" + std::to_string(number) + ": " + why);
  };
  if (text.compare(0, 3, "\xef\xbb\xbf") == 0)
    throw SweepSpecError(file + ":1:1: the file starts with a UTF-8 byte-order mark (save it without one)");
  for (const auto& [at, line] : setting_lines(text)) {
    number = at;
    if (line[0] == '[') {
      if (line.back() != ']') throw error("a section is '[options]' or '[axes]', got '" + line + "'");
      const std::string name = trim_blanks(line.substr(1, line.size() - 2));
      if (name == "options") section = kOptions;
      else if (name == "axes") section = kAxes;
      else throw error("unknown section [" + name + "] (options or axes)");
      continue;
    }
    const auto eq = line.find('=');
    const std::string key = trim_blanks(line.substr(0, eq));
    const std::string value = eq == std::string::npos ? std::string() : trim_blanks(line.substr(eq + 1));
    if (section == kTop) {
      if (key != "experiment" || eq == std::string::npos)
        throw error("expected 'experiment = NAME' before [options] and [axes], got '" + line + "'");
      if (!spec.experiment.empty()) throw error("experiment given twice");
      if (value.empty()) throw error("experiment: must not be empty");
      spec.experiment = value;
      spec.experiment_line = number;
      continue;
    }
    if (!option_name(key)) throw error("'" + key + "' is not an option name (like alpha or max-steps)");
    if (const char* why = reserved_reason(key)) throw error("--" + key + ": " + why);
    if (section == kOptions) {
      spec.options.push_back({key, value, eq == std::string::npos, number});
      continue;
    }
    if (eq == std::string::npos) throw error("axis " + key + ": expected '" + key + " = V1, V2, ...'");
    SweepAxis axis{key, {}, number};
    if (!value.empty()) {
      std::size_t start = 0;
      while (true) {
        const auto comma = value.find(',', start);
        const std::string v = trim_blanks(value.substr(start, comma - start));
        if (v.empty()) throw error("axis " + key + ": empty value in '" + value + "'");
        axis.values.push_back(v);
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
    }
    if (axis.values.empty()) throw error("axis " + key + ": no values");
    for (const auto& other : spec.axes)
      if (other.name == key)
        throw error("axis " + key + " given twice (also line " + std::to_string(other.line) + ")");
    spec.axes.push_back(std::move(axis));
  }
  number = spec.experiment_line;
  if (spec.experiment.empty())
    throw SweepSpecError(file + ":1: no 'experiment = NAME' line (latent-learning, vlpb, ...)");
  // A fixed --param beside a swept one is merged by key (srse experiment lays its --param
  // over the protocol's world.KEY by key): both are passed, and a key set by both is refused,
  // since the fixed value would hold at no point.
  const auto key_of = [](const std::string& kv) { return kv.substr(0, kv.find('=')); };
  for (const auto& axis : spec.axes)
    for (const auto& o : spec.options) {
      if (o.name != axis.name) continue;
      number = axis.line;
      if (axis.name != "param")
        throw error("--" + axis.name + " is both an axis and a fixed option (line " + std::to_string(o.line) + ")");
      for (const std::string& v : axis.values)
        if (key_of(v) == key_of(o.value))
          throw error("--param " + key_of(v) + " is both swept and fixed (line " + std::to_string(o.line) +
                      "): the fixed value would hold at no point");
    }
  std::uint64_t points = 1;
  for (const auto& axis : spec.axes) {
    points *= axis.values.size();
    if (points > kMaxSweepPoints) {
      number = axis.line;
      throw error("more than " + std::to_string(kMaxSweepPoints) + " grid points");
    }
  }
  return spec;
}

std::uint64_t SweepSpec::points() const {
  std::uint64_t n = 1;
  for (const auto& a : axes) n *= a.values.size();
  return n;
}

std::vector<std::string> SweepSpec::values(std::uint64_t i) const {
  std::vector<std::string> out(axes.size());
  for (std::size_t a = axes.size(); a-- > 0;) {  // the last axis varies fastest
    out[a] = axes[a].values[i % axes[a].values.size()];
    i /= axes[a].values.size();
  }
  return out;
}

std::vector<std::string> SweepSpec::arguments(std::uint64_t i) const {
  std::vector<std::string> args{experiment};
  for (const auto& o : options) args.push_back("--" + o.name + (o.flag ? "" : "=" + o.value));
  const auto v = values(i);
  for (std::size_t a = 0; a < axes.size(); ++a) args.push_back("--" + axes[a].name + "=" + v[a]);
  return args;
}

std::string SweepSpec::describe(std::uint64_t i) const {
  std::string out;
  const auto v = values(i);
  for (std::size_t a = 0; a < axes.size(); ++a)
    out += (a ? " --" : "--") + axes[a].name + "=" + v[a];
  return out;
}

std::string SweepSpec::canonical() const {
  std::string out = "srse sweep 1\nexperiment " + experiment + "\n";
  for (const auto& o : options) out += "option " + o.name + (o.flag ? "\n" : "=" + o.value + "\n");
  for (const auto& a : axes) {
    out += "axis " + a.name;
    for (const auto& v : a.values) out += "\n  " + v;
    out += "\n";
  }
  return out;
}

std::string SweepSpec::where(const std::string& message, std::uint64_t point,
                             const std::vector<std::string>& about) const {
  int line = experiment_line;
  std::size_t best = 0;
  auto consider = [&](const std::string& name, int at) {
    const std::string word = "--" + name;
    for (auto pos = message.find(word); pos != std::string::npos; pos = message.find(word, pos + 1)) {
      const auto end = pos + word.size();
      const bool bounded = end == message.size() || !(option_name(std::string(1, message[end])));
      if (bounded && word.size() > best) {
        best = word.size();
        line = at;
      }
    }
  };
  for (const auto& o : options) consider(o.name, o.line);
  for (const auto& a : axes) consider(a.name, a.line);
  if (best > 0) return file + ":" + std::to_string(line) + ": ";
  // No option named: a fixed option, or the point's value of an axis, whose value the message
  // quotes (a file that is not there), the longest one.
  auto quoted = [&](const std::string& value, int at) {
    if (value.size() >= 3 && value.size() > best && message.find(value) != std::string::npos) {
      best = value.size();
      line = at;
    }
  };
  for (const auto& o : options) quoted(o.value, o.line);
  if (point < points()) {
    const auto v = values(point);
    for (std::size_t a = 0; a < axes.size(); ++a) quoted(v[a], axes[a].line);
  }
  if (best > 0) return file + ":" + std::to_string(line) + ": ";
  // Still nothing: the first axis, else fixed option, of those the message is about.
  for (const auto& name : about)
    for (const auto& a : axes)
      if (a.name == name) return file + ":" + std::to_string(a.line) + ": ";
  for (const auto& name : about)
    for (const auto& o : options)
      if (o.name == name) return file + ":" + std::to_string(o.line) + ": ";
  return file + ":" + std::to_string(line) + ": ";
}

ShardId parse_shard(const std::string& word, std::uint64_t max) {
  const auto slash = word.find('/');
  auto number = [](const std::string& s) {
    if (s.empty() || s.size() > 9 || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
      throw std::invalid_argument("expected K/N (shard K of N, 0 <= K < N), got");
    return std::stoull(s);
  };
  ShardId id;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    id.k = number(word.substr(0, slash));
    id.n = number(word.substr(slash + 1));
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument("expected K/N (shard K of N, 0 <= K < N), got '" + word + "'");
  }
  if (id.n < 1 || id.n > max)
    throw std::invalid_argument("N must be in 1.." + std::to_string(max) + ", got '" + word + "'");
  if (id.k >= id.n)
    throw std::invalid_argument("K must be in 0.." + std::to_string(id.n - 1) + " (shards count from 0), got '" + word + "'");
  return id;
}

std::vector<std::uint64_t> shard_points(ShardId shard, std::uint64_t points) {
  std::vector<std::uint64_t> out;
  for (std::uint64_t i = shard.k; i < points; i += shard.n) out.push_back(i);
  return out;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string sweep_header(const std::vector<std::string>& axes, const std::string& experiment_header) {
  std::string out = "point";
  for (const auto& a : axes) out += "," + csv_field("--" + a);
  return out + "," + experiment_header;
}

std::string sweep_rows(std::uint64_t point, const std::vector<std::string>& values,
                       const std::string& experiment_rows) {
  std::string prefix = std::to_string(point);
  for (const auto& v : values) prefix += "," + csv_field(v);
  prefix += ",";
  std::string out;
  for (const auto& line : text_lines(experiment_rows))
    if (!line.empty()) out += prefix + line + "\n";
  return out;
}

std::string format_shard(const Shard& s, std::uint64_t (*checksum)(std::string_view)) {
  std::string rows;
  std::size_t count = 0;
  for (const auto& r : s.rows) {
    rows += r;
    count += static_cast<std::size_t>(std::count(r.begin(), r.end(), '\n'));
  }
  std::string out = "# srse sweep shard " + std::to_string(s.id.k) + "/" + std::to_string(s.id.n) + "\n";
  out += "# srse " + s.version + "\n";
  out += "# spec " + hex(s.spec_hash) + "\n";
  out += "# points " + std::to_string(s.points) + "\n";
  out += "# indices";
  for (auto i : s.indices) out += " " + std::to_string(i);
  out += "\n" + s.header + "\n" + rows;
  out += "# end " + std::to_string(count) + " rows, checksum " + hex(checksum(rows)) + "\n";
  return out;
}

Shard parse_shard_file(const std::string& text, std::uint64_t (*checksum)(std::string_view)) {
  Shard s;
  const auto lines = text_lines(text);
  auto field = [&](std::size_t i, const std::string& prefix) {
    if (i >= lines.size() || lines[i].compare(0, prefix.size(), prefix) != 0)
      throw std::runtime_error(i == 0 ? "not a shard of srse sweep (no '# srse sweep shard K/N' line)"
                                      : "truncated or damaged: line " + std::to_string(i + 1) +
                                            " should begin '" + prefix + "'");
    return lines[i].substr(prefix.size());
  };
  auto number = [](const std::string& s) {
    if (s.empty() || s.size() > 18 || s.find_first_not_of("0123456789") != std::string::npos)
      throw std::runtime_error("damaged: '" + s + "' is not a number");
    return std::stoull(s);
  };
  try {
    s.id = parse_shard(field(0, "# srse sweep shard "), kMaxSweepPoints);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("damaged shard line: ") + e.what());
  }
  s.version = field(1, "# srse ");
  if (s.version.empty()) throw std::runtime_error("damaged: no srse version");
  const std::string hash = field(2, "# spec ");
  if (hash.size() != 16 || hash.find_first_not_of("0123456789abcdef") != std::string::npos)
    throw std::runtime_error("damaged: spec hash '" + hash + "'");
  s.spec_hash = std::stoull(hash, nullptr, 16);
  s.points = number(field(3, "# points "));
  if (s.points < 1 || s.points > kMaxSweepPoints) throw std::runtime_error("damaged: points " + std::to_string(s.points));
  const std::string indices = field(4, "# indices");
  for (std::size_t start = 0; start < indices.size();) {
    if (indices[start] != ' ') throw std::runtime_error("damaged: indices '" + indices + "'");
    auto end = indices.find(' ', start + 1);
    if (end == std::string::npos) end = indices.size();
    s.indices.push_back(number(indices.substr(start + 1, end - start - 1)));
    start = end;
  }
  if (s.indices != shard_points(s.id, s.points))
    throw std::runtime_error("its point indices are not those of shard " + std::to_string(s.id.k) + "/" +
                             std::to_string(s.id.n) + " of " + std::to_string(s.points) + " points");
  if (lines.size() < 7 || text.back() != '\n' || lines.back().compare(0, 6, "# end ") != 0)
    throw std::runtime_error("truncated: no '# end' line");
  s.header = lines[5];
  const std::size_t columns = csv_fields(s.header).size();
  if (s.header.compare(0, 6, "point,") != 0)
    throw std::runtime_error("damaged: line 6 should be the header, beginning 'point,'");
  std::string rows;
  s.rows.assign(s.indices.size(), std::string());
  std::size_t at = 0;  // the position in indices of the point being read
  for (std::size_t i = 6; i + 1 < lines.size(); ++i) {
    const std::string& line = lines[i];
    if (const std::size_t n = csv_fields(line).size(); n != columns)
      throw std::runtime_error("line " + std::to_string(i + 1) + ": " + std::to_string(n) + " fields, but the header has " +
                               std::to_string(columns));
    rows += line + "\n";
    const auto comma = line.find(',');
    const std::uint64_t point = number(line.substr(0, comma));
    while (at < s.indices.size() && s.indices[at] != point && !s.rows[at].empty()) ++at;
    if (at == s.indices.size() || s.indices[at] != point)
      throw std::runtime_error("line " + std::to_string(i + 1) + ": a row of point " + std::to_string(point) +
                               " out of order or not of this shard");
    s.rows[at] += line + "\n";
  }
  for (std::size_t j = 0; j < s.indices.size(); ++j)
    if (s.rows[j].empty()) throw std::runtime_error("no rows for point " + std::to_string(s.indices[j]));
  const std::string end = "# end " + std::to_string(lines.size() - 7) + " rows, checksum " + hex(checksum(rows));
  if (lines.back() != end) throw std::runtime_error("damaged: the rows do not match '" + lines.back() + "'");
  return s;
}

std::string merge_shards(const std::vector<Shard>& shards, const std::vector<std::string>& names) {
  if (shards.empty()) throw std::runtime_error("no shards");
  const Shard& first = shards[0];
  const std::string& first_name = names[0];
  auto id = [](const Shard& s) { return std::to_string(s.id.k) + "/" + std::to_string(s.id.n); };
  std::vector<const Shard*> by_k(first.id.n, nullptr);
  std::vector<std::size_t> where(first.id.n, 0);
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const Shard& s = shards[i];
    if (s.spec_hash != first.spec_hash || s.points != first.points)
      throw std::runtime_error(names[i] + ": a shard of another spec (spec " + hex(s.spec_hash) + ", " +
                               std::to_string(s.points) + " points; " + first_name + ": spec " +
                               hex(first.spec_hash) + ", " + std::to_string(first.points) + " points)");
    if (s.version != first.version)
      throw std::runtime_error(names[i] + ": written by srse " + s.version + ", but " + first_name +
                               " by srse " + first.version + " (run every shard with one srse)");
    if (s.id.n != first.id.n)
      throw std::runtime_error(names[i] + ": shard " + id(s) + ", but " + first_name + " is shard " +
                               id(first) + " (the shards of one merge are of the same N)");
    if (s.header != first.header)
      throw std::runtime_error(names[i] + ": its columns differ from those of " + first_name);
    if (by_k[s.id.k] != nullptr)
      throw std::runtime_error(names[i] + ": shard " + id(s) + " given twice (also " + names[where[s.id.k]] + ")");
    by_k[s.id.k] = &s;
    where[s.id.k] = i;
  }
  std::string missing;
  std::size_t count = 0;
  for (std::uint64_t k = 0; k < first.id.n; ++k)
    if (by_k[k] == nullptr && ++count <= 5)
      missing += (missing.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(first.id.n);
  if (count > 0)
    throw std::runtime_error("missing shard" + std::string(count > 1 ? "s " : " ") + missing +
                             (count > 5 ? ", ..." : "") + " (" + std::to_string(count) + " of " +
                             std::to_string(first.id.n) + " missing)");
  std::string csv = first.header + "\n";
  for (std::uint64_t i = 0; i < first.points; ++i) csv += by_k[i % first.id.n]->rows[i / first.id.n];
  return csv;
}

}  // namespace srse
