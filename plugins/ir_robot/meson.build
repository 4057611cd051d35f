# The ir-robot world (srse-robot(7)): reads the grid maze's `.maze` files with the SDK's
# srse/grid_file.hpp.
world_plugins += shared_module('ir_robot', 'ir_robot.cpp', kwargs : plugin_kwargs)
