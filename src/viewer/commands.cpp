#include "viewer/commands.hpp"

namespace srse::viewer {

const std::vector<CommandInfo>& command_table() {
  static const std::vector<CommandInfo> table = {
      {CommandId::kStepForward, ' ', kKeyRight, "step", "step forward one event"},
      {CommandId::kStepBack, kKeyLeft, 'b', "back", "step back one event (a seek)"},
      {CommandId::kRunPause, 'r', kKeyNone, "run", "run / pause"},
      {CommandId::kFaster, '+', kKeyNone, "faster", "run faster"},
      {CommandId::kSlower, '-', kKeyNone, "slower", "run slower"},
      {CommandId::kJump, 'g', kKeyNone, "jump", "jump to a step (N) or an event (eN)"},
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
      {CommandId::kFirst, kKeyHome, kKeyNone, "first", "go to the first row"},
      {CommandId::kLast, kKeyEnd, kKeyNone, "last", "go to the last row"},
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
      {CommandId::kRedraw, kKeyRedraw, kKeyNone, "redraw", "redraw the whole screen"},
      {CommandId::kHelp, '?', kKeyF1, "help", "show / hide this help"},
      {CommandId::kQuit, 'q', kKeyNone, "quit", "quit"},
  };
  return table;
}

const CommandInfo* command_for(int key) {
  for (const auto& c : command_table())
    if (c.key == key || (c.alt_key != kKeyNone && c.alt_key == key)) return &c;
  return nullptr;
}

namespace {

struct Named {
  int key;
  const char* name;
};
constexpr Named kNamed[] = {
    {' ', "space"},          {kKeyUp, "up"},         {kKeyDown, "down"},     {kKeyLeft, "left"},
    {kKeyRight, "right"},    {kKeyPageUp, "pgup"},   {kKeyPageDown, "pgdn"}, {kKeyHome, "home"},
    {kKeyEnd, "end"},        {kKeyEnter, "enter"},   {kKeyEscape, "esc"},    {kKeyBackspace, "backspace"},
    {kKeyTab, "tab"},        {kKeyDelete, "delete"}, {kKeyInsert, "insert"}, {kKeyRedraw, "^L"},
    {kKeyOther, "other-key"},
};

}  // namespace

std::string key_name(int key) {
  for (const Named& n : kNamed)
    if (n.key == key) return n.name;
  if (key >= kKeyF1 && key <= kKeyF12) return "f" + std::to_string(key - kKeyF1 + 1);
  if (key > 32 && key < 127) return std::string(1, static_cast<char>(key));
  return "?";
}

int parse_key(const std::string& name) {
  for (const Named& n : kNamed)
    if (name == n.name) return n.key;
  for (int k = kKeyF1; k <= kKeyF12; ++k)
    if (key_name(k) == name) return k;
  if (name.size() == 1 && name[0] > 32 && name[0] < 127) return name[0];
  return kKeyNone;
}

const std::vector<PromptInfo>& prompt_table() {
  static const std::vector<PromptInfo> table = {
      {PromptId::kJump, "g", "jump to step N (or event eN):",
       "digits, or e and digits; enter jumps, esc cancels"},
      {PromptId::kFilter, "/", "filter by sign:", "text; enter filters (empty: all), esc cancels"},
      {PromptId::kReplayFile, "w", "write replay to (session.srr):",
       "a file name; enter writes (empty: session.srr), esc cancels"},
      {PromptId::kCheckpointFile, "c", "write checkpoint to (session.srck):",
       "a file name; enter writes (empty: session.srck), esc cancels"},
      {PromptId::kGoal, "G", "assert a goal, priority P (+/-):",
       "type to search the known signs, up and down choose, + and - change the priority, "
       "enter asserts, esc cancels"},
      {PromptId::kDiscard, "1-9 G x", "discard the events after this one?",
       "asked when acting live before the newest event, with how many would go: y discards "
       "them and acts, any other key keeps them and does nothing"},
  };
  return table;
}

const PromptInfo& prompt_info(PromptId id) {
  for (const auto& p : prompt_table())
    if (p.id == id) return p;
  return prompt_table().front();
}

}  // namespace srse::viewer
