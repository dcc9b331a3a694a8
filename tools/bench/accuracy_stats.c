/* Statistics of the accuracy benchmark (accuracy_stats.h). The numerical methods are the
 * textbook ones: the incomplete beta function by its continued fraction (evaluated with
 * the modified Lentz method), Student's t CDF from it (t^2 = df x / (1 - x) maps T onto a
 * beta(df/2, 1/2) variable), quantiles by bisection on the monotone CDF, Welch's interval
 * with the Welch-Satterthwaite degrees of freedom, the Anderson-Darling
 * two-sample statistic in Scholz & Stephens' (1987) form for ties, its p-value by
 * relabelling whole runs (exact enumeration, or seeded random relabellings), and Holm's
 * (1979) step-down procedure. */
#define _GNU_SOURCE
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "accuracy_stats.h"

void acc_mean_sd(const double *x, int n, double *mean, double *sd)
{
  double s = 0, ss = 0;
  for (int i = 0; i < n; i++) s += x[i];
  *mean = n > 0 ? s / n : NAN;
  for (int i = 0; i < n; i++) ss += (x[i] - *mean) * (x[i] - *mean);
  *sd = n > 1 ? sqrt(ss / (n - 1)) : 0;
}

/* The continued fraction of I_x(a, b) (converges fast for x < (a + 1)/(a + b + 2)). */
static double betacf(double a, double b, double x)
{
  const double tiny = 1e-300;
  double c = 1, d = 1 - (a + b) * x / (a + 1);
  if (fabs(d) < tiny) d = tiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= 1000; m++) {
    double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a - 1 + m2) * (a + m2)); /* even term d_{2m} */
    d = 1 + aa * d;
    if (fabs(d) < tiny) d = tiny;
    c = 1 + aa / c;
    if (fabs(c) < tiny) c = tiny;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + 1 + m2)); /* odd term d_{2m+1} */
    d = 1 + aa * d;
    if (fabs(d) < tiny) d = tiny;
    c = 1 + aa / c;
    if (fabs(c) < tiny) c = tiny;
    d = 1 / d;
    double del = d * c;
    h *= del;
    if (fabs(del - 1) < 1e-15) break;
  }
  return h;
}

double acc_betai(double a, double b, double x)
{
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  /* x^a (1-x)^b / (a B(a, b)), the prefactor of the fraction */
  double lbt = lgamma(a + b) - lgamma(a) - lgamma(b) + a * log(x) + b * log1p(-x);
  if (x < (a + 1) / (a + b + 2)) return exp(lbt) * betacf(a, b, x) / a;
  return 1 - exp(lbt) * betacf(b, a, 1 - x) / b; /* I_x(a, b) = 1 - I_{1-x}(b, a) */
}

double acc_t_cdf(double t, double df)
{
  /* P(|T| > |t|) = I_{df/(df+t^2)}(df/2, 1/2) */
  double tail = acc_betai(df / 2, 0.5, df / (df + t * t));
  return t >= 0 ? 1 - tail / 2 : tail / 2;
}

/* The p-quantile of a continuous increasing CDF by bisection on [lo, hi] (widened until
 * it brackets p), to the doubles' resolution. */
