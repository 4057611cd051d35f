#include "viewer/commands.hpp"

namespace srse::viewer {

const std::vector<CommandInfo>& command_table() {
  static const std::vector<CommandInfo> table = {
      {CommandId::kStepForward, ' ', kKeyRight, "step", "step forward one event"},
      {CommandId::kStepBack, kKeyLeft, 'b', "back", "step back one event (a seek)"},
      {CommandId::kRunPause, 'r', kKeyNone, "run", "run / pause"},
      {CommandId::kFaster, '+', kKeyNone, "faster", "run faster"},
      {CommandId::kSlower, '-', kKeyNone, "slower", "run slower"},
      {CommandId::kJump, 'g', kKeyNone, "jump", "jump to an agent step (N) or an event (eN)"},
      {CommandId::kNextTrial, 'n', kKeyNone, "next-trial", "run to the end of the trial"},
      {CommandId::kTogglePanelMap, 'M', kKeyNone, "map", "show / hide the world map"},
      {CommandId::kTogglePanelTraces, 'T', kKeyNone, "traces", "show / hide the traces"},
      {CommandId::kTogglePanelPredictions, 'P', kKeyNone, "predictions",
       "show / hide the predictions"},
      {CommandId::kTogglePanelPath, 'V', kKeyNone, "path", "show / hide the valenced path"},
      {CommandId::kTogglePanelGoals, 'L', kKeyNone, "goals", "show / hide the goal list"},
      {CommandId::kBrowser, 'h', kKeyNone, "hypotheses", "hypothesis browser: larger / normal"},
      {CommandId::kScrollUp, kKeyUp, 'k', "up", "scroll the hypotheses up"},
      {CommandId::kScrollDown, kKeyDown, 'j', "down", "scroll the hypotheses down"},
      {CommandId::kPageUp, kKeyPageUp, kKeyNone, "page-up", "scroll up a page"},
      {CommandId::kPageDown, kKeyPageDown, kKeyNone, "page-down", "scroll down a page"},
      {CommandId::kSort, 's', kKeyNone, "sort", "sort hypotheses by Cm / activations / creation"},
      {CommandId::kFilter, '/', kKeyNone, "filter", "filter hypotheses by a sign (empty: all)"},
      {CommandId::kClassFilter, 'C', kKeyNone, "class",
       "filter by class: reliable / partial / at-chance / unjudged / all"},
      {CommandId::kOperator, 'o', kKeyNone, "operator",
       "take control as the operator / hand it back to the model"},
      {CommandId::kAssertGoal, 'G', kKeyNone, "assert-goal", "assert a known sign as a goal"},
      {CommandId::kRemoveGoal, 'x', kKeyNone, "remove-goal", "remove the top goal"},
      {CommandId::kWriteReplay, 'w', kKeyNone, "write-replay", "write the session as a replay"},
      {CommandId::kWriteCheckpoint, 'c', kKeyNone, "checkpoint", "write a checkpoint"},
      {CommandId::kHelp, '?', kKeyNone, "help", "show / hide this help"},
      {CommandId::kQuit, 'q', kKeyNone, "quit", "quit"},
  };
  return table;
}

const CommandInfo* command_for(int key) {
  for (const auto& c : command_table())
    if (c.key == key || (c.alt_key != kKeyNone && c.alt_key == key)) return &c;
  return nullptr;
}

std::string key_name(int key) {
  switch (key) {
    case ' ': return "space";
    case kKeyUp: return "up";
    case kKeyDown: return "down";
    case kKeyLeft: return "left";
    case kKeyRight: return "right";
    case kKeyPageUp: return "pgup";
    case kKeyPageDown: return "pgdn";
    case kKeyEnter: return "enter";
    case kKeyEscape: return "esc";
    case kKeyBackspace: return "backspace";
    default: break;
  }
  if (key > 32 && key < 127) return std::string(1, static_cast<char>(key));
  return "?";
}

int parse_key(const std::string& name) {
  for (int k : {int(' '), int(kKeyUp), int(kKeyDown), int(kKeyLeft), int(kKeyRight),
                int(kKeyPageUp), int(kKeyPageDown), int(kKeyEnter), int(kKeyEscape),
                int(kKeyBackspace)})
    if (key_name(k) == name) return k;
  if (name.size() == 1 && name[0] > 32 && name[0] < 127) return name[0];
  return kKeyNone;
}

}  // namespace srse::viewer
