# The corridor example against ABI 3's headers and version script, as srse-world.pc built it then.
compat_plugins += shared_module('corridor', '../corridor.cpp',
  name_prefix : '', gnu_symbol_visibility : 'inlineshidden', include_directories : include_directories('include'),
  link_args : ['-Wl,--version-script=' + (meson.current_source_dir() / 'world-plugin.map'), '-Wl,--exclude-libs,ALL'],
  link_depends : files('world-plugin.map'), build_by_default : true)
