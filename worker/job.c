/* Job parsing: schema validation, the cross-field rules, defaults (docs/design.md section 8)
 * and the one conversion to SI. */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "canon.h"
#include "job.h"

extern const char wrk_job_schema_text[];

const cJSON *wrk_job_schema(void)
{
  static cJSON *schema;
  if (!schema) schema = cJSON_Parse(wrk_job_schema_text);
  return schema;
}

/* Packing fractions used to turn N into a particle radius: RCP 0.641 (the paper at
 * N = 10011), HCP 0.7405 (pi / (3 sqrt 2), the lattice's). */
static double packing_fraction(wrk_packing p) { return p == WRK_PACK_HCP ? 0.7405 : 0.641; }

static const cJSON *member(const cJSON *o, const char *k)
{
  return o ? cJSON_GetObjectItemCaseSensitive(o, k) : NULL;
}

static double num(const cJSON *o, const char *k, double def)
{
  const cJSON *v = member(o, k);
  return cJSON_IsNumber(v) ? v->valuedouble : def;
}

/* An integer field as a double in [lo, hi), the range of the integer type it goes to, else
 * def: converting a value outside that range (or NaN) is undefined, and the schema's
 * validator reports the field's own range anyway. */
static double inum(const cJSON *o, const char *k, double def, double lo, double hi)
{
  double v = num(o, k, def);
  return v >= lo && v < hi ? v : def;
}

static const char *str(const cJSON *o, const char *k, const char *def)
{
  const cJSON *v = member(o, k);
  return cJSON_IsString(v) ? v->valuestring : def;
}

static int id_ok(const char *s)
{
  if (!s[0] || s[0] == '.') return 0;
  for (; *s; s++) {
    char c = *s;
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
          c == '_' || c == '-'))
      return 0;
  }
  return 1;
}

static void parse_planet(const cJSON *j, wrk_job *job, wrk_errlist *e)
{
  const cJSON *pl = member(j, "planet");
  const char *name = str(pl, "name", "earth");
  snprintf(job->planet_name, sizeof job->planet_name, "%s", name);
  eng_planet preset = {0, 0};
  if (strcmp(name, "custom") != 0) eng_planet_preset(name, &preset, NULL, 0);
  if (strcmp(name, "custom") == 0) {
    if (!member(pl, "mass"))
      wrk_errlist_add(e, "planet.mass", "required when planet.name is \"custom\"");
    if (!member(pl, "radius"))
      wrk_errlist_add(e, "planet.radius", "required when planet.name is \"custom\"");
  }
  job->enc.planet.mass = num(pl, "mass", preset.mass);
  job->enc.planet.radius = num(pl, "radius", preset.radius / 1e3) * 1e3;
}

static void parse_encounter(const cJSON *j, wrk_job *job, wrk_errlist *e)
{
  const cJSON *en = member(j, "encounter");
  double rp = job->enc.planet.radius;
  double q = num(en, "q", 0);
  job->enc.q = q * rp;
  if (member(en, "e")) {
    if (member(en, "v_inf")) wrk_errlist_add(e, "encounter.e", "give v_inf or e, not both");
    job->enc.use_e = 1;
    job->enc.e = num(en, "e", 0);
  } else {
    job->enc.use_e = 0;
    job->enc.v_inf = num(en, "v_inf", 0) * 1e3;
  }
  double dl = num(en, "d_limit", 2.5), sf = num(en, "start_factor", 10);
  job->enc.d_limit = dl * rp;
  job->enc.start_factor = sf;
  double d0 = member(en, "start_distance") ? num(en, "start_distance", 0) : sf * dl;
  job->enc.start_distance = d0 * rp;
  const char *which =
      member(en, "start_distance") ? "encounter.start_distance" : "encounter.start_factor";
  if (q > 0 && d0 <= q)
    wrk_errlist_add(e, which, "the start distance %g planet radii must exceed q = %g", d0, q);
  if (job->enc.use_e && job->enc.e < 1 && q > 0) {
    double apo = q * (1 + job->enc.e) / (1 - job->enc.e);
    if (d0 > apo)
      wrk_errlist_add(
          e, which,
          "the start distance %g planet radii lies beyond apoapse %g of the e = %g ellipse", d0,
          apo, job->enc.e);
  }
}

