// viewer/commands.hpp — every viewer command is one row of one table (tig's request table):
// the key that triggers it, its name and its help text. The help screen, `srse view
// --list-keys` and the key list of srse-view(1) are all generated from this table.
#pragma once

#include <string>
#include <vector>

namespace srse::viewer {

enum class CommandId {
  kStepForward, kStepBack, kRunPause, kFaster, kSlower, kJump, kNextTrial, kTogglePanelMap,
  kTogglePanelTraces, kTogglePanelPredictions, kTogglePanelPath, kTogglePanelGoals,
  kBrowser, kScrollUp, kScrollDown, kPageUp, kPageDown, kSort, kFilter, kClassFilter, kOperator,
  kAssertGoal, kRemoveGoal, kWriteReplay, kWriteCheckpoint, kHelp, kQuit,
};

/// Key codes: printable characters are themselves; named keys use these values (curses's own
/// KEY_* codes are mapped onto them in display.cpp, and the key script uses their names).
enum Key : int {
  kKeyUp = 0x101, kKeyDown, kKeyLeft, kKeyRight, kKeyPageUp, kKeyPageDown, kKeyEnter, kKeyEscape,
  kKeyBackspace, kKeyResize, kKeyTick, kKeyNone = -1,
};

struct CommandInfo {
  CommandId id;
  int key;
  int alt_key;           ///< a second key, or kKeyNone
  const char* name;
  const char* help;
};

const std::vector<CommandInfo>& command_table();
/// The command bound to `key`, or nullptr.
const CommandInfo* command_for(int key);
/// "space", "left", "q", ... (the names the key script and the help screen use).
std::string key_name(int key);
/// Parses one key name of a key script; kKeyNone if unknown.
int parse_key(const std::string& name);

}  // namespace srse::viewer
