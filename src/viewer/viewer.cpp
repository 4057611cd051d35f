#include "viewer/viewer.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <optional>

#include "run/world_calls.hpp"
#include "viewer/layout.hpp"

namespace srse::viewer {

namespace {

// Every string goes onto the screen through here: one longer than its room ends in '~'.
void text(Canvas& s, int x, int y, const std::string& str, CellStyle style = CellStyle::kText,
          int max_width = 1 << 20) {
  const std::string shown = elide(str, max_width);
  for (int i = 0; i < static_cast<int>(shown.size()); ++i) s.put(x + i, y, shown[i], style);
}

// A frame with its title on the top line; `reserve` cells at the title line's right end are
// kept clear for a mark drawn there ("^", " ^ more ").
void box(Canvas& s, Rect r, const std::string& title, int reserve = 0) {
  if (r.w < 2 || r.h < 2) return;
  for (int i = 1; i < r.w - 1; ++i) {
    s.put(r.x + i, r.y, '-', CellStyle::kPlain);
    s.put(r.x + i, r.y + r.h - 1, '-', CellStyle::kPlain);
  }
  for (int j = 1; j < r.h - 1; ++j) {
    s.put(r.x, r.y + j, '|', CellStyle::kPlain);
    s.put(r.x + r.w - 1, r.y + j, '|', CellStyle::kPlain);
  }
  for (int cx : {r.x, r.x + r.w - 1})
    for (int cy : {r.y, r.y + r.h - 1}) s.put(cx, cy, '+', CellStyle::kPlain);
  text(s, r.x + 2, r.y, " " + title + " ", CellStyle::kText, r.w - 4 - reserve);
}

// Blanks `r`: the screen before drawing, and what an overlay or a line of its own covers.
void fill(Canvas& s, Rect r, CellStyle style) {
  for (int j = 0; j < r.h; ++j)
    for (int i = 0; i < r.w; ++i) s.put(r.x + i, r.y + j, ' ', style);
}

std::string fmt(const char* f, auto... args) {
  const int n = std::snprintf(nullptr, 0, f, args...);
  std::string out(n > 0 ? n : 0, '\0');
  std::snprintf(out.data(), out.size() + 1, f, args...);
  return out;
}

// Draws `t` at (x, y) in `w` columns and at most `lines` lines (the header first, if `header`).
// Rows that do not fit are not left out silently: the last line counts them. Returns the lines
// used.
int put_table(Canvas& s, Table& t, int x, int y, int w, int lines, bool header,
              const std::function<CellStyle(std::size_t)>& style) {
  if (lines <= 0) return 0;
  t.fit(w);
  int used = 0;
  if (header) text(s, x, y + used++, t.header(), CellStyle::kText, w);
  const int room = lines - used;
  const bool all = static_cast<int>(t.rows()) <= room;
  const std::size_t shown = all ? t.rows() : static_cast<std::size_t>(std::max(room - 1, 0));
  for (std::size_t i = 0; i < shown; ++i) text(s, x, y + used++, t.row(i), style(i), w);
  if (!all && used < lines) text(s, x, y + used++, fmt("(%zu more)", t.rows() - shown), CellStyle::kText, w);
  return used;
}

const std::string& response_name(const Animat& a, ResponseId r) {
  static const std::string none = "-";
  const auto& rs = a.world().info().responses;
  return r < rs.size() ? rs[r].name : none;
}

// Each response name's shortest prefix that no other response name begins with ("turn-about":
// "t"), for tables too narrow for the names: they are abbreviated before any sign is cut.
std::vector<std::pair<std::string, std::string>> response_abbreviations(const Animat& a) {
  const auto& rs = a.world().info().responses;
  std::vector<std::pair<std::string, std::string>> out;
  for (const ResponseInfo& r : rs) {
    std::size_t k = 1;
    for (; k < r.name.size(); ++k) {
      bool unique = true;
      for (const ResponseInfo& other : rs)
        unique = unique && (&other == &r || other.name.compare(0, k, r.name, 0, k) != 0);
      if (unique) break;
    }
    out.emplace_back(r.name, r.name.substr(0, k));
  }
  return out;
}

// A table row about hypothesis `h`: `before`, its s1 r1 s2 as three cells (so that its signs
// can be shortened when narrow), then `after`.
std::vector<std::string> hypothesis_row(const Animat& an, const Hypothesis& h, std::vector<std::string> before,
                                        const std::vector<std::string>& after) {
  const Agent& a = an.agent();
  before.insert(before.end(), {a.signs().sign_name(h.s1), response_name(an, h.r1), a.signs().sign_name(h.s2)});
  before.insert(before.end(), after.begin(), after.end());
  return before;
}

// ... about the live hypothesis `id`; an id that names none (removed: the core drops removed
// ones from the step's events, so this is only a guard) shows as "?" rather than being read.
std::vector<std::string> hypothesis_row(const Animat& an, HypothesisId id, std::vector<std::string> before,
                                        const std::vector<std::string>& after) {
  const Agent& a = an.agent();
  if (!a.hypotheses().alive(id)) {
    before.insert(before.end(), {"?", "?", "?"});
    before.insert(before.end(), after.size(), "");
    return before;
  }
  return hypothesis_row(an, a.hypotheses()[id], std::move(before), after);
}

// The tokens the s1 of `id` adds to its parent's, as a sign is named ("a&b@-1"); "-" without
// a parent.
std::string extra_name(const Agent& a, HypothesisId id) {
  const std::vector<TokenId> extra = a.extra_tokens(id);
  if (extra.empty()) return "-";
  std::string name;
  for (TokenId t : extra) name += (name.empty() ? "" : "&") + a.signs().token_name(t);
  return name;
}

// Whether `id` was differentiated from a hypothesis still live (its parent; "-" if not).
bool has_parent(const Agent& a, HypothesisId id) {
  const HypothesisId p = a.hypotheses()[id].parent;
  return p != kNone && a.hypotheses().alive(p);
}

std::string parent_name(const Agent& a, HypothesisId id) {
  return has_parent(a, id) ? std::to_string(a.hypotheses()[id].parent) : "-";
}

// A step or event number as typed: digits only. (std::stoull took "-5" as a huge number and
// "1x" as 1, and its exception said only "stoull".)
std::optional<std::uint64_t> parse_number(const std::string& s) {
  std::uint64_t v = 0;
  const char* end = s.data() + s.size();
  const auto [at, ec] = std::from_chars(s.data(), end, v);
  if (s.empty() || ec != std::errc() || at != end) return std::nullopt;
  return v;
}

// The lines a scrolling command moves by, `page` lines a page; 0 for any other command.
int scroll_step(CommandId id, int page) {
  switch (id) {
    case CommandId::kScrollUp: return -1;
    case CommandId::kScrollDown: return 1;
    case CommandId::kPageUp: return -page;
    case CommandId::kPageDown: return page;
    default: return 0;
  }
}

bool is_scroll(CommandId id) { return scroll_step(id, 1) != 0; }

// "step 1733", or "the start" before the first perception (Session::step's numbering).
std::string step_text(const Session& s) {
  const auto n = s.step();
  return n ? fmt("step %llu", static_cast<unsigned long long>(*n)) : "the start";
}

// "1-4": the digits that take a world's n responses (at most nine).
std::string digit_range(std::size_t n) { return n <= 1 ? "1" : fmt("1-%zu", std::min<std::size_t>(n, 9)); }

// "2 (E)": a response as its digit (when it has one) and its name.
std::string response_label(const Animat& a, ResponseId r) {
  return r < 9 ? fmt("%u (%s)", r + 1, response_name(a, r).c_str()) : response_name(a, r);
}

// "1 N, 2 E, 4 W": responses as the digits that take them and their names.
std::string responses_text(const Animat& a, const std::vector<ResponseId>& rs) {
  std::string out;
  for (ResponseId r : rs)
    out += (out.empty() ? "" : ", ") + (r < 9 ? std::to_string(r + 1) + " " : "") + response_name(a, r);
  return out.empty() ? "none" : out;
}

constexpr const char* kDefaultReplay = "session.srr";
constexpr const char* kDefaultCheckpoint = "session.srck";

}  // namespace

Viewer::Viewer(Session& session) : session_(session) {
  if (session_.message().empty()) session_.set_message(session_.origin());
}

int Viewer::tick_delay_ms() const { return 200; }

void Viewer::tick() {
  if (seeking_) {
    seek_some();
    return;
  }
  if (!running_) return;
  for (int i = 0; i < speed_; ++i) {
    if (!session_.forward()) {
      running_ = false;
      break;
    }
  }
}

std::vector<SignId> Viewer::chooser_signs() const {
  std::vector<SignId> out;
  const SignTable& signs = session_.animat().agent().signs();
  for (SignId s = 0; s < signs.size(); ++s)
    if (chooser_filter_.empty() || signs.sign_name(s).find(chooser_filter_) != std::string::npos)
      out.push_back(s);
  return out;
}

std::vector<HypothesisId> Viewer::browser_rows() const {
  const Agent& a = session_.animat().agent();
  std::vector<HypothesisId> rows;
  // Ids have gaps where hypotheses were removed (HypothesisStore::alive): a dead id is never read.
  for (HypothesisId h = 0; h < a.hypotheses().id_end(); ++h) {
    if (!a.hypotheses().alive(h)) continue;
    if (class_filter_ && a.classify(h) != *class_filter_) continue;
    const Hypothesis& x = a.hypotheses()[h];
    if (!filter_.empty() && a.signs().sign_name(x.s1).find(filter_) == std::string::npos &&
        a.signs().sign_name(x.s2).find(filter_) == std::string::npos)
      continue;
    rows.push_back(h);
  }
  auto key = [&](HypothesisId h) {
    const Hypothesis& x = a.hypotheses()[h];
    switch (sort_) {
      case SortBy::kCm: return -x.cm;
      case SortBy::kActivations: return -double(x.activations);
      case SortBy::kCreated: return double(x.created);
    }
    return 0.0;
  };
  std::stable_sort(rows.begin(), rows.end(), [&](HypothesisId p, HypothesisId q) { return key(p) < key(q); });
  return rows;
}

void Viewer::jump(const std::string& to) {  // "N": step N; "eN": event N
  const bool event = !to.empty() && to[0] == 'e';
  const std::optional<std::uint64_t> n = parse_number(event ? to.substr(1) : to);
  if (!n) {
    session_.set_message("g: expected a step number N or an event eN, not '" + to + "'");
    return;
  }
  start_seek({event, *n, 'g'});
}

// Every seek goes a chunk of events at a time: the first at once (a short seek is done before
// the screen is drawn again), the rest a chunk a tick, so that any key can cancel it.
void Viewer::start_seek(Seek to) {
  running_ = false;
  seeking_ = to;
  seek_some();
}

void Viewer::seek_some() {
  const Seek to = *seeking_;
  const bool done = to.event ? session_.seek_to(to.to, kSeekChunk) : session_.seek_step(to.to, kSeekChunk);
  if (!done) return;
  seeking_.reset();
  if (to.event) {
    if (to.to > session_.size()) session_.set_message(fmt("g: there are %zu events; this is the last", session_.size()));
    return;
  }
  if (const auto at = session_.step(); !at || *at < to.to)
    session_.set_message("g: stopped at " + step_text(session_) + ": " + session_.message());
}

// Where a seek has got to: "step 1200" (a g N), "event 1200" (a g eN or a b).
std::string Viewer::seek_progress() const {
  return seeking_->event ? fmt("event %zu", session_.position()) : step_text(session_);
}

void Viewer::finish_prompt() {
  overlay_ = Layer::kNone;
  try {
    switch (prompt_for_) {
      case PromptId::kJump: jump(prompt_); break;
      case PromptId::kFilter:
        filter_ = prompt_;
        scroll_ = 0;
        break;
      case PromptId::kReplayFile:
      case PromptId::kCheckpointFile: write_session_file(); break;
      case PromptId::kGoal:
      case PromptId::kDiscard: break;  // not typed prompts
    }
  } catch (const std::exception& e) {
    session_.set_message(std::string("error: ") + e.what());
  }
  prompt_.clear();
}

void Viewer::write_session_file() {
  const bool replay = prompt_for_ == PromptId::kReplayFile;
  const std::string file = !prompt_.empty() ? prompt_ : replay ? kDefaultReplay : kDefaultCheckpoint;
  if (replay) session_.write_replay(file);
  else session_.write_checkpoint(file);
  session_.set_message("wrote " + file);
}

// --- keys -------------------------------------------------------------------------------------
// As in htop and tig: a key goes to the open overlay's handler, if there is one, else to the
// command table; each handler returns what the display loop is to do.

HandleResult Viewer::handle_key(int key) {
  if (key == kKeyResize) return {};
  if (key == kKeyTick) {
    tick();
    return {};
  }
  if (seeking_ && key != 'q') {  // any key cancels a seek (q quits)
    session_.set_message(fmt("%c: cancelled at ", seeking_->key) + seek_progress() +
                         fmt(" (of %llu)", static_cast<unsigned long long>(seeking_->to)));
    seeking_.reset();
    return {};
  }
  switch (overlay_) {
    case Layer::kHelp: return help_key(key);
    case Layer::kPrompt: return prompt_key(key);
    case Layer::kGoalChooser: return chooser_key(key);
    case Layer::kConfirm: return confirm_key(key);
    case Layer::kNone: break;
  }
  return command_key(key);
}

// The scrolling keys scroll it, Ctrl-L redraws it; any other key closes it.
HandleResult Viewer::help_key(int key) {
  HandleResult r;
  const CommandInfo* c = command_for(key);
  if (c != nullptr && (is_scroll(c->id) || c->id == CommandId::kFirst || c->id == CommandId::kLast)) {
    scroll_help(*c);
    return r;
  }
  if (c != nullptr && c->id == CommandId::kRedraw) {
    r.clear = true;
    return r;
  }
  overlay_ = Layer::kNone;
  if (key == 'q') r.quit = true;
  return r;
}

void Viewer::scroll_help(const CommandInfo& c) {
  const HelpView v = help_view(width_, height_);
  const int end = std::max(int(v.lines.size()) - v.page, 0);
  help_scroll_ = c.id == CommandId::kFirst ? 0
                 : c.id == CommandId::kLast ? end
                                            : std::clamp(help_scroll_ + scroll_step(c.id, v.page), 0, end);
}

// Text, backspace, enter and esc; any other key (a function key, an arrow) does nothing here.
HandleResult Viewer::prompt_key(int key) {
  if (key == kKeyEnter) finish_prompt();
  else if (key == kKeyEscape) overlay_ = Layer::kNone, prompt_.clear();
  else if (key == kKeyBackspace) { if (!prompt_.empty()) prompt_.pop_back(); }
  else if (key >= 32 && key < 127) prompt_ += static_cast<char>(key);
  return {};
}

HandleResult Viewer::chooser_key(int key) {
  const auto signs = chooser_signs();
  if (key == kKeyEscape) overlay_ = Layer::kNone;
  else if (key == kKeyUp) chooser_index_ = std::max(0, chooser_index_ - 1);
  else if (key == kKeyDown) chooser_index_ = std::min<int>(chooser_index_ + 1, int(signs.size()) - 1);
  else if (key == '+') chooser_priority_ += 1.0;
  else if (key == '-') chooser_priority_ -= 1.0;
  else if (key == kKeyBackspace) { if (!chooser_filter_.empty()) chooser_filter_.pop_back(); chooser_index_ = 0; }
  else if (key == kKeyEnter) choose_goal(signs);
  else if (key > 32 && key < 127) {
    chooser_filter_ += static_cast<char>(key);
    chooser_index_ = 0;
  }
  return {};
}

// y acts, discarding the events after the position; any other key keeps them and does nothing.
HandleResult Viewer::confirm_key(int key) {
  overlay_ = Layer::kNone;
  std::function<void()> act = std::move(pending_);
  pending_ = nullptr;
  if (key == 'y') act();
  else
    session_.set_message(fmt("kept the %zu events after event %zu: nothing done", session_.future(),
                             session_.position()));
  return {};
}

void Viewer::act_or_ask(const std::string& what, std::function<void()> act) {
  const std::size_t future = session_.future();
  if (future == 0) {
    act();
    return;
  }
  confirm_ = fmt("%s discards the %zu event%s after event %zu: y discards, any other key keeps them",
                 what.c_str(), future, future == 1 ? "" : "s", session_.position());
  pending_ = std::move(act);
  overlay_ = Layer::kConfirm;
}

void Viewer::choose_goal(const std::vector<SignId>& signs) {
  overlay_ = Layer::kNone;
  if (chooser_index_ < 0 || chooser_index_ >= int(signs.size())) {
    session_.set_message("G: no known sign contains '" + chooser_filter_ + "'");
    return;
  }
  const std::string sign = session_.animat().agent().signs().sign_name(signs[chooser_index_]);
  const double priority = chooser_priority_;
  act_or_ask("G (" + sign + ")", [this, sign, priority] { session_.assert_goal(sign, priority); });
}

HandleResult Viewer::command_key(int key) {
  HandleResult r;
  const CommandInfo* c = command_for(key);
  if (c != nullptr && c->id == CommandId::kQuit) {  // the last message stays on the final screen
    r.quit = true;
    return r;
  }
  if (c != nullptr && c->id == CommandId::kRedraw) {  // the screen again, messages and all
    r.clear = true;
    return r;
  }
  session_.set_message("");  // a key's message is about that key: the last one's goes
  if (key >= '1' && key <= '9') operator_key(key);  // digits 1..9 take the responses 0..8
  else if (c != nullptr) run_command(*c);
  else if (key > 32 && key < 127) session_.set_message("unknown key '" + key_name(key) + "' (? for help)");
  else if (key == kKeyOther) session_.set_message("that key does nothing here (? for help)");
  else session_.set_message(key_name(key) + " does nothing here (? for help)");
  return r;
}

// What a key cannot do in this state it says, so that no key is silently ignored.
void Viewer::say(int key, const std::string& why) { session_.set_message(key_name(key) + ": " + why); }

void Viewer::run_command(const CommandInfo& c) {
  switch (c.id) {
    case CommandId::kStepForward: session_.forward(); break;
    case CommandId::kStepBack:
      if (session_.position() == 0) session_.back();  // says there is nothing before the start
      else start_seek({true, session_.position() - 1, 'b'});
      break;
    case CommandId::kRunPause: run_pause(c); break;
    case CommandId::kFaster:
    case CommandId::kSlower: change_speed(c); break;
    case CommandId::kJump: open_prompt(PromptId::kJump); break;
    case CommandId::kNextTrial: session_.next_trial(); break;
    case CommandId::kTogglePanelMap:
    case CommandId::kTogglePanelGoals:
    case CommandId::kTogglePanelTraces:
    case CommandId::kTogglePanelPredictions:
    case CommandId::kTogglePanelPath:
    case CommandId::kBrowser: toggle_panel(c); break;
    case CommandId::kScrollUp:
    case CommandId::kScrollDown:
    case CommandId::kPageUp:
    case CommandId::kPageDown:
    case CommandId::kFirst:
    case CommandId::kLast: scroll_browser(c); break;
    case CommandId::kSort:
      sort_ = sort_ == SortBy::kCm ? SortBy::kActivations
                                   : sort_ == SortBy::kActivations ? SortBy::kCreated : SortBy::kCm;
      scroll_ = 0;
      break;
    case CommandId::kFilter: open_prompt(PromptId::kFilter, filter_); break;
    case CommandId::kClassFilter: cycle_class_filter(); break;
    case CommandId::kOperator:
    case CommandId::kAssertGoal:
    case CommandId::kRemoveGoal: operator_command(c); break;
    case CommandId::kWriteReplay: open_prompt(PromptId::kReplayFile); break;
    case CommandId::kWriteCheckpoint: open_prompt(PromptId::kCheckpointFile); break;
    case CommandId::kHelp:
      overlay_ = Layer::kHelp;
      help_scroll_ = 0;
      break;
    case CommandId::kRedraw:  // handled by command_key
    case CommandId::kQuit: break;
  }
}

void Viewer::run_pause(const CommandInfo& c) {
  if (running_) running_ = false;
  else if (const std::string why = session_.blocked(); !why.empty()) say(c.key, why);
  else running_ = true;
}

void Viewer::change_speed(const CommandInfo& c) {
  const int before = speed_;
  speed_ = c.id == CommandId::kFaster ? std::min(speed_ * 2, kMaxSpeed) : std::max(speed_ / 2, 1);
  if (speed_ == before) say(c.key, fmt("already the %s (x%d)", speed_ == 1 ? "slowest" : "fastest", speed_));
  else say(c.key, fmt("speed x%d%s", speed_, running_ ? "" : " (r runs)"));
}

// A prompt opens empty but for the filter, which opens on the filter in force to be edited.
void Viewer::open_prompt(PromptId what, const std::string& text) {
  overlay_ = Layer::kPrompt;
  prompt_for_ = what;
  prompt_ = text;
}

bool& Viewer::panel_shown(CommandId id) {
  switch (id) {
    case CommandId::kTogglePanelMap: return show_map_;
    case CommandId::kTogglePanelGoals: return show_goals_;
    case CommandId::kTogglePanelTraces: return show_traces_;
    case CommandId::kTogglePanelPredictions: return show_predictions_;
    case CommandId::kTogglePanelPath: return show_path_;
    default: return big_browser_;
  }
}

void Viewer::toggle_panel(const CommandInfo& c) {
  bool& shown = panel_shown(c.id);
  shown = !shown;
  // The middle and right columns are under the large browser: what changes there is unseen.
  const bool covered = c.id == CommandId::kTogglePanelTraces ||
                       c.id == CommandId::kTogglePanelPredictions || c.id == CommandId::kTogglePanelPath;
  if (covered && big_browser_)
    say(c.key, fmt("%s the %s, under the large browser (h for the normal layout)",
                   shown ? "shows" : "hides", c.name));
}

void Viewer::scroll_browser(const CommandInfo& c) {
  const int page = browser_page();
  const int by = c.id == CommandId::kFirst ? -(1 << 30) : c.id == CommandId::kLast ? 1 << 30 : scroll_step(c.id, page);
  // Kept within the list, so that scrolling back always moves at once.
  const int end = std::max(0, int(browser_rows().size()) - page);
  const int to = std::clamp(scroll_ + by, 0, end);
  if (to == scroll_) say(c.key, by < 0 ? "at the top of the hypotheses" : "at the end of the hypotheses");
  scroll_ = to;
}

// C: all -> reliable -> partial -> at-chance -> unjudged -> all. The message says how many
// match, as the browser's title does.
void Viewer::cycle_class_filter() {
  static constexpr HypothesisClass kOrder[] = {HypothesisClass::kReliable, HypothesisClass::kPartial,
                                               HypothesisClass::kAtChance, HypothesisClass::kUnjudged};
  if (!class_filter_) class_filter_ = kOrder[0];
  else if (*class_filter_ == kOrder[3]) class_filter_.reset();
  else class_filter_ = *(std::find(std::begin(kOrder), std::end(kOrder), *class_filter_) + 1);
  scroll_ = 0;
  const std::size_t live = session_.animat().agent().hypotheses().size();
  if (!class_filter_) say('C', fmt("all %zu hypotheses", live));
  else
    say('C', fmt("%s only: %zu of %zu hypotheses", class_name(*class_filter_), browser_rows().size(), live));
}

// Operator actions change the run, so a recorded session refuses them all alike.
void Viewer::operator_command(const CommandInfo& c) {
  if (!session_.is_live()) {
    say(c.key, kRecordedIsFixed);
  } else if (c.id == CommandId::kOperator) {
    session_.set_control(session_.control() == Control::kModel ? Control::kOperator : Control::kModel);
    running_ = false;
  } else if (c.id == CommandId::kAssertGoal) {
    overlay_ = Layer::kGoalChooser;
    chooser_filter_.clear();
    chooser_index_ = 0;
    chooser_priority_ = 1.0;
  } else if (const Goal* g = session_.animat().agent().goals().top()) {  // kRemoveGoal
    const std::string sign = session_.animat().agent().signs().sign_name(g->sign);
    act_or_ask("x (remove " + sign + ")", [this, sign] { session_.remove_goal(sign); });
  } else {
    say(c.key, "there is no goal to remove");
  }
}

// A digit takes that response, if the world has it and has it available now (its mask).
void Viewer::operator_key(int key) {
  const Animat& a = session_.animat();
  const std::size_t n = a.world().info().responses.size();
  const auto r = static_cast<ResponseId>(key - '1');
  if (!session_.is_live()) {
    say(key, kRecordedIsFixed);
  } else if (session_.control() != Control::kOperator) {
    say(key, fmt("the model has control: press o to take it, then %s choose a response", digit_range(n).c_str()));
  } else if (r >= n) {
    session_.operator_step(r);  // says the world has no such response
  } else if (const Next next = session_.next(); next.what != Next::What::kStep) {
    session_.operator_step(r);  // no response now: the trial protocol's next event
  } else if (!next.error.empty()) {
    say(key, "the world cannot say which responses are available: " + next.error);
  } else if (!std::binary_search(next.available.begin(), next.available.end(), r)) {
    say(key, response_label(a, r) + " is not available here; available: " + responses_text(a, next.available));
  } else {
    act_or_ask(response_label(a, r), [this, r] { session_.operator_step(r); });
  }
}

// --- layout and drawing ---------------------------------------------------------------------

namespace {

// A line of fields (a table of headers only): the short forms, then fewer fields, when narrow.
std::string fields(std::vector<Column> columns, int width, const std::string& separator) {
  Table t(std::move(columns), separator);
  t.fit(width);
  return t.header();
}

// A world draws itself whole into a canvas larger than any panel; the panel shows a part. The
// canvas starts at kProbeSize square and doubles while the drawing reaches its edge (a robot
// world draws several characters a cell), up to kMaxProbeSize.
constexpr int kProbeSize = 256, kMaxProbeSize = 2048;

// The extent of a world's drawing: the cells it wrote.
std::pair<int, int> drawn_extent(const Canvas& c) {
  int w = 0, h = 0;
  for (int j = 0; j < c.height(); ++j)
    for (int i = 0; i < c.width(); ++i)
      if (c.at(i, j).ch != ' ') w = std::max(w, i + 1), h = std::max(h, j + 1);
  return {w, h};
}

// The animat's world drawn into `canvas` with `overlay`, through WorldCalls' checks.
void render(const Animat& a, Canvas& canvas, const srse::Overlay& overlay) {
  a.calls().render(canvas, overlay, a.agent().step());
}

// The side of the square canvas a world's whole drawing fits in (the drawing of the state at
// hand: a map does not change its size as the robot moves).
int canvas_size(const Animat& a) {
  for (int size = kProbeSize;; size *= 2) {
    Canvas probe(size, size);
    render(a, probe, {});
    const auto [w, h] = drawn_extent(probe);
    if ((w < size && h < size) || size >= kMaxProbeSize) return size;
  }
}

std::pair<int, int> map_extent(const Animat& a, int size) {
  Canvas probe(size, size);
  render(a, probe, {});
  return drawn_extent(probe);
}

// The first of a map's `size` cells shown in `room` cells: 0 if it all fits, else the robot
// (at `robot`, -1 if none was drawn) centred, without showing past either edge.
int viewport(int size, int room, int robot) {
  if (size <= room || robot < 0) return 0;
  return std::clamp(robot - room / 2, 0, size - room);
}

// ... with the robot at `sixths` sixths of the room instead of the middle.
int placed(int size, int room, int robot, int sixths) {
  if (size <= room || robot < 0) return 0;
  return std::clamp(robot - room * sixths / 6, 0, size - room);
}

// Where a drawing has the robot, the next steps of the valenced path (the path cells nearest
// the robot) and the goal.
struct MapMarks {
  std::pair<int, int> robot{-1, -1};
  std::vector<std::pair<int, int>> next_steps, goal;
};
constexpr std::size_t kNextSteps = 6;

MapMarks map_marks(const Canvas& full, int w, int h) {
  MapMarks m;
  std::vector<std::pair<int, int>> path;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const CellStyle st = full.at(i, j).style;
      if (st == CellStyle::kRobot && m.robot.first < 0) m.robot = {i, j};
      if (st == CellStyle::kPath) path.emplace_back(i, j);
      if (st == CellStyle::kGoal) m.goal.emplace_back(i, j);
    }
  const auto far = [&](std::pair<int, int> p) {
    return std::max(std::abs(p.first - m.robot.first), std::abs(p.second - m.robot.second));
  };
  std::stable_sort(path.begin(), path.end(), [&](auto p, auto q) { return far(p) < far(q); });
  path.resize(std::min(path.size(), kNextSteps));
  m.next_steps = std::move(path);
  return m;
}

// How well the window `r` of the drawing `shown` (drawn for that window) shows the marks of
// the whole drawing `full`: a mark counts where the window holds it as the whole drawing has
// it, not covered by the world's own panel. The robot first, then the next steps, then the goal.
long window_score(const Canvas& full, const Canvas& shown, const MapMarks& m, Rect r) {
  const auto seen = [&](std::pair<int, int> p) {
    const auto [x, y] = p;
    if (x < r.x || x >= r.x + r.w || y < r.y || y >= r.y + r.h) return false;
    return shown.at(x, y).ch == full.at(x, y).ch && shown.at(x, y).style == full.at(x, y).style;
  };
  long score = m.robot.first >= 0 && seen(m.robot) ? 10000 : 0;
  for (const auto& p : m.next_steps) score += seen(p) ? 100 : 0;
  for (const auto& p : m.goal) score += seen(p) ? 1 : 0;
  return score;
}

CellStyle plain(std::size_t) { return CellStyle::kText; }

}  // namespace

