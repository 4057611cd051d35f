# Fuzz targets for the checkpoint and replay loaders and the SDK's grid file reader (fuzz_targets.cpp).
#
# Always: one regression runner per target (regression_main.cpp, no libFuzzer), registered as the
# test fuzz-regression-TARGET, which feeds it every seed in corpus/TARGET and every past crash in
# regressions/TARGET. With -Dfuzzers=true and clang: the libFuzzer executables fuzz-TARGET
# (alias target `fuzzers`, which also builds the world plugins). scripts/fuzz sets up build-fuzz
# (ASan + UBSan, coverage via -fsanitize=fuzzer-no-link on everything) and runs them.
fuzz_deps = [run_dep, io_dep, cereal_dep]
fuzz_inc = [public_inc, gen_inc]

fuzz_targets = {
  'checkpoint' : 'FUZZ_CHECKPOINT',
  'checkpoint_payload' : 'FUZZ_CHECKPOINT_PAYLOAD',
  'maze' : 'FUZZ_MAZE',
  'replay' : 'FUZZ_REPLAY',
  'replay_payload' : 'FUZZ_REPLAY_PAYLOAD',
}

build_fuzzers = get_option('fuzzers')
if build_fuzzers and cxx.get_id() != 'clang'
  warning('-Dfuzzers=true needs clang (libFuzzer); the fuzz-* executables are not built')
  build_fuzzers = false
endif
if build_fuzzers and not get_option('cpp_args').contains('-fsanitize=fuzzer-no-link')
  warning('fuzzers without -Dcpp_args=-fsanitize=fuzzer-no-link: the libraries get no ' +
          'coverage instrumentation (use scripts/fuzz)')
endif

fuzz_exes = []
foreach target, macro : fuzz_targets
  corpus_dirs = [meson.current_source_dir() / 'corpus' / target,
                 meson.current_source_dir() / 'regressions' / target]
  runner = executable('fuzz-regression-' + target, 'fuzz_targets.cpp', 'regression_main.cpp',
    cpp_args : ['-D' + macro],
    include_directories : fuzz_inc,
    dependencies : fuzz_deps)
  test('fuzz-regression-' + target, runner, args : corpus_dirs,
       workdir : meson.project_source_root(), suite : 'quick', depends : world_plugins, timeout : 60)

  if build_fuzzers
    fuzz_exes += executable('fuzz-' + target, 'fuzz_targets.cpp',
      cpp_args : ['-D' + macro, '-fsanitize=fuzzer'],
      link_args : ['-fsanitize=fuzzer'],
      include_directories : fuzz_inc,
      dependencies : fuzz_deps)
  endif
endforeach

if build_fuzzers
  alias_target('fuzzers', fuzz_exes + world_plugins)
endif
