# One folder per world plugin; each adds itself to `world_plugins` (PipeWire/QEMU style).
plugin_kwargs = {
  'name_prefix' : '',
  'gnu_symbol_visibility' : 'inlineshidden',
  # Only the ABI symbols are exported (srse-plugin(7), EXPORTED SYMBOLS).
  'link_args' : world_plugin_link_args,
  'link_depends' : world_plugin_map,
  'include_directories' : public_inc,
  'install' : true,
  'install_dir' : plugin_install_dir,
}
world_plugins = []
subdir('grid_maze')
subdir('tmaze')
subdir('ir_robot')
