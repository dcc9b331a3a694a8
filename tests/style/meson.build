# The house rules, checked on every build: prefixes, no I/O in engine/, SQL only in db/.
style_libs = [libengine.full_path() + ':eng_']
style_deps = [libengine]
foreach pair : [['libwrk', 'wrk_'], ['libwrkjob', 'wrk_'], ['libwrkcanon', 'wrk_'], ['libdb', 'db_'], ['libsch', 'sch_']]
  if is_variable(pair[0])
    lib = get_variable(pair[0])
    style_libs += lib.full_path() + ':' + pair[1]
    style_deps += lib
  endif
endforeach
test('house_rules', find_program('check_rules.sh'),
  args: [meson.project_source_root()] + style_libs,
  depends: style_deps, suite: 'unit')
