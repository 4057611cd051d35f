# grid-maze 1.1.0 as it was at ABI 2 (README; its mask), against today's headers.
compat_plugins += shared_module('grid_maze', 'grid_maze.cpp', 'maze_file.cpp', kwargs : compat_source_kwargs)