Layout Viewer::layout(int width, int height) const {
  Layout l;
  const int top = 1, bottom = height - 2;  // the last line is the status, one for messages
  const int avail = bottom - top;
  const auto [map_w, map_h] = map_extent(session_.animat(), world_canvas_size());
  // The left column is as narrow as the goals allow, for the tables beside it (at 80x24 the
  // valenced path's five columns just fit), and a wide map gets a viewport.
  // With both hidden, the column is left out and the others take its room.
  const int left_w =
      !show_map_ && !show_goals_ ? 0 : std::clamp(map_w + 2, 23, std::max(23, width * 3 / 10));
  const int rest = width - left_w;
  const int mid_w = std::min(rest / 2, std::max(34, rest * 2 / 5)), right_w = rest - mid_w;
  // Left column: map, goals.
  int ly = top;
  if (show_map_) {
    l.map = {0, ly, left_w, std::min(map_h + 2, avail - 4)};
    ly += l.map.h;
  }
  if (show_goals_) l.goals = {0, ly, left_w, bottom - ly};
  // Middle and right: traces / predictions, path / browser (or the browser across both).
  if (big_browser_) {
    l.browser = {left_w, top, rest, avail};
    return l;
  }
  const int upper = std::min(11, avail / 2);
  int my = top;
  if (show_traces_) {
    l.traces = {left_w, my, mid_w, upper};
    my += upper;
  }
  if (show_predictions_) l.predictions = {left_w, my, mid_w, bottom - my};
  int ry = top;
  if (show_path_) {
    l.path = {left_w + mid_w, ry, right_w, upper};
    ry += upper;
  }
  l.browser = {left_w + mid_w, ry, right_w, bottom - ry};
  return l;
}

