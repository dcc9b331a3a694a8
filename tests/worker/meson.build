# rubble-worker tests. Library-level tests are C programs on libwrk; the
# process-level ones drive the real rubble-worker through its protocol from bash.
test_worker_validate = executable('test_worker_validate', 'test_worker_validate.c',
  dependencies: [wrk_dep])
test('worker_validate', test_worker_validate, args: [meson.project_source_root()],
  suite: 'unit', protocol: 'tap')
test_worker_input = executable('test_worker_input', 'test_worker_input.c',
  dependencies: [wrk_dep])
test('worker_input', test_worker_input, suite: 'unit', protocol: 'tap')
test_worker_files = executable('test_worker_files', 'test_worker_files.c',
  dependencies: [wrk_dep])
test('worker_files', test_worker_files, suite: 'unit', protocol: 'tap')
test_worker_bound = executable('test_worker_bound', 'test_worker_bound.c',
  dependencies: [wrk_dep])
test('worker_bound', test_worker_bound, suite: 'unit', protocol: 'tap')

# Process-level tests: bash drives the real rubble-worker.
wrk_jtool = executable('jtool', 'jtool.c', dependencies: [wrk_dep])
wrk_test_args = [rubble_worker.full_path(), wrk_jtool.full_path(), meson.project_source_root()]
foreach t : ['roundtrip', 'badjobs', 'checkpoint', 'snapshots', 'corrupt', 'skips', 'stop', 'bounds', 'perturb']
  test('worker_' + t, find_program('test_worker_' + t + '.sh'), args: wrk_test_args,
    depends: [rubble_worker, wrk_jtool], suite: 'integration', timeout: 60, protocol: 'tap')
endforeach

# Strict resume: a checkpoint of another build or layout is refused (ckpt_tool forges one).
wrk_ckpt_tool = executable('ckpt_tool', 'ckpt_tool.c', dependencies: [wrk_dep])
test('worker_strict_resume', find_program('test_worker_strict_resume.sh'),
  args: wrk_test_args + [wrk_ckpt_tool.full_path()],
  depends: [rubble_worker, wrk_jtool, wrk_ckpt_tool], suite: 'integration', timeout: 60)

# Numerical health of the progenitor (docs/design.md 3.6).
test_worker_health = executable('test_worker_health', 'test_worker_health.c',
  dependencies: [wrk_dep])
test('worker_health', test_worker_health, suite: 'unit', protocol: 'tap', timeout: 60)
