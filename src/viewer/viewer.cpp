#include "viewer/viewer.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <functional>
#include <optional>

#include "viewer/layout.hpp"

namespace srse::viewer {

namespace {

// Every string goes onto the screen through here: one longer than its room ends in '~'.
void text(Canvas& s, int x, int y, const std::string& str, CellStyle style = CellStyle::kText,
          int max_width = 1 << 20) {
  const std::string shown = elide(str, max_width);
  for (int i = 0; i < static_cast<int>(shown.size()); ++i) s.put(x + i, y, shown[i], style);
}

void box(Canvas& s, Rect r, const std::string& title) {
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
  text(s, r.x + 2, r.y, " " + title + " ", CellStyle::kText, r.w - 4);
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

constexpr const char* kDefaultReplay = "session.srr";
constexpr const char* kDefaultCheckpoint = "session.srck";

}  // namespace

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

void Viewer::jump(const std::string& to) {  // "N": the agent's step N; "eN": event N
  const bool event = !to.empty() && to[0] == 'e';
  const std::optional<std::uint64_t> n = parse_number(event ? to.substr(1) : to);
  if (!n) {
    session_.set_message("g: expected a step number N or an event eN, not '" + to + "'");
    return;
  }
  if (!event) {
    running_ = false;
    seeking_ = *n;
    seek_some();  // a short seek is done at once
    return;
  }
  session_.seek(*n);
  if (*n > session_.size())
    session_.set_message(fmt("g: there are %zu events; this is the last", session_.size()));
}

void Viewer::seek_some() {
  if (!session_.seek_step(*seeking_, kSeekChunk)) return;
  const Step at = session_.animat().agent().step();
  if (at < *seeking_)
    session_.set_message(fmt("g: stopped at step %llu: ", static_cast<unsigned long long>(at)) +
                         session_.message());
  seeking_.reset();
}

void Viewer::finish_prompt() {
  overlay_ = Layer::kNone;
  try {
    switch (prompt_for_) {
      case PromptFor::kJump: jump(prompt_); break;
      case PromptFor::kFilter:
        filter_ = prompt_;
        scroll_ = 0;
        break;
      case PromptFor::kReplayFile:
      case PromptFor::kCheckpointFile: write_session_file(); break;
    }
  } catch (const std::exception& e) {
    session_.set_message(std::string("error: ") + e.what());
  }
  prompt_.clear();
}

void Viewer::write_session_file() {
  const bool replay = prompt_for_ == PromptFor::kReplayFile;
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
    session_.set_message(fmt("g: cancelled at step %llu (of %llu)",
                             static_cast<unsigned long long>(session_.animat().agent().step()),
                             static_cast<unsigned long long>(*seeking_)));
    seeking_.reset();
    return {};
  }
  switch (overlay_) {
    case Layer::kHelp: return help_key(key);
    case Layer::kPrompt: return prompt_key(key);
    case Layer::kGoalChooser: return chooser_key(key);
    case Layer::kNone: break;
  }
  return command_key(key);
}

HandleResult Viewer::help_key(int key) {  // the scrolling keys scroll it; any other key closes it
  HandleResult r;
  const CommandInfo* c = command_for(key);
  if (c != nullptr && is_scroll(c->id)) {
    const HelpView v = help_view(width_, height_);
    help_scroll_ = std::clamp(help_scroll_ + scroll_step(c->id, v.page), 0,
                              std::max(int(v.lines.size()) - v.page, 0));
    return r;
  }
  overlay_ = Layer::kNone;
  if (key == 'q') r.quit = true;
  return r;
}

HandleResult Viewer::prompt_key(int key) {
  if (key == kKeyEnter) finish_prompt();
  else if (key == kKeyEscape) overlay_ = Layer::kNone, prompt_.clear();
  else if (key == kKeyBackspace) { if (!prompt_.empty()) prompt_.pop_back(); }
  else if (key == ' ' || (key > 32 && key < 127)) prompt_ += static_cast<char>(key);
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

void Viewer::choose_goal(const std::vector<SignId>& signs) {
  overlay_ = Layer::kNone;
  if (chooser_index_ >= 0 && chooser_index_ < int(signs.size()))
    session_.assert_goal(session_.animat().agent().signs().sign_name(signs[chooser_index_]),
                         chooser_priority_);
  else session_.set_message("G: no known sign contains '" + chooser_filter_ + "'");
}

HandleResult Viewer::command_key(int key) {
  HandleResult r;
  const CommandInfo* c = command_for(key);
  if (c != nullptr && c->id == CommandId::kQuit) {  // the last message stays on the final screen
    r.quit = true;
    return r;
  }
  session_.set_message("");  // a key's message is about that key: the last one's goes
  if (key >= '1' && key <= '9') operator_key(key);  // digits 1..9 take the responses 0..8
  else if (c != nullptr) run_command(*c);
  else if (key_name(key) == "?") session_.set_message("unknown key (? for help)");
  else if (key > 32 && key < 127) session_.set_message("unknown key '" + key_name(key) + "' (? for help)");
  else session_.set_message(key_name(key) + " does nothing here (? for help)");
  return r;
}

// What a key cannot do in this state it says, so that no key is silently ignored.
void Viewer::say(int key, const std::string& why) { session_.set_message(key_name(key) + ": " + why); }

void Viewer::run_command(const CommandInfo& c) {
  switch (c.id) {
    case CommandId::kStepForward: session_.forward(); break;
    case CommandId::kStepBack: session_.back(); break;
    case CommandId::kRunPause: run_pause(c); break;
    case CommandId::kFaster:
    case CommandId::kSlower: change_speed(c); break;
    case CommandId::kJump: open_prompt(PromptFor::kJump); break;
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
    case CommandId::kPageDown: scroll_browser(c); break;
    case CommandId::kSort:
      sort_ = sort_ == SortBy::kCm ? SortBy::kActivations
                                   : sort_ == SortBy::kActivations ? SortBy::kCreated : SortBy::kCm;
      scroll_ = 0;
      break;
    case CommandId::kFilter: open_prompt(PromptFor::kFilter, filter_); break;
    case CommandId::kClassFilter: cycle_class_filter(); break;
    case CommandId::kOperator:
    case CommandId::kAssertGoal:
    case CommandId::kRemoveGoal: operator_command(c); break;
    case CommandId::kWriteReplay: open_prompt(PromptFor::kReplayFile); break;
    case CommandId::kWriteCheckpoint: open_prompt(PromptFor::kCheckpointFile); break;
    case CommandId::kHelp:
      overlay_ = Layer::kHelp;
      help_scroll_ = 0;
      break;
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
void Viewer::open_prompt(PromptFor what, const std::string& text) {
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
  const int by = scroll_step(c.id, page);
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
    session_.remove_goal(session_.animat().agent().signs().sign_name(g->sign));
  } else {
    say(c.key, "there is no goal to remove");
  }
}

void Viewer::operator_key(int key) {
  if (!session_.is_live()) say(key, kRecordedIsFixed);
  else if (session_.control() != Control::kOperator)
    say(key, "the model has control: press o to take it, then 1-9 choose a response");
  else session_.operator_step(static_cast<ResponseId>(key - '1'));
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

// The side of the square canvas a world's whole drawing fits in (the drawing of the state at
// hand: a map does not change its size as the robot moves).
int canvas_size(const World& world) {
  for (int size = kProbeSize;; size *= 2) {
    Canvas probe(size, size);
    world.render(probe, {});
    const auto [w, h] = drawn_extent(probe);
    if ((w < size && h < size) || size >= kMaxProbeSize) return size;
  }
}

std::pair<int, int> map_extent(const World& world, int size) {
  Canvas probe(size, size);
  world.render(probe, {});
  return drawn_extent(probe);
}

// The first of a map's `size` cells shown in `room` cells: 0 if it all fits, else the robot
// (at `robot`, -1 if none was drawn) centred, without showing past either edge.
int viewport(int size, int room, int robot) {
  if (size <= room || robot < 0) return 0;
  return std::clamp(robot - room / 2, 0, size - room);
}

CellStyle plain(std::size_t) { return CellStyle::kText; }

}  // namespace

Layout Viewer::layout(int width, int height) const {
  Layout l;
  const int top = 1, bottom = height - 2;  // the last line is the status, one for messages
  const int avail = bottom - top;
  const auto [map_w, map_h] = map_extent(session_.animat().world(), world_canvas_size());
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
  if (canvas_size_ == 0) canvas_size_ = canvas_size(session_.animat().world());
  return canvas_size_;
}

int Viewer::browser_page() const { return std::max(layout(width_, height_).browser.h - 3, 1); }

void Viewer::draw_map(Canvas& s, Rect r) const {
  const Animat& a = session_.animat();
  box(s, r, "world: " + a.world().info().world_name);
  Canvas full(world_canvas_size(), world_canvas_size());
  srse::Overlay ov;
  const Agent& agent = a.agent();
  if (const Goal* g = agent.goals().top())
    for (TokenId t : agent.signs().items(g->sign))
      if (a.world_token(t) != kNone) ov.goal_tokens.push_back(a.world_token(t));
  for (const ValencedArc& link : agent.valenced_path())
    for (TokenId t : agent.signs().items(link.sign))
      if (a.world_token(t) != kNone) ov.path_tokens.push_back(a.world_token(t));
  a.world().render(full, ov);
  // A map larger than its panel follows the robot.
  const auto [map_w, map_h] = drawn_extent(full);
  int robot_x = -1, robot_y = -1;
  for (int j = 0; j < map_h && robot_x < 0; ++j)
    for (int i = 0; i < map_w; ++i)
      if (full.at(i, j).style == CellStyle::kRobot) {
        robot_x = i, robot_y = j;
        break;
      }
  const int iw = r.w - 2, ih = r.h - 2;
  const int ox = viewport(map_w, iw, robot_x), oy = viewport(map_h, ih, robot_y);
  if (map_w > iw || map_h > ih) {  // a window of the drawing: the world may keep a panel in it
    ov.view_x = ox, ov.view_y = oy, ov.view_w = std::min(iw, map_w), ov.view_h = std::min(ih, map_h);
    full = Canvas(full.width(), full.height());
    a.world().render(full, ov);
  }
  for (int j = 0; j < ih && oy + j < full.height(); ++j)
    for (int i = 0; i < iw && ox + i < full.width(); ++i)
      if (const Cell& c = full.at(ox + i, oy + j); c.ch != ' ') s.put(r.x + 1 + i, r.y + 1 + j, c.ch, c.style);
  // The frame marks the sides with more map beyond them.
  if (ox > 0) s.put(r.x, r.y + r.h / 2, '<', CellStyle::kText);
  if (ox + iw < map_w) s.put(r.x + r.w - 1, r.y + r.h / 2, '>', CellStyle::kText);
  if (oy > 0) s.put(r.x + r.w - 3, r.y, '^', CellStyle::kText);
  if (oy + ih < map_h) s.put(r.x + r.w - 3, r.y + r.h - 1, 'v', CellStyle::kText);
}

void Viewer::draw_traces(Canvas& s, Rect r) const {
  box(s, r, "traces");
  const Animat& an = session_.animat();
  const Agent& a = an.agent();
  Table t({{.header = "step", .right = true}, {.header = "response", .short_header = "r"},
           {.header = "signs", .min_width = 4}});
  for (std::size_t i = 0; i < a.trace().size(); ++i) {  // newest first
    const TraceEntry& e = a.trace().back(i);
    std::string signs;
    for (SignId sg : e.signs) signs += (signs.empty() ? "" : " ") + a.signs().sign_name(sg);
    t.add_row({std::to_string(e.step), e.response == kNone ? "-" : response_name(an, e.response), signs});
  }
  put_table(s, t, r.x + 1, r.y + 1, r.w - 2, r.h - 2, true, plain);
}

void Viewer::draw_predictions(Canvas& s, Rect r) const {
  box(s, r, "predictions");
  const Animat& an = session_.animat();
  const Agent& a = an.agent();
  const int x = r.x + 1, w = r.w - 2, end = r.y + r.h - 1;
  int y = r.y + 1;
  auto line = [&](const std::string& str) {
    if (y < end) text(s, x, y++, str, CellStyle::kText, w);
  };
  const Column sign{.min_width = 3}, resp{};
  Table due({{}, sign, resp, sign, {.right = true, .drop = 1}, {.right = true, .tight = true}});
  for (const auto& c : a.corroborations())
    due.add_row(hypothesis_row(an, c.hypothesis, {c.success ? "ok" : "no"},
                               {fmt("%.2f>", c.cm_before), fmt("%.2f", c.cm_after)}));
  due.fit(w);
  line(due.shown(4) ? "due now (Cm before>after):" : "due now (Cm after):");
  if (due.rows() == 0) line("  (none)");
  y += put_table(s, due, x, y, w, end - y, false, [&](std::size_t i) {
    return a.corroborations()[i].success ? CellStyle::kText : CellStyle::kGoal;
  });
  Table made({sign, resp, sign, {.right = true}});
  for (HypothesisId id : a.predictions())
    made.add_row(hypothesis_row(an, id, {}, {fmt("@%llu", static_cast<unsigned long long>(a.step() - 1 + a.hypotheses()[id].delay))}));
  line("made at this step:");
  if (made.rows() == 0) line("  (none)");
  y += put_table(s, made, x, y, w, end - y, false, plain);
  if (!a.created().empty()) line(fmt("created: %zu new", a.created().size()));
  // Hypothesis management at this step (paper §2.3): the competitors made, with the hypothesis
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
    for (const Removal& rm : a.removed())
      if (rm.evicted == evicted)
        gone.add_row(
            hypothesis_row(an, rm.hypothesis, {std::to_string(rm.id)}, {fmt("%.2f", rm.hypothesis.cm)}));
    if (gone.rows() == 0) continue;
    line(evicted ? "evicted (the cap), Cm:" : "discarded (at chance), Cm:");
    y += put_table(s, gone, x, y, w, end - y, false, [](std::size_t) { return CellStyle::kGoal; });
  }
}

void Viewer::draw_path(Canvas& s, Rect r) const {
  box(s, r, "valenced path");
  const Animat& an = session_.animat();
  const Agent& a = an.agent();
  const auto path = a.valenced_path();
  if (path.empty()) {
    text(s, r.x + 1, r.y + 1, a.goals().empty() ? "(no goal)" : "(no path from here)", CellStyle::kText, r.w - 2);
    return;
  }
  Table t({{.header = "sign", .min_width = 4}, {.header = "resp", .short_header = "r"},
           {.header = "Ce", .right = true, .drop = 1}, {.header = "Pv", .right = true},
           {.header = "level", .short_header = "lv", .right = true, .drop = 2}});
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
      {.header = "id", .right = true, .drop = 3}, {.header = "s1", .min_width = 4}, {.header = "r"},
      {.header = "s2", .min_width = 4}, {.header = "Cm", .right = true}, {.header = "class", .drop = 2},
      {.header = "act", .right = true, .drop = 5}, {.header = "succ", .right = true, .drop = 6},
      {.header = "t", .right = true, .drop = 8}, {.header = "made", .right = true, .drop = 9}};
  if (parents)
    columns.insert(columns.end(), {{.header = "parent", .short_header = "par", .right = true, .drop = 4},
                                   {.header = "adds", .drop = 7, .min_width = 4}});
  Table t(std::move(columns));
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
  text(s, 0, 0,
       " " + fields({{.header = "srse view"},
                     {.header = info.world_name + " (" + info.name + " " + info.version + ")",
                      .short_header = info.world_name, .min_width = 8},
                     {.header = "? help  q quit"}},
                    s.width() - 1, "  "),
       CellStyle::kText, s.width());
}

void Viewer::draw_status(Canvas& s) const {
  const Animat& a = session_.animat();
  const int y = s.height() - 1;
  std::string mode = "exploring";
  if (session_.control() == Control::kOperator) mode = "operator";
  else if (const ReplayEvent* e = session_.last_event(); e && e->kind == EventKind::kStep)
    mode = mode_name(session_.last_decision().mode);
  else if (!a.agent().goals().empty()) mode = "valenced";
  std::vector<Column> f = {
      {.header = fmt("step %llu", static_cast<unsigned long long>(a.agent().step()))},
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
      seeking_ ? fmt("seeking step %llu of %llu -- any key cancels",
                     static_cast<unsigned long long>(a.agent().step()), static_cast<unsigned long long>(*seeking_))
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
  for (const auto& c : command_table())
    add(key_name(c.key) + (c.alt_key != kKeyNone ? " " + key_name(c.alt_key) : ""), c.name, c.help);
  std::string responses;
  const auto& rs = session_.animat().world().info().responses;
  for (std::size_t i = 0; i < rs.size() && i < 9; ++i) responses += fmt(" %zu=%s", i + 1, rs[i].name.c_str());
  add("1-9", "respond", "as the operator, take a response:" + responses);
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
  box(s, r, lines > v.page ? "help: up/down, pgup/pgdn scroll; other keys close" : "help (any key closes)");
  for (int i = 0; i < v.page && first + i < lines; ++i)
    text(s, r.x + 2, r.y + 1 + i, v.lines[first + i], CellStyle::kText, r.w - 4);
  // Where there is more, the frame says so.
  if (first > 0) text(s, r.x + r.w - 11, r.y, " ^ more ");
  if (first + v.page < lines) text(s, r.x + r.w - 11, r.y + r.h - 1, " v more ");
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
  draw_title(s);
  const Layout l = layout(s.width(), s.height());
  if (l.map.w > 0) draw_map(s, l.map);
  if (l.goals.w > 0) draw_goals(s, l.goals);
  if (l.traces.w > 0) draw_traces(s, l.traces);
  if (l.predictions.w > 0) draw_predictions(s, l.predictions);
  if (l.path.w > 0) draw_path(s, l.path);
  draw_browser(s, l.browser);
  draw_status(s);
  if (overlay_ == Layer::kHelp) draw_help(s);
  if (overlay_ == Layer::kGoalChooser) draw_chooser(s);
  if (overlay_ == Layer::kPrompt) draw_prompt(s);
}

void Viewer::draw_prompt(Canvas& s) const {
  const std::string what = prompt_for_ == PromptFor::kJump ? "jump to step N (or event eN): "
                           : prompt_for_ == PromptFor::kFilter ? "filter by sign: "
                           : prompt_for_ == PromptFor::kReplayFile
                               ? std::string("write replay to (") + kDefaultReplay + "): "
                               : std::string("write checkpoint to (") + kDefaultCheckpoint + "): ";
  fill(s, {0, s.height() - 2, s.width(), 1}, CellStyle::kText);
  // A long answer shows its end, where the typing is.
  const std::string line = what + prompt_ + "_";
  const int room = s.width() - 2;
  text(s, 1, s.height() - 2,
       int(line.size()) <= room ? line : std::string(1, kElided) + line.substr(line.size() - room + 1));
}

}  // namespace srse::viewer
