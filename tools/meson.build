# Tools: an engine demo scene (a pile settling under its own gravity) and the benchmarks
# (tools/bench.sh NAME).
executable('demo_settle', 'demo_settle.c', dependencies: [engine_dep, m_dep])
subdir('bench')
