# rubble-worker: the job daemon (docs/design.md section 4). Everything but main.c goes
# into libwrk so that tests/worker can call the parts directly.
wrk_job_schema_c = custom_target('wrk_job_schema_c',
  input: files('../schemas/job.schema.json'),
  output: 'job_schema.c',
  command: [embed, 'wrk_job_schema_text', '@INPUT@', '@OUTPUT@'])

# canonical JSON and content hashes: shared with the scheduler (job ids)
libwrkcanon = static_library('wrkcanon', 'canon.c', dependencies: [cjson_dep, xxhash_dep, m_dep])
wrk_canon_dep = declare_dependency(link_with: libwrkcanon, dependencies: [cjson_dep, xxhash_dep, m_dep],
  include_directories: include_directories('.'))

# the job's parser and validator with the embedded schema: shared with the scheduler, so
# that `rubble init` checks every job as the worker does (one definition of the fields)
libwrkjob = static_library('wrkjob', 'validate.c', 'job.c', wrk_job_schema_c,
  dependencies: [engine_dep, cjson_dep, m_dep, wrk_canon_dep])
wrk_job_dep = declare_dependency(link_with: libwrkjob,
  dependencies: [engine_dep, cjson_dep, m_dep, wrk_canon_dep],
  include_directories: include_directories('.'))

wrk_src = ['protocol.c', 'h5util.c', 'snapshot.c',
           'xdmf.c', 'series.c', 'bound.c', 'checkpoint.c', 'pilecache.c', 'result.c', 'scene.c',
           'pile.c', 'replay.c']
wrk_deps = [wrk_job_dep, engine_dep, cjson_dep, hdf5_dep, xxhash_dep, m_dep, wrk_canon_dep]

libwrk = static_library('wrk', wrk_src,
  dependencies: wrk_deps,
  include_directories: include_directories('.'))
wrk_dep = declare_dependency(link_with: libwrk, dependencies: wrk_deps,
  include_directories: include_directories('.'))

rubble_worker = executable('rubble-worker', 'main.c', dependencies: [wrk_dep], install: true)

# Benchmark helper (tools/bench/bench_worker.sh), never a test.
executable('bench_worker_snapshot', 'bench_snapshot.c', dependencies: [wrk_dep])
