# One folder per world plugin; each adds itself to `world_plugins` (PipeWire/QEMU style).
plugin_kwargs = {
  'name_prefix' : '',
  'gnu_symbol_visibility' : 'hidden',
  'include_directories' : public_inc,
  'install' : true,
  'install_dir' : plugin_install_dir,
}
world_plugins = []
subdir('grid_maze')
