// tests/test_world_file.cpp — the plugins' world-file header reader (src/srse/world_file.hpp).
// The header is included first and alone: it must stand on the standard library.
#include <srse/world_file.hpp>

#include <catch2/catch.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace {

using srse::HeaderLine;
using srse::WorldFileError;
using srse::WorldFileReader;

const std::vector<std::string> kKeys = {"name", "length", "note"};

// Everything the reader yields, one string per item: "H key=value @line:value_column" for a
// header line, "B line:text" for a body line; or "E what()" for the error that stopped it.
std::vector<std::string> read_all(std::string_view text, std::vector<std::string> keys = kKeys) {
  std::vector<std::string> out;
  try {
    WorldFileReader reader(text, "w.world", std::move(keys));
    while (const HeaderLine* h = reader.next_header())
      out.push_back("H " + h->key + "=" + h->value + " @" + std::to_string(h->line) + ":" +
                    std::to_string(h->value_column));
    for (std::string_view line; reader.next_line(line);)
      out.push_back("B " + std::to_string(reader.line_number()) + ":" + std::string(line));
  } catch (const WorldFileError& e) {
    out.push_back(std::string("E ") + e.what());
  }
  return out;
}

std::string error_of(std::string_view text, std::vector<std::string> keys = kKeys) {
  const auto items = read_all(text, std::move(keys));
  return items.empty() || items.back().rfind("E ", 0) != 0 ? "(no error)" : items.back().substr(2);
}

using Items = std::vector<std::string>;

}  // namespace

TEST_CASE("world_file: header lines, then the body", "[world_file]") {
  CHECK(read_all("name: corridor\nlength:  6  \nbody 1\nbody 2\n") ==
        Items{"H name=corridor @1:7", "H length=6 @2:10", "B 3:body 1", "B 4:body 2"});
  // The value is the rest of the line: it may hold ':' and inner spaces.
  CHECK(read_all("note: a: b  c\n") == Items{"H note=a: b  c @1:7"});
  // No newline at the end of the file.
  CHECK(read_all("name: x") == Items{"H name=x @1:7"});
  CHECK(read_all("name: x\nlast") == Items{"H name=x @1:7", "B 2:last"});
  CHECK(read_all("") == Items{});
}

TEST_CASE("world_file: empty values point just past the ':'", "[world_file]") {
  CHECK(read_all("name:\n") == Items{"H name= @1:6"});
  CHECK(read_all("length:    \n") == Items{"H length= @1:8"});
}

TEST_CASE("world_file: comments anywhere, blank lines in the header", "[world_file]") {
  CHECK(read_all("; a comment\n\n   \nname: x\n;\n;name: not a header line\nlength: 2\n") ==
        Items{"H name=x @4:7", "H length=2 @7:9"});
  // In the body, comment lines are skipped and blank lines are the plugin's.
  CHECK(read_all("name: x\nrow\n; between\n\n  \nrow\n") ==
        Items{"H name=x @1:7", "B 2:row", "B 4:", "B 5:  ", "B 6:row"});
  // A ';' that is not the first character does not make a comment.
  CHECK(read_all("name: x\n ; no\n") == Items{"H name=x @1:7", "B 2: ; no"});
}

TEST_CASE("world_file: the header ends at the first other line", "[world_file]") {
  // Not `key:` at column 1: a leading space, an empty key, a key character it does not allow.
  CHECK(read_all(" name: x\n") == Items{"B 1: name: x"});
  CHECK(read_all(":x\n") == Items{"B 1::x"});
  CHECK(read_all("na.me: x\n") == Items{"B 1:na.me: x"});
  // A header-like line in the body is the plugin's to judge, and is not checked.
  CHECK(read_all("name: x\nrow\nname: y\nbogus: z\n") ==
        Items{"H name=x @1:7", "B 2:row", "B 3:name: y", "B 4:bogus: z"});
}

TEST_CASE("world_file: CRLF line endings", "[world_file]") {
  CHECK(read_all("name: x\r\nlength: 3 \r\n\r\nrow\r\n") ==
        Items{"H name=x @1:7", "H length=3 @2:9", "B 4:row"});
  // Only the '\r' that ends a line is part of the line ending.
  CHECK(read_all("name: x\nrow\r\r\n") == Items{"H name=x @1:7", "B 2:row\r"});
  CHECK(error_of("name: x\r\r\n") == "w.world:1:8: unexpected control character byte 0x0D in a header line");
}

