// io/scripts.hpp — what srse may write into a script (the gnuplot .gp of an experiment, a sweep
// or a trajectory; the Slurm job script of `srse sweep --emit slurm`), and the one quoting
// function of each language. Every script srse writes is made with these functions only.
//
// The rule (srse(1), srse-experiment(1), srse-sweep(1), srse-run(1)): a script holds srse's
// own text, numbers, and text it was given only as written by the quoting function of the
// script's language. A name the language cannot quote is refused before any work; text that is
// only shown (a title, a label) has its control characters written as \xHH instead.
//
// gnuplot: a single-quoted string, the quote written twice. Nothing else is special inside one
// (no backquote or macro substitution, no backslash escapes), but a newline ends the command
// even inside quotes, so it cannot be quoted: a file name with one is refused. A gnuplot
// script names no directory: it finds the files beside it from the path it was run as (ARG0),
// and srse runs it as `gnuplot -c SCRIPT FILE...` with the files it draws as arguments, which
// gnuplot never reads as code. A file name is written after the script's directory (`./` for a
// relative one), so that a name beginning with '<' or '|' is a file, not a command.
//
// bash: a single-quoted word, or, when the text has a byte outside printable ASCII, a $'...'
// word with each such byte written \xHH: always one line, valid in a comment as in a command.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace srse {

/// Text that a script language cannot quote (what() says why).
struct ScriptTextError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// A gnuplot single-quoted string ('' for a quote). Throws ScriptTextError for a newline or a
/// NUL, which gnuplot cannot quote.
std::string gnuplot_quote(std::string_view s);
/// Text only shown (a title, a key entry, a tic label) as a gnuplot string: each control
/// character (0x01-0x1f, 0x7f) written as the four characters \xHH, then gnuplot_quote.
std::string gnuplot_text(std::string_view s);
/// A tic label (`set xtics ("label" 0, ...)`), which gnuplot reads as a format: '%' written
/// twice, then gnuplot_text.
std::string gnuplot_tic_label(std::string_view s);
/// The first lines of a gnuplot script that draws the files beside it: they set `here` to the
/// script's directory as it was run (from ARG0; "./" when run from its own directory), ending
/// in '/' and beginning with '/' or "./".
std::string gnuplot_preamble();
/// The line that sets the gnuplot variable `var` to a file: the value given to gnuplot with -e,
/// else argument `arg` of `gnuplot -c SCRIPT ...` (from 1), else the file `name` beside the
/// script. Throws ScriptTextError when `name` cannot be quoted.
std::string gnuplot_file_variable(std::string_view var, int arg, std::string_view name);
/// Throws std::runtime_error "<label> <file>: ..." unless the file name of `file` can be
/// written into a gnuplot script (gnuplot_quote): checked before any work.
void check_gnuplot_name(const std::filesystem::path& file, const std::string& label);
/// A file srse writes under a temporary name: the temporary, and the name it will have.
struct PendingName {
  std::filesystem::path temporary;
  std::string final_name;
};
/// Runs `gnuplot -c SCRIPT FILE...` and waits: `script` and each of `files` is passed as one
/// argument, made absolute first. Throws std::runtime_error "gnuplot failed on SCRIPT:
/// <gnuplot's first message>" (naming each file by its final name: the temporaries are gone
/// by the time it is read) or "gnuplot: not found ...". The child is registered with
/// io/cleanup.hpp from before it exists.
void run_gnuplot(const PendingName& script, const std::vector<PendingName>& files);

/// A bash word for `s` (see above).
std::string shell_quote(std::string_view s);

/// `s` for a one-line message: each control character written as \xHH (\n as "\n").
std::string printable(std::string_view s);

}  // namespace srse
