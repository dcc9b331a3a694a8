# rubble-worker tests. Library-level tests are C programs on libwrk; the
# process-level ones drive the real rubble-worker through its protocol from bash.
test_worker_validate = executable('test_worker_validate', 'test_worker_validate.c',
  dependencies: [wrk_dep])
test('worker_validate', test_worker_validate, args: [meson.project_source_root()],
  suite: 'unit', protocol: 'tap')
test_worker_files = executable('test_worker_files', 'test_worker_files.c',
  dependencies: [wrk_dep])
test('worker_files', test_worker_files, suite: 'unit', protocol: 'tap')

# Process-level tests: bash drives the real rubble-worker.
wrk_jtool = executable('jtool', 'jtool.c', dependencies: [wrk_dep])
wrk_test_args = [rubble_worker.full_path(), wrk_jtool.full_path(), meson.project_source_root()]
foreach t : ['roundtrip', 'badjobs', 'checkpoint', 'snapshots', 'corrupt', 'skips', 'stop']
  test('worker_' + t, find_program('test_worker_' + t + '.sh'), args: wrk_test_args,
    depends: [rubble_worker, wrk_jtool], suite: 'integration', timeout: 60, protocol: 'tap')
endforeach

# Numerical health of the progenitor (docs/design.md 3.6).
test_worker_health = executable('test_worker_health', 'test_worker_health.c',
  dependencies: [wrk_dep])
test('worker_health', test_worker_health, suite: 'unit', protocol: 'tap', timeout: 60)
