# grid-maze 1.1.0 against ABI 2's headers, with the flags of its time (as ABI 1's).
compat_plugins += shared_module('grid_maze', '../grid_maze.cpp', '../maze_file.cpp',
  name_prefix : '', gnu_symbol_visibility : 'hidden', include_directories : include_directories('include'),
  build_by_default : true)
