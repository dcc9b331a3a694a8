/* The accuracy benchmark's statistics (tools/bench/accuracy_stats.c) against textbook
 * values: Student's t quantiles (the tables give 4 decimals: checked to 6e-5), the exact
 * t CDF for df = 1 (Cauchy) and df = 2, the Welch-Satterthwaite degrees of freedom worked
 * by hand, the two-sample Anderson-Darling statistic worked by hand (Scholz & Stephens
 * 1987, eq. 7), its permutation p-values where they can be counted, its calibration under
 * the null (a binomial band), and Holm's procedure on a worked example. */
#include "../common/check.h"
#include "accuracy_stats.h"

static int near(double a, double b, double tol) { return fabs(a - b) <= tol; }

/* A^2_akN by hand for x = {1, 2}, y = {3, 4} (N = 4, no ties: h_j = 1, B_aj = j - 1/2):
 * the terms of each sample are 1/0.75, 9/2.75, 9/2.75, 1/0.75 (sum 304/33), each sum over
 * its n_i = 2, times (N - 1)/N^2 = 3/16: A^2 = 57/33 (near the no-ties form's eq. 3,
 * 5/3, as it should be: ~1 is the null's mean for two samples). All values tied: 0. */
static void check_anderson_darling(void)
{
  double z[] = {1, 2, 3, 4};
  unsigned char lab[] = {0, 0, 1, 1};
  CHECK(near(acc_ad2(z, lab, 4), 57.0 / 33, 1e-13), "A2 of {1,2} vs {3,4} = 57/33 (%.6f)",
        acc_ad2(z, lab, 4));
  double t[] = {5, 5, 5, 5, 5};
  unsigned char tl[] = {0, 1, 0, 1, 1};
  CHECK(acc_ad2(t, tl, 5) == 0, "all values tied: A2 = 0");
  /* interleaved, with a tie across the samples: the statistic is a function of ranks only */
  double u[] = {1, 2, 2, 3, 4, 5}, w[] = {10, 20, 20, 30, 40, 50};
  unsigned char ul[] = {0, 1, 0, 1, 0, 1};
  CHECK(acc_ad2(u, ul, 6) > 0 && near(acc_ad2(u, ul, 6), acc_ad2(w, ul, 6), 1e-13),
        "A2 invariant under a monotone map of the values (ties kept)");
}

