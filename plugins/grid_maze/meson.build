# The grid-maze world (grid_maze.hpp, srse-maze(5)); the `.maze` format is read with the SDK's
# srse/grid_file.hpp, which ir-robot and outside plugins use too.
world_plugins += shared_module('grid_maze', 'grid_maze.cpp', kwargs : plugin_kwargs)