TEST_CASE("world_file: keys outside the allowed list, and keys given twice", "[world_file]") {
  CHECK(error_of("name: x\ncolour: red\n") ==
        "w.world:2:1: unknown header key 'colour' (allowed: name, length, note)");
  CHECK(error_of("Name: x\n") == "w.world:1:1: unknown header key 'Name' (allowed: name, length, note)");
  CHECK(error_of("name: x\n\n; c\nname: y\n") ==
        "w.world:4:1: duplicate header key 'name' (first given on line 1)");
  // An empty list allows every key; duplicates are still refused.
  CHECK(read_all("colour: red\nsize-2_b: 3\n", {}) == Items{"H colour=red @1:9", "H size-2_b=3 @2:11"});
  CHECK(error_of("a: 1\na: 2\n", {}) == "w.world:2:1: duplicate header key 'a' (first given on line 1)");
}

TEST_CASE("world_file: tabs and control characters in header lines", "[world_file]") {
  CHECK(error_of("name:\tx\n") == "w.world:1:6: tab characters are not allowed");
  // The tab is reported before the key is judged.
  CHECK(error_of("bogus: a\tb\n") == "w.world:1:9: tab characters are not allowed");
  CHECK(error_of("name: a\x02z\n") == "w.world:1:8: unexpected control character byte 0x02 in a header line");
  CHECK(error_of("note: \x7f\n") == "w.world:1:7: unexpected control character byte 0x7F in a header line");
  // Bytes of 0x80 and above (UTF-8 text) are allowed in values.
  CHECK(read_all("note: caf\xC3\xA9\n") == Items{"H note=caf\xC3\xA9 @1:7"});
}

TEST_CASE("world_file: the first offending line is the one reported", "[world_file]") {
  CHECK(error_of("name: x\nname: y\ncolour: z\n") ==
        "w.world:2:1: duplicate header key 'name' (first given on line 1)");
  // next_line() reads the rest of the header, with its checks, if next_header() was not called.
  WorldFileReader reader("name: x\nbad: y\nrow\n", "w.world", kKeys);
  std::string_view line;
  CHECK_THROWS_WITH(reader.next_line(line),
                    "w.world:2:1: unknown header key 'bad' (allowed: name, length, note)");
}

TEST_CASE("world_file: a byte-order mark is refused", "[world_file]") {
  CHECK(error_of("\xEF\xBB\xBFname: x\n") ==
        "w.world:1:1: the file starts with a UTF-8 byte-order mark (save it without one)");
}

TEST_CASE("world_file: find, header, has_content and the plugin's own errors", "[world_file]") {
  WorldFileReader reader("; c\nname: corridor\nlength: six\nrow\n", "w.world", kKeys);
  while (reader.next_header() != nullptr) {
  }
  REQUIRE(reader.header().size() == 2);
  CHECK(reader.header()[1].key == "length");
  CHECK(reader.find("note") == nullptr);
  const HeaderLine* length = reader.find("length");
  REQUIRE(length != nullptr);
  CHECK(reader.has_content());
  CHECK(reader.file() == "w.world");
  try {
    reader.fail_value(*length, "length must be a number, not 'six'");
    FAIL("fail_value did not throw");
  } catch (const WorldFileError& e) {
    CHECK(std::string(e.what()) == "w.world:3:9: length must be a number, not 'six'");
    CHECK(e.file() == "w.world");
    CHECK(e.line() == 3);
    CHECK(e.column() == 9);
    CHECK(e.reason() == "length must be a number, not 'six'");
  }
  CHECK_THROWS_WITH(reader.fail(4, 2, "bad row"), "w.world:4:2: bad row");

  WorldFileReader blank("\n   \n\n", "b.world", kKeys);
  std::string_view line;
  while (blank.next_line(line)) {
  }
  CHECK_FALSE(blank.has_content());
  CHECK(blank.line_number() == 3);
  WorldFileReader comment(";\n", "c.world", kKeys);
  CHECK(comment.next_header() == nullptr);
  CHECK(comment.has_content());
}

TEST_CASE("world_file: describe_char keeps messages on one line", "[world_file]") {
  CHECK(srse::world_file::describe_char('x') == "'x'");
  CHECK(srse::world_file::describe_char('\n') == "byte 0x0A");
  CHECK(srse::world_file::describe_char(0xC3) == "byte 0xC3");
}
