-- rubble campaign database, schema version 1 (docs/database.md explains every column).
-- Applied by db/ (db_open) to a fresh database; later versions add migrations in
-- db/db_migrate.c and bump meta.schema_version. Only the scheduler process writes.
-- Units: as in the job JSON (q in planet radii, v_inf in km/s, period in hours, density
-- in g/cm^3) and SI where a result name does not say otherwise; times are Unix seconds.

CREATE TABLE meta (
  key   TEXT PRIMARY KEY,
  value TEXT NOT NULL
);

-- One row per campaign spec name; an extended spec with the same name updates spec/axes.
CREATE TABLE campaigns (
  id          INTEGER PRIMARY KEY,
  name        TEXT NOT NULL UNIQUE,
  spec        TEXT NOT NULL,            -- the campaign spec as last given to `rubble init`
  axes        TEXT NOT NULL,            -- JSON array of the swept view columns, in spec order
  retries     INTEGER NOT NULL DEFAULT 2,   -- failed attempts retried before a job is failed
  heartbeat_s REAL NOT NULL DEFAULT 120,    -- worker silence that counts as a hang, s
  created_at  REAL NOT NULL,
  updated_at  REAL NOT NULL
);

-- One row per distinct job: id = XXH3-128 of the canonical job JSON + physics version.
CREATE TABLE jobs (
  id              TEXT PRIMARY KEY,
  params          TEXT NOT NULL,        -- canonical job JSON (sorted keys)
  physics_version TEXT NOT NULL,
  state           TEXT NOT NULL DEFAULT 'pending'
                  CHECK (state IN ('pending', 'running', 'done', 'failed')),
  attempts        INTEGER NOT NULL DEFAULT 0,  -- times dispatched to a worker
  failures        INTEGER NOT NULL DEFAULT 0,  -- attempts that ended in an error
  last_error      TEXT,                 -- reason of the last failed attempt
  created_at      REAL NOT NULL,
  started_at      REAL,                 -- last dispatch
  finished_at     REAL,                 -- done or failed
  run_s           REAL,                 -- wall time of the finishing attempt, s
  worker          TEXT,                 -- worker slot and pid of the last attempt; Slurm: slurm:<array job>_<task>
  worker_pid      INTEGER,
  worker_start    TEXT,                 -- the worker's process start time (/proc), pid reuse guard; Slurm: queued | running
  progress        REAL,                 -- last reported fraction 0..1
  sim_t           REAL,                 -- last reported simulated time, s
  eta_s           REAL                  -- last reported remaining wall time, s
);
CREATE INDEX jobs_state ON jobs (state);

-- Which campaign holds which job, and the dispatch order inside the campaign.
CREATE TABLE campaign_jobs (
  campaign_id INTEGER NOT NULL REFERENCES campaigns (id),
  job_id      TEXT NOT NULL REFERENCES jobs (id),
  ord         INTEGER NOT NULL,
  PRIMARY KEY (campaign_id, job_id)
);
CREATE INDEX campaign_jobs_job ON campaign_jobs (job_id);

-- Every scalar of the worker's result line (schemas/result.schema.json), one row per job.
CREATE TABLE results (
  job_id           TEXT PRIMARY KEY REFERENCES jobs (id),
  m_lr_over_m0     REAL,
  m_bound_over_m0  REAL,
  eps_lr           REAL,
  alpha1           REAL,
  alpha2           REAL,
  a_m              REAL,
  b_m              REAL,
  c_m              REAL,
  a_eq_m           REAL,
  b_eq_m           REAL,
  c_eq_m           REAL,
  p_lr_h           REAL,
  p_lr_over_p0     REAL,
  omega_hat_lr     REAL,
  rot_index_lr     REAL,
  tumbling_lr      INTEGER,
  bulk_density_lr  REAL,
  outcome_class    TEXT,
  n_fragments      INTEGER,
  n_clumps         INTEGER,
  n_lost           INTEGER,
  n_particles      INTEGER,
  m0_kg            REAL,
  t_end_s          REAL,
  steps            INTEGER,
  wall_s           REAL,
  energy_err       REAL,
  angmom_err       REAL,
  max_overlap_frac REAL,
  engine_version   TEXT,
  build_id         TEXT,
  final_state_hash TEXT,
  settings         TEXT,                -- JSON object: numerics and skips actually used
  raw              TEXT NOT NULL,       -- the whole result line but its series (table series)
  recorded_at      REAL NOT NULL,
  cpu_s            REAL,                -- schema 6: CPU time beside wall_s, s
  omega_hat_lr_rho0 REAL,               -- schema 6: Omega_hat with the progenitor's density
  progenitor_eps   REAL,                -- schema 6: the settled progenitor before the encounter
  progenitor_alpha1 REAL,
  progenitor_alpha2 REAL,
  progenitor_p_h   REAL,
  progenitor_omega_hat REAL,
  progenitor_bulk_density REAL,
  progenitor_rot_index REAL,            -- schema 8: the settled progenitor's rotation index
  progenitor_tumbling INTEGER           -- and tumbling flag (as rot_index_lr, tumbling_lr)
);

