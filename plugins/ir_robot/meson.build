# The ir-robot world (srse-robot(7)): reads the grid maze's `.maze` files with its parser.
world_plugins += shared_module('ir_robot', 'ir_robot.cpp', dependencies : grid_maze_parser_dep,
  kwargs : plugin_kwargs)
