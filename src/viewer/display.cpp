#include "viewer/display.hpp"

#include <unistd.h>

#include <csignal>
#include <charconv>
#include <sstream>
#include <stdexcept>

#include <ncurses.h>

namespace srse::viewer {

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int sig) { g_stop = sig; }

// Every curses code becomes one of the viewer's own (viewer/commands.hpp): printable
// characters are themselves, each key the viewer names has its code, and any other key is
// kKeyOther, so that no code of the terminal library can reach a command by equalling one of
// the viewer's (F1 was taken for backspace, Home for page-down).
int map_key(int ch) {
  if (ch >= 32 && ch < 127) return ch;
  if (ch >= KEY_F(1) && ch <= KEY_F(12)) return kKeyF1 + (ch - KEY_F(1));
  switch (ch) {
    case KEY_UP: return kKeyUp;
    case KEY_DOWN: return kKeyDown;
    case KEY_LEFT: return kKeyLeft;
    case KEY_RIGHT: return kKeyRight;
    case KEY_PPAGE: return kKeyPageUp;
    case KEY_NPAGE: return kKeyPageDown;
    case KEY_HOME: return kKeyHome;
    case KEY_END: return kKeyEnd;
    case KEY_ENTER: case '\n': case '\r': return kKeyEnter;
    case 27: return kKeyEscape;
    case KEY_BACKSPACE: case 127: case 8: return kKeyBackspace;
    case '\t': return kKeyTab;
    case KEY_DC: return kKeyDelete;
    case KEY_IC: return kKeyInsert;
    case 12: return kKeyRedraw;  // Ctrl-L
    case KEY_RESIZE: return kKeyResize;
    default: return kKeyOther;
  }
}

int attr_for(CellStyle st) {
  switch (st) {
    case CellStyle::kWall: return COLOR_PAIR(1);
    case CellStyle::kRobot: return COLOR_PAIR(2) | A_BOLD;
    case CellStyle::kEnd: return COLOR_PAIR(3) | A_BOLD;
    case CellStyle::kGoal: return COLOR_PAIR(4) | A_BOLD;
    case CellStyle::kPath: return COLOR_PAIR(5) | A_BOLD;
    default: return A_NORMAL;
  }
}

// Ends curses however the viewer leaves: normal return, exception or signal.
struct CursesSession {
  CursesSession() {
    initscr();
    cbreak();
    noecho();
    keypad(stdscr, TRUE);
    set_escdelay(25);
    curs_set(0);
    if (has_colors()) {
      start_color();
      use_default_colors();
      init_pair(1, COLOR_BLUE, -1);
      init_pair(2, COLOR_YELLOW, -1);
      init_pair(3, COLOR_GREEN, -1);
      init_pair(4, COLOR_RED, -1);
      init_pair(5, COLOR_CYAN, -1);
    }
  }
  ~CursesSession() {
    curs_set(1);
    endwin();
  }
};

}  // namespace

int run_on_terminal(Viewer& viewer) {
  if (!::isatty(0) || !::isatty(1)) throw std::runtime_error("view: not a terminal (use --keys and --dump-screen)");
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &sa, nullptr);
  CursesSession curses;
  while (!g_stop) {
    int h = 0, w = 0;
    getmaxyx(stdscr, h, w);
    viewer.resize(w, h);
    Canvas screen(w, h);
    viewer.draw(screen);
    erase();
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const Cell& c = screen.at(x, y);
        if (c.ch == ' ') continue;
        const int attr = attr_for(c.style);
        attron(attr);
        mvaddch(y, x, static_cast<unsigned char>(c.ch));
        attroff(attr);
      }
    refresh();
    // A seek goes on between keys: poll, so that any key can cancel it.
    timeout(viewer.seeking() ? 0 : viewer.running() ? viewer.tick_delay_ms() : -1);
    const int ch = getch();
    if (ch == ERR) {
      viewer.tick();
      continue;
    }
    const HandleResult r = viewer.handle_key(map_key(ch));
    if (r.quit) break;
    if (r.clear) clearok(curscr, TRUE);  // the next refresh repaints every cell
  }
  return static_cast<int>(g_stop);
}

std::string run_script(Viewer& viewer, const std::string& script, int width, int height) {
  viewer.resize(width, height);
  std::istringstream in(script);
  std::string word;
  while (in >> word) {
    if (word[0] == '#') {  // a comment to the end of the line
      std::string rest;
      std::getline(in, rest);
      continue;
    }
    if (word.rfind("type:", 0) == 0) {
      for (char c : word.substr(5)) viewer.handle_key(c == '_' ? ' ' : c);
      continue;
    }
    if (word.rfind("tick:", 0) == 0) {
      int ticks = 0;  // digits only, and a bound: "tick:x" said only "stoi", "tick:-1" nothing
      const char* end = word.data() + word.size();
      const auto [at, ec] = std::from_chars(word.data() + 5, end, ticks);
      if (word.size() == 5 || ec != std::errc() || at != end || ticks < 0 || ticks > 1000000)
        throw std::invalid_argument("'" + word + "': expected tick:N, N ticks from 0 to 1000000");
      for (int i = ticks; i > 0; --i) viewer.handle_key(kKeyTick);
      continue;
    }
    const int key = parse_key(word);
    if (key == kKeyNone) throw std::invalid_argument("unknown key '" + word + "'");
    if (viewer.handle_key(key).quit) break;
  }
  Canvas screen(width, height);
  viewer.draw(screen);
  std::string out;
  for (int y = 0; y < height; ++y) {
    std::string row = screen.row_text(y);
    row.erase(row.find_last_not_of(' ') + 1);
    out += row + "\n";
  }
  return out;
}

}  // namespace srse::viewer