int Viewer::world_canvas_size() const {
  if (canvas_size_ == 0) canvas_size_ = canvas_size(session_.animat());
  return canvas_size_;
}

int Viewer::browser_page() const { return std::max(layout(width_, height_).browser.h - 3, 1); }

void Viewer::draw_map(Canvas& s, Rect r, const Ahead& ahead) const {
  const Animat& a = session_.animat();
  Canvas full(world_canvas_size(), world_canvas_size());
  srse::Overlay ov;
  const Agent& agent = a.agent();
  if (const Goal* g = agent.goals().top())
    for (TokenId t : agent.signs().items(g->sign))
      if (a.world_token(t) != kNone) ov.goal_tokens.push_back(a.world_token(t));
  for (const ValencedArc& link : ahead.path)
    for (TokenId t : agent.signs().items(link.sign))
      if (a.world_token(t) != kNone) ov.path_tokens.push_back(a.world_token(t));
  render(a, full, ov);
  const auto extent = drawn_extent(full);  // not a structured binding: the lambda below captures it
  const int map_w = extent.first, map_h = extent.second;
  const int iw = r.w - 2, ih = r.h - 2;
  int ox = 0, oy = 0;
  if (map_w > iw || map_h > ih) {
    // A map larger than its panel shows a window of the drawing, in which the world may keep a
    // panel of its own (the robot's sensors). Of the windows that put the robot at 1/6 ... 5/6
    // of the panel each way, the one that shows the robot and most of the next steps of its
    // path (the path cells nearest it), then of the goal, uncovered; ties: the most centred.
    const MapMarks marks = map_marks(full, map_w, map_h);
    const auto window = [&, map_w = map_w, map_h = map_h](int x, int y) {
      srse::Overlay w = ov;
      w.view_x = x, w.view_y = y, w.view_w = std::min(iw, map_w), w.view_h = std::min(ih, map_h);
      Canvas c(full.width(), full.height());
      render(a, c, w);
      return c;
    };
    const int cx = viewport(map_w, iw, marks.robot.first), cy = viewport(map_h, ih, marks.robot.second);
    long best = std::numeric_limits<long>::min();
    for (int fy = 1; fy <= 5; ++fy)
      for (int fx = 1; fx <= 5; ++fx) {
        const int x = placed(map_w, iw, marks.robot.first, fx), y = placed(map_h, ih, marks.robot.second, fy);
        if ((map_w <= iw && fx != 1) || (map_h <= ih && fy != 1)) continue;  // one window that way
        const long score = window_score(full, window(x, y), marks, {x, y, iw, ih}) * 1000 -
                           std::abs(x - cx) - std::abs(y - cy);
        if (score > best) best = score, ox = x, oy = y;
      }
    full = window(ox, oy);
  }
  // The frame marks the sides with more map beyond them; the title keeps clear of the marks.
  box(s, r, "world: " + a.world().info().world_name, oy > 0 ? 2 : 0);
  for (int j = 0; j < ih && oy + j < full.height(); ++j)
    for (int i = 0; i < iw && ox + i < full.width(); ++i)
      if (const Cell& c = full.at(ox + i, oy + j); c.ch != ' ') s.put(r.x + 1 + i, r.y + 1 + j, c.ch, c.style);
  if (ox > 0) s.put(r.x, r.y + r.h / 2, '<', CellStyle::kText);
  if (ox + iw < map_w) s.put(r.x + r.w - 1, r.y + r.h / 2, '>', CellStyle::kText);
  if (oy > 0) s.put(r.x + r.w - 3, r.y, '^', CellStyle::kText);
  if (oy + ih < map_h) s.put(r.x + r.w - 3, r.y + r.h - 1, 'v', CellStyle::kText);
}

