// run/sweep.hpp — a parameter grid over one experiment's options (srse-sweep(1)), its shards
// and their merge (srse-merge(1)); text in, text out, no files.
//
// A spec names the experiment, fixed options and axes (option -> values). Point i of the grid
// is the cartesian product in row-major order: the axes in the order the spec lists them, the
// last one varying fastest. Shard K of N holds the points i with i mod N == K. A shard's output
// carries the spec's hash, K/N, the number of points and the point indices, so that merge can
// refuse shards of another spec, a missing shard or one given twice; merging all of them gives
// exactly the bytes of the unsharded sweep's CSV (sweep_csv()).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace srse {

/// An error in a spec: what() is "FILE:LINE: why".
struct SweepSpecError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SweepOption {
  std::string name;   ///< the long option without "--"
  std::string value;  ///< passed verbatim as --name=value
  bool flag = false;  ///< a switch given alone: --name
  int line = 0;
};

struct SweepAxis {
  std::string name;
  std::vector<std::string> values;  ///< each passed verbatim as --name=value
  int line = 0;
};

/// More points than this is a typo, not a sweep.
inline constexpr std::uint64_t kMaxSweepPoints = 1'000'000;

struct SweepSpec {
  std::string file;  ///< as given, for messages
  std::string experiment;
  int experiment_line = 0;
  std::vector<SweepOption> options;  ///< [options], in spec order
  std::vector<SweepAxis> axes;       ///< [axes], in spec order

  std::uint64_t points() const;
  /// The value of each axis at point i (i < points()).
  std::vector<std::string> values(std::uint64_t i) const;
  /// The words of `srse experiment` for point i: the experiment, then the fixed options, then
  /// the axes' values, each as one word --name=value (a flag as --name).
  std::vector<std::string> arguments(std::uint64_t i) const;
  /// The same words, the axes' only, joined by spaces (for messages; empty without axes).
  std::string describe(std::uint64_t i) const;
  /// The grid as text that changes whenever any point's arguments change (and only then): the
  /// spec's identity, hashed into every shard.
  std::string canonical() const;
  /// "FILE:LINE: " for the spec line that an experiment's error message is about: the line of
  /// the longest option name it mentions as "--name", else of the fixed option, or the axis at
  /// point `point` (when given), whose value (of 3 characters or more) it quotes, the longest
  /// such value, else of the first axis, then fixed option, among `about` (the options the
  /// message is about when it names none), else the experiment's line.
  std::string where(const std::string& message, std::uint64_t point = kNoPoint,
                    const std::vector<std::string>& about = {}) const;
  static constexpr std::uint64_t kNoPoint = ~std::uint64_t(0);
};

/// Parses a spec (srse-sweep(1), SPEC FORMAT). Throws SweepSpecError.
SweepSpec parse_sweep_spec(const std::string& text, const std::string& file);

/// Shard K of N ("K/N", 0 <= K < N <= max); throws std::invalid_argument with the reason.
struct ShardId {
  std::uint64_t k = 0, n = 1;
};
ShardId parse_shard(const std::string& word, std::uint64_t max);
/// The points of shard K of N among `points`, ascending.
std::vector<std::uint64_t> shard_points(ShardId shard, std::uint64_t points);

/// The sweep CSV's header: "point", the axes as "--name", then the experiment's header.
std::string sweep_header(const std::vector<std::string>& axes, const std::string& experiment_header);
/// CSV field: quoted (quotes doubled) when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& s);
/// The fields of one CSV line (quoted fields unquoted).
std::vector<std::string> csv_fields(const std::string& line);
/// `s` without its leading and trailing spaces and tabs.
std::string trim_blanks(const std::string& s);
/// The lines of an INI-subset file (a sweep spec, a protocol) that say something, numbered from
/// 1: each without its '\r' and its blanks at both ends; empty lines and comments (from '#'
/// or ';' at the start) left out.
std::vector<std::pair<int, std::string>> setting_lines(const std::string& text);
/// The lines of a text, without their '\n' (a last line without one included).
std::vector<std::string> text_lines(const std::string& text);
/// One point's rows: each row of the experiment's CSV (header removed) prefixed with the point
/// index and the axes' values.
std::string sweep_rows(std::uint64_t point, const std::vector<std::string>& values,
                       const std::string& experiment_rows);

/// A shard's output file: metadata, the header, the rows of its points in order, and a footer
/// with the row count and checksum of the rows.
struct Shard {
  std::string version;  ///< of the srse that ran it: results of two versions are not merged
  std::uint64_t spec_hash = 0;
  ShardId id;
  std::uint64_t points = 0;            ///< in the whole grid
  std::vector<std::uint64_t> indices;  ///< of this shard's points
  std::string header;                  ///< the CSV header line, without newline
  /// rows[j]: the CSV rows (each ending in a newline) of point indices[j]
  std::vector<std::string> rows;
};
/// `checksum` hashes the bytes of the rows (fnv1a, io/frame.hpp, passed in: run/ does no I/O).
std::string format_shard(const Shard& shard, std::uint64_t (*checksum)(std::string_view));
/// Parses a shard file's text; throws std::runtime_error with the reason (not a shard,
/// truncated, checksum, indices not those of K/N, rows of another point).
Shard parse_shard_file(const std::string& text, std::uint64_t (*checksum)(std::string_view));
/// Checks that the shards are all the shards of one sweep, each once (names[i] is shards[i]'s
/// file, for messages), and returns the sweep's CSV: the header, then every point's rows in
/// grid order. Throws std::runtime_error naming the file and the reason.
std::string merge_shards(const std::vector<Shard>& shards, const std::vector<std::string>& names);

}  // namespace srse
