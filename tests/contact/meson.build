# Contact engine tests (issue 2). Each program is one concern; the expected values are
# derived in each file's comment.
contact_unit = ['restitution', 'unequal', 'oblique', 'rolling', 'slider', 'gas', 'neighbors',
                'skin', 'determinism', 'restore', 'badinput', 'far', 'simd', 'heavy']
foreach t : contact_unit
  src = 'test_contact_' + t + '.c'
  if fs.exists(src)
    exe = executable('test_contact_' + t, src, dependencies: [engine_dep, m_dep],
                     c_args: test_c_args)
    test('contact_' + t, exe, suite: 'unit', timeout: 120)
  endif
endforeach
if fs.exists('test_contact_gas.c')
  test('contact_gas_long', executable('test_contact_gas_long', 'test_contact_gas.c',
       dependencies: [engine_dep, m_dep], c_args: test_c_args + ['-DGAS_LONG']),
       suite: 'slow', timeout: 1200)
endif
