# Rubble piles: packings, spin-up, determinism. Reduced N by default, the paper's N in
# suite 'slow'.
foreach t : ['test_piles_hcp', 'test_piles_rcp', 'test_piles_spin']
  test(t, executable(t, t + '.c', dependencies: [engine_dep, m_dep]), suite: 'unit',
       timeout: 120, protocol: 'tap')
endforeach
test('test_piles_paper', executable('test_piles_paper', 'test_piles_paper.c',
     dependencies: [engine_dep, m_dep]), suite: 'slow', timeout: 3600, protocol: 'tap')