void Viewer::draw_traces(Canvas& s, Rect r) const {
  box(s, r, "traces");
  const Animat& an = session_.animat();
  const Agent& a = an.agent();
  Table t({{.header = "step", .right = true}, {.header = "response", .short_header = "r", .abbreviated = true},
           {.header = "signs", .min_width = 4}});
  t.set_abbreviations(response_abbreviations(an));
  for (std::size_t i = 0; i < a.trace().size(); ++i) {  // newest first
    const TraceEntry& e = a.trace().back(i);
    std::string signs;
    for (SignId sg : e.signs) signs += (signs.empty() ? "" : " ") + a.signs().sign_name(sg);
    t.add_row({std::to_string(e.step), e.response == kNone ? "-" : response_name(an, e.response), signs});
  }
  put_table(s, t, r.x + 1, r.y + 1, r.w - 2, r.h - 2, true, plain);
}

namespace {

// What the animat does next, in two parts: the response (or the event) and why.
std::pair<std::string, std::string> next_text(const Session& session, const Next& n,
                                              const std::vector<ValencedArc>& path) {
  const Animat& an = session.animat();
  const Agent& a = an.agent();
  switch (n.what) {
    case Next::What::kNothing: return {"next: nothing", session.blocked()};
    case Next::What::kBeginTrial:
      return {fmt("next: trial %llu begins", static_cast<unsigned long long>(an.trials_done() + 1)), ""};
    case Next::What::kEndTrial:
      return {"next: the trial ends", an.calls().done(an.agent().step()) ? "the end is reached" : "its step cap is reached"};
    case Next::What::kGoalEvent:
      return {std::string("next: ") + (n.event.kind == EventKind::kAssertGoal ? "goal " : "goal removed: ") + n.event.sign,
              "as recorded"};
    case Next::What::kStep: break;
  }
  if (!n.error.empty()) return {"next: ?", "the world cannot say: " + n.error};
  const Decision& d = n.decision;
  if (d.response == kNone) return {"next: the operator's", "available: " + responses_text(an, n.available)};
  const std::string head = "next: " + response_name(an, d.response) + " (" + mode_name(d.mode) + ")";
  const std::size_t all = an.world().info().responses.size();
  switch (d.mode) {
    case Mode::kExploring: {
      std::string why = n.available.empty() || n.available.size() == all
                            ? fmt("a draw among all %zu responses", all)
                            : fmt("a draw among the %zu available: ", n.available.size()) + responses_text(an, n.available);
      if (!path.empty()) why += "; no hypothesis names the path's next response";
      return {head, why};
    }
    case Mode::kValenced: {
      const bool active = std::binary_search(a.active_signs().begin(), a.active_signs().end(), d.via_sign);
      const std::string sign = d.via_sign == kNone ? "?" : a.signs().sign_name(d.via_sign);
      std::string why = active ? fmt("the path's arc %u from ", d.via_arc) + sign
                               : fmt("keeping the course of arc %u from ", d.via_arc) + sign;
      if (!path.empty() && path.front().arc == d.via_arc) why += fmt(", Pv %.3f", path.front().pv);
      return {head, why};
    }
    case Mode::kRule: return {head, "a behaviour rule for a sign active now"};
    case Mode::kOperator: return {head, "the operator's, as recorded"};
  }
  return {head, ""};
}

// Why there is a goal but no valenced path from here (srse-model(7), RESPONSE SELECTION): no
// hypothesis leads to the goal, or those that do start from no sign active here, or the arcs
// from here are not available now, or the map is still being built.
std::string no_path_reason(const Animat& an, const Next& next) {
  const Agent& a = an.agent();
  const Goal* top = a.goals().top();
  if (top == nullptr) return "(no goal)";
  const SignTable& signs = a.signs();
  const std::string goal = signs.sign_name(top->sign);
  const auto& active = a.active_signs();
  if (std::binary_search(active.begin(), active.end(), top->sign))
    return goal + " is active here: the goal is met at the next perception";
  // The signs from which hypotheses with Cm > 0 lead to the goal, found backwards from it.
  std::vector<char> leads(signs.size(), 0);
  std::vector<SignId> open = {top->sign};
  std::size_t count = 0;
  while (!open.empty()) {
    const SignId s2 = open.back();
    open.pop_back();
    for (const InArc& in : a.hypotheses().predicting(s2))
      if (in.s1 < leads.size() && !leads[in.s1] && a.hypotheses()[in.id].cm > 0.0) {
        leads[in.s1] = 1;
        ++count;
        open.push_back(in.s1);
      }
  }
  if (count == 0) return "no hypothesis leads to " + goal + " yet";
  std::string here;
  bool reached = false;
  for (SignId s : active) {
    here += (here.empty() ? "" : " ") + signs.sign_name(s);
    reached = reached || leads[s];
  }
  if (!reached)
    return fmt("hypotheses lead to %s from %zu sign%s, none active here (%s)", goal.c_str(), count,
               count == 1 ? "" : "s", here.c_str());
  if (a.params().dpm_budget > 0 && !a.dpm().complete())
    return "the map to " + goal + " is still being built (--dpm-budget)";
  if (!next.available.empty() && next.available.size() < an.world().info().responses.size())
    return "the arcs from here to " + goal + " take responses not available now (available: " +
           responses_text(an, next.available) + ")";
  return "no arc from here to " + goal + " is on the map";
}

// The status line's mode: how the next response is chosen, or what comes instead of one.
std::string mode_label(const Session& session, const Next& n) {
  switch (n.what) {
    case Next::What::kStep: return n.error.empty() ? mode_name(n.decision.mode) : "world error";
    case Next::What::kEndTrial: return "trial over";
    case Next::What::kBeginTrial: return "between trials";
    case Next::What::kGoalEvent: return "goal event";
    case Next::What::kNothing: break;
  }
  return session.is_live() ? "run over" : "recording over";
}

}  // namespace

