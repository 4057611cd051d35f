#include "viewer/viewer.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <optional>

namespace srse::viewer {

namespace {

void text(Canvas& s, int x, int y, const std::string& str, CellStyle style = CellStyle::kText,
          int max_width = 1 << 20) {
  for (int i = 0; i < static_cast<int>(str.size()) && i < max_width; ++i) s.put(x + i, y, str[i], style);
}

void box(Canvas& s, int x, int y, int w, int h, const std::string& title) {
  if (w < 2 || h < 2) return;
  for (int i = 1; i < w - 1; ++i) {
    s.put(x + i, y, '-', CellStyle::kPlain);
    s.put(x + i, y + h - 1, '-', CellStyle::kPlain);
  }
  for (int j = 1; j < h - 1; ++j) {
    s.put(x, y + j, '|', CellStyle::kPlain);
    s.put(x + w - 1, y + j, '|', CellStyle::kPlain);
  }
  for (int cx : {x, x + w - 1})
    for (int cy : {y, y + h - 1}) s.put(cx, cy, '+', CellStyle::kPlain);
  text(s, x + 2, y, " " + title + " ", CellStyle::kText, w - 4);
}

std::string fmt(const char* f, auto... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, args...);
  return buf;
}

const std::string& response_name(const Animat& a, ResponseId r) {
  static const std::string none = "-";
  const auto& rs = a.world().info().responses;
  return r < rs.size() ? rs[r].name : none;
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

}  // namespace

std::vector<std::pair<SignId, HypothesisId>> valenced_path(const Animat& animat) {
  std::vector<std::pair<SignId, HypothesisId>> path;
  const Agent& agent = animat.agent();
  const DynamicPolicyMap& dpm = agent.dpm();
  if (!dpm.built()) return path;
  SignId at = kNone;
  double best = DynamicPolicyMap::kUnreached;
  for (SignId s : agent.active_signs())
    if (dpm.best_arc(s) != kNone && dpm.pv(s) < best) {
      best = dpm.pv(s);
      at = s;
    }
  for (int guard = 0; at != kNone && guard < 256; ++guard) {
    const HypothesisId arc = dpm.best_arc(at);
    path.emplace_back(at, arc);
    if (arc == kNone) break;
    at = agent.hypotheses()[arc].s2;
  }
  return path;
}

int Viewer::tick_delay_ms() const { return 200; }

void Viewer::tick() {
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
  for (HypothesisId h = 0; h < a.hypotheses().size(); ++h) {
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
    session_.seek_step(*n);
    return;
  }
  session_.seek(*n);
  if (*n > session_.size())
    session_.set_message(fmt("g: there are %zu events; this is the last", session_.size()));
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
        session_.write_replay(prompt_.empty() ? "session.srr" : prompt_);
        session_.set_message("wrote " + (prompt_.empty() ? std::string("session.srr") : prompt_));
        break;
      case PromptFor::kCheckpointFile:
        session_.write_checkpoint(prompt_.empty() ? "session.srck" : prompt_);
        session_.set_message("wrote " + (prompt_.empty() ? std::string("session.srck") : prompt_));
        break;
    }
  } catch (const std::exception& e) {
    session_.set_message(std::string("error: ") + e.what());
  }
  prompt_.clear();
}