static void parse_body(const cJSON *j, wrk_job *job, wrk_errlist *e)
{
  const cJSON *b = member(j, "body");
  wrk_body *body = &job->body;
  body->packing = strcmp(str(b, "packing", "rcp"), "hcp") == 0 ? WRK_PACK_HCP : WRK_PACK_RCP;
  body->radius = num(b, "radius", 1000);
  double phi = packing_fraction(body->packing);
  if (member(b, "N")) {
    if (member(b, "particle_radius"))
      wrk_errlist_add(e, "body.N", "give N or particle_radius, not both");
    body->n = (long)inum(b, "N", 2, -0x1p63, 0x1p63);
    body->particle_radius = body->radius * cbrt(phi / (double)(body->n > 0 ? body->n : 1));
  } else {
    body->n = 0;
    body->particle_radius = num(b, "particle_radius", 40);
    double n_est = phi * pow(body->radius / body->particle_radius, 3);
    if (body->particle_radius > 0 && n_est < 2)
      wrk_errlist_add(e, "body.particle_radius",
                      "must be small enough for >= 2 particles in body.radius = %g m, got %g m "
                      "(about %.3g particles)",
                      body->radius, body->particle_radius, n_est);
    if (n_est > 1e7)
      wrk_errlist_add(e, "body.particle_radius",
                      "gives about %.3g particles, more than 1e7 (body.radius = %g m, got %g m)",
                      n_est, body->radius, body->particle_radius);
  }
  if (member(b, "bulk_density")) {
    if (member(b, "particle_density"))
      wrk_errlist_add(e, "body.bulk_density", "give particle_density or bulk_density, not both");
    body->bulk_density = num(b, "bulk_density", 0) * 1e3;
    body->particle_density = 0;
  } else {
    body->bulk_density = 0;
    body->particle_density =
        num(b, "particle_density", body->packing == WRK_PACK_HCP ? 3.34 : 3.85) * 1e3;
  }
  body->period = num(b, "period", 4.3) * 3600.0;
  if (body->period > 0 && body->period < 0.1 * 3600.0)
    wrk_errlist_add(e, "body.period", "must be 0 (not spinning) or at least 0.1 h, got %g h",
                    body->period / 3600.0);
  const cJSON *ax = member(b, "spin_axis");
  eng_spin_axis_prograde(body->spin_axis);
  if (cJSON_IsArray(ax) && cJSON_GetArraySize(ax) == 3) {
    double v[3], n2 = 0;
    for (int i = 0; i < 3; i++) {
      const cJSON *c = cJSON_GetArrayItem(ax, i);
      v[i] = cJSON_IsNumber(c) ? c->valuedouble : 0;
      n2 += v[i] * v[i];
    }
    if (!(n2 > 0) || !isfinite(n2)) {
      wrk_errlist_add(e, "body.spin_axis", "must be a nonzero finite vector");
    } else {
      for (int i = 0; i < 3; i++) body->spin_axis[i] = v[i] / sqrt(n2);
    }
  }
  body->seed = (uint64_t)inum(b, "seed", 1, 0, 0x1p64);
  body->perturb_m = num(b, "perturb_m", 0);
  body->perturb_tide = strcmp(str(b, "perturb_at", "start"), "tide") == 0;
  body->spin_principal = strcmp(str(b, "spin_about", WRK_DEF_SPIN_ABOUT), "principal") == 0;
  /* the default is the packing's own rule (eng_pile_default); RCP has no other */
  const char *carve =
      str(b, "carve", wrk_default_carve(body->packing == WRK_PACK_HCP ? "hcp" : "rcp"));
  body->carve_centre = strcmp(carve, "centre") == 0;
  if (!body->carve_centre && body->packing != WRK_PACK_HCP)
    wrk_errlist_add(e, "body.carve",
                    "\"inside\" is for body.packing \"hcp\" only: the RCP body keeps the spheres "
                    "whose centre is inside its radius (engine/pack_rcp.c), \"centre\"");
  if (body->particle_radius > 0 && fabs(body->perturb_m) > 0.01 * body->particle_radius)
    wrk_errlist_add(e, "body.perturb_m",
                    "must be at most 1 %% of the particle radius (%g m) in size: it stands for "
                    "round-off, got %g m",
                    body->particle_radius, body->perturb_m);
}