void Viewer::draw_predictions(Canvas& s, Rect r, const Ahead& ahead) const {
  box(s, r, "predictions");
  const Animat& an = session_.animat();
  const Agent& a = an.agent();
  const int x = r.x + 1, w = r.w - 2, end = r.y + r.h - 1;
  int y = r.y + 1;
  auto line = [&](const std::string& str) {
    if (y < end) text(s, x, y++, str, CellStyle::kText, w);
  };
  const auto abbreviations = response_abbreviations(an);
  const Column sign{.min_width = 3}, resp{.abbreviated = true};
  Table due({{}, sign, resp, sign, {.right = true, .drop = 1}, {.right = true, .tight = true}});
  due.set_abbreviations(abbreviations);
  for (const auto& c : a.corroborations())
    due.add_row(hypothesis_row(an, c.hypothesis, {c.success ? "ok" : "no"},
                               {fmt("%.2f>", c.cm_before), fmt("%.2f", c.cm_after)}));
  due.fit(w);
  line(due.shown(4) ? "due now (Cm before>after):" : "due now (Cm after):");
  if (due.rows() == 0) line("  (none)");
  y += put_table(s, due, x, y, w, end - y, false, [&](std::size_t i) {
    return a.corroborations()[i].success ? CellStyle::kText : CellStyle::kGoal;
  });
  if (!a.created().empty()) line(fmt("created: %zu new", a.created().size()));
  // This step's hypothesis management (paper §2.3): the competitors made, with the hypothesis
  // each was differentiated from and the tokens its s1 adds; the hypotheses removed.
  // (A competitor is its parent with tokens added to s1: "44 from 30 +a@-1".)
  if (!a.differentiated().empty()) {
    line("differentiated:");
    Table diff({{.right = true}, {}, {.right = true}, {.min_width = 4}});
    for (HypothesisId id : a.differentiated())
      if (a.hypotheses().alive(id))
        diff.add_row({std::to_string(id), "from", parent_name(a, id), "+" + extra_name(a, id)});
    y += put_table(s, diff, x, y, w, end - y, false, plain);
  }
  for (const bool evicted : {false, true}) {
    Table gone({{.right = true}, sign, resp, sign, {.right = true}});
    gone.set_abbreviations(abbreviations);
    for (const Removal& rm : a.removed())
      if (rm.evicted == evicted)
        gone.add_row(
            hypothesis_row(an, rm.hypothesis, {std::to_string(rm.id)}, {fmt("%.2f", rm.hypothesis.cm)}));
    if (gone.rows() == 0) continue;
    line(evicted ? "evicted (the cap), Cm:" : "discarded (at chance), Cm:");
    y += put_table(s, gone, x, y, w, end - y, false, [](std::size_t) { return CellStyle::kGoal; });
  }
  // Then what the animat does from this step (Agent::next_decision): the response and why,
  // and the predictions that response makes, with the step each is due at.
  const Next& next = ahead.next;
  const auto [head, why] = next_text(session_, next, ahead.path);
  line(head);
  if (!why.empty())
    for (const std::string& part : wrap(why, w - 2)) line("  " + part);
  if (next.what == Next::What::kStep && next.decision.response != kNone) {
    Table made({sign, resp, sign, {.right = true}});
    made.set_abbreviations(abbreviations);
    const Step n = a.step() - 1;  // the step the response follows
    for (HypothesisId id : next.predictions)
      made.add_row(hypothesis_row(an, id, {}, {fmt("@%llu", static_cast<unsigned long long>(n + a.hypotheses()[id].delay))}));
    line("it predicts:");
    if (made.rows() == 0) line("  (nothing)");
    y += put_table(s, made, x, y, w, end - y, false, plain);
  }
}

