# The corridor world plugin, built out of tree against an installed srse with pkg-config alone:
#   meson setup build && ninja -C build && SRSE_PLUGIN_PATH=$PWD/build srse run corridor-6.world
project('corridor-world', 'cpp', version : '1.0.0', meson_version : '>= 1.0.0',
  default_options : ['cpp_std=c++20', 'warning_level=3'])

# Include path, hidden visibility, -ffp-contract=off and the version script that exports only
# the ABI symbols: all from srse-world.pc.
srse_world = dependency('srse-world')

shared_module('corridor', 'corridor.cpp',
  name_prefix : '',   # corridor.so: the plugin is named by its file
  dependencies : srse_world,
  install : true,
  install_dir : srse_world.get_variable(pkgconfig : 'plugindir'))
