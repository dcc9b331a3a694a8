# rubble: the campaign manager and CLI (docs/design.md section 5).
sch_demo_h = custom_target('sch_demo_spec.h',
  input: '../examples/campaign-demo.json', output: 'sch_demo_spec.h',
  command: [embed, 'sch_demo_spec', '@INPUT@', '@OUTPUT@'])
sch_c_args = []
sch_deps = [db_dep, uv_dep, cjson_dep, xxhash_dep, m_dep, engine_dep, wrk_canon_dep, wrk_job_dep,
            hdf5_dep]
sch_src = ['fields.c', 'jobcheck.c', 'canon.c', 'spec.c', 'reference.c', 'grid.c', 'table.c', 'where.c', 'cli_common.c', 'cli_init.c',
           'cli_run.c', 'cli_status.c', 'cli_query.c', 'cli_export.c', 'cli_show.c',
           'cli_map.c', 'cli_theory.c', 'cli_edit.c', 'refine.c', 'cli_refine.c', 'pool.c', 'progress.c', 'slurm.c', 'slurm_task.c',
           'serve.c', 'serve_http.c', 'serve_api.c', 'serve_series.c', 'ticks.c', 'phi.c', 'cli_report.c']
if cairo_dep.found()
  sch_src += ['map.c', 'map_spread.c', 'plot.c', 'report_maps.c', 'report_series.c', 'report_frag.c',
              'report_sl9.c', 'report_snap.c']
  sch_deps += cairo_dep
  # cairo's toy fonts come from fontconfig; FcFini at the end keeps leak checkers quiet
  sch_fc_dep = dependency('fontconfig', required: false)
  if sch_fc_dep.found()
    sch_deps += sch_fc_dep
    sch_c_args += '-DSCH_HAVE_FONTCONFIG=1'
  endif
else
  sch_src += ['map_none.c', 'report_none.c']
endif
sch_page_c = custom_target('sch_serve_page.c',
  input: 'serve_page.html', output: 'sch_serve_page.c',
  command: [embed, 'sch_serve_page', '@INPUT@', '@OUTPUT@'])
libsch = static_library('sch', sch_src, sch_demo_h, sch_page_c, dependencies: sch_deps, c_args: sch_c_args)
sch_dep = declare_dependency(link_with: libsch, dependencies: sch_deps)
rubble_exe = executable('rubble', 'main.c', dependencies: sch_dep, install: true)
