# grid-maze 1.0.0 against ABI 1's headers, as plugins/meson.build built it then: hidden
# visibility, no version script (every symbol of the standard library it instantiated exported),
# the factory a BOOST_DLL_ALIAS.
compat_plugins += shared_module('grid_maze', '../grid_maze.cpp', '../maze_file.cpp',
  name_prefix : '', gnu_symbol_visibility : 'hidden', include_directories : include_directories('include'),
  build_by_default : true)
