/* SSDEM contact forces (docs/design.md section 7; pkdgrav: Schwartz et al. 2012, Zhang et al.
 * 2017): normal spring-dashpot, tangential spring-dashpot-slider with the spring carried
 * with the pair, rolling and twisting spring-dashpot-sliders scaled by beta.
 *
 * The Verlet list is walked in chunks: a branch-free kernel (every rare case a select)
 * computes each listed pair's force and torques into small buffers and updates its history
 * in place; listed pairs that do not touch get exactly +0 and a cleared history (a contact
 * is forgotten when its overlap ends). A scalar loop then adds the buffers to the particles
 * in list order (row i summed first, then added to particle i once; each pair's share to
 * j in turn): the touching pairs in (i, j) order are the same whatever the skin, and the
 * +0 of the others changes no bit (forces start from +0 or a non-zero value, see
 * external_forces), so the force sum is bit-identical for any skin. Streaming the whole
 * list (~1.3 pairs per contact at skin 0.1 r in a settled pile) keeps the pair arrays and
 * the history contiguous: cheaper than gathering only the touching pairs; the scalar
 * scatter skips the non-touching ones (their +0 is the identity).
 *
 * The rolling and twisting lever is b = beta R*, R* = s_p s_n/(s_p + s_n) (Zhang et al.
 * 2017, sect. 2, as this project has read pkdgrav's SSDEM). A check of the factor: a
 * disk of radius a under a uniform load slips in twist at (2/3) a mu_S F_N; with Jiang et
 * al.'s (2015) a = beta r for equal spheres, r = 2 R*, that is (4/3) mu_S beta R* F_N, the
 * form M_T,max = mu_T mu_S beta R* F_N with mu_T = 1.3 used by Zhang et al. With a lever
 * 2 R* the same mu_T would mean twice that disk. LLNL Spheral's pkdgrav-derived model
 * uses 2 l_p l_n/(l_p + l_n) = 2 R* (equal spheres) with the same coefficients: twice
 * these limits. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "sim_internal.h"
#ifdef _OPENMP
#include <omp.h>
#endif

enum { CHUNK = 256 };

typedef struct chunk_out {
  double fx[CHUNK], fy[CHUNK], fz[CHUNK];
  double px[CHUNK], py[CHUNK], pz[CHUNK]; /* torque on p (lower index) */
  double qx[CHUNK], qy[CHUNK], qz[CHUNK]; /* torque on n */
  double ov[CHUNK];                       /* overlap / smaller radius; -1: not touching */
} chunk_out;

typedef struct kparams {
  double h, kn, ks, mus, mur, mut, beta, cnc, csc;
  double iks, ikn; /* 1/k_S, 1/k_N (0 for a zero stiffness: its spring holds no force) */
} kparams;

/* sin(phi) and 1 - cos(phi) without libm calls (vectorisable). The spring carry turns by
 * phi = (h/2)(w_p + w_n).nbar per step, ~1e-5 rad in a resting pile and ~1e-3 in a
 * violent one: for |phi| <= 1/16 (SMALL_PHI) the Taylor series of both directly, to
 * phi^9 and phi^10 (the first omitted terms 2e-20 and 4e-21 relative); larger angles
 * (which the kernel still takes) reduce phi/2 to [-pi, pi], take an eighth of it by
 * Taylor series (|q| <= 0.393: the first omitted terms below 1e-18 relative), then three
 * angle doublings. The choice is per pair, so the SIMD kernel gives the same bits. */
#define SMALL_PHI 0.0625
static inline void sincos_small(double phi, double *sn, double *omc)
{
  double x = phi * phi;
  double s = 1 + x * (-1.0 / 6 + x * (1.0 / 120 + x * (-1.0 / 5040 + x * (1.0 / 362880))));
  double c = 1 + x * (-1.0 / 12 + x * (1.0 / 360 + x * (-1.0 / 20160 + x * (1.0 / 1814400))));
  *sn = phi * s;
  *omc = (0.5 * x) * c;
}

static inline void sincos_omc(double phi, double *sn, double *omc)
{
  if (fabs(phi) <= SMALL_PHI) {
    sincos_small(phi, sn, omc);
    return;
  }
  double a = 0.5 * phi;
  a -= 6.283185307179586 * rint(a * 0.15915494309189535);
  double q = 0.125 * a, q2 = q * q;
  double s =
      q *
      (1 + q2 * (-1.0 / 6 +
                 q2 * (1.0 / 120 + q2 * (-1.0 / 5040 +
                                         q2 * (1.0 / 362880 + q2 * (-1.0 / 39916800 +
                                                                    q2 * (1.0 / 6227020800.0)))))));
  double c =
      1 + q2 * (-0.5 + q2 * (1.0 / 24 +
                             q2 * (-1.0 / 720 + q2 * (1.0 / 40320 +
                                                      q2 * (-1.0 / 3628800 +
                                                            q2 * (1.0 / 479001600 +
                                                                  q2 * (-1.0 / 87178291200.0)))))));
  for (int r = 0; r < 3; r++) {
    double s2 = 2 * s * c;
    c = (c - s) * (c + s);
    s = s2;
  }
  /* now s, c = sin, cos of phi/2 */
  *sn = 2 * s * c;
  *omc = 2 * s * s;
}

/* The projection of v onto the plane normal to the unit n: v minus its component along
 * n, in place; *l0 = |v|^2 before, returns |v|^2 after. The caller rescales it to the
 * length v had (one reciprocal serves both projections and b^2, see LTINY). */
static inline double tangent(double nx, double ny, double nz, double *vx, double *vy, double *vz,
                             double *l0)
{
  double vn = *vx * nx + *vy * ny + *vz * nz;
  *l0 = *vx * *vx + *vy * *vy + *vz * *vz;
  *vx -= vn * nx;
  *vy -= vn * ny;
  *vz -= vn * nz;
  return *vx * *vx + *vy * *vy + *vz * *vz;
}

/* The reciprocal of a product of three squared lengths gives the three reciprocals, so
 * each factor below LTINY is replaced by 1 (keeping the product in range): a spring that
 * short (|S| < 1e-45 m, |theta_R| < 1e-45 rad) is not rescaled (its out-of-plane part is
 * 1e-45 of nothing that matters), and a lever b < 1e-45 m has a rolling stiffness
 * k_N b^2 that holds no torque. */
#define LTINY 1e-90

/* The reference kernel, pairs q0..m-1 of the chunk. Every operation is written in the order
 * the AVX-512 kernel below repeats, and neither contracts a*b + c into an FMA, so the two
 * give the same bits (tests/contact/test_contact_simd.c). */
