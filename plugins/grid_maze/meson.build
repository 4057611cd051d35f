# The .maze parser is a static library so that the tests (and later the CLI's world-file
# helpers) can use it without loading the plugin.
grid_maze_parser = static_library('grid_maze_parser', 'maze_file.cpp',
  include_directories : public_inc, pic : true, gnu_symbol_visibility : 'inlineshidden')
grid_maze_parser_dep = declare_dependency(link_with : grid_maze_parser,
  include_directories : [public_inc, include_directories('.')], dependencies : [boost_fs_dep])
world_plugins += shared_module('grid_maze', 'grid_maze.cpp', link_with : grid_maze_parser,
  kwargs : plugin_kwargs)
