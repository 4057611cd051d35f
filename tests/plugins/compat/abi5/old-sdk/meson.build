# The metric test plugin and the corridor example against ABI 5's headers and version script.
foreach name, source : {'metric' : '../metric_plugin.cpp', 'corridor' : '../corridor-world/corridor.cpp'}
  compat_plugins += shared_module(name, source,
    name_prefix : '', gnu_symbol_visibility : 'inlineshidden', include_directories : include_directories('include'),
    link_args : ['-Wl,--version-script=' + (meson.current_source_dir() / 'world-plugin.map'), '-Wl,--exclude-libs,ALL'],
    link_depends : files('world-plugin.map'), build_by_default : true)
endforeach