__attribute__((optimize("fp-contract=off"))) static void kernel(const eng_sim *restrict sim,
                                                                const kparams *kp, size_t k0,
                                                                size_t q0, size_t m,
                                                                chunk_out *restrict o)
{
  /* signed view of the indices (allowed aliasing): the gathers take int32 lanes */
  const int32_t *restrict I = (const int32_t *)sim->pairs.i + k0;
  const int32_t *restrict J = (const int32_t *)sim->pairs.j + k0;
  const double *restrict R = sim->kr;
  double *restrict hsx = sim->pairs.h[ENG_H_SX] + k0, *restrict hsy = sim->pairs.h[ENG_H_SY] + k0;
  double *restrict hsz = sim->pairs.h[ENG_H_SZ] + k0, *restrict hrx = sim->pairs.h[ENG_H_RX] + k0;
  double *restrict hry = sim->pairs.h[ENG_H_RY] + k0, *restrict hrz = sim->pairs.h[ENG_H_RZ] + k0;
  double *restrict htt = sim->pairs.h[ENG_H_TT] + k0, *restrict hnx = sim->pairs.h[ENG_H_NX] + k0;
  double *restrict hny = sim->pairs.h[ENG_H_NY] + k0, *restrict hnz = sim->pairs.h[ENG_H_NZ] + k0;
  const double h = kp->h, kn = kp->kn, ks = kp->ks, mus = kp->mus, mur = kp->mur;
  const double mut = kp->mut, beta = kp->beta, cnc = kp->cnc, csc = kp->csc;
  const double iks = kp->iks, ikn = kp->ikn;

  for (size_t q = q0; q < m; q++) {
    const int32_t i = I[q], j = J[q];
    const double *restrict ri = R + (size_t)i * ENG_KR, *restrict rj = R + (size_t)j * ENG_KR;
    /* geometry */
    double rx = rj[ENG_KR_X] - ri[ENG_KR_X], ry = rj[ENG_KR_Y] - ri[ENG_KR_Y];
    double rz = rj[ENG_KR_Z] - ri[ENG_KR_Z];
    double d2 = rx * rx + ry * ry + rz * rz;
    double si = ri[ENG_KR_S], sj = rj[ENG_KR_S], ssum = si + sj;
    int touch = d2 < ssum * ssum;
    /* one divide for 1/d, 1/|l_p l_n|, 1/(s_p + s_n), 1/min(s) and mu: the reciprocal of
     * their product (l_p l_n < 0 only where one centre lies inside the other sphere, a
     * zero product only for coincident centres: 1 then, the results are garbage as
     * before, for the guard to report) */
    double d = sqrt(d2), smin = si < sj ? si : sj, ims = ri[ENG_KR_IM] + rj[ENG_KR_IM];
    double lpd = 0.5 * ((si * si - sj * sj) + d2), lnd = d2 - lpd; /* l_p d, l_n d */
    double ds = d * ssum, mp = smin * ims, pp = fabs(lpd * lnd), g = (ds * mp) * pp;
    double rg = 1.0 / (g > 0 ? g : 1.0);
    double invd = ((ssum * mp) * pp) * rg;
    double nx = rx * invd, ny = ry * invd, nz = rz * invd;
    double xo = ssum - d;
    double lp = lpd * invd, ln = d - lp;
    double smu = sqrt(((ds * smin) * pp) * rg); /* sqrt of mu = 1/(1/m_p + 1/m_n) */
    double cn = cnc * smu, cs = csc * smu;
    /* contact-point relative velocity from predicted velocities */
    double wix = ri[ENG_KR_WX], wiy = ri[ENG_KR_WY], wiz = ri[ENG_KR_WZ];
    double wjx = rj[ENG_KR_WX], wjy = rj[ENG_KR_WY], wjz = rj[ENG_KR_WZ];
    double ux =
        rj[ENG_KR_VX] - ri[ENG_KR_VX] - lp * (wiy * nz - wiz * ny) - ln * (wjy * nz - wjz * ny);
    double uy =
        rj[ENG_KR_VY] - ri[ENG_KR_VY] - lp * (wiz * nx - wix * nz) - ln * (wjz * nx - wjx * nz);
    double uz =
        rj[ENG_KR_VZ] - ri[ENG_KR_VZ] - lp * (wix * ny - wiy * nx) - ln * (wjx * ny - wjy * nx);
    double un = ux * nx + uy * ny + uz * nz;
    double utx = ux - un * nx, uty = uy - un * ny, utz = uz - un * nz;
    /* history; a new contact starts with n_old = n and zero springs */
    double sx = hsx[q], sy = hsy[q], sz = hsz[q];
    double tx = hrx[q], ty = hry[q], tz = hrz[q], tt = htt[q];
    double ox = hnx[q], oy = hny[q], oz = hnz[q];
    int was = ox * ox + oy * oy + oz * oz > 0;
    ox = was ? ox : nx;
    oy = was ? oy : ny;
    oz = was ? oz : nz;
    /* carry the springs: about nbar = unit(n_old + n) by (h/2)(w_p + w_n).nbar ... */
    double bx = ox + nx, by = oy + ny, bz = oz + nz;
    double ib = 1.0 / sqrt(bx * bx + by * by + bz * bz); /* |n_old + n|^2 = 2 (1 + c) */
    bx *= ib;
    by *= ib;
    bz *= ib;
    double phi = 0.5 * h * ((wix + wjx) * bx + (wiy + wjy) * by + (wiz + wjz) * bz);
    double sn, omc;
    sincos_omc(phi, &sn, &omc);
    /* Rodrigues: v' = v + sin (b x v) + (1 - cos) b x (b x v) */
    double cx = by * sz - bz * sy, cy = bz * sx - bx * sz, cz = bx * sy - by * sx;
    double ex = by * cz - bz * cy, ey = bz * cx - bx * cz, ez = bx * cy - by * cx;
    sx += sn * cx + omc * ex;
    sy += sn * cy + omc * ey;
    sz += sn * cz + omc * ez;
    cx = by * tz - bz * ty;
    cy = bz * tx - bx * tz;
    cz = bx * ty - by * tx;
    ex = by * cz - bz * cy;
    ey = bz * cx - bx * cz;
    ez = bx * cy - by * cx;
    tx += sn * cx + omc * ex;
    ty += sn * cy + omc * ey;
    tz += sn * cz + omc * ez;
    /* ... then by the rotation taking n_old to n: with a = n_old x n, c = n_old.n,
     * v' = c v + a x v + (a.v)/(1 + c) a (Rodrigues without trigonometry) */
    double ax = oy * nz - oz * ny, ay = oz * nx - ox * nz, az = ox * ny - oy * nx;
    double cc = ox * nx + oy * ny + oz * nz, ic = (2 * ib) * ib; /* 1/(1 + c) */
    double av = (ax * sx + ay * sy + az * sz) * ic;
    double s2x = cc * sx + (ay * sz - az * sy) + av * ax;
    double s2y = cc * sy + (az * sx - ax * sz) + av * ay;
    double s2z = cc * sz + (ax * sy - ay * sx) + av * az;
    av = (ax * tx + ay * ty + az * tz) * ic;
    double t2x = cc * tx + (ay * tz - az * ty) + av * ax;
    double t2y = cc * ty + (az * tx - ax * tz) + av * ay;
    double t2z = cc * tz + (ax * ty - ay * tx) + av * az;
    /* the two rotations leave a second-order part along n: project S and theta_R back
     * onto the tangent plane, lengths kept (docs/design.md section 7) */
    double l0s, l0t, l1s = tangent(nx, ny, nz, &s2x, &s2y, &s2z, &l0s);
    double l1t = tangent(nx, ny, nz, &t2x, &t2y, &t2z, &l0t);
    double b = (beta * si * sj) * (((d * mp) * pp) * rg), b2 = b * b; /* beta R* */
    double Ls = l1s > LTINY ? l1s : 1.0, Lt = l1t > LTINY ? l1t : 1.0;
    double B2 = b2 > LTINY ? b2 : 1.0, rr = 1.0 / ((Ls * Lt) * B2);
    double scs = l1s > LTINY ? sqrt(l0s * ((Lt * B2) * rr)) : 1.0;
    double sct = l1t > LTINY ? sqrt(l0t * ((Ls * B2) * rr)) : 1.0;
    double ib2 = (Ls * Lt) * rr; /* 1/b^2 */
    s2x *= scs;
    s2y *= scs;
    s2z *= scs;
    t2x *= sct;
    t2y *= sct;
    t2z *= sct;
    sx = s2x + utx * h;
    sy = s2y + uty * h;
    sz = s2z + utz * h;
    /* normal: F_N = (-k_N x + C_N u.n) n (Schwartz et al. 2012, sect. 2). The friction limits
     * use its compressive part F_c = max(0, k_N x - C_N u.n): a contact under net tension
     * (the dashpot pulling harder than the spring pushes) holds no friction or torque. */
    double fnm = -kn * xo + cn * un, mfn = -fnm;
    double fc = mfn > 0 ? mfn : 0.0;
    /* tangential spring-dashpot-slider (Schwartz et al. 2012, sect. 2; Luding 2008):
     * trial F_T = k_S S + C_S u_t; past mu_S F_c it slips, F_T is scaled to
     * the limit along itself and the spring truncated to S = (F_T - C_S u_t)/k_S, the
     * length that gives that force with the dashpot (0 where the dashpot alone exceeds it) */
    double cux = cs * utx, cuy = cs * uty, cuz = cs * utz;
    double ftx = ks * sx + cux, fty = ks * sy + cuy, ftz = ks * sz + cuz;
    double lim = mus * fc, lim2 = lim * lim;
    double f2 = ftx * ftx + fty * fty + ftz * ftz;
    int slip = f2 > lim2;
    double fsc = lim / sqrt(slip ? f2 : 1.0); /* |trial| > lim >= 0 where used */
    double sk = cux * cux + cuy * cuy + cuz * cuz > lim2 ? 0.0 : iks;
    ftx = slip ? fsc * ftx : ftx;
    fty = slip ? fsc * fty : fty;
    ftz = slip ? fsc * ftz : ftz;
    sx = slip ? (ftx - cux) * sk : sx;
    sy = slip ? (fty - cuy) * sk : sy;
    sz = slip ? (ftz - cuz) * sk : sz;
    /* torques of F_T: l_p n x F_T on p, l_n n x F_T on n */
    double mx = ny * ftz - nz * fty, my = nz * ftx - nx * ftz, mz = nx * fty - ny * ftx;
    /* rolling and twisting, b = beta R* (Zhang et al. 2017, sect. 2; stiffnesses
     * k_R = k_N b^2, k_Tw = 2 k_S b^2, limits mu_R b F_c and mu_T mu_S b F_c) */
    double dwx = wjx - wix, dwy = wjy - wiy, dwz = wjz - wiz;
    double wtw = nx * dwx + ny * dwy + nz * dwz;
    double cr = 0.5 * (ln - lp) * (d2 * ((ds * mp) * rg)); /* 1/|l_p l_n| = d^2/pp */
    cr = lpd * lnd < 0 ? -cr : cr;
    double wrx = dwx - wtw * nx + cr * (ny * uz - nz * uy);
    double wry = dwy - wtw * ny + cr * (nz * ux - nx * uz);
    double wrz = dwz - wtw * nz + cr * (nx * uy - ny * ux);
    double kroll = kn * b2, croll = cn * b2, ktw = 2 * ks * b2, ctw = 2 * cs * b2;
    tx = t2x + wrx * h;
    ty = t2y + wry * h;
    tz = t2z + wrz * h;
    /* the same slider for rolling: trial M_R = k_R theta_R + C_R w_r scaled to its limit,
     * theta_R truncated to (M_R - C_R w_r)/k_R */
    double cwx = croll * wrx, cwy = croll * wry, cwz = croll * wrz;
    double mrx = kroll * tx + cwx, mry = kroll * ty + cwy, mrz = kroll * tz + cwz;
    double mrmax = mur * b * fc, mrmax2 = mrmax * mrmax;
    double m2 = mrx * mrx + mry * mry + mrz * mrz;
    int rslip = m2 > mrmax2;
    double rsc = mrmax / sqrt(rslip ? m2 : 1.0);
    double rk = cwx * cwx + cwy * cwy + cwz * cwz > mrmax2 ? 0.0 : ikn * ib2;
    mrx = rslip ? rsc * mrx : mrx;
    mry = rslip ? rsc * mry : mry;
    mrz = rslip ? rsc * mrz : mrz;
    tx = rslip ? (mrx - cwx) * rk : tx;
    ty = rslip ? (mry - cwy) * rk : ty;
    tz = rslip ? (mrz - cwz) * rk : tz;
    /* and for twisting */
    tt += wtw * h;
    double ctu = ctw * wtw, mtt = ktw * tt + ctu;
    double mtmax = mut * mus * b * fc;
    int tslip = fabs(mtt) > mtmax;
    double tk = fabs(ctu) > mtmax ? 0.0 : 0.5 * iks * ib2;
    double mt = tslip ? copysign(mtmax, mtt) : mtt;
    tt = tslip ? (mt - ctu) * tk : tt;
    double Mx = mrx + mt * nx, My = mry + mt * ny, Mz = mrz + mt * nz;
    /* outputs: exactly +0 and a cleared history for listed pairs not touching */
    o->fx[q] = touch ? fnm * nx + ftx : 0.0;
    o->fy[q] = touch ? fnm * ny + fty : 0.0;
    o->fz[q] = touch ? fnm * nz + ftz : 0.0;
    o->px[q] = touch ? lp * mx + Mx : 0.0;
    o->py[q] = touch ? lp * my + My : 0.0;
    o->pz[q] = touch ? lp * mz + Mz : 0.0;
    o->qx[q] = touch ? ln * mx - Mx : 0.0;
    o->qy[q] = touch ? ln * my - My : 0.0;
    o->qz[q] = touch ? ln * mz - Mz : 0.0;
    hsx[q] = touch ? sx : 0.0;
    hsy[q] = touch ? sy : 0.0;
    hsz[q] = touch ? sz : 0.0;
    hrx[q] = touch ? tx : 0.0;
    hry[q] = touch ? ty : 0.0;
    hrz[q] = touch ? tz : 0.0;
    htt[q] = touch ? tt : 0.0;
    hnx[q] = touch ? nx : 0.0;
    hny[q] = touch ? ny : 0.0;
    hnz[q] = touch ? nz : 0.0;
    o->ov[q] = touch ? xo * (((ds * ims) * pp) * rg) : -1.0;
  }
}