-- schema 6: the result line's series (the largest clump at each output of series.h5,
-- thinned to at most 1500 rows), one row per output; what `rubble report` draws.
-- schema 8: and the bound particles' (the final LR's particles at each output, ZM20 3.1;
-- NULL for results of older workers and rows without a record: worker/bound.h).
CREATE TABLE series (
  job_id        TEXT NOT NULL REFERENCES jobs (id),
  idx           INTEGER NOT NULL,
  t_s           REAL,                   -- orbit time (0 at the start distance), s
  t_peri_s      REAL,                   -- t_s minus the periapse time settings.t_peri_s, s
  distance_m    REAL,
  eps           REAL,
  alpha1        REAL,
  alpha2        REAL,
  period_h      REAL,                   -- NULL when not spinning
  omega_hat     REAL,                   -- own bulk density, as results.omega_hat_lr
  m_lr_over_m0  REAL,
  bound_eps       REAL,
  bound_alpha1    REAL,
  bound_alpha2    REAL,
  bound_period_h  REAL,
  bound_omega_hat REAL,
  PRIMARY KEY (job_id, idx)
);

-- The result line's fragments array, one row per clump (idx 0 = first listed).
CREATE TABLE fragments (
  job_id           TEXT NOT NULL REFERENCES jobs (id),
  idx              INTEGER NOT NULL,
  mass_kg          REAL,
  n                INTEGER,
  a_m              REAL,
  b_m              REAL,
  c_m              REAL,
  p_h              REAL,
  v_rel_lr_ms      REAL,
  v_rel_nearest_ms REAL,
  mass_frac        REAL,
  bound            INTEGER,
  PRIMARY KEY (job_id, idx)
);

-- History of attempts that did not finish (failures, heartbeat kills, interruptions).
CREATE TABLE events (
  id      INTEGER PRIMARY KEY,
  job_id  TEXT NOT NULL,
  at      REAL NOT NULL,
  kind    TEXT NOT NULL,                -- 'failure', 'interrupted', 'recovered', 'retry',
                                        -- 'removed', 'unlinked', 'disk_full'
  message TEXT
);