static double invert(double (*cdf)(double, double), double arg, double p)
{
  double lo = -1, hi = 1;
  while (cdf(lo, arg) > p && lo > -1e300) lo *= 2;
  while (cdf(hi, arg) < p && hi < 1e300) hi *= 2;
  for (int i = 0; i < 200 && hi - lo > 1e-15 * fmax(1, fabs(lo)); i++) {
    double mid = 0.5 * (lo + hi);
    if (cdf(mid, arg) < p)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

double acc_t_quantile(double p, double df) { return invert(acc_t_cdf, df, p); }

acc_welch acc_welch_ci(double mean_a, double sd_a, int n_a, double mean_b, double sd_b, int n_b,
                       double level)
{
  acc_welch w;
  double va = sd_a * sd_a / n_a, vb = sd_b * sd_b / n_b;
  w.diff = mean_b - mean_a;
  w.se = sqrt(va + vb);
  /* Welch-Satterthwaite: (va + vb)^2 / (va^2/(n_a - 1) + vb^2/(n_b - 1)) */
  double den = va * va / (n_a - 1) + vb * vb / (n_b - 1);
  w.df = den > 0 ? (va + vb) * (va + vb) / den : n_a + n_b - 2;
  w.half = w.se > 0 ? acc_t_quantile(0.5 + level / 2, w.df) * w.se : 0;
  return w;
}

acc_welch acc_paired_ci(const double *a, const double *b, int n, double level)
{
  acc_welch w;
  double *d = malloc((size_t)(n > 0 ? n : 1) * sizeof *d), sd;
  for (int i = 0; i < n && d; i++) d[i] = b[i] - a[i];
  acc_mean_sd(d ? d : a, d ? n : 0, &w.diff, &sd);
  free(d);
  w.se = sd / sqrt((double)n);
  w.df = n - 1;
  w.half = w.se > 0 ? acc_t_quantile(0.5 + level / 2, w.df) * w.se : 0;
  return w;
}

double acc_ad2(const double *z, const unsigned char *lab, int N)
{
  int n[2] = {0, 0};
  for (int i = 0; i < N; i++) n[lab[i]]++;
  if (!n[0] || !n[1]) return 0;
  double s[2] = {0, 0};
  int M[2] = {0, 0}, B = 0; /* sample counts and pooled count below the current value */
  for (int i = 0; i < N;) {
    int j = i, f[2] = {0, 0};
    while (j < N && z[j] == z[i]) f[lab[j++]]++;
    int h = j - i;
    /* Scholz & Stephens eq. 7: B_aj = B_(j-1) + h_j/2, M_aij = M_i(j-1) + f_ij/2 */
    double Ba = B + 0.5 * h, den = Ba * (N - Ba) - N * h / 4.0;
    for (int g = 0; g < 2 && den > 0; g++) {
      double d = N * (M[g] + 0.5 * f[g]) - n[g] * Ba;
      s[g] += h * d * d / den;
    }
    M[0] += f[0], M[1] += f[1], B += h, i = j;
  }
  return (N - 1.0) / ((double)N * N) * (s[0] / n[0] + s[1] / n[1]);
}

/* splitmix64 (Steele, Lea & Flood 2014): a seeded, platform-independent stream */
static unsigned long long splitmix(unsigned long long *x)
{
  unsigned long long z = (*x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

typedef struct perm_data {
  int N;
  double *z; /* the pooled values, sorted */
  int *u;    /* the run of z[i] */
  unsigned char *lab;
} perm_data;

/* A^2 with runs in_a[] (1: first ensemble) */
static double ad_of(perm_data *d, const unsigned char *in_a)
{
  for (int i = 0; i < d->N; i++) d->lab[i] = !in_a[d->u[i]];
  return acc_ad2(d->z, d->lab, d->N);
}

static int by_value(const void *a, const void *b, void *v)
{
  const double *x = v;
  double p = x[*(const int *)a], q = x[*(const int *)b];
  return p < q ? -1 : p > q ? 1 : *(const int *)a - *(const int *)b;
}

static double choose(int n, int k)
{
  return floor(exp(lgamma(n + 1.0) - lgamma(k + 1.0) - lgamma(n - k + 1.0)) + 0.5);
}

acc_perm acc_perm_ad(const double *v, const int *unit, int N, int n_units, int n_a, long draws,
                     unsigned long long seed)
{
  acc_perm r = {0, 1, 1, 1};
  if (N < 2 || n_a < 1 || n_a >= n_units) return r;
  perm_data d = {N, malloc((size_t)N * sizeof(double)), malloc((size_t)N * sizeof(int)),
                 malloc((size_t)N)};
  int *ord = malloc((size_t)N * sizeof *ord), *c = malloc((size_t)n_units * sizeof *c);
  unsigned char *in_a = calloc((size_t)n_units, 1);
  for (int i = 0; i < N; i++) ord[i] = i;
  qsort_r(ord, (size_t)N, sizeof *ord, by_value, (void *)v);
  for (int i = 0; i < N; i++) d.z[i] = v[ord[i]], d.u[i] = unit[ord[i]];
  for (int k = 0; k < n_a; k++) in_a[k] = 1;
  r.stat = ad_of(&d, in_a);
  double lim = r.stat * (1 - 1e-12), total = choose(n_units, n_a);
  long count = 0;
  if (total <= draws + 1) { /* every choice of n_a runs, lexicographically */
    r.labellings = 0;
    for (int k = 0; k < n_a; k++) c[k] = k;
    for (;;) {
      memset(in_a, 0, (size_t)n_units);
      for (int k = 0; k < n_a; k++) in_a[c[k]] = 1;
      count += ad_of(&d, in_a) >= lim;
      r.labellings++;
      int k = n_a - 1;
      while (k >= 0 && c[k] == n_units - n_a + k) k--;
      if (k < 0) break;
      c[k]++;
      for (int j = k + 1; j < n_a; j++) c[j] = c[j - 1] + 1;
    }
    r.p = (double)count / r.labellings;
  } else { /* random choices: a partial Fisher-Yates shuffle of the runs */
    r.exact = 0;
    for (int k = 0; k < n_units; k++) c[k] = k;
    for (long t = 0; t < draws; t++) {
      for (int k = 0; k < n_a; k++) {
        int j = k + (int)(splitmix(&seed) % (unsigned long long)(n_units - k)), x = c[k];
        c[k] = c[j], c[j] = x;
      }
      memset(in_a, 0, (size_t)n_units);
      for (int k = 0; k < n_a; k++) in_a[c[k]] = 1;
      count += ad_of(&d, in_a) >= lim;
    }
    r.labellings = draws + 1;
    r.p = (1.0 + count) / (1.0 + draws);
  }
  free(d.z), free(d.u), free(d.lab), free(ord), free(c), free(in_a);
  return r;
}

void acc_holm(const double *p, int m, double alpha, int *rejected)
{
  int *o = malloc((size_t)m * sizeof *o);
  for (int i = 0; i < m; i++) o[i] = i, rejected[i] = 0;
  for (int i = 1; i < m; i++) /* insertion sort by p: m is a handful */
    for (int j = i; j > 0 && p[o[j]] < p[o[j - 1]]; j--) {
      int x = o[j];
      o[j] = o[j - 1], o[j - 1] = x;
    }
  for (int i = 0; i < m && p[o[i]] <= alpha / (m - i); i++) rejected[o[i]] = 1;
  free(o);
}
