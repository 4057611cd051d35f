# grid-maze's own tests (test_grid_maze.cpp): the `.maze` format's messages as grid-maze reads it,
# the world's moves, mask and perception. The generic conformance suite runs on the plugin from
# tests/test_conformance.cpp, with every declared choice and the sets of conformance.params.
test('maze', executable('test_maze', 'test_grid_maze.cpp', '../grid_maze.cpp',
  include_directories : unit_test_inc + [include_directories('..')], kwargs : unit_test_kwargs),
  kwargs : unit_test_run_kwargs)