-- Swept parameters beside the results: what sqlite3 and pandas users query.
-- One row per (campaign, job); result columns are NULL until the job is done.
-- A parameter holds the value the job ran with: as the job gives it, else, once the job
-- is done, the default the worker filled in (results.settings.resolved, h_s, skin_m,
-- eccentricity; n_particles from the result). The job id hashes the job as given, so
-- filling defaults here changes no id.
CREATE VIEW outcomes AS
SELECT
  c.name AS campaign,
  j.id AS job,
  j.state AS state,
  cj.ord AS ord,
  COALESCE(json_extract(j.params, '$.planet.name'), json_extract(r.settings, '$.resolved.planet.name')) AS planet,
  COALESCE(json_extract(j.params, '$.planet.mass'), json_extract(r.settings, '$.resolved.planet.mass')) AS planet_mass,
  COALESCE(json_extract(j.params, '$.planet.radius'), json_extract(r.settings, '$.resolved.planet.radius')) AS planet_radius,
  COALESCE(json_extract(j.params, '$.encounter.q'), json_extract(r.settings, '$.resolved.encounter.q')) AS q,
  COALESCE(json_extract(j.params, '$.encounter.v_inf'), json_extract(r.settings, '$.resolved.encounter.v_inf')) AS v_inf,
  COALESCE(json_extract(j.params, '$.encounter.e'), json_extract(r.settings, '$.eccentricity')) AS e,
  COALESCE(json_extract(j.params, '$.encounter.d_limit'), json_extract(r.settings, '$.resolved.encounter.d_limit')) AS d_limit,
  COALESCE(json_extract(j.params, '$.encounter.start_factor'), json_extract(r.settings, '$.resolved.encounter.start_factor')) AS start_factor,
  COALESCE(json_extract(j.params, '$.encounter.start_distance'), json_extract(r.settings, '$.resolved.encounter.start_distance')) AS start_distance,
  COALESCE(json_extract(j.params, '$.body.packing'), json_extract(r.settings, '$.resolved.body.packing')) AS packing,
  COALESCE(json_extract(j.params, '$.body.carve'), json_extract(r.settings, '$.resolved.body.carve')) AS carve,
  COALESCE(json_extract(j.params, '$.body.spin_about'), json_extract(r.settings, '$.resolved.body.spin_about')) AS spin_about,
  COALESCE(json_extract(j.params, '$.body.N'), r.n_particles) AS n_particles,
  COALESCE(json_extract(j.params, '$.body.particle_radius'), json_extract(r.settings, '$.resolved.body.particle_radius')) AS particle_radius,
  COALESCE(json_extract(j.params, '$.body.radius'), json_extract(r.settings, '$.resolved.body.radius')) AS body_radius,
  COALESCE(json_extract(j.params, '$.body.particle_density'), json_extract(r.settings, '$.resolved.body.particle_density')) AS particle_density,
  COALESCE(json_extract(j.params, '$.body.bulk_density'), json_extract(r.settings, '$.resolved.body.bulk_density')) AS bulk_density,
  COALESCE(json_extract(j.params, '$.body.period'), json_extract(r.settings, '$.resolved.body.period')) AS period,
  COALESCE(json_extract(j.params, '$.body.seed'), json_extract(r.settings, '$.resolved.body.seed')) AS seed,
  COALESCE(json_extract(j.params, '$.material.preset'), json_extract(r.settings, '$.resolved.material.preset')) AS preset,
  COALESCE(json_extract(j.params, '$.material.k_n'), json_extract(r.settings, '$.resolved.material.k_n')) AS k_n,
  COALESCE(json_extract(j.params, '$.material.k_s'), json_extract(r.settings, '$.resolved.material.k_s')) AS k_s,
  COALESCE(json_extract(j.params, '$.material.eps_n'), json_extract(r.settings, '$.resolved.material.eps_n')) AS eps_n,
  COALESCE(json_extract(j.params, '$.material.eps_s'), json_extract(r.settings, '$.resolved.material.eps_s')) AS eps_s,
  COALESCE(json_extract(j.params, '$.material.mu_s'), json_extract(r.settings, '$.resolved.material.mu_s')) AS mu_s,
  COALESCE(json_extract(j.params, '$.material.mu_r'), json_extract(r.settings, '$.resolved.material.mu_r')) AS mu_r,
  COALESCE(json_extract(j.params, '$.material.mu_t'), json_extract(r.settings, '$.resolved.material.mu_t')) AS mu_t,
  COALESCE(json_extract(j.params, '$.material.beta'), json_extract(r.settings, '$.resolved.material.beta')) AS beta,
  COALESCE(json_extract(j.params, '$.numerics.h'), json_extract(r.settings, '$.h_s')) AS h,
  COALESCE(json_extract(j.params, '$.numerics.steps_per_contact'), json_extract(r.settings, '$.resolved.numerics.steps_per_contact')) AS steps_per_contact,
  COALESCE(json_extract(j.params, '$.numerics.theta'), json_extract(r.settings, '$.resolved.numerics.theta')) AS theta,
  COALESCE(json_extract(j.params, '$.numerics.gravity'), json_extract(r.settings, '$.resolved.numerics.gravity')) AS gravity,
  COALESCE(json_extract(j.params, '$.numerics.gravity_every'), json_extract(r.settings, '$.resolved.numerics.gravity_every')) AS gravity_every,
  COALESCE(json_extract(j.params, '$.numerics.skin'), json_extract(r.settings, '$.skin_m')) AS skin,
  COALESCE(json_extract(j.params, '$.numerics.accuracy'), json_extract(r.settings, '$.resolved.numerics.accuracy')) AS accuracy,
  COALESCE(json_extract(j.params, '$.numerics.approach_f'), json_extract(r.settings, '$.resolved.numerics.approach_f')) AS approach_f,
  COALESCE(json_extract(j.params, '$.numerics.approach_dlimit'), json_extract(r.settings, '$.resolved.numerics.approach_dlimit')) AS approach_dlimit,
  COALESCE(json_extract(j.params, '$.numerics.departure_f'), json_extract(r.settings, '$.resolved.numerics.departure_f')) AS departure_f,
  COALESCE(json_extract(j.params, '$.run.end'), json_extract(r.settings, '$.resolved.run.end')) AS run_end,
  COALESCE(json_extract(j.params, '$.body.perturb_m'), json_extract(r.settings, '$.resolved.body.perturb_m')) AS perturb_m,
  COALESCE(json_extract(j.params, '$.run.end_after_periapse'), json_extract(r.settings, '$.resolved.run.end_after_periapse')) AS end_after_periapse,
  COALESCE(json_extract(j.params, '$.run.snapshot_every'), json_extract(r.settings, '$.resolved.run.snapshot_every')) AS snapshot_every,
  r.m_lr_over_m0, r.m_bound_over_m0, r.eps_lr, r.alpha1, r.alpha2, r.a_m, r.b_m, r.c_m,
  r.a_eq_m, r.b_eq_m, r.c_eq_m, r.p_lr_h, r.p_lr_over_p0, r.omega_hat_lr, r.rot_index_lr,
  r.tumbling_lr, r.bulk_density_lr, r.outcome_class, r.n_fragments, r.n_clumps, r.n_lost,
  r.n_particles AS n_particles_result, r.m0_kg, r.t_end_s, r.steps, r.wall_s, r.energy_err,
  r.angmom_err, r.max_overlap_frac, r.engine_version, r.build_id, r.final_state_hash,
  r.cpu_s, r.omega_hat_lr_rho0, r.progenitor_eps, r.progenitor_alpha1, r.progenitor_alpha2,
  r.progenitor_p_h, r.progenitor_omega_hat, r.progenitor_bulk_density,
  r.progenitor_rot_index, r.progenitor_tumbling,
  j.attempts, j.failures, j.last_error
