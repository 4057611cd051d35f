# The .tmaze parser and layout are a static library so that tests/test_tmaze.cpp can use them
# without loading the plugin.
tmaze_parser = static_library('tmaze_parser', 'tmaze_file.cpp',
  include_directories : public_inc, pic : true, gnu_symbol_visibility : 'inlineshidden')
world_plugins += shared_module('tmaze', 'tmaze.cpp', link_with : tmaze_parser, kwargs : plugin_kwargs)
