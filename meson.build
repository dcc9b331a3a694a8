project('rubble', 'c',
  version: '0.1.0',
  meson_version: '>= 1.0',
  default_options: ['c_std=gnu11', 'warning_level=3', 'buildtype=release',
                    'b_ndebug=if-release'])

cc = meson.get_compiler('c')
m_dep = cc.find_library('m', required: true)

# Same job, same bits, whatever the build: no fused multiply-add contraction (the
# -march=native benchmark build would otherwise round differently from the default one).
add_project_arguments('-ffp-contract=off', language: 'c')

# Optional CPU tuning for benchmarks on the build machine: -Dnative=true.
if get_option('native')
  add_project_arguments('-march=native', language: 'c')
endif

# -Dfuzz=true (tools/fuzz.sh, clang): coverage for libFuzzer in every object, so that the
# harnesses of tests/fuzz see into the libraries they call.
if get_option('fuzz')
  add_project_arguments('-fsanitize=fuzzer-no-link', language: 'c')
endif

sqlite_dep = dependency('sqlite3')
uv_dep = dependency('libuv')
hdf5_dep = dependency('hdf5', language: 'c')
cjson_dep = dependency('libcjson')
cairo_dep = dependency('cairo', required: false)
xxhash_dep = dependency('libxxhash') # job ids (XXH3-128)

build_id = '@0@-@1@-@2@'.format(meson.project_version(), get_option('buildtype'),
                                  get_option('b_sanitize'))
add_project_arguments('-DRUBBLE_VERSION="@0@"'.format(meson.project_version()),
                      '-DRUBBLE_BUILD_ID="@0@"'.format(build_id), language: 'c')

# One build-time helper embeds text files (schemas, the demo spec) as C strings, so the
# installed binaries need no data files: embed SYMBOL INPUT OUTPUT.
embed = executable('rubble-embed', 'tools/embed.c', native: true, install: false)

# Each room is its own folder.
foreach d : ['engine', 'db', 'worker', 'scheduler', 'schemas', 'tools', 'tests']
  subdir(d)
endforeach

# `meson test` runs the default suites (unit, integration); 'slow' and 'ecosystem' only on
# request (tools/test.sh runs 'ecosystem').
add_test_setup('default', exclude_suites: ['slow', 'ecosystem'], is_default: true)
