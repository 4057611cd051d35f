project('srse', 'cpp',
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>= 1.0.0',
  default_options : ['cpp_std=c++20', 'warning_level=3', 'buildtype=debugoptimized', 'b_ndebug=if-release',
                     # srse-world.pc finds the headers relative to itself: a staged install works.
                     'pkgconfig.relocatable=true'])

cxx = meson.get_compiler('cpp')

# Exact reproducibility (srse-model(7), DETERMINISM): no fused multiply-add contraction, never -ffast-math.
add_project_arguments('-ffp-contract=off', '-fno-fast-math', language : 'cpp')

plugin_install_dir = get_option('prefix') / get_option('libdir') / 'srse' / 'plugins'
plugin_build_dir = meson.current_build_dir() / 'plugins'
world_install_dir = get_option('prefix') / get_option('datadir') / 'srse' / 'worlds'
# The same seen from the installed srse (bin/ → ../share/srse/worlds), so that a relocated or
# staged install finds its own worlds; empty when bindir or datadir is absolute.
world_dir_from_bin = ''
if not get_option('bindir').startswith('/') and not get_option('datadir').startswith('/')
  foreach _ : get_option('bindir').split('/')
    world_dir_from_bin += '../'
  endforeach
  world_dir_from_bin += get_option('datadir') / 'srse' / 'worlds'
endif

# A world plugin exports the ABI symbols of srse/world.hpp and nothing else: hidden visibility
# (inline functions too), then this version script for what the standard library's headers
# declare visible. Out-of-tree plugins get the same from srse-world.pc.
world_plugin_map = files('src/srse/world-plugin.map')
world_plugin_link_args = [
  '-Wl,--version-script=' + (meson.current_source_dir() / 'src/srse/world-plugin.map'),
  '-Wl,--exclude-libs,ALL',
]

pcg_dep = declare_dependency()   # header-only, /usr/include/pcg_random.hpp
if not cxx.has_header('pcg_random.hpp')
  error('pcg-cpp not found: install libpcg-cpp-dev')
endif
cereal_dep = dependency('cereal', required : false)
if not cereal_dep.found()
  if not cxx.has_header('cereal/cereal.hpp')
    error('cereal not found: install libcereal-dev')
  endif
  cereal_dep = declare_dependency()
endif
boost_po_dep = dependency('boost', modules : ['program_options'])
json_dep = dependency('nlohmann_json')  # nlohmann-json3-dev: srse inspect --json and its tests
# Boost.DLL is header-only; what it links is Boost.Filesystem.
boost_fs_dep = dependency('boost', modules : ['filesystem'])
dl_dep = cxx.find_library('dl', required : false)
thread_dep = dependency('threads')

version_conf = configuration_data()
version_conf.set('VERSION', meson.project_version())
version_hpp = configure_file(input : 'src/srse/version.hpp.in', output : 'version.hpp',
                             configuration : version_conf)

public_inc = include_directories('src')
gen_inc = include_directories('.')

subdir('src/core')
subdir('plugins')
subdir('src/run')
subdir('src/io')
subdir('src/check')
subdir('src/viewer')
subdir('src/cli')
subdir('man')
subdir('tests')
# Each plugin's own tests, beside it (plugins/NAME/tests/), built like the others of tests/.
foreach dir : world_plugin_dirs
  if import('fs').is_file('plugins' / dir / 'tests' / 'meson.build')
    subdir('plugins' / dir / 'tests')
  endif
endforeach
benchmark_dep = dependency('benchmark', required : get_option('benchmarks'))
if benchmark_dep.found()
  subdir('bench')
endif

# The plugin SDK (srse-plugin(7), BUILDING A PLUGIN): the public headers, the version script,
# srse-world.pc and the world files.
sdk_headers = [
  'src/srse/world.hpp',
  'src/srse/types.hpp',
  'src/srse/rng.hpp',
  'src/srse/world_file.hpp',
  'src/srse/params.hpp',
  'src/srse/grid_file.hpp',
  'src/srse/saved_bytes.hpp',
  version_hpp,
]
install_headers(sdk_headers, subdir : 'srse')
sdk_data_dir = get_option('datadir') / 'srse'
install_data(world_plugin_map, install_dir : sdk_data_dir)
# Every world file of worlds/, so that the installed srse runs each experiment's default world
# (tolman-honzik's .tmaze too), the aliased worlds of doc/reproduction.md and the literature's
# mazes (srse-maze(5)).
install_data('worlds/latent-33.maze', 'worlds/latent-33-v1.maze', 'worlds/latent-33-detour.maze',
             'worlds/aliased-corridors.maze',
             'worlds/woods1.maze', 'worlds/woods14.maze', 'worlds/maze4.maze', 'worlds/mazef1.maze',
             'worlds/mazef2.maze', 'worlds/mazef3.maze', 'worlds/mazef4.maze',
             'worlds/tolman-honzik-14.tmaze', 'worlds/tolman-honzik-14-aliased.tmaze',
             install_dir : sdk_data_dir / 'worlds')
# The shipped experiments (srse-protocol(5)): `srse experiment NAME` finds them there, and
# they name their worlds relative to themselves (../worlds/).
install_data('experiments/latent-learning.protocol', 'experiments/vlpb.protocol',
             'experiments/tolman-honzik.protocol', 'experiments/tolman-honzik-detour.protocol',
             'experiments/moved-goal.protocol',
             install_dir : sdk_data_dir / 'experiments')
# The ABI number, read from the header that defines it, so that the .pc can never disagree.
world_abi = import('fs').read('src/srse/world.hpp').split('inline constexpr std::uint32_t kWorldAbi = ')[1].split(';')[0].strip()
pkg = import('pkgconfig')
pkg.generate(
  name : 'srse-world',
  filebase : 'srse-world',
  description : 'Build srse world plugins: <srse/world.hpp>, <srse/types.hpp>, <srse/rng.hpp>, ' +
                '<srse/world_file.hpp>, <srse/params.hpp>, <srse/grid_file.hpp>, <srse/saved_bytes.hpp> ' +
                '(C++20; rng.hpp also needs pcg_random.hpp from libpcg-cpp-dev, which has no .pc)',
  url : 'man:srse-plugin(7)',
  # Hidden visibility and the version script: a plugin exports the ABI symbols only. No fused
  # multiply-add: a world's arithmetic is part of the reproducible run (srse-model(7)).
  extra_cflags : ['-fvisibility=hidden', '-fvisibility-inlines-hidden', '-ffp-contract=off'],
  libraries : ['-Wl,--version-script=${versionscript}', '-Wl,--exclude-libs,ALL'],
  variables : [
    'versionscript=${datadir}/srse/world-plugin.map',
    'worlddir=${datadir}/srse/worlds',
    'plugindir=${libdir}/srse/plugins',
    'abi=' + world_abi,
  ],
)
