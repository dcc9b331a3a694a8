# Kepler orbits, the encounter frame, encounter set-up, and the sim's leapfrog with the tide.
foreach t : ['test_kepler_orbit', 'test_tide_frame', 'test_encounter_badinput', 'test_tide_sim']
  test(t, executable(t, t + '.c', dependencies: [engine_dep]), suite: 'unit', timeout: 60,
       protocol: 'tap')
endforeach