static void parse_material(const cJSON *j, wrk_job *job)
{
  const cJSON *m = member(j, "material");
  eng_material *mat = &job->mat;
  eng_material_default(mat);
  const char *preset = str(m, "preset", "");
  snprintf(job->preset, sizeof job->preset, "%s", preset);
  /* (mu_S, beta) per friction angle, docs/design.md section 8 */
  if (strcmp(preset, "phi27") == 0) {
    mat->mu_s = 0.6;
    mat->beta = 0.5;
  } else if (strcmp(preset, "phi32") == 0) {
    mat->mu_s = 1.0;
    mat->beta = 0.8;
  } else if (strcmp(preset, "phi18") == 0) {
    mat->mu_s = 0.2;
    mat->beta = 0.3;
  }
  mat->k_n = num(m, "k_n", 3.9e9);
  mat->k_s = num(m, "k_s", 2.0 / 7.0 * mat->k_n);
  mat->eps_n = num(m, "eps_n", 0.55);
  mat->eps_s = num(m, "eps_s", 0.55);
  mat->mu_s = num(m, "mu_s", mat->mu_s);
  mat->mu_r = num(m, "mu_r", 1.05);
  mat->mu_t = num(m, "mu_t", 1.3);
  mat->beta = num(m, "beta", mat->beta);
}

const char *wrk_default_carve(const char *packing)
{
  return packing && !strcmp(packing, "hcp") ? "inside" : "centre";
}

const char *wrk_accuracy_name(wrk_accuracy a)
{
  return a == WRK_ACC_CONVERGED ? "converged" : a == WRK_ACC_PAPER ? "paper" : "default";
}

/* accuracy = "converged" or "paper" is one computation (docs/design.md 3.7): h = t_c/50
 * (converged) or t_c/39 (paper), gravity every step at theta = 0.3, no skips; a field
 * given with another value is a contradiction. */
static void check_preset(const wrk_numerics *nu, wrk_errlist *e)
{
  int spc = nu->accuracy == WRK_ACC_PAPER ? WRK_PAPER_STEPS_PER_CONTACT : WRK_REF_STEPS_PER_CONTACT;
  char why[160];
  snprintf(why, sizeof why, "with accuracy \"%s\" (%s; leave the field out)",
           wrk_accuracy_name(nu->accuracy),
           nu->accuracy == WRK_ACC_PAPER ? "the paper's own scheme" : "the converged computation");
  if (nu->h > 0) wrk_errlist_add(e, "numerics.h", "must be left out %s: h = t_c/%d", why, spc);
  if (nu->steps_per_contact != spc)
    wrk_errlist_add(e, "numerics.steps_per_contact", "must be %d %s, got %g", spc, why,
                    nu->steps_per_contact);
  if (nu->theta != WRK_REF_THETA)
    wrk_errlist_add(e, "numerics.theta", "must be %g %s, got %g", WRK_REF_THETA, why, nu->theta);
  if (nu->gravity_every != 1)
    wrk_errlist_add(e, "numerics.gravity_every", "must be 1 %s, got %d", why, nu->gravity_every);
  if (nu->approach_f != 0)
    wrk_errlist_add(e, "numerics.approach_f", "must be 0 %s, got %g", why, nu->approach_f);
  if (nu->approach_dlimit != 0)
    wrk_errlist_add(e, "numerics.approach_dlimit", "must be 0 %s, got %g", why,
                    nu->approach_dlimit);
  if (nu->departure_f != 0)
    wrk_errlist_add(e, "numerics.departure_f", "must be 0 %s, got %g", why, nu->departure_f);
}