void Viewer::run_command(const CommandInfo& c) {
  // What a key cannot do in this state it says, so that no key is silently ignored.
  const std::string key = key_name(c.key) + ": ";
  auto say = [&](const std::string& why) { session_.set_message(key + why); };
  const bool live = session_.is_live();
  switch (c.id) {
    case CommandId::kStepForward: session_.forward(); break;
    case CommandId::kStepBack: session_.back(); break;
    case CommandId::kRunPause:
      if (running_) running_ = false;
      else if (const std::string why = session_.blocked(); !why.empty()) say(why);
      else running_ = true;
      break;
    case CommandId::kFaster:
    case CommandId::kSlower: {
      const int before = speed_;
      speed_ = c.id == CommandId::kFaster ? std::min(speed_ * 2, kMaxSpeed) : std::max(speed_ / 2, 1);
      if (speed_ == before) say(fmt("already the %s (x%d)", speed_ == 1 ? "slowest" : "fastest", speed_));
      else say(fmt("speed x%d%s", speed_, running_ ? "" : " (r runs)"));
      break;
    }
    case CommandId::kJump:
      overlay_ = Layer::kPrompt;
      prompt_for_ = PromptFor::kJump;
      break;
    case CommandId::kNextTrial: session_.next_trial(); break;
    case CommandId::kTogglePanelMap: show_map_ = !show_map_; break;
    case CommandId::kTogglePanelGoals: show_goals_ = !show_goals_; break;
    case CommandId::kTogglePanelTraces:
    case CommandId::kTogglePanelPredictions:
    case CommandId::kTogglePanelPath: {
      bool& shown = c.id == CommandId::kTogglePanelTraces        ? show_traces_
                    : c.id == CommandId::kTogglePanelPredictions ? show_predictions_
                                                                 : show_path_;
      shown = !shown;
      if (big_browser_)
        say(fmt("%s the %s, under the large browser (h for the normal layout)",
                shown ? "shows" : "hides", c.name));
      break;
    }
    case CommandId::kBrowser: big_browser_ = !big_browser_; break;
    case CommandId::kScrollUp: scroll_ = std::max(0, scroll_ - 1); break;
    case CommandId::kScrollDown: ++scroll_; break;
    case CommandId::kPageUp: scroll_ = std::max(0, scroll_ - 10); break;
    case CommandId::kPageDown: scroll_ += 10; break;
    case CommandId::kSort:
      sort_ = sort_ == SortBy::kCm ? SortBy::kActivations
                                   : sort_ == SortBy::kActivations ? SortBy::kCreated : SortBy::kCm;
      scroll_ = 0;
      break;
    case CommandId::kFilter:
      overlay_ = Layer::kPrompt;
      prompt_for_ = PromptFor::kFilter;
      prompt_ = filter_;
      break;
    case CommandId::kOperator:
      if (!live) {
        say(kRecordedIsFixed);
        break;
      }
      session_.set_control(session_.control() == Control::kModel ? Control::kOperator : Control::kModel);
      running_ = false;
      break;
    case CommandId::kAssertGoal:
      if (!live) {
        say(kRecordedIsFixed);
        break;
      }
      overlay_ = Layer::kGoalChooser;
      chooser_filter_.clear();
      chooser_index_ = 0;
      chooser_priority_ = 1.0;
      break;
    case CommandId::kRemoveGoal:
      if (!live) say(kRecordedIsFixed);
      else if (const Goal* g = session_.animat().agent().goals().top())
        session_.remove_goal(session_.animat().agent().signs().sign_name(g->sign));
      else say("there is no goal to remove");
      break;
    case CommandId::kWriteReplay:
      overlay_ = Layer::kPrompt;
      prompt_for_ = PromptFor::kReplayFile;
      break;
    case CommandId::kWriteCheckpoint:
      overlay_ = Layer::kPrompt;
      prompt_for_ = PromptFor::kCheckpointFile;
      break;
    case CommandId::kHelp: overlay_ = Layer::kHelp; break;
    case CommandId::kQuit: break;
  }
}

void Viewer::operator_key(int key) {
  const std::string says = std::string(1, static_cast<char>(key)) + ": ";
  if (!session_.is_live()) session_.set_message(says + kRecordedIsFixed);
  else if (session_.control() != Control::kOperator)
    session_.set_message(says + "the model has control: press o to take it, then 1-9 choose a response");
  else session_.operator_step(static_cast<ResponseId>(key - '1'));
}