void Viewer::draw_path(Canvas& s, Rect r, const Ahead& ahead) const {
  box(s, r, "valenced path");
  const Animat& an = session_.animat();
  const Agent& a = an.agent();
  const auto& path = ahead.path;
  if (path.empty()) {
    const std::string why = no_path_reason(an, ahead.next);
    const std::string said = a.goals().empty() ? why : "(no path from here: " + why + ")";
    int y = r.y + 1;
    for (const std::string& part : wrap(said, r.w - 2))
      if (y < r.y + r.h - 1) text(s, r.x + 1, y++, part, CellStyle::kText, r.w - 2);
    return;
  }
  Table t({{.header = "sign", .min_width = 4}, {.header = "resp", .short_header = "r", .abbreviated = true},
           {.header = "Ce", .right = true, .drop = 1}, {.header = "Pv", .right = true},
           {.header = "level", .short_header = "lv", .right = true, .drop = 2}});
  t.set_abbreviations(response_abbreviations(an));
  for (const ValencedArc& link : path) {
    std::string resp = "goal", ce;
    if (link.arc != kNone && a.hypotheses().alive(link.arc)) {
      const Hypothesis& hh = a.hypotheses()[link.arc];
      resp = response_name(an, hh.r1);
      ce = fmt("%.3f", cost_estimate(hh, a.response_cost()));  // eqn 4 over the arc's t
    }
    t.add_row({a.signs().sign_name(link.sign), resp, ce, fmt("%.3f", link.pv), std::to_string(link.level)});
  }
  put_table(s, t, r.x + 1, r.y + 1, r.w - 2, r.h - 2, true,
            [](std::size_t i) { return i == 0 ? CellStyle::kPath : CellStyle::kText; });
}

