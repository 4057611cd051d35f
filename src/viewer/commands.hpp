// viewer/commands.hpp — every viewer command is one row of one table (tig's request table):
// the key that triggers it, its name and its help text; every prompt is one row of another.
// The help screen, `srse view --list-keys` and the key list of srse-view(1) are all generated
// from these tables.
#pragma once

#include <string>
#include <vector>

namespace srse::viewer {

enum class CommandId {
  kStepForward, kStepBack, kRunPause, kFaster, kSlower, kJump, kNextTrial, kTogglePanelMap,
  kTogglePanelTraces, kTogglePanelPredictions, kTogglePanelPath, kTogglePanelGoals,
  kBrowser, kScrollUp, kScrollDown, kPageUp, kPageDown, kFirst, kLast, kSort, kFilter,
  kClassFilter, kOperator, kAssertGoal, kRemoveGoal, kWriteReplay, kWriteCheckpoint, kRedraw,
  kHelp, kQuit,
};

/// Key codes: printable characters are themselves; every other key has one of these values,
/// far above any terminal library's codes (display.cpp maps each curses code onto one of them
/// explicitly, kKeyOther for any key the viewer does not name; the key script uses their
/// names).
enum Key : int {
  kKeyUp = 0x10000, kKeyDown, kKeyLeft, kKeyRight, kKeyPageUp, kKeyPageDown, kKeyHome, kKeyEnd,
  kKeyEnter, kKeyEscape, kKeyBackspace, kKeyTab, kKeyDelete, kKeyInsert,
  kKeyRedraw,  ///< Ctrl-L
  kKeyF1, kKeyF12 = kKeyF1 + 11,
  kKeyOther,   ///< a key the viewer has no name for (a control character, an unusual key)
  kKeyResize, kKeyTick, kKeyNone = -1,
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
/// "space", "left", "f1", "^L", "q", ... (the names the key script and the help screen use).
std::string key_name(int key);
/// Parses one key name of a key script; kKeyNone if unknown.
int parse_key(const std::string& name);

enum class PromptId { kJump, kFilter, kReplayFile, kCheckpointFile, kGoal, kDiscard };

/// A question the viewer asks on the message line (or, for G, in a box).
struct PromptInfo {
  PromptId id;
  const char* opened_by;  ///< the keys that ask it
  const char* text;       ///< what it asks (kDiscard: the line also says what and how many)
  const char* answer;     ///< the keys it takes
};

const std::vector<PromptInfo>& prompt_table();
const PromptInfo& prompt_info(PromptId id);

}  // namespace srse::viewer