/* splitmix64 again (the tests' own draws) and Box-Muller normals */
static unsigned long long rs = 12345;
static double uniform(void)
{
  unsigned long long z = (rs += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return ((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}
static double normal(void) { return sqrt(-2 * log(1 - uniform())) * cos(2 * M_PI * uniform()); }

/* Permutation p-values that can be counted: 5 vs 5 disjoint runs of one value each: 2 of
 * the C(10, 5) = 252 relabellings (the observed one and its mirror) reach the observed A2,
 * p = 2/252 (counted: 252 <= 999 + 1); 2 vs 2 runs of three values each, disjoint: 2 of C(4, 2) = 6; 20 vs 20
 * (C(40, 20) ~ 1.4e11: random relabellings) disjoint: none of 999 draws reaches it,
 * p = 1/1000. Under the null (6 vs 6 normals, 2000 trials) the share with p <= 0.05 is at
 * most 0.05 (46 of 924 relabellings: 0.0498), so the count is Binomial(2000, 0.0498):
 * mean 99.6, sd 9.7, inside [70, 130] (3 sd) unless the test is miscalibrated; the
 * statistic's own null mean is k - 1 = 1. */
static void check_permutation(void)
{
  double v[40];
  int u[40];
  for (int i = 0; i < 10; i++) v[i] = i, u[i] = i;
  acc_perm r = acc_perm_ad(v, u, 10, 10, 5, 999, 1);
  CHECK(r.exact && r.labellings == 252 && near(r.p, 2.0 / 252, 1e-15),
        "5 vs 5 disjoint: exact over 252, p = 2/252 (%.6f)", r.p);
  for (int i = 0; i < 12; i++) v[i] = i, u[i] = i / 3;
  r = acc_perm_ad(v, u, 12, 4, 2, 999, 1);
  CHECK(r.exact && r.labellings == 6 && near(r.p, 2.0 / 6, 1e-15),
        "2 vs 2 runs of 3 fragments, disjoint: p = 2/6 (whole runs relabelled, %.4f)", r.p);
  for (int i = 0; i < 40; i++) v[i] = i, u[i] = i;
  r = acc_perm_ad(v, u, 40, 40, 20, 999, 7);
  CHECK(!r.exact && r.labellings == 1000 && near(r.p, 1.0 / 1000, 1e-15),
        "20 vs 20 disjoint: 999 random relabellings, p = 1/1000 (%.5f)", r.p);
  acc_perm r2 = acc_perm_ad(v, u, 40, 40, 20, 999, 7);
  CHECK(r2.p == r.p && r2.stat == r.stat, "seeded: the same p twice");
  int hits = 0;
  double mean = 0;
  for (int t = 0; t < 2000; t++) {
    for (int i = 0; i < 12; i++) v[i] = normal(), u[i] = i;
    acc_perm q = acc_perm_ad(v, u, 12, 12, 6, 999, 0);
    hits += q.p <= 0.05;
    mean += q.stat / 2000;
  }
  CHECK(hits >= 70 && hits <= 130, "null calibration: %d of 2000 at p <= 0.05 (band 70-130)", hits);
  /* E[A2] = k - 1 = 1 under the null (Scholz & Stephens 1987, section 2); its sd ~0.7, so
   * the mean of 2000 has se 0.016: inside 1 +- 0.064 (4 se) */
  CHECK(fabs(mean - 1) <= 0.064, "null mean of A2 %.4f (k - 1 = 1, +- 4 se)", mean);
}

/* Holm at 0.05 over p = {0.01, 0.04, 0.03, 0.005}: 0.005 <= 0.05/4, 0.01 <= 0.05/3, then
 * 0.03 > 0.05/2 stops it: the first and last rejected, the others not. */
static void check_holm(void)
{
  double p[] = {0.01, 0.04, 0.03, 0.005};
  int rej[4];
  acc_holm(p, 4, 0.05, rej);
  CHECK(rej[0] && !rej[1] && !rej[2] && rej[3], "Holm rejects 0.005 and 0.01 only");
}

int main(void)
{
  check_traps();
  /* incomplete beta: I_x(1, 1) = x, I_x(a, 1) = x^a, I_1/2(a, a) = 1/2 by symmetry */
  CHECK(near(acc_betai(1, 1, 0.3), 0.3, 1e-14), "I_0.3(1, 1) = 0.3");
  CHECK(near(acc_betai(2.5, 1, 0.6), pow(0.6, 2.5), 1e-14), "I_0.6(2.5, 1) = 0.6^2.5");
  CHECK(near(acc_betai(7.3, 7.3, 0.5), 0.5, 1e-13), "I_0.5(7.3, 7.3) = 1/2");
  /* t CDF: df = 1 is Cauchy, F(1) = 3/4; df = 2: F(t) = 1/2 + t / (2 sqrt(2 + t^2)) */
  CHECK(near(acc_t_cdf(1, 1), 0.75, 1e-14), "t_1 CDF at 1 = 0.75 (Cauchy)");
  CHECK(near(acc_t_cdf(-1.5, 2), 0.5 - 1.5 / (2 * sqrt(2 + 2.25)), 1e-14), "t_2 CDF at -1.5");
  /* two-sided 95 % (and 90 %, 99 %) critical values, any table of Student's t */
  static const struct {
    double p, df, q;
  } T[] = {{0.975, 1, 12.7062}, {0.975, 2, 4.3027},  {0.975, 5, 2.5706},
           {0.975, 9, 2.2622},  {0.975, 10, 2.2281}, {0.975, 18, 2.1009},
           {0.975, 30, 2.0423}, {0.95, 10, 1.8125},  {0.995, 5, 4.0321}};
  for (size_t i = 0; i < sizeof T / sizeof T[0]; i++) {
    double q = acc_t_quantile(T[i].p, T[i].df);
    CHECK(near(q, T[i].q, 6e-5), "t quantile p = %g, df = %g: %.5f (table %.4f)", T[i].p, T[i].df,
          q, T[i].q);
  }
  CHECK(near(acc_t_quantile(0.025, 10), -2.2281, 6e-5), "t quantile p = 0.025, df = 10 (symmetry)");
  CHECK(near(acc_t_quantile(0.975, 1e7), 1.959964, 1e-5), "df -> infinity: the normal's 1.959964");
  /* Welch: n = 10 a side, sd 1 and 2: va = 0.1, vb = 0.4, se = sqrt(0.5),
   * df = 0.25 / (0.01/9 + 0.16/9) = 13.2353 */
  acc_welch w = acc_welch_ci(3.0, 1.0, 10, 3.5, 2.0, 10, 0.95);
  CHECK(near(w.diff, 0.5, 1e-15) && near(w.se, sqrt(0.5), 1e-15), "Welch diff 0.5, se sqrt(0.5)");
  CHECK(near(w.df, 0.25 / (0.17 / 9), 1e-12), "Welch-Satterthwaite df = %.4f (13.2353)", w.df);
  CHECK(near(w.half, acc_t_quantile(0.975, w.df) * w.se, 1e-14) && w.half > 2.145 * w.se &&
            w.half < 2.160 * w.se,
        "half-width = t_0.975(13.2) se = %.4f se (tables: between 2.160 at 13 and 2.145 at 14)",
        w.half / w.se);
  /* equal sds and sizes: df = 2 (n - 1) */
  w = acc_welch_ci(0, 1, 10, 0, 1, 10, 0.95);
  CHECK(near(w.df, 18, 1e-12) && near(w.half / w.se, 2.1009, 6e-5),
        "equal spreads: df 18, t 2.1009");
  /* paired: b - a = {1, 2, 3, 4} + 10: mean 12.5, sd sqrt(5/3), t_0.975(3) = 3.1824 */
  double pa[] = {5, 1, 7, 3}, pb[] = {16, 13, 20, 17};
  acc_welch pw = acc_paired_ci(pa, pb, 4, 0.95);
  CHECK(near(pw.diff, 12.5, 1e-14) && near(pw.se, sqrt(5.0 / 3) / 2, 1e-14) && pw.df == 3 &&
            near(pw.half / pw.se, 3.1824, 6e-5),
        "paired: diff 12.5, se sqrt(5/3)/2, df 3, t 3.1824");
  double pc[] = {1, 2, 3}, pd[] = {1, 2, 3};
  pw = acc_paired_ci(pc, pd, 3, 0.95);
  CHECK(pw.diff == 0 && pw.half == 0, "paired: identical runs give diff 0, half 0");
  check_anderson_darling();
  check_permutation();
  check_holm();
  double mean, sd, v[] = {2, 4, 4, 4, 5, 5, 7, 9};
  acc_mean_sd(v, 8, &mean, &sd);
  CHECK(mean == 5 && near(sd, sqrt(32.0 / 7), 1e-14), "mean 5, sd sqrt(32/7)");
  return check_done();
}
