# Outcome analysis: shapes, spins, clumps, the whole-run outcome and bound-particle tracking.
foreach t : ['test_analysis_shape', 'test_analysis_spin', 'test_analysis_fof',
             'test_analysis_outcome', 'test_analysis_tumble']
  test(t, executable(t, t + '.c', dependencies: [engine_dep, m_dep]), suite: 'unit',
       protocol: 'tap')
endforeach