static void parse_numerics(const cJSON *j, wrk_job *job, wrk_errlist *e)
{
  const cJSON *n = member(j, "numerics");
  wrk_numerics *nu = &job->num;
  if (member(n, "h") && member(n, "steps_per_contact"))
    wrk_errlist_add(e, "numerics.h", "give h or steps_per_contact, not both");
  const char *acc = str(n, "accuracy", "default");
  nu->accuracy = !strcmp(acc, "converged") || !strcmp(acc, "reference") ? WRK_ACC_CONVERGED
                 : !strcmp(acc, "paper")                               ? WRK_ACC_PAPER
                                                                       : WRK_ACC_DEFAULT;
  int ref = nu->accuracy != WRK_ACC_DEFAULT;
  nu->h = num(n, "h", 0);
  nu->steps_per_contact =
      num(n, "steps_per_contact", !ref                            ? WRK_DEF_STEPS_PER_CONTACT
                                  : nu->accuracy == WRK_ACC_PAPER ? WRK_PAPER_STEPS_PER_CONTACT
                                                                  : WRK_REF_STEPS_PER_CONTACT);
  nu->theta = num(n, "theta", ref ? WRK_REF_THETA : WRK_DEF_THETA);
  nu->gravity =
      strcmp(str(n, "gravity", "tree"), "direct") == 0 ? ENG_GRAVITY_DIRECT : ENG_GRAVITY_TREE;
  nu->gravity_every =
      (int)inum(n, "gravity_every", ref ? 1 : WRK_DEF_GRAVITY_EVERY, -0x1p31, 0x1p31);
  nu->skin = num(n, "skin", 0);
  nu->threads = (int)inum(n, "threads", 1, 1, 65);
  nu->approach_f = num(n, "approach_f", ref ? 0 : WRK_DEF_APPROACH_F);
  nu->approach_dlimit = num(n, "approach_dlimit", 0);
  nu->departure_f = num(n, "departure_f", ref ? 0 : WRK_DEF_DEPARTURE_F);
  if (ref) check_preset(nu, e);
}

/* output.dir becomes directory names: no control character (a newline would make a name
 * with a newline) and no ".." component (the files stay under the worker's directory
 * or the absolute root given). */
static void check_out_dir(const char *d, wrk_errlist *e)
{
  if (!d) return;
  for (const char *c = d; *c; c++)
    if ((unsigned char)*c < 0x20 || *c == 0x7f) {
      wrk_errlist_add(e, "output.dir",
                      "must not contain control characters, got one (code %d) at character %zu",
                      (unsigned char)*c, (size_t)(c - d));
      return;
    }
  for (const char *c = d; (c = strstr(c, "..")) != NULL; c += 2)
    if ((c == d || c[-1] == '/') && (c[2] == '\0' || c[2] == '/')) {
      wrk_errlist_add(e, "output.dir",
                      "must not contain a \"..\" component (files stay inside the run directory), "
                      "got \"%.60s\"",
                      d);
      return;
    }
}

/* The body must pass the planet without touching it: q R_p > R_p + body.radius. The
 * model has no planet surface, so a grazing or colliding encounter has no meaning here. */
static void check_clearance(const cJSON *j, const wrk_job *job, wrk_errlist *e)
{
  const cJSON *q = member(member(j, "encounter"), "q");
  double rp = job->enc.planet.radius, rb = job->body.radius;
  if (!cJSON_IsNumber(q) || !(rp > 0) || !(job->enc.q > 0)) return;
  if (job->enc.q <= rp + rb)
    wrk_errlist_add(e, "encounter.q",
                    "must be > %.9g (1 + body.radius / R_p: the body must pass the planet without "
                    "touching it), got %g",
                    1.0 + rb / rp, q->valuedouble);
}

