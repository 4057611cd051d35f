// viewer/viewer.hpp — the viewer's state and drawing, independent of the terminal: keys go in
// through handle_key(), the screen comes out as a character Canvas (the world plugins' canvas
// type). display.cpp puts it on a curses terminal; the headless mode (--keys, --dump-screen)
// writes it to a file. Panels draw from a read-only view of the session; only commands change
// the session.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "srse/world.hpp"
#include "viewer/commands.hpp"
#include "viewer/session.hpp"

namespace srse::viewer {

inline constexpr int kMinWidth = 80, kMinHeight = 24;
inline constexpr int kMaxSpeed = 1024;  // events per tick
inline constexpr std::size_t kSeekChunk = 1000;  // events re-applied per tick of a long seek

/// A panel's place on the screen; w == 0: not shown.
struct Rect {
  int x = 0, y = 0, w = 0, h = 0;
};
struct Layout {
  Rect map, goals, traces, predictions, path, browser;
};

/// The help overlay at a screen size: its frame and every line (those that do not fit scroll).
struct HelpView {
  Rect box;
  std::vector<std::string> lines;
  int page = 0;  ///< lines shown at once
};

struct HandleResult {
  bool redraw = true;
  bool clear = false;  ///< repaint every cell (Ctrl-L), not only those that changed
  bool quit = false;
};

class Viewer {
 public:
  /// The message line starts by saying what a viewed file is (Session::origin).
  explicit Viewer(Session& session);
  /// The screen size the keys act on (a page of scrolling); draw() takes its canvas's size.
  void resize(int width, int height) { width_ = width, height_ = height; }
  HandleResult handle_key(int key);
  /// One tick of the run clock: steps `speed` events when running.
  void tick();
  void draw(Canvas& screen) const;
  bool running() const { return running_; }
  /// A seek on its way, a g or a b (a tick takes it kSeekChunk events further; any key but q
  /// cancels it).
  bool seeking() const { return seeking_.has_value(); }
  int tick_delay_ms() const;

 private:
  enum class Layer { kNone, kHelp, kPrompt, kGoalChooser, kConfirm };
  enum class SortBy { kCm, kActivations, kCreated };
  /// Where a seek is going: a step (g N) or an event position (g eN, b).
  struct Seek {
    bool event = false;
    std::uint64_t to = 0;
    int key = 'g';  // the key that started it, which its messages name
  };

  // Keys: one handler per overlay, then the command table (one function per kind of command).
  HandleResult help_key(int key);
  HandleResult prompt_key(int key);
  HandleResult chooser_key(int key);
  HandleResult confirm_key(int key);
  HandleResult command_key(int key);
  void run_command(const CommandInfo& c);
  void run_pause(const CommandInfo& c);
  void change_speed(const CommandInfo& c);
  void open_prompt(PromptId what, const std::string& text = "");
  bool& panel_shown(CommandId toggle);
  void toggle_panel(const CommandInfo& c);
  void scroll_browser(const CommandInfo& c);
  void scroll_help(const CommandInfo& c);
  void cycle_class_filter();
  void operator_command(const CommandInfo& c);
  void operator_key(int key);
  /// Runs `act` (an operator action) now, or, before the newest event of a live run, asks
  /// first: `what` names the action in the question.
  void act_or_ask(const std::string& what, std::function<void()> act);
  void choose_goal(const std::vector<SignId>& signs);
  void finish_prompt();
  void write_session_file();
  /// The message "<key>: <why>", for a key that cannot do its job now.
  void say(int key, const std::string& why);
  void jump(const std::string& to);
  void start_seek(Seek to);
  void seek_some();
  std::string seek_progress() const;
  std::vector<SignId> chooser_signs() const;
  std::vector<HypothesisId> browser_rows() const;

  Layout layout(int width, int height) const;
  int browser_page() const;  // hypotheses shown at the current size
  int world_canvas_size() const;  // the side of the canvas the world's map is drawn into, found once
  HelpView help_view(int width, int height) const;
  /// What a drawing shows of the animat's next move, found once per drawing.
  struct Ahead {
    Next next;
    std::vector<ValencedArc> path;
  };
  void draw_title(Canvas& s) const;
  void draw_map(Canvas& s, Rect r, const Ahead& ahead) const;
  void draw_traces(Canvas& s, Rect r) const;
  void draw_predictions(Canvas& s, Rect r, const Ahead& ahead) const;
  void draw_path(Canvas& s, Rect r, const Ahead& ahead) const;
  void draw_goals(Canvas& s, Rect r) const;
  void draw_browser(Canvas& s, Rect r) const;
  void draw_status(Canvas& s, const Ahead& ahead) const;
  void draw_help(Canvas& s) const;
  void draw_chooser(Canvas& s) const;
  void draw_prompt(Canvas& s) const;

  Session& session_;
  int width_ = 100, height_ = 30;
  bool running_ = false;
  std::optional<Seek> seeking_;
  int speed_ = 1;  // events per tick
  bool show_map_ = true, show_traces_ = true, show_predictions_ = true, show_path_ = true,
       show_goals_ = true, big_browser_ = false;
  SortBy sort_ = SortBy::kCm;
  std::string filter_;
  std::optional<HypothesisClass> class_filter_;  // C: only hypotheses of this class
  int scroll_ = 0;
  int help_scroll_ = 0;  // first help line shown
  mutable int canvas_size_ = 0;  // world_canvas_size(), 0 until first asked
  Layer overlay_ = Layer::kNone;
  PromptId prompt_for_ = PromptId::kJump;
  std::string prompt_;
  std::string chooser_filter_;
  int chooser_index_ = 0;
  double chooser_priority_ = 1.0;
  std::string confirm_;                 // kConfirm: the question
  std::function<void()> pending_;       // kConfirm: the action it is about
};

}  // namespace srse::viewer