/* Running sums of the current row i (the list is sorted by i): its force and torque are
 * added to particle i once per row, in row order, whatever the chunking and the skin (a
 * non-touching pair adds +0 to the row sum, which changes no bit). */
typedef struct row_acc {
  uint32_t i;
  int open;
  double fx, fy, fz, tx, ty, tz;
} row_acc;

/* Adds the row sum to particle i, or, for a boundary particle (bnd, see the threads
 * section), keeps it in rsum for the gather that runs after the other threads' pairs. */
static inline __attribute__((always_inline)) void row_flush(eng_sim *sim, const uint8_t *bnd,
                                                            row_acc *r)
{
  if (!r->open) return;
  eng_particles *p = &sim->p;
  if (bnd && bnd[r->i]) {
    double *s = sim->rsum + 6 * (size_t)r->i;
    s[0] = r->fx;
    s[1] = r->fy;
    s[2] = r->fz;
    s[3] = r->tx;
    s[4] = r->ty;
    s[5] = r->tz;
  } else {
    p->fx[r->i] += r->fx;
    p->fy[r->i] += r->fy;
    p->fz[r->i] += r->fz;
    p->tx[r->i] += r->tx;
    p->ty[r->i] += r->ty;
    p->tz[r->i] += r->tz;
  }
  r->open = 0;
}

/* Adds chunk k0..k0+m-1 to the particles in list order; a boundary j's share is left to
 * the gather (bnd NULL: none). */