void Viewer::draw_goals(Canvas& s, Rect r) const {
  box(s, r, "goals");
  const Agent& a = session_.animat().agent();
  const auto goals = a.goals().ordered();
  const auto& satisfied = session_.satisfied_now();
  const int inner = r.h - 2;
  int y = r.y + 1;
  if (goals.empty()) text(s, r.x + 1, y++, "(none: exploring)", CellStyle::kText, r.w - 2);
  Table t({{}, {.min_width = 4}, {}, {}});
  for (std::size_t i = 0; i < goals.size(); ++i)
    t.add_row({i == 0 ? ">" : " ", a.signs().sign_name(goals[i].sign), fmt("p=%g", goals[i].priority),
               goals[i].rewarded ? "reward" : ""});
  y += put_table(s, t, r.x + 1, y, r.w - 2, std::max(inner - int(satisfied.size()), 1), false,
                 [](std::size_t i) { return i == 0 ? CellStyle::kGoal : CellStyle::kText; });
  for (SignId sg : satisfied)
    if (y < r.y + r.h - 1) text(s, r.x + 1, y++, "  satisfied: " + a.signs().sign_name(sg), CellStyle::kEnd, r.w - 2);
}

void Viewer::draw_browser(Canvas& s, Rect r) const {
  const auto rows = browser_rows();
  const int visible = std::max(r.h - 3, 0);
  const int first = std::min(scroll_, std::max(0, int(rows.size()) - visible));
  const int last = std::min(first + visible, int(rows.size()));
  const char* by = sort_ == SortBy::kCm ? "Cm" : sort_ == SortBy::kActivations ? "activations" : "creation";
  const std::string range = fmt("%d-%d of %zu", first + 1, last, rows.size());
  // The class filter names the rows: "partial hypotheses 1-13 of 23", narrow "partial 1-8/23".
  const std::string what = class_filter_ ? class_name(*class_filter_) : "hypotheses";
  std::vector<Column> title = {
      {.header = (class_filter_ ? what + " hypotheses " : what + " ") + (rows.empty() ? "0" : range),
       .short_header = what + " " + (rows.empty() ? "0" : fmt("%d-%d/%zu", first + 1, last, rows.size()))},
      {.header = std::string("by ") + by, .drop = 1}};
  if (!filter_.empty()) title.push_back({.header = "filter " + filter_, .min_width = 8});
  box(s, r, fields(title, r.w - 6, ", "));
  const Animat& an = session_.animat();
  const Agent& a = an.agent();
  // Dropped when narrow, first to last: made, t, adds, succ, act, parent, id, class (a parent
  // names an id, so both stay longer than the counts). Parent and adds are shown when some
  // hypothesis listed has a parent (one made by differentiation).
  const bool parents = std::any_of(rows.begin(), rows.end(), [&](HypothesisId h) { return has_parent(a, h); });
  std::vector<Column> columns = {
      {.header = "id", .right = true, .drop = 3}, {.header = "s1", .min_width = 4}, {.header = "r", .abbreviated = true},
      {.header = "s2", .min_width = 4}, {.header = "Cm", .right = true}, {.header = "class", .drop = 2},
      {.header = "act", .right = true, .drop = 5}, {.header = "succ", .right = true, .drop = 6},
      {.header = "t", .right = true, .drop = 8}, {.header = "made", .right = true, .drop = 9}};
  if (parents)
    columns.insert(columns.end(), {{.header = "parent", .short_header = "par", .right = true, .drop = 4},
                                   {.header = "adds", .drop = 7, .min_width = 4}});
  Table t(std::move(columns));
  t.set_abbreviations(response_abbreviations(an));
  for (int i = first; i < last; ++i) {
    const Hypothesis& h = a.hypotheses()[rows[i]];
    std::vector<std::string> after = {fmt("%.3f", h.cm), class_name(a.classify(rows[i])),
                                      std::to_string(h.activations), std::to_string(h.successes),
                                      std::to_string(h.delay), std::to_string(h.created)};
    if (parents) after.insert(after.end(), {parent_name(a, rows[i]), extra_name(a, rows[i])});
    t.add_row(hypothesis_row(an, h, {std::to_string(rows[i])}, after));
  }
  put_table(s, t, r.x + 1, r.y + 1, r.w - 2, r.h - 2, true, plain);
}

void Viewer::draw_title(Canvas& s) const {
  const WorldInfo& info = session_.animat().world().info();
  // A file viewed is named first: "replay valenced.srr", "checkpoint run.srck".
  std::vector<Column> f = {{.header = "srse view"}};
  if (const auto& file = session_.viewed(); !file.empty())
    f.push_back({.header = (session_.is_live() ? "checkpoint " : "replay ") + file.filename().string(),
                 .short_header = file.filename().string(), .min_width = 8});
  f.insert(f.end(), {{.header = info.world_name + " (" + info.name + " " + info.version + ")",
                      .short_header = info.world_name, .min_width = 8},
                     {.header = "? help  q quit"}});
  text(s, 0, 0, " " + fields(f, s.width() - 1, "  "), CellStyle::kText, s.width());
}

