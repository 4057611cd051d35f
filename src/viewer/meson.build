ncurses_dep = dependency('ncurses')
viewer_lib = static_library('srse_viewer', 'commands.cpp', 'layout.cpp', 'session.cpp', 'timeline.cpp', 'viewer.cpp', 'display.cpp',
  include_directories : [public_inc, gen_inc],
  dependencies : [ncurses_dep, cereal_dep, io_dep, run_dep])
viewer_dep = declare_dependency(link_with : viewer_lib, dependencies : [ncurses_dep, io_dep, run_dep])
