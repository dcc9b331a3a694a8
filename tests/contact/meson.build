# Contact engine tests. Each program is one concern; the expected values are
# derived in each file's comment.
contact_unit = ['restitution', 'unequal', 'oblique', 'rolling', 'slider', 'gas', 'neighbors',
                'skin', 'determinism', 'restore', 'badinput', 'far', 'simd', 'heavy', 'threads']
foreach t : contact_unit
  exe = executable('test_contact_' + t, 'test_contact_' + t + '.c',
                   dependencies: [engine_dep, m_dep], c_args: test_c_args)
  # passive: idle OpenMP threads sleep instead of spinning (the threads test, shared cores);
  # the threads test's ~7 s of CPU waits at every barrier for a core on a loaded machine
  # (90 s of wall at a load of 9 on 2 cores)
  test('contact_' + t, exe, suite: 'unit', timeout: t == 'threads' ? 300 : 120,
       protocol: 'tap', env: {'OMP_WAIT_POLICY': 'passive'})
endforeach
test('contact_gas_long', executable('test_contact_gas_long', 'test_contact_gas.c',
     dependencies: [engine_dep, m_dep], c_args: test_c_args + ['-DGAS_LONG']),
     suite: 'slow', timeout: 1200, protocol: 'tap')
