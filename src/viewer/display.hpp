// viewer/display.hpp — the only place that talks to a terminal (ncurses).
#pragma once

#include "viewer/viewer.hpp"

namespace srse::viewer {

/// Runs the viewer on the terminal until quit. Restores the terminal on return, on errors
/// (rethrown after endwin) and on SIGINT/SIGTERM/SIGHUP. Throws std::runtime_error
/// "not a terminal" when stdin or stdout is not one. Returns 0 after quit, or the number of the
/// signal that ended it.
int run_on_terminal(Viewer& viewer);

/// Runs a key script headless on a canvas of the given size and returns the final screen as
/// text (one line per row, trailing spaces trimmed). Throws std::invalid_argument for an
/// unknown key name.
std::string run_script(Viewer& viewer, const std::string& script, int width, int height);

}  // namespace srse::viewer
