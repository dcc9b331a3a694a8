# Skips (rigid approach, settled end, rigid departure) and numerical stability stress (issue 7). Each
# program is one concern; the expected values are derived in each file's comment.
stress_unit = ['skip_rotator', 'skip_poll', 'skip_threshold', 'skip_depart', 'settle', 'stress_guard', 'stress_timestep',
               'stress_isolated']
foreach t : stress_unit
  src = 'test_' + t + '.c'
  if fs.exists(src)
    exe = executable('test_' + t, src, dependencies: [engine_dep, m_dep], c_args: test_c_args)
    test(t, exe, suite: 'unit', timeout: 120)
  endif
endforeach
# The long isolated run: 1e6 steps of a settled body (minutes), opt-in.
if fs.exists('test_stress_isolated.c')
  test('stress_isolated_long', executable('test_stress_isolated_long', 'test_stress_isolated.c',
       dependencies: [engine_dep, m_dep], c_args: test_c_args + ['-DISOLATED_LONG']),
       suite: 'slow', timeout: 3600)
endif
