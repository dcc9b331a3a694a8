# Third-party readers of our files: pandas, h5py and matplotlib (docs/python.md) and
# ParaView's XDMF reader. Suite 'ecosystem': not in the default `meson test`, run by
# tools/test.sh after it has installed the Debian packages; each test skips (77) and says
# why where its package is missing.
eco_env = environment()
eco_env.set('RUBBLE', rubble_exe.full_path())
eco_env.set('REAL_WORKER', rubble_worker.full_path())
eco_env.set('SOURCE_ROOT', meson.project_source_root())
eco_env.set('NO_COLOR', '1')
foreach t : ['python', 'paraview']
  test('ecosystem_' + t, find_program('test_' + t + '.sh'), env: eco_env,
       depends: [rubble_exe, rubble_worker], suite: 'ecosystem', protocol: 'tap',
       timeout: 300)
endforeach