static void parse_run(const cJSON *j, wrk_job *job, wrk_errlist *e)
{
  const cJSON *r = member(j, "run");
  job->run.end_after_periapse = num(r, "end_after_periapse", 48) * 3600.0;
  job->run.snapshot_every = num(r, "snapshot_every", 0);
  job->run.series_every = num(r, "series_every", 600);
  job->run.checkpoint_every = num(r, "checkpoint_every", 60);
  job->run.max_wall = num(r, "max_wall", 0);
  /* the converged computation ends at the fixed time; the paper's when settled */
  wrk_accuracy acc = job->num.accuracy;
  const char *end_def = acc == WRK_ACC_CONVERGED ? "fixed" : acc == WRK_ACC_PAPER ? "settled" : WRK_DEF_END;
  job->run.settled_end = strcmp(str(r, "end", end_def), "settled") == 0;
  if (acc != WRK_ACC_DEFAULT && strcmp(str(r, "end", end_def), end_def) != 0)
    wrk_errlist_add(e, "run.end", "must be \"%s\" with accuracy \"%s\" (%s), got \"%s\"",
                    end_def, wrk_accuracy_name(acc),
                    acc == WRK_ACC_PAPER ? "the paper's own scheme" : "the converged computation",
                    str(r, "end", end_def));
  job->run.settle_tol = num(r, "settle_tol", 0.002);
  job->run.settle_window = num(r, "settle_window", 7200);
  job->run.settle_min = num(r, "settle_min_after_periapse", 4) * 3600.0;
  if (job->run.settled_end && job->run.series_every <= 0 && job->run.snapshot_every <= 0)
    wrk_errlist_add(
        e, "run.series_every",
        "must be > 0 with run.end = \"settled\" (the criterion is checked at each series row)");
  job->out_dir = strdup(str(member(j, "output"), "dir", "runs"));
  check_out_dir(job->out_dir, e);
}

/* Sets job->id from "id" or the content hash; also job->canonical. */
static void set_identity(const cJSON *j, wrk_job *job)
{
  cJSON *d = cJSON_Duplicate(j, 1);
  cJSON_DeleteItemFromObjectCaseSensitive(d, "type");
  cJSON_DeleteItemFromObjectCaseSensitive(d, "id");
  /* the thread count changes no bit of the results: the same job whatever it is */
  cJSON *nu = cJSON_GetObjectItemCaseSensitive(d, "numerics");
  if (cJSON_IsObject(nu) && cJSON_GetObjectItemCaseSensitive(nu, "threads")) {
    cJSON_DeleteItemFromObjectCaseSensitive(nu, "threads");
    if (!nu->child) cJSON_DeleteItemFromObjectCaseSensitive(d, "numerics"); /* as if absent */
  }
  job->canonical = wrk_canon_print(d);
  cJSON_Delete(d);
  const cJSON *id = member(j, "id");
  if (cJSON_IsString(id) && id_ok(id->valuestring) && strlen(id->valuestring) < sizeof job->id) {
    snprintf(job->id, sizeof job->id, "%s", id->valuestring);
    job->id_given = 1;
  } else if (job->canonical) {
    wrk_hash128_hex(job->canonical, strlen(job->canonical), job->id);
    job->id_given = 0;
  }
}

/* Parse and validate; identity: also the canonical JSON, the id and the given copy (the
 * costly part, which a check alone does not need). */
