# The tmaze world (tmaze.hpp, srse-tmaze(5)): the `.tmaze` format and its layout in tmaze_file.cpp.
world_plugins += shared_module('tmaze', 'tmaze.cpp', 'tmaze_file.cpp', kwargs : plugin_kwargs)
