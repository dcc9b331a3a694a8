# libengine: the physics. libc and libm only, no I/O (DESIGN section 2).
# Each file is one concern; files listed here that do not exist yet are skipped so
# that parallel work can land file by file.
eng_candidates = [
  # core state, contacts, neighbours, integrator (issue 2)
  'status.c', 'particles.c', 'material.c', 'contact.c', 'neighbors.c', 'sfc.c',
  'integrate.c', 'sim.c', 'history.c',
  # gravity (issue 3)
  'gravity_direct.c', 'tree.c', 'tree_walk.c', 'gravity.c', 'slow.c',
  # planet and orbit (issue 3)
  'kepler.c', 'tide.c', 'encounter.c',
  # rubble piles and analysis (issue 4)
  'pack_hcp.c', 'pack_rcp.c', 'spinup.c', 'pile_key.c', 'rng.c', 'pile_settle.c',
  'clumps.c', 'shape.c', 'outcome.c', 'track.c',
  # theory (issue 4)
  'ellipsoid.c', 'theory.c',
  # guards (issue 7)
  'guard.c',
  # skips: rigid approach, settled end, rigid departure (issue 7)
  'approach.c', 'settle.c', 'depart.c',
]
eng_src = []
foreach f : eng_candidates
  if fs.exists(f)
    eng_src += f
  endif
endforeach

libengine = static_library('engine', eng_src,
  dependencies: [m_dep],
  include_directories: include_directories('.'))
engine_dep = declare_dependency(link_with: libengine, dependencies: [m_dep],
  include_directories: include_directories('.'))