static inline __attribute__((always_inline)) void scatter(eng_sim *sim, const uint8_t *bnd,
                                                          size_t k0, size_t m, const chunk_out *o,
                                                          double *acc, row_acc *r)
{
  double maxov = acc[0], nwarn = acc[1], ncont = acc[2];
  eng_particles *p = &sim->p;
  const uint32_t *I = sim->pairs.i + k0, *J = sim->pairs.j + k0;
  /* a pair not touching holds +0 everywhere: skipping it changes no bit (a sum that
   * starts at +0 or non-zero never becomes -0, so adding +0 is the identity); the
   * touching ones are listed first, in order, without a branch */
  uint16_t idx[CHUNK];
  size_t nt = 0;
  for (size_t q = 0; q < m; q++) {
    idx[nt] = (uint16_t)q;
    nt += o->ov[q] >= 0;
  }
  for (size_t t = 0; t < nt; t++) {
    size_t q = idx[t];
    uint32_t i = I[q], j = J[q];
    if (!r->open || i != r->i) {
      row_flush(sim, bnd, r);
      *r = (row_acc){i, 1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    }
    r->fx += o->fx[q];
    r->fy += o->fy[q];
    r->fz += o->fz[q];
    r->tx += o->px[q];
    r->ty += o->py[q];
    r->tz += o->pz[q];
    if (!(bnd && bnd[j])) {
      p->fx[j] -= o->fx[q];
      p->fy[j] -= o->fy[q];
      p->fz[j] -= o->fz[q];
      p->tx[j] += o->qx[q];
      p->ty[j] += o->qy[q];
      p->tz[j] += o->qz[q];
    }
    double ov = o->ov[q];
    maxov = ov > maxov ? ov : maxov;
    nwarn += ov > 0.03;
    ncont += 1;
  }
  acc[0] = maxov;
  acc[1] = nwarn;
  acc[2] = ncont;
}

/* ---- AVX-512 kernel: the scalar kernel above, eight contacts per iteration ---------
 * Same operations in the same order (no FMA), the particle records read whole and
 * transposed in registers (v_records), the pair indices and the history streamed
 * contiguously, results masked where not touching.
 * Compiled for AVX-512 whatever the build's -march and chosen at run time when the CPU
 * has it, so that every build gets the fast path and the same bits. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#include <immintrin.h>
#define ENG_AVX512_KERNEL 1
#define VT                __attribute__((target("avx512f,avx2"), optimize("fp-contract=off"))) static inline
typedef __m512d vd;
VT vd v_c(double c) { return _mm512_set1_pd(c); }
#define VADD      _mm512_add_pd
#define VSUB      _mm512_sub_pd
#define VMUL      _mm512_mul_pd
#define VDIV      _mm512_div_pd
#define VGT(a, b) _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ)
/* c ? a : b */
#define VSEL(c, a, b) _mm512_mask_blend_pd(c, b, a)

/* sincos_small of the scalar kernel, the same operations */
VT void v_sincos_small(vd phi, vd *sn, vd *omc)
{
  vd x = VMUL(phi, phi);
  vd s = VADD(v_c(-1.0 / 5040), VMUL(x, v_c(1.0 / 362880)));
  s = VADD(v_c(1.0 / 120), VMUL(x, s));
  s = VADD(v_c(-1.0 / 6), VMUL(x, s));
  s = VADD(v_c(1), VMUL(x, s));
  vd c = VADD(v_c(-1.0 / 20160), VMUL(x, v_c(1.0 / 1814400)));
  c = VADD(v_c(1.0 / 360), VMUL(x, c));
  c = VADD(v_c(-1.0 / 12), VMUL(x, c));
  c = VADD(v_c(1), VMUL(x, c));
  *sn = VMUL(phi, s);
  *omc = VMUL(VMUL(v_c(0.5), x), c);
}

/* The lanes of the large-angle branch of sincos_omc */
VT void v_sincos_large(vd phi, vd *sn, vd *omc)
{
  vd a = VMUL(v_c(0.5), phi);
  a = VSUB(a, VMUL(v_c(6.283185307179586),
                   _mm512_roundscale_pd(VMUL(a, v_c(0.15915494309189535)),
                                        _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC)));
  vd q = VMUL(v_c(0.125), a), q2 = VMUL(q, q);
  /* Horner from the inside out, exactly as the scalar expression nests */
  vd s = VADD(v_c(-1.0 / 39916800), VMUL(q2, v_c(1.0 / 6227020800.0)));
  s = VADD(v_c(1.0 / 362880), VMUL(q2, s));
  s = VADD(v_c(-1.0 / 5040), VMUL(q2, s));
  s = VADD(v_c(1.0 / 120), VMUL(q2, s));
  s = VADD(v_c(-1.0 / 6), VMUL(q2, s));
  s = VADD(v_c(1), VMUL(q2, s));
  s = VMUL(q, s);
  vd c = VADD(v_c(1.0 / 479001600), VMUL(q2, v_c(-1.0 / 87178291200.0)));
  c = VADD(v_c(-1.0 / 3628800), VMUL(q2, c));
  c = VADD(v_c(1.0 / 40320), VMUL(q2, c));
  c = VADD(v_c(-1.0 / 720), VMUL(q2, c));
  c = VADD(v_c(1.0 / 24), VMUL(q2, c));
  c = VADD(v_c(-0.5), VMUL(q2, c));
  c = VADD(v_c(1), VMUL(q2, c));
  for (int r = 0; r < 3; r++) {
    vd s2 = VMUL(VMUL(v_c(2), s), c);
    c = VMUL(VSUB(c, s), VADD(c, s));
    s = s2;
  }
  *sn = VMUL(VMUL(v_c(2), s), c);
  *omc = VMUL(VMUL(v_c(2), s), s);
}

/* a*b - c*d, in that order */
#define VCR(a, b, c, d) VSUB(VMUL(a, b), VMUL(c, d))

/* tangent() of the scalar kernel, the same operations */
VT vd v_tangent(vd nx, vd ny, vd nz, vd *vx, vd *vy, vd *vz, vd *l0)
{
  vd vn = VADD(VADD(VMUL(*vx, nx), VMUL(*vy, ny)), VMUL(*vz, nz));
  *l0 = VADD(VADD(VMUL(*vx, *vx), VMUL(*vy, *vy)), VMUL(*vz, *vz));
  *vx = VSUB(*vx, VMUL(vn, nx));
  *vy = VSUB(*vy, VMUL(vn, ny));
  *vz = VSUB(*vz, VMUL(vn, nz));
  return VADD(VADD(VMUL(*vx, *vx), VMUL(*vy, *vy)), VMUL(*vz, *vz));
}

/* The eleven kernel fields of the records of particles I[0..7], one vector per field:
 * each record is read with two contiguous loads (fields 0-7, then 8-11) and the 8 x 11
 * block transposed in registers, cheaper than eleven gathers on this hardware; the
 * values, hence the bits, are the same. */
VT void v_records(const double *R, const int *I, vd f[ENG_KR_WZ + 1])
{
  const double *r[8];
  for (int k = 0; k < 8; k++) r[k] = R + (size_t)I[k] * ENG_KR;
  vd t[8], u[8];
  for (int k = 0; k < 8; k += 2) {
    vd a = _mm512_loadu_pd(r[k]), b = _mm512_loadu_pd(r[k + 1]);
    t[k] = _mm512_unpacklo_pd(a, b);     /* fields 0 2 4 6 of k, k+1 */
    t[k + 1] = _mm512_unpackhi_pd(a, b); /* fields 1 3 5 7 */
  }
  u[0] = _mm512_shuffle_f64x2(t[0], t[2], 0x88); /* fields 0 4 of 0..3 */
  u[1] = _mm512_shuffle_f64x2(t[0], t[2], 0xDD); /* 2 6 */
  u[2] = _mm512_shuffle_f64x2(t[1], t[3], 0x88); /* 1 5 */
  u[3] = _mm512_shuffle_f64x2(t[1], t[3], 0xDD); /* 3 7 */
  u[4] = _mm512_shuffle_f64x2(t[4], t[6], 0x88);
  u[5] = _mm512_shuffle_f64x2(t[4], t[6], 0xDD);
  u[6] = _mm512_shuffle_f64x2(t[5], t[7], 0x88);
  u[7] = _mm512_shuffle_f64x2(t[5], t[7], 0xDD);
  f[0] = _mm512_shuffle_f64x2(u[0], u[4], 0x88);
  f[4] = _mm512_shuffle_f64x2(u[0], u[4], 0xDD);
  f[2] = _mm512_shuffle_f64x2(u[1], u[5], 0x88);
  f[6] = _mm512_shuffle_f64x2(u[1], u[5], 0xDD);
  f[1] = _mm512_shuffle_f64x2(u[2], u[6], 0x88);
  f[5] = _mm512_shuffle_f64x2(u[2], u[6], 0xDD);
  f[3] = _mm512_shuffle_f64x2(u[3], u[7], 0x88);
  f[7] = _mm512_shuffle_f64x2(u[3], u[7], 0xDD);
  /* fields 8-11 (w and padding): z_a = [0 | 2], z_b = [1 | 3], z_c = [4 | 6], z_d = [5 | 7]
   * so that the lane shuffle below leaves the particles in order 0..7 */
#define W4(k)    _mm512_castpd256_pd512(_mm256_loadu_pd(r[k] + ENG_KR_WX))
#define WP(k, l) _mm512_insertf64x4(W4(k), _mm256_loadu_pd(r[l] + ENG_KR_WX), 1)
  vd za = WP(0, 2), zb = WP(1, 3), zc = WP(4, 6), zd = WP(5, 7);
#undef WP
#undef W4
  vd lab = _mm512_unpacklo_pd(za, zb), lcd = _mm512_unpacklo_pd(zc, zd);
  vd hab = _mm512_unpackhi_pd(za, zb), hcd = _mm512_unpackhi_pd(zc, zd);
  f[ENG_KR_WX] = _mm512_shuffle_f64x2(lab, lcd, 0x88);
  f[ENG_KR_WZ] = _mm512_shuffle_f64x2(lab, lcd, 0xDD);
  f[ENG_KR_WY] = _mm512_shuffle_f64x2(hab, hcd, 0x88);
}

/* fp-contract=off: GCC implements these intrinsics as generic vector arithmetic and would
 * otherwise fuse mul + add into FMA, which the scalar kernel does not do */
__attribute__((target("avx512f,avx2"), optimize("fp-contract=off"))) static size_t
kernel_avx512(const eng_sim *restrict sim, const kparams *kp, size_t k0, size_t m,
              chunk_out *restrict o)
{
  const double *R = sim->kr;
  const int *I = (const int *)sim->pairs.i + k0, *J = (const int *)sim->pairs.j + k0;
  double *H[ENG_H_COUNT];
  for (int c = 0; c < ENG_H_COUNT; c++) H[c] = sim->pairs.h[c] + k0;
  const vd h = v_c(kp->h), kn = v_c(kp->kn), ks = v_c(kp->ks), mus = v_c(kp->mus);
  const vd mur = v_c(kp->mur), mut = v_c(kp->mut), beta = v_c(kp->beta);
  const vd cnc = v_c(kp->cnc), csc = v_c(kp->csc), zero = _mm512_setzero_pd();
  const vd half = v_c(0.5), one = v_c(1.0), mkn = v_c(-kp->kn);
  const vd iks = v_c(kp->iks), ikn = v_c(kp->ikn);
  const vd hh = VMUL(half, h), two_ks = VMUL(v_c(2), ks);
  const __m512i sign = _mm512_set1_epi64((long long)0x8000000000000000ull);
  size_t q = 0;
  for (; q + 8 <= m; q += 8) {
    vd fi[ENG_KR_WZ + 1], fj[ENG_KR_WZ + 1];
    v_records(R, I + q, fi);
    v_records(R, J + q, fj);
#define GI(f) fi[ENG_KR_##f]
#define GJ(f) fj[ENG_KR_##f]
#define GK(a) _mm512_loadu_pd((a) + q)
    vd rx = VSUB(GJ(X), GI(X)), ry = VSUB(GJ(Y), GI(Y)), rz = VSUB(GJ(Z), GI(Z));
    vd d2 = VADD(VADD(VMUL(rx, rx), VMUL(ry, ry)), VMUL(rz, rz));
    vd si = GI(S), sj = GJ(S), ssum = VADD(si, sj);
    __mmask8 touch = _mm512_cmp_pd_mask(d2, VMUL(ssum, ssum), _CMP_LT_OQ);
    vd d = _mm512_sqrt_pd(d2), smin = _mm512_min_pd(si, sj), ims = VADD(GI(IM), GJ(IM));
    vd lpd = VMUL(half, VADD(VSUB(VMUL(si, si), VMUL(sj, sj)), d2)), lnd = VSUB(d2, lpd);
    vd ds = VMUL(d, ssum), mp = VMUL(smin, ims), pp = _mm512_abs_pd(VMUL(lpd, lnd));
    vd g = VMUL(VMUL(ds, mp), pp);
    vd rg = VDIV(one, VSEL(VGT(g, zero), g, one));
    vd invd = VMUL(VMUL(VMUL(ssum, mp), pp), rg);
    vd nx = VMUL(rx, invd), ny = VMUL(ry, invd), nz = VMUL(rz, invd);
    vd xo = VSUB(ssum, d);
    vd lp = VMUL(lpd, invd), ln = VSUB(d, lp);
    vd smu = _mm512_sqrt_pd(VMUL(VMUL(VMUL(ds, smin), pp), rg));
    vd cn = VMUL(cnc, smu), cs = VMUL(csc, smu);
    vd wix = GI(WX), wiy = GI(WY), wiz = GI(WZ);
    vd wjx = GJ(WX), wjy = GJ(WY), wjz = GJ(WZ);
    vd ux = VSUB(VSUB(VSUB(GJ(VX), GI(VX)), VMUL(lp, VCR(wiy, nz, wiz, ny))),
                 VMUL(ln, VCR(wjy, nz, wjz, ny)));
    vd uy = VSUB(VSUB(VSUB(GJ(VY), GI(VY)), VMUL(lp, VCR(wiz, nx, wix, nz))),
                 VMUL(ln, VCR(wjz, nx, wjx, nz)));
    vd uz = VSUB(VSUB(VSUB(GJ(VZ), GI(VZ)), VMUL(lp, VCR(wix, ny, wiy, nx))),
                 VMUL(ln, VCR(wjx, ny, wjy, nx)));
    vd un = VADD(VADD(VMUL(ux, nx), VMUL(uy, ny)), VMUL(uz, nz));
    vd utx = VSUB(ux, VMUL(un, nx)), uty = VSUB(uy, VMUL(un, ny)), utz = VSUB(uz, VMUL(un, nz));
    vd sx = GK(H[ENG_H_SX]), sy = GK(H[ENG_H_SY]), sz = GK(H[ENG_H_SZ]);
    vd tx = GK(H[ENG_H_RX]), ty = GK(H[ENG_H_RY]), tz = GK(H[ENG_H_RZ]), tt = GK(H[ENG_H_TT]);
    vd ox = GK(H[ENG_H_NX]), oy = GK(H[ENG_H_NY]), oz = GK(H[ENG_H_NZ]);
    __mmask8 was = VGT(VADD(VADD(VMUL(ox, ox), VMUL(oy, oy)), VMUL(oz, oz)), zero);
    ox = VSEL(was, ox, nx);
    oy = VSEL(was, oy, ny);
    oz = VSEL(was, oz, nz);
    vd bx = VADD(ox, nx), by = VADD(oy, ny), bz = VADD(oz, nz);
    vd ib = VDIV(one, _mm512_sqrt_pd(VADD(VADD(VMUL(bx, bx), VMUL(by, by)), VMUL(bz, bz))));
    bx = VMUL(bx, ib);
    by = VMUL(by, ib);
    bz = VMUL(bz, ib);
    vd phi = VMUL(hh, VADD(VADD(VMUL(VADD(wix, wjx), bx), VMUL(VADD(wiy, wjy), by)),
                           VMUL(VADD(wiz, wjz), bz)));
    vd sn, omc;
    __mmask8 small = _mm512_cmp_pd_mask(_mm512_abs_pd(phi), v_c(SMALL_PHI), _CMP_LE_OQ);
    v_sincos_small(phi, &sn, &omc);
    if (small != 0xFF) { /* some lane turns by more (or is NaN): the reduced series there */
      vd sl, ol;
      v_sincos_large(phi, &sl, &ol);
      sn = VSEL(small, sn, sl);
      omc = VSEL(small, omc, ol);
    }
    vd cx = VCR(by, sz, bz, sy), cy = VCR(bz, sx, bx, sz), cz = VCR(bx, sy, by, sx);
    vd ex = VCR(by, cz, bz, cy), ey = VCR(bz, cx, bx, cz), ez = VCR(bx, cy, by, cx);
    sx = VADD(sx, VADD(VMUL(sn, cx), VMUL(omc, ex)));
    sy = VADD(sy, VADD(VMUL(sn, cy), VMUL(omc, ey)));
    sz = VADD(sz, VADD(VMUL(sn, cz), VMUL(omc, ez)));
    cx = VCR(by, tz, bz, ty);
    cy = VCR(bz, tx, bx, tz);
    cz = VCR(bx, ty, by, tx);
    ex = VCR(by, cz, bz, cy);
    ey = VCR(bz, cx, bx, cz);
    ez = VCR(bx, cy, by, cx);
    tx = VADD(tx, VADD(VMUL(sn, cx), VMUL(omc, ex)));
    ty = VADD(ty, VADD(VMUL(sn, cy), VMUL(omc, ey)));
    tz = VADD(tz, VADD(VMUL(sn, cz), VMUL(omc, ez)));
    vd ax = VCR(oy, nz, oz, ny), ay = VCR(oz, nx, ox, nz), az = VCR(ox, ny, oy, nx);
    vd cc = VADD(VADD(VMUL(ox, nx), VMUL(oy, ny)), VMUL(oz, nz)), ic = VMUL(VMUL(v_c(2), ib), ib);
    vd av = VMUL(VADD(VADD(VMUL(ax, sx), VMUL(ay, sy)), VMUL(az, sz)), ic);
    vd s2x = VADD(VADD(VMUL(cc, sx), VCR(ay, sz, az, sy)), VMUL(av, ax));
    vd s2y = VADD(VADD(VMUL(cc, sy), VCR(az, sx, ax, sz)), VMUL(av, ay));
    vd s2z = VADD(VADD(VMUL(cc, sz), VCR(ax, sy, ay, sx)), VMUL(av, az));
    av = VMUL(VADD(VADD(VMUL(ax, tx), VMUL(ay, ty)), VMUL(az, tz)), ic);
    vd t2x = VADD(VADD(VMUL(cc, tx), VCR(ay, tz, az, ty)), VMUL(av, ax));
    vd t2y = VADD(VADD(VMUL(cc, ty), VCR(az, tx, ax, tz)), VMUL(av, ay));
    vd t2z = VADD(VADD(VMUL(cc, tz), VCR(ax, ty, ay, tx)), VMUL(av, az));
    vd l0s, l0t, l1s = v_tangent(nx, ny, nz, &s2x, &s2y, &s2z, &l0s);
    vd l1t = v_tangent(nx, ny, nz, &t2x, &t2y, &t2z, &l0t);
    vd b = VMUL(VMUL(VMUL(beta, si), sj), VMUL(VMUL(VMUL(d, mp), pp), rg)), b2 = VMUL(b, b);
    const vd tiny = v_c(LTINY);
    __mmask8 ks_on = VGT(l1s, tiny), kt_on = VGT(l1t, tiny);
    vd Ls = VSEL(ks_on, l1s, one), Lt = VSEL(kt_on, l1t, one), B2 = VSEL(VGT(b2, tiny), b2, one);
    vd rr = VDIV(one, VMUL(VMUL(Ls, Lt), B2));
    vd scs = VSEL(ks_on, _mm512_sqrt_pd(VMUL(l0s, VMUL(VMUL(Lt, B2), rr))), one);
    vd sct = VSEL(kt_on, _mm512_sqrt_pd(VMUL(l0t, VMUL(VMUL(Ls, B2), rr))), one);
    vd ib2 = VMUL(VMUL(Ls, Lt), rr);
    s2x = VMUL(s2x, scs);
    s2y = VMUL(s2y, scs);
    s2z = VMUL(s2z, scs);
    t2x = VMUL(t2x, sct);
    t2y = VMUL(t2y, sct);
    t2z = VMUL(t2z, sct);
    sx = VADD(s2x, VMUL(utx, h));
    sy = VADD(s2y, VMUL(uty, h));
    sz = VADD(s2z, VMUL(utz, h));
    vd fnm = VADD(VMUL(mkn, xo), VMUL(cn, un)), mfn = VSUB(zero, fnm);
    vd fc = VSEL(VGT(mfn, zero), mfn, zero);
    vd cux = VMUL(cs, utx), cuy = VMUL(cs, uty), cuz = VMUL(cs, utz);
    vd ftx = VADD(VMUL(ks, sx), cux), fty = VADD(VMUL(ks, sy), cuy), ftz = VADD(VMUL(ks, sz), cuz);
    vd lim = VMUL(mus, fc), lim2 = VMUL(lim, lim);
    vd f2 = VADD(VADD(VMUL(ftx, ftx), VMUL(fty, fty)), VMUL(ftz, ftz));
    __mmask8 slip = VGT(f2, lim2);
    vd fsc = VDIV(lim, _mm512_sqrt_pd(VSEL(slip, f2, one)));
    vd sk = VSEL(VGT(VADD(VADD(VMUL(cux, cux), VMUL(cuy, cuy)), VMUL(cuz, cuz)), lim2), zero, iks);
    ftx = VSEL(slip, VMUL(fsc, ftx), ftx);
    fty = VSEL(slip, VMUL(fsc, fty), fty);
    ftz = VSEL(slip, VMUL(fsc, ftz), ftz);
    sx = VSEL(slip, VMUL(VSUB(ftx, cux), sk), sx);
    sy = VSEL(slip, VMUL(VSUB(fty, cuy), sk), sy);
    sz = VSEL(slip, VMUL(VSUB(ftz, cuz), sk), sz);
    vd mx = VCR(ny, ftz, nz, fty), my = VCR(nz, ftx, nx, ftz), mz = VCR(nx, fty, ny, ftx);
    vd dwx = VSUB(wjx, wix), dwy = VSUB(wjy, wiy), dwz = VSUB(wjz, wiz);
    vd wtw = VADD(VADD(VMUL(nx, dwx), VMUL(ny, dwy)), VMUL(nz, dwz));
    vd cr = VMUL(VMUL(half, VSUB(ln, lp)), VMUL(d2, VMUL(VMUL(ds, mp), rg)));
    cr = _mm512_castsi512_pd(_mm512_xor_si512(
        _mm512_castpd_si512(cr),
        _mm512_maskz_mov_epi64(_mm512_cmp_pd_mask(VMUL(lpd, lnd), zero, _CMP_LT_OQ), sign)));
    vd wrx = VADD(VSUB(dwx, VMUL(wtw, nx)), VMUL(cr, VCR(ny, uz, nz, uy)));
    vd wry = VADD(VSUB(dwy, VMUL(wtw, ny)), VMUL(cr, VCR(nz, ux, nx, uz)));
    vd wrz = VADD(VSUB(dwz, VMUL(wtw, nz)), VMUL(cr, VCR(nx, uy, ny, ux)));
    vd kroll = VMUL(kn, b2), croll = VMUL(cn, b2), ktw = VMUL(two_ks, b2);
    vd ctw = VMUL(VMUL(v_c(2), cs), b2);
    tx = VADD(t2x, VMUL(wrx, h));
    ty = VADD(t2y, VMUL(wry, h));
    tz = VADD(t2z, VMUL(wrz, h));
    vd cwx = VMUL(croll, wrx), cwy = VMUL(croll, wry), cwz = VMUL(croll, wrz);
    vd mrx = VADD(VMUL(kroll, tx), cwx), mry = VADD(VMUL(kroll, ty), cwy);
    vd mrz = VADD(VMUL(kroll, tz), cwz);
    vd mrmax = VMUL(VMUL(mur, b), fc), mrmax2 = VMUL(mrmax, mrmax);
    vd m2 = VADD(VADD(VMUL(mrx, mrx), VMUL(mry, mry)), VMUL(mrz, mrz));
    __mmask8 rslip = VGT(m2, mrmax2);
    vd rsc = VDIV(mrmax, _mm512_sqrt_pd(VSEL(rslip, m2, one)));
    vd rk = VSEL(VGT(VADD(VADD(VMUL(cwx, cwx), VMUL(cwy, cwy)), VMUL(cwz, cwz)), mrmax2), zero,
                 VMUL(ikn, ib2));
    mrx = VSEL(rslip, VMUL(rsc, mrx), mrx);
    mry = VSEL(rslip, VMUL(rsc, mry), mry);
    mrz = VSEL(rslip, VMUL(rsc, mrz), mrz);
    tx = VSEL(rslip, VMUL(VSUB(mrx, cwx), rk), tx);
    ty = VSEL(rslip, VMUL(VSUB(mry, cwy), rk), ty);
    tz = VSEL(rslip, VMUL(VSUB(mrz, cwz), rk), tz);
    tt = VADD(tt, VMUL(wtw, h));
    vd ctu = VMUL(ctw, wtw), mtt = VADD(VMUL(ktw, tt), ctu);
    vd mtmax = VMUL(VMUL(VMUL(mut, mus), b), fc);
    __mmask8 tslip = VGT(_mm512_abs_pd(mtt), mtmax);
    vd tk = VSEL(VGT(_mm512_abs_pd(ctu), mtmax), zero, VMUL(VMUL(half, iks), ib2));
    vd csgn =
        _mm512_castsi512_pd(_mm512_or_si512(_mm512_andnot_si512(sign, _mm512_castpd_si512(mtmax)),
                                            _mm512_and_si512(sign, _mm512_castpd_si512(mtt))));
    vd mt = VSEL(tslip, csgn, mtt);
    tt = VSEL(tslip, VMUL(VSUB(mt, ctu), tk), tt);
    vd Mx = VADD(mrx, VMUL(mt, nx)), My = VADD(mry, VMUL(mt, ny)), Mz = VADD(mrz, VMUL(mt, nz));
#define ST(a, v) _mm512_storeu_pd(a, _mm512_maskz_mov_pd(touch, v))
    ST(o->fx + q, VADD(VMUL(fnm, nx), ftx));
    ST(o->fy + q, VADD(VMUL(fnm, ny), fty));
    ST(o->fz + q, VADD(VMUL(fnm, nz), ftz));
    ST(o->px + q, VADD(VMUL(lp, mx), Mx));
    ST(o->py + q, VADD(VMUL(lp, my), My));
    ST(o->pz + q, VADD(VMUL(lp, mz), Mz));
    ST(o->qx + q, VSUB(VMUL(ln, mx), Mx));
    ST(o->qy + q, VSUB(VMUL(ln, my), My));
    ST(o->qz + q, VSUB(VMUL(ln, mz), Mz));
    _mm512_storeu_pd(o->ov + q,
                     VSEL(touch, VMUL(xo, VMUL(VMUL(VMUL(ds, ims), pp), rg)), v_c(-1.0)));
/* history: lanes neither touching now nor live before are zero already: not rewritten */
#define SK(a, v)                                                                                   \
  _mm512_mask_storeu_pd((a) + q, (__mmask8)(touch | was), _mm512_maskz_mov_pd(touch, v))
    SK(H[ENG_H_SX], sx);
    SK(H[ENG_H_SY], sy);
    SK(H[ENG_H_SZ], sz);
    SK(H[ENG_H_RX], tx);
    SK(H[ENG_H_RY], ty);
    SK(H[ENG_H_RZ], tz);
    SK(H[ENG_H_TT], tt);
    SK(H[ENG_H_NX], nx);
    SK(H[ENG_H_NY], ny);
    SK(H[ENG_H_NZ], nz);
#undef SK
#undef ST
#undef GI
#undef GJ
#undef GK
  }
  return q;
}

int eng_contact_simd_available(void)
{
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx2");
}
#else
int eng_contact_simd_available(void) { return 0; }
#endif

/* External fast forces: m g and the central pull m c towards the origin. The + 0.0
 * turns a -0 into +0, so that adding the +0 of non-touching listed pairs never changes
 * a bit (skin independence). */
static inline void external_one(eng_sim *sim, size_t i)
{
  eng_particles *p = &sim->p;
  const double gx = sim->cfg.g[0], gy = sim->cfg.g[1], gz = sim->cfg.g[2];
  const double c = sim->cfg.central_pull;
  double r2 = p->x[i] * p->x[i] + p->y[i] * p->y[i] + p->z[i] * p->z[i];
  double pull = c / (sqrt(r2) + (r2 == 0)); /* 0 at the origin without dividing by 0 */
  double m = p->m[i];
  p->fx[i] = m * (gx - pull * p->x[i]) + 0.0;
  p->fy[i] = m * (gy - pull * p->y[i]) + 0.0;
  p->fz[i] = m * (gz - pull * p->z[i]) + 0.0;
  p->tx[i] = 0.0;
  p->ty[i] = 0.0;
  p->tz[i] = 0.0;
}

/* ---- the sum over threads ------------------------------------------------------------
 * The serial sum adds, to each particle x, the external force, then the share of every
 * pair (a, x) (a < x: all in rows before x's, in list order), then the sum of its own
 * row. Thread t takes the rows of particles part[t] .. part[t+1] - 1 (about equal pair
 * counts) and runs exactly that serial sum over them: its own particles get their
 * external force, then its chunks in list order. A particle x whose pairs all lie in
 * its own thread's rows therefore gets the serial sum's operations in the serial order.
 * The others, the boundary particles (some pair (a, x) in another thread's rows: a
 * surface of the particle range along the space-filling curve), are deferred: the pairs
 * naming one as j keep their outputs in po, its row sum is kept in rsum, and after a
 * barrier its owner adds them in the serial order (external force, the pairs (a, x) in
 * list order, its row sum). The same bits for any thread count and one barrier per
 * evaluation; one thread runs the serial sum directly (no lists). */
enum { PO_FX, PO_FY, PO_FZ, PO_QX, PO_QY, PO_QZ, PO_COUNT };

void eng_contact_free(eng_sim *sim)
{
  void **a[] = {(void **)&sim->rstart, (void **)&sim->bnd,   (void **)&sim->rsum,
                (void **)&sim->bstart, (void **)&sim->blist, (void **)&sim->bpair,
                (void **)&sim->bslot,  (void **)&sim->po};
  for (size_t k = 0; k < sizeof a / sizeof a[0]; k++) {
    free(*a[k]);
    *a[k] = NULL;
  }
  sim->tl_ncap = sim->tl_pcap = 0;
  sim->tl_rebuilds = -1;
}

static int grow(void **a, size_t n, size_t size)
{
  void *v = realloc(*a, n * size);
  if (!v) return -1;
  *a = v;
  return 0;
}

static int sum_reserve(eng_sim *sim, size_t n, size_t pcap)
{
  if (sim->tl_ncap < n) {
    sim->tl_ncap = 0;
    if (grow((void **)&sim->rstart, n + 1, sizeof *sim->rstart) ||
        grow((void **)&sim->bnd, n, sizeof *sim->bnd) ||
        grow((void **)&sim->rsum, 6 * n, sizeof *sim->rsum) ||
        grow((void **)&sim->bstart, n + 2, sizeof *sim->bstart) ||
        grow((void **)&sim->blist, n, sizeof *sim->blist))
      return -1;
    sim->tl_ncap = n;
  }
  if (sim->tl_pcap < pcap) {
    sim->tl_pcap = 0;
    if (grow((void **)&sim->bpair, pcap, sizeof *sim->bpair) ||
        grow((void **)&sim->bslot, pcap, sizeof *sim->bslot) ||
        grow((void **)&sim->po, PO_COUNT * pcap, sizeof *sim->po))
      return -1;
    sim->tl_pcap = pcap;
  }
  return 0;
}

/* The threads' row ranges, the boundary particles and their pairs for the current list
 * (rebuilt when the list or the thread count changed); -1 when out of memory. */
static int sum_lists(eng_sim *sim)
{
  const eng_pairs *pr = &sim->pairs;
  const size_t n = sim->p.n, np = pr->n;
  const int T = sim->nthreads;
  if (sim->tl_rebuilds == sim->n_rebuilds && sim->tl_n == np && sim->tl_nn == n &&
      sim->tl_threads == T)
    return 0;
  if (sum_reserve(sim, n, pr->cap ? pr->cap : 1)) return -1;
  uint32_t *rs = sim->rstart;
  memset(rs, 0, (n + 1) * sizeof *rs);
  for (size_t k = 0; k < np; k++) rs[pr->i[k] + 1]++;
  for (size_t i = 0; i < n; i++) rs[i + 1] += rs[i];
  /* part[t]: the first particle whose row starts at or after t np / T */
  size_t x = 0;
  for (int t = 0; t < T; t++) {
    size_t want = np * (size_t)t / (size_t)T;
    while (x < n && rs[x] < want) x++;
    sim->part[t] = (uint32_t)x;
  }
  sim->part[T] = (uint32_t)n;
  /* boundary: named as j by a pair of another thread's rows (rows of a < x come first) */
  uint8_t *bnd = sim->bnd;
  memset(bnd, 0, n);
  for (int t = 0; t + 1 < T; t++)
    for (size_t k = rs[sim->part[t]]; k < rs[sim->part[t + 1]]; k++)
      bnd[pr->j[k]] |= pr->j[k] >= sim->part[t + 1];
  size_t nbp = 0, nb = 0;
  uint32_t *bs = sim->bstart;
  memset(bs, 0, (n + 2) * sizeof *bs);
  for (size_t k = 0; k < np; k++)
    if (bnd[pr->j[k]]) {
      sim->bpair[nbp++] = (uint32_t)k;
      bs[pr->j[k] + 2]++;
    }
  for (size_t i = 0; i < n; i++) bs[i + 2] += bs[i + 1];
  for (size_t s = 0; s < nbp; s++) sim->bslot[bs[pr->j[sim->bpair[s]] + 1]++] = (uint32_t)s;
  /* bs[x] .. bs[x + 1] are now x's slots, in list order */
  for (size_t i = 0; i < n; i++)
    if (bnd[i]) sim->blist[nb++] = (uint32_t)i;
  size_t s = 0, b = 0;
  for (int t = 0; t <= T; t++) {
    uint32_t k0 = t < T ? rs[sim->part[t]] : (uint32_t)np;
    while (s < nbp && sim->bpair[s] < k0) s++;
    while (b < nb && sim->blist[b] < sim->part[t]) b++;
    sim->bpfirst[t] = (uint32_t)s;
    sim->bfirst[t] = (uint32_t)b;
  }
  sim->nbp = nbp;
  sim->tl_rebuilds = sim->n_rebuilds;
  sim->tl_n = np;
  sim->tl_nn = n;
  sim->tl_threads = T;
  return 0;
}

/* The kernels of pairs k0 .. k0 + m - 1 into o (the rest of a chunk after the SIMD kernel,
 * < 8 pairs, in the scalar one). */
static void chunk_kernel(const eng_sim *sim, const kparams *kp, int simd, size_t k0, size_t m,
                         chunk_out *o)
{
  (void)simd;
#ifdef ENG_AVX512_KERNEL
  size_t q0 = simd ? kernel_avx512(sim, kp, k0, m, o) : 0;
#else
  size_t q0 = 0;
#endif
  kernel(sim, kp, k0, q0, m, o);
}

/* Thread t's part of the sum: its particles' external forces, then its rows' chunks in
 * list order; the boundary pairs' outputs into po. acc: max overlap, warnings, contacts. */
static void sum_rows(eng_sim *sim, const kparams *kp, int simd, int t, double acc[3])
{
  const uint32_t x0 = sim->part[t], x1 = sim->part[t + 1];
  const size_t kb = sim->rstart[x0], k1 = sim->rstart[x1];
  for (size_t x = x0; x < x1; x++) external_one(sim, x);
  for (uint32_t b = sim->bfirst[t]; b < sim->bfirst[t + 1]; b++)
    memset(sim->rsum + 6 * (size_t)sim->blist[b], 0, 6 * sizeof(double));
  const uint32_t *bp = sim->bpair;
  size_t s = sim->bpfirst[t], s1 = sim->bpfirst[t + 1];
  chunk_out o;
  row_acc row = {0, 0, 0, 0, 0, 0, 0, 0};
  for (size_t k0 = kb; k0 < k1; k0 += CHUNK) {
    size_t m = k1 - k0 < CHUNK ? k1 - k0 : CHUNK;
    chunk_kernel(sim, kp, simd, k0, m, &o);
    for (; s < s1 && bp[s] < k0 + m; s++) {
      size_t q = bp[s] - k0;
      double *r = sim->po + s * PO_COUNT;
      r[PO_FX] = o.fx[q];
      r[PO_FY] = o.fy[q];
      r[PO_FZ] = o.fz[q];
      r[PO_QX] = o.qx[q];
      r[PO_QY] = o.qy[q];
      r[PO_QZ] = o.qz[q];
    }
    scatter(sim, sim->bnd, k0, m, &o, acc, &row);
  }
  row_flush(sim, sim->bnd, &row);
}

/* Thread t's boundary particles, after every thread's rows: the pairs naming each as j in
 * list order, then its row sum. */
static void sum_boundary(eng_sim *sim, int t)
{
  eng_particles *p = &sim->p;
  const uint32_t *bs = sim->bstart, *sl = sim->bslot;
  for (uint32_t b = sim->bfirst[t]; b < sim->bfirst[t + 1]; b++) {
    uint32_t x = sim->blist[b];
    double f[6] = {p->fx[x], p->fy[x], p->fz[x], p->tx[x], p->ty[x], p->tz[x]};
    for (uint32_t u = bs[x]; u < bs[x + 1]; u++) {
      const double *po = sim->po + (size_t)sl[u] * PO_COUNT;
      for (int c = 0; c < 3; c++) f[c] -= po[PO_FX + c];
      for (int c = 0; c < 3; c++) f[3 + c] += po[PO_QX + c];
    }
    const double *r = sim->rsum + 6 * (size_t)x;
    for (int c = 0; c < 6; c++) f[c] += r[c];
    p->fx[x] = f[0];
    p->fy[x] = f[1];
    p->fz[x] = f[2];
    p->tx[x] = f[3];
    p->ty[x] = f[4];
    p->tz[x] = f[5];
  }
}

/* Every thread's rows, a barrier, every thread's boundary particles; a team smaller than
 * the partition (a thread limit) takes several parts each, the same bits. */
static void sum_threads(eng_sim *sim, const kparams *kp, int simd, double acc[3])
{
  const int T = sim->nthreads;
  double part_acc[ENG_MAX_THREADS][3];
  for (int t = 0; t < T; t++) part_acc[t][0] = part_acc[t][1] = part_acc[t][2] = 0;
#ifdef _OPENMP
#pragma omp parallel num_threads(T) if (T > 1)
#endif
  {
#ifdef _OPENMP
    int me = omp_get_thread_num(), nt = omp_get_num_threads();
#else
    int me = 0, nt = 1;
#endif
    for (int t = me; t < T; t += nt) sum_rows(sim, kp, simd, t, part_acc[t]);
#ifdef _OPENMP
#pragma omp barrier
#endif
    for (int t = me; t < T; t += nt) sum_boundary(sim, t);
  }
  for (int t = 0; t < T; t++) {
    acc[0] = part_acc[t][0] > acc[0] ? part_acc[t][0] : acc[0];
    acc[1] += part_acc[t][1];
    acc[2] += part_acc[t][2];
  }
}

void eng_contact_forces(eng_sim *sim)
{
  const eng_material *mt = &sim->cfg.mat;
  kparams kp = {sim->cfg.h,
                mt->k_n,
                mt->k_s,
                mt->mu_s,
                mt->mu_r,
                mt->mu_t,
                mt->beta,
                sim->cn_coef,
                sim->cs_coef,
                mt->k_s > 0 ? 1.0 / mt->k_s : 0.0,
                mt->k_n > 0 ? 1.0 / mt->k_n : 0.0};
  double acc[3] = {0, 0, 0};
  int simd = sim->simd && sim->p.n < ((size_t)1 << 27); /* int32 index view */
  if (sim->nthreads > 1 && sum_lists(sim) == 0) {
    sum_threads(sim, &kp, simd, acc);
  } else { /* one thread (or no memory for the thread lists): the serial sum itself */
    chunk_out o;
    row_acc row = {0, 0, 0, 0, 0, 0, 0, 0};
    size_t np = sim->pairs.n;
    for (size_t i = 0; i < sim->p.n; i++) external_one(sim, i);
    for (size_t k0 = 0; k0 < np; k0 += CHUNK) {
      size_t m = np - k0 < CHUNK ? np - k0 : CHUNK;
      chunk_kernel(sim, &kp, simd, k0, m, &o);
      scatter(sim, NULL, k0, m, &o, acc, &row);
    }
    row_flush(sim, NULL, &row);
  }
  sim->last_max_ov = acc[0];
  if (acc[0] > sim->max_ov) sim->max_ov = acc[0];
  sim->n_warn += (long)acc[1];
  sim->n_contacts = (size_t)acc[2];
}

double eng_contact_spring_energy(const eng_sim *sim)
{
  const eng_particles *p = &sim->p;
  const eng_pairs *pr = &sim->pairs;
  const eng_material *mt = &sim->cfg.mat;
  double e = 0;
  for (size_t k = 0; k < pr->n; k++) {
    uint32_t i = pr->i[k], j = pr->j[k];
    double rx = p->x[j] - p->x[i], ry = p->y[j] - p->y[i], rz = p->z[j] - p->z[i];
    double d = sqrt(rx * rx + ry * ry + rz * rz), xo = p->s[i] + p->s[j] - d;
    if (xo <= 0) continue;
    double b = mt->beta * p->s[i] * p->s[j] / (p->s[i] + p->s[j]), b2 = b * b;
    const double *const *hh = (const double *const *)pr->h;
    double s2 = hh[ENG_H_SX][k] * hh[ENG_H_SX][k] + hh[ENG_H_SY][k] * hh[ENG_H_SY][k] +
                hh[ENG_H_SZ][k] * hh[ENG_H_SZ][k];
    double r2 = hh[ENG_H_RX][k] * hh[ENG_H_RX][k] + hh[ENG_H_RY][k] * hh[ENG_H_RY][k] +
                hh[ENG_H_RZ][k] * hh[ENG_H_RZ][k];
    double t2 = hh[ENG_H_TT][k] * hh[ENG_H_TT][k];
    e += 0.5 * mt->k_n * xo * xo + 0.5 * mt->k_s * s2 + 0.5 * mt->k_n * b2 * r2 +
         0.5 * 2 * mt->k_s * b2 * t2;
  }
  return e;
}