FROM jobs j
CROSS JOIN campaign_jobs cj ON cj.job_id = j.id -- jobs in file order, links by index: 3x faster at 1e5
JOIN campaigns c ON c.id = cj.campaign_id
LEFT JOIN results r ON r.job_id = j.id;

-- Per grid point over its replicas (docs/database.md "outcome_stats"): a point
-- (outcome_points.point) is a job without the fields that make replicas of it (body.seed,
-- body.perturb_m, body.perturb_at), in one campaign. The parameters are the outcomes view's (equal over a
-- point's replicas; seed and perturb_m are what differ, so they are left out). n counts the
-- done replicas; the means and sample standard deviations (two passes: exact 0 when the
-- replicas agree) are over them; frac_* are the fractions of each outcome class among
-- them; outcome_class is the class of most of them (ties: the more severe).
CREATE VIEW outcome_points AS
SELECT o.*, json_remove(j.params, '$.body.seed', '$.body.perturb_m', '$.body.perturb_at') AS point
FROM outcomes o JOIN jobs j ON j.id = o.job;

CREATE VIEW outcome_stats AS
WITH p AS (SELECT * FROM outcome_points), m AS (
  SELECT campaign, point, avg(m_lr_over_m0) AS m_lr_over_m0, avg(eps_lr) AS eps_lr,
         avg(p_lr_over_p0) AS p_lr_over_p0
  FROM p GROUP BY campaign, point
), s AS (
  SELECT p.campaign AS campaign, p.point AS point, min(p.ord) AS ord,
  min(p.planet) AS planet, min(p.planet_mass) AS planet_mass, min(p.planet_radius) AS planet_radius, min(p.q) AS q,
  min(p.v_inf) AS v_inf, min(p.e) AS e, min(p.d_limit) AS d_limit, min(p.start_factor) AS start_factor,
  min(p.start_distance) AS start_distance, min(p.packing) AS packing, min(p.carve) AS carve, min(p.spin_about) AS spin_about, min(p.n_particles) AS n_particles, min(p.particle_radius) AS particle_radius,
  min(p.body_radius) AS body_radius, min(p.particle_density) AS particle_density, min(p.bulk_density) AS bulk_density, min(p.period) AS period,
  min(p.preset) AS preset, min(p.k_n) AS k_n, min(p.k_s) AS k_s, min(p.eps_n) AS eps_n,
  min(p.eps_s) AS eps_s, min(p.mu_s) AS mu_s, min(p.mu_r) AS mu_r, min(p.mu_t) AS mu_t,
  min(p.beta) AS beta, min(p.h) AS h, min(p.steps_per_contact) AS steps_per_contact, min(p.theta) AS theta,
  min(p.gravity) AS gravity, min(p.gravity_every) AS gravity_every, min(p.skin) AS skin, min(p.accuracy) AS accuracy,
  min(p.approach_f) AS approach_f, min(p.approach_dlimit) AS approach_dlimit, min(p.departure_f) AS departure_f, min(p.run_end) AS run_end,
  min(p.end_after_periapse) AS end_after_periapse, min(p.snapshot_every) AS snapshot_every,
  count(*) AS n_jobs, count(p.outcome_class) AS n, sum(p.state = 'failed') AS n_failed,
  sum(p.state = 'pending' OR p.state = 'running') AS n_left,
  m.m_lr_over_m0 AS m_lr_over_m0_mean,
  CASE WHEN count(p.m_lr_over_m0) < 2 THEN NULL WHEN min(p.m_lr_over_m0) = max(p.m_lr_over_m0) THEN 0.0
       ELSE sqrt(sum((p.m_lr_over_m0 - m.m_lr_over_m0) * (p.m_lr_over_m0 - m.m_lr_over_m0)) / (count(p.m_lr_over_m0) - 1)) END AS m_lr_over_m0_sd,
  m.eps_lr AS eps_lr_mean,
  CASE WHEN count(p.eps_lr) < 2 THEN NULL WHEN min(p.eps_lr) = max(p.eps_lr) THEN 0.0
       ELSE sqrt(sum((p.eps_lr - m.eps_lr) * (p.eps_lr - m.eps_lr)) / (count(p.eps_lr) - 1)) END AS eps_lr_sd,
  m.p_lr_over_p0 AS p_lr_over_p0_mean,
  CASE WHEN count(p.p_lr_over_p0) < 2 THEN NULL WHEN min(p.p_lr_over_p0) = max(p.p_lr_over_p0) THEN 0.0
       ELSE sqrt(sum((p.p_lr_over_p0 - m.p_lr_over_p0) * (p.p_lr_over_p0 - m.p_lr_over_p0)) / (count(p.p_lr_over_p0) - 1)) END AS p_lr_over_p0_sd,
  avg(CASE WHEN p.outcome_class IS NOT NULL THEN p.outcome_class = 'deformation' END) AS frac_deformation,
  avg(CASE WHEN p.outcome_class IS NOT NULL THEN p.outcome_class = 'shedding' END) AS frac_shedding,
  avg(CASE WHEN p.outcome_class IS NOT NULL THEN p.outcome_class = 'disruption' END) AS frac_disruption,
  count(DISTINCT p.outcome_class) AS n_classes
  FROM p JOIN m ON m.campaign = p.campaign AND m.point = p.point
  GROUP BY p.campaign, p.point
)
SELECT s.*,
  CASE WHEN s.n = 0 THEN NULL
       WHEN s.frac_disruption >= s.frac_shedding AND s.frac_disruption >= s.frac_deformation THEN 'disruption'
       WHEN s.frac_shedding >= s.frac_deformation THEN 'shedding'
       ELSE 'deformation' END AS outcome_class
FROM s;
