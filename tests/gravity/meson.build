# Gravity: tree, direct summation, softening kernel, slow-force module, and through the
# integrator r-RESPA and a cold collapse.
foreach t : ['test_gravity_kernel', 'test_tree_vs_direct', 'test_sphere_potential',
             'test_gravity_badinput', 'test_slow_rebuild', 'test_respa', 'test_cold_collapse']
  test(t, executable(t, t + '.c', dependencies: [engine_dep, m_dep],
                     c_args: test_c_args),
       suite: 'unit', timeout: 120, protocol: 'tap')
endforeach
