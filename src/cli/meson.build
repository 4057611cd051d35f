srse_exe = executable('srse',
  'main.cpp', 'options.cpp', 'command_run.cpp', 'command_worlds.cpp',
  'command_experiment.cpp', 'command_files.cpp', 'command_inspect.cpp', 'run_loop.cpp',
  'command_view.cpp', 'command_check_plugin.cpp',
  include_directories : [public_inc, gen_inc],
  dependencies : [check_dep, run_dep, io_dep, viewer_dep, boost_po_dep, cereal_dep, json_dep],
  install : true)
