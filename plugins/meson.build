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
# Each folder holds one plugin, its header, and its own tests in tests/ (subdir'ed from the
# top-level meson.build once the test helpers exist), with conformance.params there.
world_plugin_dirs = ['grid_maze', 'tmaze', 'ir_robot']
foreach dir : world_plugin_dirs
  subdir(dir)
endforeach
