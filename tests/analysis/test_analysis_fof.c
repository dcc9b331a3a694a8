/* Friends-of-friends clumps (docs/design.md section 7: i, j linked when
 * |r_i - r_j| <= L (s_i + s_j), L = 1.1).
 *
 * Two touching-sphere clumps whose nearest spheres (radius r) are a surface gap g apart
 * have those spheres' centres 2r + g apart, linked exactly when g <= 0.2 r. A gap of
 * exactly 0.2 r sits exactly on that threshold (2.2 r = 1.1 * 2r), where rounding
 * decides, so we test g = 0.21 r (two clumps, 5 % beyond the threshold) and g = 0.19 r
 * and 0.05 r (one clump).
 *
 * The cell-grid FoF must equal the O(N^2) reference pair by pair on random sets (any
 * difference is a missed or spurious link: the numbering is the same function of the
 * partition), including sets spread over 1e7 m with negative coordinates (the grid is
 * hashed, not a box), mixed radii, and after shuffling the particle order (clumps are
 * numbered by mass then smallest id, members listed by id: order-independent). */
#include "../common/check.h"

/* A 5 x 5 x 5 cube of touching spheres of radius r with its low-x face at x0. */
static size_t cube(eng_particles *p, size_t n, double x0, double r)
{
  for (int i = 0; i < 5; i++) {
    for (int j = 0; j < 5; j++) {
      for (int k = 0; k < 5; k++) {
        p->x[n] = x0 + r + 2 * r * i;
        p->y[n] = 2 * r * j;
        p->z[n] = 2 * r * k;
        p->s[n] = r;
        p->m[n] = 1.0;
        n++;
      }
    }
  }
  return n;
}

static size_t two_cubes(double gap_over_r)
{
  double r = 40;
  eng_particles p = check_particles(250);
  size_t n = cube(&p, 0, 0.0, r);
  cube(&p, n, 10 * r + gap_over_r * r, r);
  eng_clumps c;
  char err[256];
  if (eng_clumps_find(&p, ENG_FOF_LINK, &c, err, sizeof err) != ENG_OK) {
    printf("# %s\n", err);
    return 0;
  }
  size_t k = c.nclumps;
  eng_clumps_free(&c);
  check_particles_free(&p);
  return k;
}

static int same(const eng_clumps *a, const eng_clumps *b)
{
  if (a->n != b->n || a->nclumps != b->nclumps) return 0;
  for (size_t i = 0; i < a->n; i++) {
    if (a->label[i] != b->label[i] || a->member[i] != b->member[i]) return 0;
  }
  for (size_t k = 0; k <= a->nclumps; k++) {
    if (a->start[k] != b->start[k]) return 0;
  }
  return 1;
}

static void random_set(size_t n, double box, double spread, uint64_t seed, const char *name)
{
  eng_particles p = check_particles(n);
  const uint64_t base = seed;
  for (size_t i = 0; i < n; i++) {
    /* clusters of ~20 particles scattered over `spread`, particles within `box` of their
     * cluster's centre: many links, many clumps */
    uint64_t cs = base * 1000003u + i / 20;
    double cx = (check_uniform(&cs) - 0.5) * spread, cy = (check_uniform(&cs) - 0.5) * spread,
           cz = (check_uniform(&cs) - 0.5) * spread;
    p.x[i] = cx + (check_uniform(&seed) - 0.5) * box;
    p.y[i] = cy + (check_uniform(&seed) - 0.5) * box;
    p.z[i] = cz + (check_uniform(&seed) - 0.5) * box;
    p.s[i] = 10 + 30 * check_uniform(&seed);
    p.m[i] = (double)(1 + check_rand(&seed) % 3); /* integer masses: exact ties happen */
    p.id[i] = 7 * i + 3;
  }
  eng_clumps fast, ref;
  char err[256];
  eng_status s1 = eng_clumps_find(&p, ENG_FOF_LINK, &fast, err, sizeof err);
  eng_status s2 = eng_clumps_find_direct(&p, ENG_FOF_LINK, &ref, err, sizeof err);
  CHECK(s1 == ENG_OK && s2 == ENG_OK, "%s: both ran", name);
  size_t multi = 0;
  for (size_t k = 0; k < ref.nclumps; k++) multi += ref.start[k + 1] - ref.start[k] > 1;
  CHECK(same(&fast, &ref),
        "%s: grid FoF equals the O(N^2) reference (%zu clumps, %zu of "
        "them with more than one particle, largest %zu)",
        name, ref.nclumps, multi, ref.start[1]);
  /* a test set without structure could not tell a wrong linker from a right one */
  CHECK(multi >= 20 && ref.nclumps >= 20, "%s: the set has structure", name);
  int sorted = 1;
  for (size_t k = 1; k < fast.nclumps; k++) sorted &= fast.mass[k] <= fast.mass[k - 1];
  CHECK(sorted, "%s: clumps by decreasing mass", name);
  /* the same set in another order gives the same clumps, by id */
  check_particles_shuffle(&p, seed + 1);
  eng_clumps sh;
  eng_clumps_find(&p, ENG_FOF_LINK, &sh, err, sizeof err);
  int ok = sh.nclumps == fast.nclumps;
  for (size_t k = 0; ok && k < fast.nclumps; k++) {
    ok &= sh.mass[k] == fast.mass[k] && sh.start[k + 1] == fast.start[k + 1];
    for (size_t j = fast.start[k]; ok && j < fast.start[k + 1]; j++) {
      ok &= p.id[sh.member[j]] == 7 * fast.member[j] + 3;
    }
  }
  CHECK(ok, "%s: shuffled order gives the same clumps and members by id", name);
  eng_clumps_free(&sh);
  eng_clumps_free(&fast);
  eng_clumps_free(&ref);
  check_particles_free(&p);
}

int main(void)
{
  check_traps();
  CHECK(two_cubes(0.21) == 2, "gap 0.21 r: two clumps");
  CHECK(two_cubes(0.19) == 1, "gap 0.19 r: one clump");
  CHECK(two_cubes(0.05) == 1, "gap 0.05 r: one clump");
  CHECK(two_cubes(5.0) == 2, "gap 5 r: two clumps");
  random_set(3000, 130, 3000, 1, "compact random set");
  random_set(3000, 120, 1.0e7, 2, "random set spread over 1e7 m");
  random_set(2000, 100, 900, 3, "overlapping clusters");

  eng_particles one = check_particles(1);
  one.s[0] = 40;
  one.m[0] = 1;
  eng_clumps c;
  char err[256];
  CHECK(eng_clumps_find(&one, ENG_FOF_LINK, &c, err, sizeof err) == ENG_OK && c.nclumps == 1,
        "a single particle is one clump");
  eng_clumps_free(&c);
  one.x[0] = NAN;
  feclearexcept(FE_ALL_EXCEPT);
  fedisableexcept(FE_INVALID);
  CHECK(eng_clumps_find(&one, ENG_FOF_LINK, &c, err, sizeof err) == ENG_ERR_NUMERICAL,
        "a NaN position is refused: %s", err);
  check_particles_free(&one);
  return check_done();
}
