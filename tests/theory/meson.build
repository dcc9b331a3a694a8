# Holsapple's static Drucker-Prager theory: spin limits, tidal failure distance.
foreach t : ['test_theory_limits']
  test(t, executable(t, t + '.c', dependencies: [engine_dep]), suite: 'unit', timeout: 30,
       protocol: 'tap')
endforeach
