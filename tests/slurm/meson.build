# Slurm backend tests (issue 14): each test starts a private single-node Slurm
# (cluster.sh: munged, slurmctld, slurmd, all state in its scratch directory) and stops it
# at the end; skipped (77) when not root or Slurm is not installed (tools/test.sh installs
# slurm-wlm and munge as root). Suite 'slurm', part of the default `meson test`.
if not is_variable('rubble_exe') or not is_variable('fake_worker')
  subdir_done()
endif
slurm_env = environment()
slurm_env.set('RUBBLE', rubble_exe.full_path())
slurm_env.set('FAKE_WORKER', fake_worker.full_path())
slurm_env.set('NO_COLOR', '1')
slurm_deps = [rubble_exe, fake_worker]
if is_variable('rubble_worker')
  slurm_env.set('REAL_WORKER', rubble_worker.full_path())
  slurm_deps += rubble_worker
endif
foreach t : ['identical', 'scancel_resume', 'fail_retry', 'pack']
  test('slurm_' + t, find_program('test_' + t + '.sh'), env: slurm_env, depends: slurm_deps,
    suite: 'slurm', timeout: 180, is_parallel: false)
endforeach
