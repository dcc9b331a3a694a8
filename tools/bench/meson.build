# Benchmarks (never tests): built here, run by tools/bench.sh NAME.
foreach b : ['contacts', 'gravity', 'piles', 'accuracy', 'stability', 'material']
  if fs.exists('bench_' + b + '.c')
    executable('bench_' + b, 'bench_' + b + '.c', dependencies: [engine_dep, m_dep])
  endif
endforeach
# Accuracy benchmark driver (issue 7, engineer G): tools/bench/bench_accuracy.sh runs it.
if fs.exists('accuracy_driver.c')
  acc_deps = [cjson_dep, m_dep, engine_dep] # engine.h: the physics version in the cache
  acc_args = []
  if cairo_dep.found()
    acc_deps += cairo_dep
    acc_args += '-DHAVE_CAIRO'
  endif
  executable('accuracy_driver', 'accuracy_driver.c', dependencies: acc_deps, c_args: acc_args)
endif
# Step cost at the paper's size (issue 7, engineer G).
if fs.exists('accuracy_stepcost.c')
  executable('accuracy_stepcost', 'accuracy_stepcost.c', dependencies: [engine_dep, m_dep])
endif