static int from_json(const cJSON *j, wrk_job *job, wrk_errlist *errs, int identity)
{
  memset(job, 0, sizeof *job);
  eng_encounter_spec_default(&job->enc);
  const cJSON *schema = wrk_job_schema();
  if (!schema) {
    wrk_errlist_add(errs, "", "internal: the embedded job schema does not parse");
    return -1;
  }
  int before = errs->count;
  wrk_schema_validate(schema, j, errs);
  if (!cJSON_IsObject(j)) return -1;
  if (identity) set_identity(j, job);
  const cJSON *id = member(j, "id");
  if (cJSON_IsString(id) && !id_ok(id->valuestring))
    wrk_errlist_add(
        errs, "id",
        "must use letters, digits, '.', '_' and '-' only and not start with '.', got \"%.40s\"",
        id->valuestring);
  /* Field values are only read once their types are right (the getters fall back to
   * defaults otherwise), so the combination rules below never see a wrong type. */
  parse_planet(j, job, errs);
  parse_encounter(j, job, errs);
  parse_body(j, job, errs);
  parse_material(j, job);
  parse_numerics(j, job, errs);
  parse_run(j, job, errs);
  if (!wrk_errlist_has(errs, "encounter.q")) check_clearance(j, job, errs);
  if (identity) {
    job->given = cJSON_Duplicate(j, 1);
    cJSON_DeleteItemFromObjectCaseSensitive(job->given, "type");
  }
  return errs->count > before ? -1 : 0;
}

int wrk_job_from_json(const cJSON *j, wrk_job *job, wrk_errlist *errs)
{
  return from_json(j, job, errs, 1);
}

int wrk_job_check(const cJSON *j, wrk_job *job, wrk_errlist *errs)
{
  return from_json(j, job, errs, 0);
}

int wrk_job_parse(const char *text, size_t len, wrk_job *job, wrk_errlist *errs)
{
  cJSON *j = wrk_json_parse_strict(text, len, errs);
  if (!j) {
    memset(job, 0, sizeof *job);
    return -1;
  }
  int rc = wrk_job_from_json(j, job, errs);
  cJSON_Delete(j);
  return rc;
}

void wrk_job_free(wrk_job *job)
{
  free(job->out_dir);
  free(job->canonical);
  cJSON_Delete(job->given);
  memset(job, 0, sizeof *job);
}

