/* Job parsing and validation at the library level:
 * - every kind of wrong field (missing, wrong type, out of range, unknown, bad enum,
 *   bad combination) is reported with its JSON path and reason;
 * - several wrong fields give several errors in ONE message;
 * - the defaults are the paper's reference values (docs/design.md section 8) and agree with the
 *   "default" of every field in schemas/job.schema.json;
 * - units are converted once (planet radii, km/s, hours, g/cm^3 -> SI);
 * - the job id is the content hash of the canonical JSON: independent of key order,
 *   different for a different value;
 * - body.carve reaches the HCP builder: N for a 1 km body at r = 40 and 60 m under each rule
 *   is the lattice count that tests/piles/test_piles_hcp.c checks against an independent
 *   enumeration (10,269 and 11,517; 2,859 and 3,383), the default is "inside" for HCP and
 *   "centre" for RCP (which has no other rule), and the pile key follows the rule. */
#define _GNU_SOURCE
#include <fenv.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "job.h"
#include "pile.h"
#include "../common/check.h"

#define MIN_ENC "\"encounter\":{\"q\":1.6,\"v_inf\":6}"

/* Parses text; returns the message (malloc'd) and the error count in *n. */
static char *errors_of(const char *text, int *n, wrk_job *job_out)
{
  wrk_job job;
  wrk_errlist e;
  wrk_errlist_init(&e);
  wrk_job_parse(text, strlen(text), &job, &e);
  *n = e.count;
  char *m = wrk_errlist_message(&e);
  wrk_errlist_free(&e);
  if (job_out)
    *job_out = job;
  else
    wrk_job_free(&job);
  return m;
}

/* One wrong field: exactly one error, whose text contains want. */
static void expect_one(const char *text, const char *want)
{
  int n;
  char *m = errors_of(text, &n, NULL);
  CHECK(n == 1 && strstr(m, want) != NULL, "%s -> [%s] (%d errors: %s)", text, want, n, m);
  free(m);
}

/* Walks the schema: every property with a literal default must equal the resolved job
 * at that path. */
static void check_defaults(const cJSON *schema, const cJSON *resolved, const char *path,
                           int *checked)
{
  const cJSON *props = cJSON_GetObjectItem(schema, "properties"), *p;
  cJSON_ArrayForEach(p, props)
  {
    char cp[256];
    snprintf(cp, sizeof cp, "%s%s%s", path, path[0] ? "." : "", p->string);
    const cJSON *def = cJSON_GetObjectItem(p, "default");
    const cJSON *got = cJSON_GetObjectItem(resolved, p->string);
    if (def) {
      int same = got && (cJSON_IsNumber(def)
                             ? cJSON_IsNumber(got) && fabs(got->valuedouble - def->valuedouble) <=
                                                          1e-12 * fabs(def->valuedouble)
                             : cJSON_Compare(def, got, 1));
      char *g = got ? cJSON_PrintUnformatted(got) : strdup("(absent)");
      char *d = cJSON_PrintUnformatted(def);
      CHECK(same, "schema default of %s = %s, resolved %s", cp, d, g);
      free(g);
      free(d);
      (*checked)++;
    }
    if (cJSON_GetObjectItem(p, "properties")) check_defaults(p, got, cp, checked);
  }
}

/* The files in examples/ must be valid jobs. */
static void check_example(const char *root, const char *name)
{
  char path[4096];
  snprintf(path, sizeof path, "%s/examples/%s", root, name);
  FILE *f = fopen(path, "rb");
  char buf[16384] = "";
  size_t n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
  if (f) fclose(f);
  buf[n] = '\0';
  int ne;
  char *m = errors_of(buf, &ne, NULL);
  CHECK(n > 0 && ne == 0, "%s is a valid job (%s)", name, m);
  free(m);
}

