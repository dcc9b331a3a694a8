/* Neighbour search against O(N^2) brute force, as SWIFT tests its
 * kernels: random configurations with polydisperse radii (0.5 to 1.5), dense (many
 * overlaps, packing fraction ~0.5) and dilute (~0.05), some particles fixed.
 * 1) The Verlet list (sim internals) must equal exactly the set of pairs with
 *    d^2 < (s_i + s_j + skin)^2, not both fixed, each once with i < j, sorted by (i, j).
 * 2) The exported contacts (public API) must equal exactly the pairs with
 *    d^2 < (s_i + s_j)^2 at the last force evaluation, also after a dilute gas has moved
 *    for 2000 steps with rebuilds and re-sorts. The brute force uses the engine's own
 *    predicates, so the sets must agree exactly, not approximately. */
#include "tc.h"
#include "sim_internal.h"

/* no_overlap: redraw a particle until it overlaps none placed before (dilute case, so
 * that it can move without tripping the 50 % overlap guard) */
static void fill(eng_particles *p, size_t n, double box, double fixed_frac, int no_overlap)
{
  tc_alloc(p, n);
  for (size_t i = 0; i < n; i++) {
    int bad;
    do {
      p->x[i] = box * tc_uniform();
      p->y[i] = box * tc_uniform();
      p->z[i] = box * tc_uniform();
      p->s[i] = 0.5 + tc_uniform();
      bad = 0;
      for (size_t j = 0; j < i && no_overlap; j++) {
        double rx = p->x[j] - p->x[i], ry = p->y[j] - p->y[i], rz = p->z[j] - p->z[i];
        double ss = p->s[i] + p->s[j];
        bad |= rx * rx + ry * ry + rz * rz < ss * ss;
      }
    } while (bad);
    p->m[i] = p->s[i] * p->s[i] * p->s[i];
    p->fixed[i] = tc_uniform() < fixed_frac;
    p->vx[i] = tc_uniform() - 0.5;
    p->vy[i] = tc_uniform() - 0.5;
    p->vz[i] = tc_uniform() - 0.5;
    p->id[i] = 1000 + 7 * i; /* not the indices */
  }
}

static int cmp_pair(const void *a, const void *b)
{
  const uint64_t *x = a, *y = b;
  if (x[0] != y[0]) return x[0] < y[0] ? -1 : 1;
  return (x[1] > y[1]) - (x[1] < y[1]);
}

static int check_list(const eng_sim *sim)
{
  const eng_particles *p = eng_sim_particles(sim);
  const eng_pairs *pr = &sim->pairs;
  double skin = sim->skin;
  size_t nb = 0, k = 0;
  int ok = 1;
  for (size_t i = 0; i < p->n; i++)
    for (size_t j = i + 1; j < p->n; j++) {
      if (p->fixed[i] && p->fixed[j]) continue;
      double rx = p->x[j] - p->x[i], ry = p->y[j] - p->y[i], rz = p->z[j] - p->z[i];
      double cut = p->s[i] + skin + p->s[j];
      if (rx * rx + ry * ry + rz * rz < cut * cut) {
        nb++;
        if (k >= pr->n || pr->i[k] != i || pr->j[k] != j) ok = 0;
        k++;
      }
    }
  return ok && nb == pr->n && nb > 0;
}

static int check_contacts(const eng_sim *sim, size_t *count)
{
  const eng_particles *p = eng_sim_particles(sim);
  size_t cap = 1024, nb = 0;
  uint64_t *bf = malloc(2 * cap * sizeof *bf);
  for (size_t i = 0; i < p->n; i++)
    for (size_t j = i + 1; j < p->n; j++) {
      if (p->fixed[i] && p->fixed[j]) continue;
      double rx = p->x[j] - p->x[i], ry = p->y[j] - p->y[i], rz = p->z[j] - p->z[i];
      double ss = p->s[i] + p->s[j];
      if (rx * rx + ry * ry + rz * rz < ss * ss) {
        if (nb == cap) bf = realloc(bf, 2 * (cap *= 2) * sizeof *bf);
        uint64_t a = p->id[i], b = p->id[j];
        bf[2 * nb] = a < b ? a : b;
        bf[2 * nb + 1] = a < b ? b : a;
        nb++;
      }
    }
  const eng_contact_rec *r;
  size_t nr = eng_sim_contacts(sim, &r);
  uint64_t *en = malloc(2 * (nr + 1) * sizeof *en);
  for (size_t k = 0; k < nr; k++) {
    en[2 * k] = r[k].id_a;
    en[2 * k + 1] = r[k].id_b;
  }
  qsort(bf, nb, 2 * sizeof *bf, cmp_pair);
  qsort(en, nr, 2 * sizeof *en, cmp_pair);
  int ok = nb == nr && memcmp(bf, en, 2 * nb * sizeof *bf) == 0;
  *count = nb;
  free(bf);
  free(en);
  return ok;
}

static void one(const char *name, size_t n, double box, int steps)
{
  eng_particles p;
  fill(&p, n, box, 0.1, steps > 0);
  eng_config cfg;
  eng_config_default(&cfg);
  cfg.mat.k_n = 1e4;
  cfg.mat.k_s = 2e3;
  cfg.skin = 0.15;
  cfg.sort_every = 37;
  cfg.h = eng_sim_default_h(&cfg.mat, &p);
  eng_sim *sim = tc_new(&cfg, &p);
  size_t nc = 0;
  int ok = check_list(sim);
  check(ok, "%s: Verlet list = brute force (%zu pairs)", name, sim->pairs.n);
  ok = check_contacts(sim, &nc);
  check(ok && (steps || nc > 1000), "%s: contacts = brute force (%zu)", name, nc);
  if (steps) {
    tc_run(sim, steps);
    check(eng_sim_rebuilds(sim) > 3, "%s: moved with rebuilds (%ld)", name, eng_sim_rebuilds(sim));
    ok = check_contacts(sim, &nc);
    check(ok && nc > 0, "%s: contacts = brute force after %d steps (%zu)", name, steps, nc);
  }
  eng_sim_free(sim);
  eng_particles_free(&p);
}

int main(void)
{
  check_traps();
  one("dense", 1500, 14, 0);
  one("dilute", 1500, 36, 2000);
  return check_done();
}