HandleResult Viewer::handle_key(int key) {
  HandleResult r;
  if (key == kKeyResize) return r;
  if (key == kKeyTick) {
    tick();
    return r;
  }
  if (overlay_ == Layer::kHelp) {
    overlay_ = Layer::kNone;
    if (key == 'q') r.quit = true;
    return r;
  }
  if (overlay_ == Layer::kPrompt) {
    if (key == kKeyEnter) finish_prompt();
    else if (key == kKeyEscape) overlay_ = Layer::kNone, prompt_.clear();
    else if (key == kKeyBackspace) { if (!prompt_.empty()) prompt_.pop_back(); }
    else if (key == ' ' || (key > 32 && key < 127)) prompt_ += static_cast<char>(key);
    return r;
  }
  if (overlay_ == Layer::kGoalChooser) {
    const auto signs = chooser_signs();
    if (key == kKeyEscape) overlay_ = Layer::kNone;
    else if (key == kKeyUp) chooser_index_ = std::max(0, chooser_index_ - 1);
    else if (key == kKeyDown) chooser_index_ = std::min<int>(chooser_index_ + 1, int(signs.size()) - 1);
    else if (key == '+') chooser_priority_ += 1.0;
    else if (key == '-') chooser_priority_ -= 1.0;
    else if (key == kKeyBackspace) { if (!chooser_filter_.empty()) chooser_filter_.pop_back(); chooser_index_ = 0; }
    else if (key == kKeyEnter) {
      overlay_ = Layer::kNone;
      if (chooser_index_ >= 0 && chooser_index_ < int(signs.size()))
        session_.assert_goal(session_.animat().agent().signs().sign_name(signs[chooser_index_]),
                             chooser_priority_);
      else session_.set_message("G: no known sign contains '" + chooser_filter_ + "'");
    } else if (key > 32 && key < 127) {
      chooser_filter_ += static_cast<char>(key);
      chooser_index_ = 0;
    }
    return r;
  }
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

// --- drawing --------------------------------------------------------------------------------

void Viewer::draw_map(Canvas& s, int x, int y, int w, int h) const {
  const Animat& a = session_.animat();
  box(s, x, y, w, h, "world: " + a.world().info().world_name);
  Canvas map(w - 2, h - 2);
  srse::Overlay ov;
  const Agent& agent = a.agent();
  if (const Goal* g = agent.goals().top())
    for (TokenId t : agent.signs().items(g->sign))
      if (a.world_token(t) != kNone) ov.goal_tokens.push_back(a.world_token(t));
  for (const auto& [sign, arc] : valenced_path(a))
    for (TokenId t : agent.signs().items(sign))
      if (a.world_token(t) != kNone) ov.path_tokens.push_back(a.world_token(t));
  a.world().render(map, ov);
  for (int j = 0; j < map.height(); ++j)
    for (int i = 0; i < map.width(); ++i)
      if (map.at(i, j).ch != ' ') s.put(x + 1 + i, y + 1 + j, map.at(i, j).ch, map.at(i, j).style);
}

void Viewer::draw_traces(Canvas& s, int x, int y, int w, int h) const {
  box(s, x, y, w, h, "traces");
  const Agent& a = session_.animat().agent();
  text(s, x + 1, y + 1, fmt("%6s  %-8s %s", "step", "response", "signs"), CellStyle::kText, w - 2);
  for (int i = 0; i < int(a.trace().size()) && i < h - 3; ++i) {
    const TraceEntry& e = a.trace().back(i);
    std::string signs;
    for (SignId sg : e.signs) signs += (signs.empty() ? "" : " ") + a.signs().sign_name(sg);
    text(s, x + 1, y + 2 + i,
         fmt("%6llu  %-8s %s", static_cast<unsigned long long>(e.step),
             e.response == kNone ? "-" : response_name(session_.animat(), e.response).c_str(),
             signs.c_str()),
         CellStyle::kText, w - 2);
  }
}

void Viewer::draw_predictions(Canvas& s, int x, int y, int w, int h) const {
  box(s, x, y, w, h, "predictions");
  const Animat& an = session_.animat();
  const Agent& a = an.agent();
  int row = y + 1;
  auto line = [&](const std::string& str, CellStyle st = CellStyle::kText) {
    if (row < y + h - 1) text(s, x + 1, row++, str, st, w - 2);
  };
  auto hyp = [&](HypothesisId id) {
    const Hypothesis& hh = a.hypotheses()[id];
    return a.signs().sign_name(hh.s1) + " " + response_name(an, hh.r1) + " " +
           a.signs().sign_name(hh.s2);
  };
  line("due now (Cm before>after):");
  if (a.corroborations().empty()) line("  (none)");
  for (const auto& c : a.corroborations())
    line(fmt("%s %s %.2f>%.2f", c.success ? "ok" : "no", hyp(c.hypothesis).c_str(), c.cm_before,
             c.cm_after),
         c.success ? CellStyle::kText : CellStyle::kGoal);
  line("made at this step:");
  if (a.predictions().empty()) line("  (none)");
  for (HypothesisId id : a.predictions())
    line(fmt("   %s @%llu", hyp(id).c_str(),
             static_cast<unsigned long long>(a.step() - 1 + a.hypotheses()[id].delay)));
  if (!a.created().empty()) line(fmt("created: %zu new", a.created().size()));
}

void Viewer::draw_path(Canvas& s, int x, int y, int w, int h) const {
  box(s, x, y, w, h, "valenced path");
  const Animat& an = session_.animat();
  const Agent& a = an.agent();
  const auto path = valenced_path(an);
  if (path.empty()) {
    text(s, x + 1, y + 1, a.goals().empty() ? "(no goal)" : "(no path from here)", CellStyle::kText, w - 2);
    return;
  }
  text(s, x + 1, y + 1, fmt("%-10s %-4s %6s %7s %5s", "sign", "resp", "Ce", "Pv", "level"),
       CellStyle::kText, w - 2);
  for (int i = 0; i < int(path.size()) && i < h - 3; ++i) {
    const auto& [sign, arc] = path[i];
    const DynamicPolicyMap& dpm = a.dpm();
    std::string resp = "goal", ce = "";
    if (arc != kNone) {
      const Hypothesis& hh = a.hypotheses()[arc];
      resp = response_name(an, hh.r1);
      ce = fmt("%6.3f", an.agent().response_cost()[hh.r1] / hh.cm);
    }
    text(s, x + 1, y + 2 + i,
         fmt("%-10s %-4s %6s %7.3f %5u", a.signs().sign_name(sign).c_str(), resp.c_str(),
             ce.c_str(), dpm.pv(sign), dpm.level(sign)),
         i == 0 ? CellStyle::kPath : CellStyle::kText, w - 2);
  }
}

void Viewer::draw_goals(Canvas& s, int x, int y, int w, int h) const {
  box(s, x, y, w, h, "goals");
  const Agent& a = session_.animat().agent();
  const auto goals = a.goals().ordered();
  int row = y + 1;
  if (goals.empty()) text(s, x + 1, row++, "(none: exploring)", CellStyle::kText, w - 2);
  for (std::size_t i = 0; i < goals.size() && row < y + h - 1; ++i)
    text(s, x + 1, row++,
         fmt("%s %-10s p=%g%s", i == 0 ? ">" : " ", a.signs().sign_name(goals[i].sign).c_str(),
             goals[i].priority, goals[i].rewarded ? " reward" : ""),
         i == 0 ? CellStyle::kGoal : CellStyle::kText, w - 2);
  for (SignId sg : session_.satisfied_now())
    if (row < y + h - 1)
      text(s, x + 1, row++, "  satisfied: " + a.signs().sign_name(sg), CellStyle::kEnd, w - 2);
}

void Viewer::draw_browser(Canvas& s, int x, int y, int w, int h) const {
  const char* by = sort_ == SortBy::kCm ? "Cm" : sort_ == SortBy::kActivations ? "activations" : "creation";
  const auto rows = browser_rows();
  box(s, x, y, w, h,
      fmt("hypotheses: %zu, by %s%s%s", rows.size(), by, filter_.empty() ? "" : ", filter ",
          filter_.c_str()));
  const Animat& an = session_.animat();
  const Agent& a = an.agent();
  const bool wide = w - 2 >= 52;  // room for the delay and the creation step
  text(s, x + 1, y + 1,
       fmt("%4s %-8s %-1s %-8s %5s %4s %4s%s", "id", "s1", "r", "s2", "Cm", "act", "succ",
           wide ? "  t   made" : ""),
       CellStyle::kText, w - 2);
  const int visible = h - 3;
  const int first = std::min(scroll_, std::max(0, int(rows.size()) - visible));
  for (int i = 0; i < visible && first + i < int(rows.size()); ++i) {
    const HypothesisId id = rows[first + i];
    const Hypothesis& x2 = a.hypotheses()[id];
    text(s, x + 1, y + 2 + i,
         fmt("%4u %-8s %-1s %-8s %5.3f %4u %4u", id, a.signs().sign_name(x2.s1).c_str(),
             response_name(an, x2.r1).c_str(), a.signs().sign_name(x2.s2).c_str(), x2.cm,
             x2.activations, x2.successes) +
             (wide ? fmt(" %2u %6llu", x2.delay, static_cast<unsigned long long>(x2.created)) : ""),
         CellStyle::kText, w - 2);
  }
}

void Viewer::draw_status(Canvas& s) const {
  const Animat& a = session_.animat();
  const int y = s.height() - 1;
  std::string mode = "exploring";
  if (session_.control() == Control::kOperator) mode = "operator";
  else if (const ReplayEvent* e = session_.last_event(); e && e->kind == EventKind::kStep)
    mode = mode_name(session_.last_decision().mode);
  else if (!a.agent().goals().empty()) mode = "valenced";
  const std::string status = fmt(
      " step %llu | trial %llu | %s | hypotheses %zu | seed %llu | event %zu/%zu | %s%s",
      static_cast<unsigned long long>(a.agent().step()),
      static_cast<unsigned long long>(a.trials_done() + (a.in_trial() ? 1 : 0)), mode.c_str(),
      a.agent().hypotheses().size(), static_cast<unsigned long long>(a.seed()), session_.position(),
      session_.size(), session_.is_live() ? "live" : "replay",
      running_ ? fmt(" | running x%d", speed_).c_str() : "");
  for (int i = 0; i < s.width(); ++i) s.put(i, y, ' ', CellStyle::kText);
  text(s, 0, y, status, CellStyle::kText, s.width());
  if (!session_.message().empty() && s.height() > 2)
    text(s, 1, y - 1, session_.message(), CellStyle::kGoal, s.width() - 2);
}

void Viewer::draw_help(Canvas& s) const {
  const auto& table = command_table();
  // One row per command, the operator's keys, and the frame: 29 rows, so it covers the title.
  const int w = std::min(s.width() - 4, 76), h = std::min(s.height() - 1, int(table.size()) + 3);
  const int x = (s.width() - w) / 2, y = 0;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) s.put(x + i, y + j, ' ', CellStyle::kText);
  box(s, x, y, w, h, "help (any key closes)");
  int row = y + 1;
  for (const auto& c : table) {
    if (row >= y + h - 2) break;  // a smaller terminal shows what fits
    std::string keys = key_name(c.key);
    if (c.alt_key != kKeyNone) keys += " " + key_name(c.alt_key);
    text(s, x + 2, row++, fmt("%-11s %-13s %s", keys.c_str(), c.name, c.help), CellStyle::kText, w - 4);
  }
  std::string responses;
  const auto& rs = session_.animat().world().info().responses;
  for (std::size_t i = 0; i < rs.size() && i < 9; ++i) responses += fmt(" %zu=%s", i + 1, rs[i].name.c_str());
  text(s, x + 2, row, "operator:   1-9 take a response:" + responses, CellStyle::kText, w - 4);
}

