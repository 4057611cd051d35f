# tmaze's own tests (test_tmaze.cpp): the `.tmaze` format, the layout, moves, doors, errors and
# perceptions. The conformance suite: tests/test_conformance.cpp with conformance.params.
test('tmaze', executable('test_tmaze', 'test_tmaze.cpp', '../tmaze.cpp', '../tmaze_file.cpp',
  include_directories : unit_test_inc + [include_directories('..')], kwargs : unit_test_kwargs),
  kwargs : unit_test_run_kwargs)
