# Test plugins as they were written for each released ABI, and the headers they were built with,
# kept verbatim (README). Each is built twice: against today's headers (source compatibility,
# build/tests/plugins/compat/abiN/) and against the headers of its ABI with that ABI's flags
# (binary compatibility, .../abiN/old-sdk/). tests/test_compat.sh lists, checks and runs each with
# today's srse.
compat_plugins = []
# Today's flags and headers, as an in-tree plugin (plugins/meson.build) but not installed.
compat_source_kwargs = {
  'name_prefix' : '',
  'gnu_symbol_visibility' : 'inlineshidden',
  'link_args' : world_plugin_link_args,
  'link_depends' : world_plugin_map,
  'include_directories' : public_inc,
  'build_by_default' : true,
}
foreach abi : ['1', '2', '3', '4', '5']
  subdir('abi' + abi)
  subdir('abi' + abi / 'old-sdk')
endforeach