cJSON *wrk_job_resolved_json(const wrk_job *job)
{
  const double rp = job->enc.planet.radius;
  cJSON *r = cJSON_CreateObject();
  cJSON_AddStringToObject(r, "id", job->id);
  cJSON *pl = cJSON_AddObjectToObject(r, "planet");
  cJSON_AddStringToObject(pl, "name", job->planet_name);
  cJSON_AddNumberToObject(pl, "mass", job->enc.planet.mass);
  cJSON_AddNumberToObject(pl, "radius", rp / 1e3);
  cJSON *en = cJSON_AddObjectToObject(r, "encounter");
  cJSON_AddNumberToObject(en, "q", job->enc.q / rp);
  if (job->enc.use_e)
    cJSON_AddNumberToObject(en, "e", job->enc.e);
  else
    cJSON_AddNumberToObject(en, "v_inf", job->enc.v_inf / 1e3);
  cJSON_AddNumberToObject(en, "d_limit", job->enc.d_limit / rp);
  cJSON_AddNumberToObject(en, "start_factor", job->enc.start_factor);
  cJSON_AddNumberToObject(en, "start_distance", job->enc.start_distance / rp);
  cJSON *b = cJSON_AddObjectToObject(r, "body");
  cJSON_AddStringToObject(b, "packing", job->body.packing == WRK_PACK_HCP ? "hcp" : "rcp");
  if (job->body.n) cJSON_AddNumberToObject(b, "N", (double)job->body.n);
  cJSON_AddNumberToObject(b, "particle_radius", job->body.particle_radius);
  cJSON_AddNumberToObject(b, "radius", job->body.radius);
  if (job->body.bulk_density > 0)
    cJSON_AddNumberToObject(b, "bulk_density", job->body.bulk_density / 1e3);
  else
    cJSON_AddNumberToObject(b, "particle_density", job->body.particle_density / 1e3);
  cJSON_AddNumberToObject(b, "period", job->body.period / 3600.0);
  const cJSON *ax = member(member(job->given, "body"), "spin_axis");
  if (cJSON_IsArray(ax))
    cJSON_AddItemToObject(b, "spin_axis", cJSON_CreateDoubleArray(job->body.spin_axis, 3));
  else
    cJSON_AddStringToObject(b, "spin_axis", "prograde");
  cJSON_AddNumberToObject(b, "seed", (double)job->body.seed);
  cJSON_AddNumberToObject(b, "perturb_m", job->body.perturb_m);
  cJSON_AddStringToObject(b, "perturb_at", job->body.perturb_tide ? "tide" : "start");
  cJSON_AddStringToObject(b, "carve", job->body.carve_centre ? "centre" : "inside");
  cJSON_AddStringToObject(b, "spin_about", job->body.spin_principal ? "principal" : "axis");
  cJSON *m = cJSON_AddObjectToObject(r, "material");
  if (job->preset[0]) cJSON_AddStringToObject(m, "preset", job->preset);
  cJSON_AddNumberToObject(m, "k_n", job->mat.k_n);
  cJSON_AddNumberToObject(m, "k_s", job->mat.k_s);
  cJSON_AddNumberToObject(m, "eps_n", job->mat.eps_n);
  cJSON_AddNumberToObject(m, "eps_s", job->mat.eps_s);
  cJSON_AddNumberToObject(m, "mu_s", job->mat.mu_s);
  cJSON_AddNumberToObject(m, "mu_r", job->mat.mu_r);
  cJSON_AddNumberToObject(m, "mu_t", job->mat.mu_t);
  cJSON_AddNumberToObject(m, "beta", job->mat.beta);
  cJSON *n = cJSON_AddObjectToObject(r, "numerics");
  if (job->num.h > 0)
    cJSON_AddNumberToObject(n, "h", job->num.h);
  else
    cJSON_AddNumberToObject(n, "steps_per_contact", job->num.steps_per_contact);
  cJSON_AddNumberToObject(n, "theta", job->num.theta);
  cJSON_AddStringToObject(n, "gravity", job->num.gravity == ENG_GRAVITY_DIRECT ? "direct" : "tree");
  cJSON_AddNumberToObject(n, "gravity_every", job->num.gravity_every);
  if (job->num.skin > 0) cJSON_AddNumberToObject(n, "skin", job->num.skin);
  cJSON_AddNumberToObject(n, "threads", job->num.threads);
  cJSON_AddStringToObject(n, "accuracy", wrk_accuracy_name(job->num.accuracy));
  cJSON_AddNumberToObject(n, "approach_f", job->num.approach_f);
  cJSON_AddNumberToObject(n, "approach_dlimit", job->num.approach_dlimit);
  cJSON_AddNumberToObject(n, "departure_f", job->num.departure_f);
  cJSON *ru = cJSON_AddObjectToObject(r, "run");
  cJSON_AddNumberToObject(ru, "end_after_periapse", job->run.end_after_periapse / 3600.0);
  cJSON_AddNumberToObject(ru, "snapshot_every", job->run.snapshot_every);
  cJSON_AddNumberToObject(ru, "series_every", job->run.series_every);
  cJSON_AddNumberToObject(ru, "checkpoint_every", job->run.checkpoint_every);
  cJSON_AddNumberToObject(ru, "max_wall", job->run.max_wall);
  cJSON_AddStringToObject(ru, "end", job->run.settled_end ? "settled" : "fixed");
  cJSON_AddNumberToObject(ru, "settle_tol", job->run.settle_tol);
  cJSON_AddNumberToObject(ru, "settle_window", job->run.settle_window);
  cJSON_AddNumberToObject(ru, "settle_min_after_periapse", job->run.settle_min / 3600.0);
  cJSON *o = cJSON_AddObjectToObject(r, "output");
  cJSON_AddStringToObject(o, "dir", job->out_dir ? job->out_dir : "runs");
  return r;
}
