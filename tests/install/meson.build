# `meson install --destdir` into a scratch tree, then the installed copy alone at work.
test('install', find_program('test_install.sh'),
  args: [meson.project_build_root(), meson.project_source_root(), cc.cmd_array()[0]],
  depends: [rubble_exe, rubble_worker, libengine], suite: 'integration', timeout: 120,
  protocol: 'tap', is_parallel: false)
