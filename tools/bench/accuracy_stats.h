/* The accuracy benchmark's statistics (tools/bench/accuracy_stats.c): the Welch confidence
 * interval of a difference of ensemble means and the two-sample Anderson-Darling
 * statistic with a run-level permutation test and Holm's procedure, tested
 * against textbook values in tests/bench/test_accuracy_stats.c. */
#ifndef RUBBLE_ACC_STATS_H
#define RUBBLE_ACC_STATS_H

/* Sample mean and standard deviation (n - 1 in the denominator; sd 0 for n < 2). */
void acc_mean_sd(const double *x, int n, double *mean, double *sd);

/* Regularized incomplete beta function I_x(a, b), a, b > 0, 0 <= x <= 1. */
double acc_betai(double a, double b, double x);
/* Student's t distribution with df > 0 degrees of freedom (df need not be an integer):
 * P(T <= t) and its inverse, the p-quantile (0 < p < 1). */
double acc_t_cdf(double t, double df);
double acc_t_quantile(double p, double df);

/* Welch's interval for mean(b) - mean(a) from the two samples' means, standard deviations
 * and sizes (n >= 2 each): diff, its standard error se, the Welch-Satterthwaite degrees of
 * freedom df and the half-width of the two-sided interval at confidence `level` (e.g. 0.95).
 * When both sds are 0, se = half = 0 and df = n_a + n_b - 2. */
typedef struct acc_welch {
  double diff, se, df, half;
} acc_welch;
acc_welch acc_welch_ci(double mean_a, double sd_a, int n_a, double mean_b, double sd_b, int n_b,
                       double level);

/* The paired interval for mean(b_k - a_k) over n >= 2 pairs: diff, se = sd(d)/sqrt(n),
 * df = n - 1, half = t_(0.5 + level/2)(n - 1) se (se = half = 0 when every d_k is the
 * same). For two ensembles that share their runs' trajectories (one knob that acts only
 * after they part, e.g. the end rule), where Welch's interval would count the common
 * chaotic spread twice. */
acc_welch acc_paired_ci(const double *a, const double *b, int n, double level);

/* The two-sample Anderson-Darling statistic A^2_akN of Scholz & Stephens (1987, JASA 82,
 * 918, eq. 7 with k = 2: the version for samples with ties, a tie's mass split half below
 * and half above it): z[0..N-1] the pooled sample sorted ascending, lab[i] 0 or 1 the
 * sample of z[i]. 0 when a sample is empty. */
double acc_ad2(const double *z, const unsigned char *lab, int N);

/* A run-level permutation test of "the two ensembles' values have one distribution" by
 * A^2_akN: value v[i] belongs to run unit[i] (0 .. n_units - 1; runs below n_a are the
 * first ensemble's), and a run keeps all its values when runs are relabelled, so values of
 * one run (its fragments) need not be independent. p: the share of relabellings (the
 * choices of n_a runs out of n_units) whose statistic is at least the observed one: over
 * all of them when they are at most draws + 1 (exact), else over `draws` random ones from
 * `seed` plus the observed one, (1 + count)/(1 + draws). Deterministic. */
typedef struct acc_perm {
  double stat, p;
  long labellings; /* how many the p-value counts over */
  int exact;
} acc_perm;
acc_perm acc_perm_ad(const double *v, const int *unit, int N, int n_units, int n_a, long draws,
                     unsigned long long seed);

/* Holm's step-down test of m hypotheses at family level alpha: rejected[i] = 1 for those
 * rejected (the i-th smallest p is rejected when it and every smaller one are <=
 * alpha / (m - i)). Controls the family-wise error like Bonferroni, never less powerful. */
void acc_holm(const double *p, int m, double alpha, int *rejected);

#endif
