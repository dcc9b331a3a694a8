# One folder per area, each with its own meson.build registering test programs in the
# suites 'unit', 'integration' or 'slow' (and 'ecosystem': third-party readers of our
# files). The default `meson test` runs unit and integration (see tools/test.sh).
test_c_args = []
foreach d : ['contact', 'gravity', 'kepler', 'analysis', 'piles', 'theory', 'worker',
             'scheduler', 'stress', 'style', 'install', 'ecosystem']
  subdir(d)
endforeach