void Viewer::draw_status(Canvas& s, const Ahead& ahead) const {
  const Animat& a = session_.animat();
  const int y = s.height() - 1;
  const std::string mode = session_.control() == Control::kOperator && session_.is_live()
                               ? "operator" : mode_label(session_, ahead.next);
  const auto step = session_.step();
  std::vector<Column> f = {
      {.header = step ? fmt("step %llu", static_cast<unsigned long long>(*step)) : "step -"},
      {.header = fmt("trial %llu", static_cast<unsigned long long>(a.trials_done() + (a.in_trial() ? 1 : 0)))},
      {.header = mode},
      {.header = fmt("hypotheses %zu", a.agent().hypotheses().size()),
       .short_header = fmt("hyp %zu", a.agent().hypotheses().size()), .drop = 1}};
  // The totals of hypothesis management, once there is one to show (a run without it keeps
  // its status line).
  const Agent& agent = a.agent();
  if (agent.differentiated_count() + agent.discarded_count() + agent.evicted_count() > 0)
    f.push_back({.header = fmt("diff %llu disc %llu evict %llu",
                               static_cast<unsigned long long>(agent.differentiated_count()),
                               static_cast<unsigned long long>(agent.discarded_count()),
                               static_cast<unsigned long long>(agent.evicted_count())),
                 .drop = 2});
  f.insert(f.end(), {
      {.header = fmt("seed %llu", static_cast<unsigned long long>(a.seed())), .drop = 3},
      {.header = fmt("event %zu/%zu", session_.position(), session_.size())},
      {.header = session_.is_live() ? "live" : "replay"}});
  if (running_) f.push_back({.header = fmt("running x%d", speed_)});
  fill(s, {0, y, s.width(), 1}, CellStyle::kText);
  text(s, 0, y, " " + fields(f, s.width() - 1, " | "), CellStyle::kText, s.width());
  const std::string message =
      seeking_ ? "seeking " + seek_progress() + fmt(" of %llu -- any key cancels", static_cast<unsigned long long>(seeking_->to))
               : session_.message();
  if (!message.empty() && s.height() > 2) text(s, 1, y - 1, message, CellStyle::kGoal, s.width() - 2);
}

HelpView Viewer::help_view(int width, int height) const {
  HelpView v;
  // Keys, name and help text in columns; a help text too long for its column goes on below.
  constexpr int kKeys = 11, kName = 13;
  const int w = std::min(width - 4, 96), text_w = std::max(w - 4 - kKeys - kName - 2, 8);
  auto add = [&](const std::string& keys, const std::string& name, const std::string& help) {
    const auto parts = wrap(help, text_w);
    for (std::size_t i = 0; i < parts.size(); ++i)
      v.lines.push_back(i == 0 ? fmt("%-*s %-*s %s", kKeys, keys.c_str(), kName, name.c_str(), parts[i].c_str())
                               : std::string(kKeys + kName + 2, ' ') + parts[i]);
  };
  // What is viewed, first, when it is a file.
  if (const std::string origin = session_.origin(); !origin.empty()) {
    for (const std::string& part : wrap(origin, w - 4)) v.lines.push_back(part);
    v.lines.emplace_back();
  }
  for (const auto& c : command_table())
    add(key_name(c.key) + (c.alt_key != kKeyNone ? " " + key_name(c.alt_key) : ""), c.name, c.help);
  std::string responses;
  const auto& rs = session_.animat().world().info().responses;
  for (std::size_t i = 0; i < rs.size() && i < 9; ++i) responses += fmt(" %zu=%s", i + 1, rs[i].name.c_str());
  add(digit_range(rs.size()), "respond", "as the operator, take an available response:" + responses);
  // The prompts, from their table: what each asks and the keys it takes.
  v.lines.emplace_back();
  v.lines.emplace_back("prompts:");
  for (const auto& p : prompt_table()) add(p.opened_by, "prompt", std::string(p.text) + " " + p.answer);
  // It covers the title and reaches down to the status line.
  const int h = std::min(height - 1, int(v.lines.size()) + 2);
  v.box = {(width - w) / 2, 0, w, h};
  v.page = std::max(h - 2, 1);
  return v;
}

void Viewer::draw_help(Canvas& s) const {
  const HelpView v = help_view(s.width(), s.height());
  const Rect& r = v.box;
  fill(s, r, CellStyle::kText);
  const int lines = int(v.lines.size());
  const int first = std::clamp(help_scroll_, 0, std::max(lines - v.page, 0));
  constexpr const char* kMore[] = {" ^ more ", " v more "};
  box(s, r, lines > v.page ? "help: up/down, pgup/pgdn, home/end scroll; other keys close" : "help (any key closes)",
      first > 0 ? 10 : 0);
  for (int i = 0; i < v.page && first + i < lines; ++i)
    text(s, r.x + 2, r.y + 1 + i, v.lines[first + i], CellStyle::kText, r.w - 4);
  // Where there is more, the frame says so.
  if (first > 0) text(s, r.x + r.w - 11, r.y, kMore[0]);
  if (first + v.page < lines) text(s, r.x + r.w - 11, r.y + r.h - 1, kMore[1]);
}

void Viewer::draw_chooser(Canvas& s) const {
  const auto signs = chooser_signs();
  const int w = 40, h = std::min(s.height() - 4, 16);
  const int x = (s.width() - w) / 2, y = 2;
  fill(s, {x, y, w, h}, CellStyle::kText);
  box(s, {x, y, w, h}, fmt("assert a goal, priority %g (+/-)", chooser_priority_));
  text(s, x + 2, y + 1, "search: " + chooser_filter_ + "_", CellStyle::kText, w - 4);
  const int visible = h - 3;
  const int first = std::max(0, chooser_index_ - visible + 1);
  const SignTable& table = session_.animat().agent().signs();
  for (int i = 0; i < visible && first + i < int(signs.size()); ++i)
    text(s, x + 2, y + 2 + i, (first + i == chooser_index_ ? "> " : "  ") + table.sign_name(signs[first + i]),
         first + i == chooser_index_ ? CellStyle::kGoal : CellStyle::kText, w - 4);
}

void Viewer::draw(Canvas& s) const {
  fill(s, {0, 0, s.width(), s.height()}, CellStyle::kPlain);
  if (s.width() < kMinWidth || s.height() < kMinHeight) {
    text(s, 0, 0, fmt("terminal too small: %dx%d, srse view needs %dx%d", s.width(), s.height(),
                      kMinWidth, kMinHeight), CellStyle::kText, s.width());
    return;
  }
  const Ahead ahead{session_.next(), session_.animat().agent().valenced_path()};
  draw_title(s);
  const Layout l = layout(s.width(), s.height());
  if (l.map.w > 0) draw_map(s, l.map, ahead);
  if (l.goals.w > 0) draw_goals(s, l.goals);
  if (l.traces.w > 0) draw_traces(s, l.traces);
  if (l.predictions.w > 0) draw_predictions(s, l.predictions, ahead);
  if (l.path.w > 0) draw_path(s, l.path, ahead);
  draw_browser(s, l.browser);
  draw_status(s, ahead);
  if (overlay_ == Layer::kHelp) draw_help(s);
  if (overlay_ == Layer::kGoalChooser) draw_chooser(s);
  if (overlay_ == Layer::kPrompt || overlay_ == Layer::kConfirm) draw_prompt(s);
}

// The line above the status: a prompt being answered (its end, where the typing is, when it
// is long), or the question before discarding events.
void Viewer::draw_prompt(Canvas& s) const {
  fill(s, {0, s.height() - 2, s.width(), 1}, CellStyle::kText);
  const int room = s.width() - 2;
  if (overlay_ == Layer::kConfirm) {
    text(s, 1, s.height() - 2, confirm_, CellStyle::kGoal, room);
    return;
  }
  const std::string line = std::string(prompt_info(prompt_for_).text) + " " + prompt_ + "_";
  text(s, 1, s.height() - 2,
       int(line.size()) <= room ? line : std::string(1, kElided) + line.substr(line.size() - room + 1));
}

}  // namespace srse::viewer