void Viewer::draw_chooser(Canvas& s) const {
  const auto signs = chooser_signs();
  const int w = 40, h = std::min(s.height() - 4, 16);
  const int x = (s.width() - w) / 2, y = 2;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) s.put(x + i, y + j, ' ', CellStyle::kText);
  box(s, x, y, w, h, fmt("assert a goal, priority %g (+/-)", chooser_priority_));
  text(s, x + 2, y + 1, "search: " + chooser_filter_ + "_", CellStyle::kText, w - 4);
  const int visible = h - 3;
  const int first = std::max(0, chooser_index_ - visible + 1);
  const SignTable& table = session_.animat().agent().signs();
  for (int i = 0; i < visible && first + i < int(signs.size()); ++i)
    text(s, x + 2, y + 2 + i, (first + i == chooser_index_ ? "> " : "  ") + table.sign_name(signs[first + i]),
         first + i == chooser_index_ ? CellStyle::kGoal : CellStyle::kText, w - 4);
}

void Viewer::draw(Canvas& s) const {
  for (int j = 0; j < s.height(); ++j)
    for (int i = 0; i < s.width(); ++i) s.put(i, j, ' ', CellStyle::kPlain);
  if (s.width() < kMinWidth || s.height() < kMinHeight) {
    text(s, 0, 0, fmt("terminal too small: %dx%d, srse view needs %dx%d", s.width(), s.height(),
                      kMinWidth, kMinHeight));
    return;
  }
  const Animat& a = session_.animat();
  text(s, 0, 0, fmt(" srse view  %s (%s %s)   ? help  q quit", a.world().info().world_name.c_str(),
                    a.world().info().name.c_str(), a.world().info().version.c_str()));
  const int top = 1, bottom = s.height() - 2;  // the last line is the status, one for messages
  const int avail = bottom - top;
  Canvas probe(256, 256);
  a.world().render(probe, {});
  int map_w = 0, map_h = 0;
  for (int j = 0; j < 256; ++j)
    for (int i = 0; i < 256; ++i)
      if (probe.at(i, j).ch != ' ') map_w = std::max(map_w, i + 1), map_h = std::max(map_h, j + 1);
  const int left_w = std::max(map_w + 2, 24);
  const int rest = s.width() - left_w;
  const int mid_w = std::min(rest / 2, std::max(34, rest * 2 / 5)), right_w = rest - mid_w;
  // Left column: map, goals.
  int ly = top;
  if (show_map_) {
    const int h = std::min(map_h + 2, avail - 4);
    draw_map(s, 0, ly, left_w, h);
    ly += h;
  }
  if (show_goals_) draw_goals(s, 0, ly, left_w, bottom - ly);
  // Middle and right: traces / predictions, path / browser (or the browser across both).
  const int upper = std::min(11, avail / 2);
  if (big_browser_) {
    draw_browser(s, left_w, top, rest, avail);
  } else {
    int my = top;
    if (show_traces_) {
      draw_traces(s, left_w, my, mid_w, upper);
      my += upper;
    }
    if (show_predictions_) draw_predictions(s, left_w, my, mid_w, bottom - my);
    int ry = top;
    if (show_path_) {
      draw_path(s, left_w + mid_w, ry, right_w, upper);
      ry += upper;
    }
    draw_browser(s, left_w + mid_w, ry, right_w, bottom - ry);
  }
  draw_status(s);
  if (overlay_ == Layer::kHelp) draw_help(s);
  if (overlay_ == Layer::kGoalChooser) draw_chooser(s);
  if (overlay_ == Layer::kPrompt) {
    const char* what = prompt_for_ == PromptFor::kJump ? "jump to step N (or event eN): "
                       : prompt_for_ == PromptFor::kFilter ? "filter by sign: "
                       : prompt_for_ == PromptFor::kReplayFile ? "write replay to (session.srr): "
                                                               : "write checkpoint to (session.srck): ";
    for (int i = 0; i < s.width(); ++i) s.put(i, s.height() - 2, ' ', CellStyle::kText);
    text(s, 1, s.height() - 2, what + prompt_ + "_");
  }
}

}  // namespace srse::viewer