int main(int argc, char **argv)
{
  feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
  if (argc > 1) {
    check_example(argv[1], "job-tiny.json");
    check_example(argv[1], "job-paper-shedding.json");
    check_example(argv[1], "job-paper-shedding-fast.json");
  }
  CHECK(wrk_job_schema() != NULL, "the embedded job schema parses");

  /* each kind of wrong field */
  expect_one("{" MIN_ENC ",\"body\":{\"N\":0}}", "body.N: must be >= 2, got 0");
  expect_one("{\"encounter\":{\"v_inf\":6}}", "encounter.q: required field missing");
  expect_one("{}", "encounter: required field missing");
  expect_one("{" MIN_ENC ",\"body\":{\"radius\":\"big\"}}",
             "body.radius: must be a number, got string \"big\"");
  expect_one("{" MIN_ENC ",\"body\":{\"N\":2.5}}", "body.N: must be an integer, got 2.5");
  expect_one("{" MIN_ENC ",\"material\":{\"eps_n\":1.5}}", "material.eps_n: must be <= 1, got 1.5");
  expect_one("{" MIN_ENC ",\"body\":{\"particle_radius\":-40}}",
             "body.particle_radius: must be >= 0.001, got -40");
  expect_one("{" MIN_ENC ",\"body\":{\"colour\":\"grey\"}}", "body.colour: unknown field");
  expect_one("{" MIN_ENC ",\"foo\":1}", "foo: unknown field");
  expect_one("{" MIN_ENC ",\"body\":{\"packing\":\"fcc\"}}",
             "body.packing: must be one of \"rcp\", \"hcp\", got string \"fcc\"");
  expect_one("{" MIN_ENC ",\"body\":{\"spin_axis\":[1,\"a\",0]}}",
             "body.spin_axis[1]: must be a number, got string \"a\"");
  expect_one("{" MIN_ENC ",\"body\":{\"spin_axis\":[1,0]}}",
             "body.spin_axis: must have 3 items, got 2");
  expect_one("{" MIN_ENC ",\"body\":{\"spin_axis\":\"up\"}}",
             "body.spin_axis: must be \"prograde\" or an array of 3 numbers, got string \"up\"");
  expect_one("{" MIN_ENC ",\"body\":{\"spin_axis\":[0,0,0]}}",
             "body.spin_axis: must be a nonzero finite vector");
  expect_one("{" MIN_ENC ",\"numerics\":{\"gravity_every\":0}}",
             "numerics.gravity_every: must be >= 1, got 0");
  expect_one("{" MIN_ENC ",\"numerics\":{\"threads\":0}}", "numerics.threads: must be >= 1, got 0");
  expect_one("{" MIN_ENC ",\"numerics\":{\"threads\":1.5}}",
             "numerics.threads: must be an integer, got 1.5");
  expect_one("{" MIN_ENC ",\"run\":[]}", "run: must be an object, got an array of 0 items");
  expect_one("{\"encounter\":{\"q\":1.6,\"v_inf\":6,\"e\":0.9}}",
             "encounter.e: give v_inf or e, not both");
  expect_one("{" MIN_ENC ",\"body\":{\"N\":100,\"particle_radius\":40}}",
             "body.N: give N or particle_radius, not both");
  expect_one("{\"encounter\":{\"q\":1.6,\"start_distance\":1.2}}",
             "encounter.start_distance: the start distance 1.2 planet radii must exceed q = 1.6");
  expect_one("{\"planet\":{\"name\":\"custom\",\"mass\":1e20}," MIN_ENC "}",
             "planet.radius: required when planet.name is \"custom\"");
  expect_one("{\"id\":\"../x\"," MIN_ENC "}", "id: must use letters, digits");
  expect_one("{" MIN_ENC ",\"body\":{\"particle_radius\":900}}",
             "body.particle_radius: must be small enough");
  expect_one("{\"type\":\"jab\"," MIN_ENC "}", "type: must be one of \"job\", got string \"jab\"");
  {
    int n;
    char *m = errors_of("{\"encounter\":{\"q\":1.6,", &n, NULL);
    CHECK(n == 1 && strstr(m, "not valid JSON"), "truncated JSON -> %s", m);
    free(m);
  }

  /* several wrong fields, one message naming each */
  {
    int n;
    char *m = errors_of("{\"encounter\":{\"q\":-1},\"body\":{\"N\":0,\"seed\":\"x\"},\"material\":{"
                        "\"mu_s\":-0.1,\"zz\":1},\"numerics\":{\"gravity\":\"fmm\"}}",
                        &n, NULL);
    const char *want[] = {"encounter.q: must be > 1, got -1",
                          "body.N: must be >= 2, got 0",
                          "body.seed: must be an integer, got string \"x\"",
                          "material.mu_s: must be >= 0, got -0.1",
                          "material.zz: unknown field",
                          "numerics.gravity: must be one of"};
    int all = 1;
    for (size_t k = 0; k < sizeof want / sizeof want[0]; k++) all &= strstr(m, want[k]) != NULL;
    CHECK(n == 6 && all, "six wrong fields, six errors in one message: %s", m);
    free(m);
  }

  /* a valid minimal job: reference values and units */
  wrk_job job;
  int n;
  char *m = errors_of("{" MIN_ENC "}", &n, &job);
  CHECK(n == 0, "minimal job is valid (%s)", m);
  free(m);
  const double RE = 6.378e6; /* ENG_EARTH_RADIUS, m */
  CHECK(fabs(job.enc.q - 1.6 * RE) < 1e-6, "q = 1.6 R_E in m: %.17g", job.enc.q);
  CHECK(job.enc.v_inf == 6000.0, "v_inf = 6 km/s = 6000 m/s: %g", job.enc.v_inf);
  CHECK(fabs(job.enc.start_distance - 25 * RE) < 1e-6, "start at 10 d_limit = 25 R_E: %g",
        job.enc.start_distance);
  CHECK(job.body.period == 4.3 * 3600, "P0 = 4.3 h = 15480 s: %g", job.body.period);
  CHECK(job.body.packing == WRK_PACK_RCP && job.body.particle_radius == 40 &&
            job.body.radius == 1000 && job.body.particle_density == 3850,
        "RCP, r = 40 m, R = 1 km, 3.85 g/cm^3");
  CHECK(job.body.spin_axis[0] == 0 && job.body.spin_axis[1] == 0 && job.body.spin_axis[2] == 1,
        "prograde = +z");
  CHECK(job.mat.k_n == 3.9e9 && fabs(job.mat.k_s - 2.0 / 7.0 * 3.9e9) < 1e-3 &&
            job.mat.eps_n == 0.55 && job.mat.eps_s == 0.55 && job.mat.mu_s == 0.2 &&
            job.mat.mu_r == 1.05 && job.mat.mu_t == 1.3 && job.mat.beta == 0.3,
        "paper material (docs/design.md section 8)");
  /* the defaults the accuracy benchmark chose (docs/performance.md) */
  CHECK(job.num.steps_per_contact == 30 && job.num.theta == 0.7 && job.num.gravity_every == 20 &&
            job.num.gravity == ENG_GRAVITY_TREE && job.num.approach_f == 0.01 &&
            job.num.departure_f == 0.01 && job.num.accuracy == WRK_ACC_DEFAULT,
        "numerics defaults: t_c/30, theta 0.7, K = 20, tree, approach and departure skips at f = "
        "0.01");
  CHECK(job.run.end_after_periapse == 48 * 3600.0 && job.run.checkpoint_every == 60 &&
            job.run.settled_end,
        "run defaults: settled end, capped 48 h after periapse, checkpoint every 60 s");
  CHECK(strcmp(job.out_dir, "runs") == 0, "output.dir = runs");
  CHECK(strlen(job.id) == 32 && !job.id_given, "id = 32 hex digits of the content hash: %s",
        job.id);

  char id1[129];
  snprintf(id1, sizeof id1, "%s", job.id);
  wrk_job_free(&job);

  /* the schema's defaults are the ones applied: a job giving only the required q */
  m = errors_of("{\"encounter\":{\"q\":1.6}}", &n, &job);
  int checked = 0;
  cJSON *res = wrk_job_resolved_json(&job);
  check_defaults(wrk_job_schema(), res, "", &checked);
  CHECK(n == 0 && checked >= 25, "%d schema defaults compared", checked);
  cJSON_Delete(res);
  wrk_job_free(&job);
  free(m);

  /* ids: key order does not matter, values do; a given id is kept */
  m = errors_of("{\"encounter\":{\"v_inf\":6,\"q\":1.6},\"type\":\"job\"}", &n, &job);
  CHECK(n == 0 && strcmp(job.id, id1) == 0, "same content, other key order and a type: same id");
  wrk_job_free(&job);
  free(m);
  /* the thread count changes no bit (tests/contact/test_contact_threads.c): not the id */
  m = errors_of("{\"encounter\":{\"v_inf\":6,\"q\":1.6},\"numerics\":{\"threads\":2}}", &n, &job);
  CHECK(n == 0 && strcmp(job.id, id1) == 0 && job.num.threads == 2,
        "numerics.threads 2: read, and the same id as without it");
  wrk_job_free(&job);
  free(m);
  m = errors_of("{\"encounter\":{\"v_inf\":6.5,\"q\":1.6}}", &n, &job);
  CHECK(n == 0 && strcmp(job.id, id1) != 0, "another v_inf: another id");
  wrk_job_free(&job);
  free(m);
  m = errors_of("{\"id\":\"abc-1\"," MIN_ENC "}", &n, &job);
  CHECK(n == 0 && strcmp(job.id, "abc-1") == 0 && job.id_given, "a given id is used");
  wrk_job_free(&job);
  free(m);

  /* presets and packing-dependent defaults */
  m = errors_of("{" MIN_ENC ",\"material\":{\"preset\":\"phi27\"},\"body\":{\"packing\":\"hcp\"},"
                            "\"planet\":{\"name\":\"jupiter\"}}",
                &n, &job);
  CHECK(n == 0 && job.mat.mu_s == 0.6 && job.mat.beta == 0.5, "phi27: (mu_S, beta) = (0.6, 0.5)");
  CHECK(job.body.particle_density == 3340, "hcp: 3.34 g/cm^3");
  CHECK(job.enc.planet.mass == 1.898e27 && job.enc.planet.radius == 7.1492e7, "jupiter preset");
  wrk_job_free(&job);
  free(m);
  m = errors_of("{" MIN_ENC ",\"material\":{\"preset\":\"phi32\",\"mu_s\":0.7}}", &n, &job);
  CHECK(n == 0 && job.mat.mu_s == 0.7 && job.mat.beta == 0.8,
        "an explicit field overrides the preset");
  wrk_job_free(&job);
  free(m);
  /* accuracy presets: converged (reference: its former name) and the paper's own scheme
   * (Zhang & Michel 2020: h = 0.03 s at r = 40 m, t_c/39; gravity every step; 10 d_limit;
   * the settled end) */
  static const char *const conv_names[] = {"converged", "reference"};
  for (int i = 0; i < 2; i++) {
    char t[200];
    snprintf(t, sizeof t, "{" MIN_ENC ",\"numerics\":{\"accuracy\":\"%s\"}}", conv_names[i]);
    m = errors_of(t, &n, &job);
    CHECK(n == 0 && job.num.accuracy == WRK_ACC_CONVERGED && job.num.steps_per_contact == 50 &&
              job.num.theta == 0.3 && job.num.gravity_every == 1 && job.num.approach_f == 0 &&
              job.num.departure_f == 0 && !job.run.settled_end,
          "accuracy %s: t_c/50, theta 0.3, K 1, no skips, fixed end", conv_names[i]);
    wrk_job_free(&job);
    free(m);
  }
  m = errors_of("{" MIN_ENC ",\"numerics\":{\"accuracy\":\"paper\"}}", &n, &job);
  CHECK(n == 0 && job.num.accuracy == WRK_ACC_PAPER && job.num.steps_per_contact == 39 &&
            job.num.theta == 0.3 && job.num.gravity_every == 1 && job.num.approach_f == 0 &&
            job.num.approach_dlimit == 0 && job.num.departure_f == 0 && job.run.settled_end &&
            job.run.end_after_periapse == 48 * 3600.0 && job.enc.start_factor == 10,
        "accuracy paper: t_c/39, K 1, no skips, from 10 d_limit, settled end capped at 48 h");
  cJSON *rs = wrk_job_resolved_json(&job);
  CHECK(!strcmp(cJSON_GetObjectItem(cJSON_GetObjectItem(rs, "numerics"), "accuracy")->valuestring,
                "paper"),
        "resolved: accuracy paper");
  cJSON_Delete(rs);
  wrk_job_free(&job);
  free(m);
  {
    /* h = t_c/39 is the paper's 0.03 s at its r = 40 m: t_c of two 40 m grains of 3.85 g/cm^3
     * (m = 1.032e9 kg, reduced m/2) with k_n = 3.9e9 N/m and eps_n = 0.55 */
    eng_material mat;
    eng_material_default(&mat);
    eng_particles p = check_particles(2);
    for (int i = 0; i < 2; i++) {
      p.s[i] = 40;
      p.m[i] = 3850 * 4.0 / 3.0 * M_PI * 40 * 40 * 40;
    }
    double h = eng_contact_time(&mat, &p) / WRK_PAPER_STEPS_PER_CONTACT;
    CHECK(fabs(h - 0.03) < 0.001, "paper: t_c/39 = %.4f s at r = 40 m (the paper's 0.03 s)", h);
    check_particles_free(&p);
  }
  expect_one("{" MIN_ENC ",\"numerics\":{\"accuracy\":\"paper\",\"theta\":0.5}}",
             "numerics.theta: must be 0.3 with accuracy \"paper\"");
  expect_one("{" MIN_ENC ",\"numerics\":{\"accuracy\":\"paper\"},\"run\":{\"end\":\"fixed\"}}",
             "run.end: must be \"settled\" with accuracy \"paper\"");
  expect_one("{" MIN_ENC ",\"numerics\":{\"accuracy\":\"converged\"},\"run\":{\"end\":\"settled\"}}",
             "run.end: must be \"fixed\" with accuracy \"converged\"");
  expect_one("{" MIN_ENC ",\"numerics\":{\"accuracy\":\"paper\",\"steps_per_contact\":50}}",
             "numerics.steps_per_contact: must be 39 with accuracy \"paper\"");
  /* body.perturb_at */
  m = errors_of("{" MIN_ENC ",\"body\":{\"perturb_m\":1e-12,\"perturb_at\":\"tide\"}}", &n, &job);
  CHECK(n == 0 && job.body.perturb_tide && job.body.perturb_m == 1e-12, "perturb_at tide");
  wrk_job_free(&job);
  free(m);
  expect_one("{" MIN_ENC ",\"body\":{\"perturb_at\":\"periapse\"}}", "body.perturb_at");
  /* body.carve: the HCP lattice's N by rule, and the defaults */
  {
    static const struct {
      double r;
      const char *carve; /* NULL: not given */
      size_t n;
    } cases[] = {{40, NULL, 10269}, {40, "inside", 10269}, {40, "centre", 11517},
                 {60, NULL, 2859},  {60, "inside", 2859},  {60, "centre", 3383}};
    char key_default[4][1024];
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
      char text[512], carve[64] = "", err[256];
      if (cases[c].carve) snprintf(carve, sizeof carve, ",\"carve\":\"%s\"", cases[c].carve);
      snprintf(text, sizeof text,
               "{" MIN_ENC ",\"body\":{\"packing\":\"hcp\",\"radius\":1000,\"particle_radius\":%g%s}}",
               cases[c].r, carve);
      m = errors_of(text, &n, &job);
      eng_pile_params pp;
      wrk_pile_engine_params(&job, &pp);
      eng_particles p = {0};
      size_t got = n == 0 && eng_pack_hcp(&pp, &p, err, sizeof err) == ENG_OK ? p.n : 0;
      CHECK(got == cases[c].n, "HCP r = %g m, carve %s: N = %zu (want %zu)", cases[c].r,
            cases[c].carve ? cases[c].carve : "not given", got, cases[c].n);
      char key[1024];
      eng_pile_key(&pp, key, sizeof key);
      if (c % 3 == 0) snprintf(key_default[c / 3], sizeof key_default[0], "%s", key);
      if (c % 3 == 1)
        CHECK(!strcmp(key, key_default[c / 3]), "r = %g m: carve \"inside\" is the default's pile",
              cases[c].r);
      if (c % 3 == 2)
        CHECK(strcmp(key, key_default[c / 3]) != 0, "r = %g m: carve \"centre\" is another pile",
              cases[c].r);
      eng_particles_free(&p);
      wrk_job_free(&job);
      free(m);
    }
    static const char *const res_want[2][2] = {{"rcp", "centre"}, {"hcp", "inside"}};
    for (int k = 0; k < 2; k++) {
      char text[256];
      snprintf(text, sizeof text, "{" MIN_ENC ",\"body\":{\"packing\":\"%s\"}}", res_want[k][0]);
      m = errors_of(text, &n, &job);
      cJSON *rj = wrk_job_resolved_json(&job);
      const cJSON *cv = cJSON_GetObjectItem(cJSON_GetObjectItem(rj, "body"), "carve");
      CHECK(n == 0 && cJSON_IsString(cv) && !strcmp(cv->valuestring, res_want[k][1]),
            "%s: resolved body.carve = %s", res_want[k][0], res_want[k][1]);
      cJSON_Delete(rj);
      wrk_job_free(&job);
      free(m);
    }
    /* body.spin_about: default "axis" (resolved), "principal" reaches the pile (its key) */
    {
      m = errors_of("{" MIN_ENC "}", &n, &job);
      cJSON *rj = wrk_job_resolved_json(&job);
      const cJSON *sa = cJSON_GetObjectItem(cJSON_GetObjectItem(rj, "body"), "spin_about");
      eng_pile_params pp;
      wrk_pile_engine_params(&job, &pp);
      CHECK(n == 0 && cJSON_IsString(sa) && !strcmp(sa->valuestring, "axis") && !pp.spin_principal,
            "spin_about: default \"axis\", the pile not turned");
      cJSON_Delete(rj);
      wrk_job_free(&job);
      free(m);
      m = errors_of("{" MIN_ENC ",\"body\":{\"spin_about\":\"principal\"}}", &n, &job);
      wrk_pile_engine_params(&job, &pp);
      char key[2048];
      eng_pile_key(&pp, key, sizeof key);
      CHECK(n == 0 && pp.spin_principal == 1 && strstr(key, " spin_principal=1"),
            "spin_about \"principal\": the pile is turned (its key says so)");
      wrk_job_free(&job);
      free(m);
      expect_one("{" MIN_ENC ",\"body\":{\"spin_about\":\"major\"}}",
                 "body.spin_about: must be one of \"axis\", \"principal\"");
    }
    expect_one("{" MIN_ENC ",\"body\":{\"carve\":\"inside\"}}",
               "body.carve: \"inside\" is for body.packing \"hcp\" only");
    expect_one("{" MIN_ENC ",\"body\":{\"packing\":\"hcp\",\"carve\":\"middle\"}}",
               "body.carve: must be one of \"inside\", \"centre\"");
  }
  m = errors_of("{" MIN_ENC ",\"body\":{\"N\":1000,\"radius\":500}}", &n, &job);
  /* N = phi (R/r)^3 with phi = 0.641: r = R (phi/N)^(1/3) = 500 * 0.0862... */
  CHECK(n == 0 && fabs(job.body.particle_radius - 500 * cbrt(0.641 / 1000)) < 1e-9,
        "N -> particle radius by the RCP packing fraction: %g", job.body.particle_radius);
  wrk_job_free(&job);
  free(m);
  return check_done();
}
