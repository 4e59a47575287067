/* HPIPM's side of the Riccati size sweep (`ocp_solvers/examples/lqr_sweep.rs`): one
 * `d_ocp_qp_ipm_solve` on seeded random strictly convex LQ problems with no inequality
 * constraints, T = 32 stages, x0 eliminated. Without constraints the solver takes its
 * unconstrained branch: one Riccati factorisation and solve (`ws->iter` stays 0).
 *
 * The problem is the construction of `LqrModel::random` (`ocp_models/src/lqr.rs`) and of
 * `lqr_problem` in `benches/crocoddyl_sweep.py`, with other random numbers (splitmix64, seed 42,
 * uniform in [-1, 1)):
 *   A = 0.95 I + 0.1/sqrt(nx) G,  B = G,  Q = I + GᵀG/nx,  R = I + GᵀG/nu,
 *   N = 0.1/sqrt(nx nu) G,  f = 0.1 g,  q = g,  r = g,  x0_i = (7 i mod 5) - 2,
 *   cost  sum_k ½xᵀQx + ½uᵀRu + xᵀNu + qᵀx + rᵀu  (k < T),  ½xᵀQx + qᵀx  (k = T),
 *   dynamics x+ = A x + B u + f.
 * HPIPM's form: S = Nᵀ (nu × nx, cost uᵀSx); stage 0 has nx = 0, b0 = A x0 + f, r0 = r + Nᵀx0
 * (its x-only cost terms are a constant and dropped); stage T has nu = 0.
 *
 *   hpipm_sweep [--batches N]   one JSON line per case: min and mean µs per solve over batches
 *                               of ~2 ms, the cases alternated batch by batch
 *   hpipm_sweep --check         one JSON line per case: HPIPM's status and iteration count, the
 *                               KKT residuals of its solution computed here in plain loops, HPIPM's
 *                               own residuals, and all controls (for a dense solve elsewhere)
 *
 * Built by `ocp_solvers/benches/hpipm_sweep.py` (gcc -O3 -march=native, the headers and
 * libraries of the `comma-deps-acados` wheel).
 */

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <blasfeo_target.h>
#include <hpipm_d_ocp_qp.h>
#include <hpipm_d_ocp_qp_dim.h>
#include <hpipm_d_ocp_qp_ipm.h>
#include <hpipm_d_ocp_qp_sol.h>

#define T 32
#define NCASES 8
static const int CASES[NCASES][2] = {{4, 2}, {8, 4}, {12, 12}, {20, 12}, {21, 6}, {30, 10}, {36, 12}, {48, 16}};

static const char *blasfeo_target(void)
{
#if defined(TARGET_X64_INTEL_SKYLAKE_X)
	return "X64_INTEL_SKYLAKE_X";
#elif defined(TARGET_X64_INTEL_HASWELL)
	return "X64_INTEL_HASWELL";
#elif defined(TARGET_X64_INTEL_SANDY_BRIDGE)
	return "X64_INTEL_SANDY_BRIDGE";
#elif defined(TARGET_X64_INTEL_CORE)
	return "X64_INTEL_CORE";
#elif defined(TARGET_X64_AMD_BULLDOZER)
	return "X64_AMD_BULLDOZER";
#elif defined(TARGET_GENERIC)
	return "GENERIC";
#else
	return "unknown";
#endif
}

/* ---- data ---------------------------------------------------------------------------------- */

static uint64_t rng_state;

/* splitmix64, the top 53 bits as a double in [0, 1), mapped to [-1, 1) */
static double uniform(void)
{
	uint64_t z = (rng_state += 0x9e3779b97f4a7c15ULL);
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
	z ^= z >> 31;
	return (double)(z >> 11) * 0x1.0p-53 * 2.0 - 1.0;
}

/* an r × c matrix of uniform entries, column-major */
static double *g(int r, int c)
{
	double *m = malloc(sizeof(double) * (r * c > 0 ? r * c : 1));
	for (int j = 0; j < c; j++)
		for (int i = 0; i < r; i++)
			m[i + j * r] = uniform();
	return m;
}

/* I + GᵀG/n for an n × n G, symmetrised exactly */
static double *spd(int n)
{
	double *gm = g(n, n), *m = malloc(sizeof(double) * n * n);
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++) {
			double s = 0.0;
			for (int k = 0; k < n; k++)
				s += gm[k + i * n] * gm[k + j * n];
			m[i + j * n] = (i == j ? 1.0 : 0.0) + s / n;
		}
	for (int j = 0; j < n; j++)
		for (int i = 0; i < j; i++) {
			double s = 0.5 * (m[i + j * n] + m[j + i * n]);
			m[i + j * n] = m[j + i * n] = s;
		}
	free(gm);
	return m;
}

struct lqr {
	int nx, nu;
	double *a, *b, *q, *r, *n, *s, *f, *qv, *rv, *x0, *b0, *r0;
};

static void lqr_random(struct lqr *p, int nx, int nu, uint64_t seed)
{
	rng_state = seed;
	p->nx = nx;
	p->nu = nu;
	p->a = g(nx, nx);
	for (int i = 0; i < nx * nx; i++)
		p->a[i] *= 0.1 / sqrt((double)nx);
	for (int i = 0; i < nx; i++)
		p->a[i + i * nx] += 0.95;
	p->b = g(nx, nu);
	p->q = spd(nx);
	p->r = spd(nu);
	p->n = g(nx, nu);
	for (int i = 0; i < nx * nu; i++)
		p->n[i] *= 0.1 / sqrt((double)(nx * nu));
	p->f = g(nx, 1);
	for (int i = 0; i < nx; i++)
		p->f[i] *= 0.1;
	p->qv = g(nx, 1);
	p->rv = g(nu, 1);
	/* S = Nᵀ, nu × nx column-major */
	p->s = malloc(sizeof(double) * nu * nx);
	for (int j = 0; j < nx; j++)
		for (int i = 0; i < nu; i++)
			p->s[i + j * nu] = p->n[j + i * nx];
	p->x0 = malloc(sizeof(double) * nx);
	for (int i = 0; i < nx; i++)
		p->x0[i] = (double)((i * 7) % 5) - 2.0;
	/* x0 eliminated: b0 = A x0 + f, r0 = r + Nᵀ x0 */
	p->b0 = malloc(sizeof(double) * nx);
	for (int i = 0; i < nx; i++) {
		double s = p->f[i];
		for (int j = 0; j < nx; j++)
			s += p->a[i + j * nx] * p->x0[j];
		p->b0[i] = s;
	}
	p->r0 = malloc(sizeof(double) * nu);
	for (int i = 0; i < nu; i++) {
		double s = p->rv[i];
		for (int j = 0; j < nx; j++)
			s += p->n[j + i * nx] * p->x0[j];
		p->r0[i] = s;
	}
}

/* ---- HPIPM --------------------------------------------------------------------------------- */

struct solver {
	struct lqr p;
	int nx[T + 1], nu[T + 1];
	struct d_ocp_qp_dim dim;
	struct d_ocp_qp qp;
	struct d_ocp_qp_sol sol;
	struct d_ocp_qp_ipm_arg arg;
	struct d_ocp_qp_ipm_ws ws;
	void *mem[5];
};

static void *zalloc(size_t n)
{
	void *m = calloc(1, n ? n : 1);
	if (!m) {
		fprintf(stderr, "out of memory\n");
		exit(1);
	}
	return m;
}

/* comp_res_exit: 0 = the bare factorisation and solve (timed), 1 = also HPIPM's residuals */
static void solver_new(struct solver *sv, int nx, int nu, int comp_res_exit)
{
	memset(sv, 0, sizeof *sv);
	lqr_random(&sv->p, nx, nu, 42);
	int zeros[T + 1] = {0};
	for (int k = 0; k <= T; k++) {
		sv->nx[k] = k == 0 ? 0 : nx;
		sv->nu[k] = k == T ? 0 : nu;
	}
	sv->mem[0] = zalloc(d_ocp_qp_dim_memsize(T));
	d_ocp_qp_dim_create(T, &sv->dim, sv->mem[0]);
	d_ocp_qp_dim_set_all(sv->nx, sv->nu, zeros, zeros, zeros, zeros, zeros, zeros, &sv->dim);

	sv->mem[1] = zalloc(d_ocp_qp_memsize(&sv->dim));
	d_ocp_qp_create(&sv->dim, &sv->qp, sv->mem[1]);
	struct lqr *p = &sv->p;
	for (int k = 0; k < T; k++) {
		d_ocp_qp_set_B(k, p->b, &sv->qp);
		d_ocp_qp_set_b(k, k == 0 ? p->b0 : p->f, &sv->qp);
		d_ocp_qp_set_R(k, p->r, &sv->qp);
		d_ocp_qp_set_r(k, k == 0 ? p->r0 : p->rv, &sv->qp);
		if (k > 0) {
			d_ocp_qp_set_A(k, p->a, &sv->qp);
			d_ocp_qp_set_S(k, p->s, &sv->qp);
			d_ocp_qp_set_Q(k, p->q, &sv->qp);
			d_ocp_qp_set_q(k, p->qv, &sv->qp);
		}
	}
	d_ocp_qp_set_Q(T, p->q, &sv->qp);
	d_ocp_qp_set_q(T, p->qv, &sv->qp);

	sv->mem[2] = zalloc(d_ocp_qp_sol_memsize(&sv->dim));
	d_ocp_qp_sol_create(&sv->dim, &sv->sol, sv->mem[2]);

	sv->mem[3] = zalloc(d_ocp_qp_ipm_arg_memsize(&sv->dim));
	d_ocp_qp_ipm_arg_create(&sv->dim, &sv->arg, sv->mem[3]);
	d_ocp_qp_ipm_arg_set_default(SPEED, &sv->arg);
	int one = 1;
	d_ocp_qp_ipm_arg_set_iter_max(&one, &sv->arg);
	d_ocp_qp_ipm_arg_set_comp_res_exit(&comp_res_exit, &sv->arg);

	sv->mem[4] = zalloc(d_ocp_qp_ipm_ws_memsize(&sv->dim, &sv->arg));
	d_ocp_qp_ipm_ws_create(&sv->dim, &sv->arg, &sv->ws, sv->mem[4]);
}

static void solve(struct solver *sv)
{
	d_ocp_qp_ipm_solve(&sv->qp, &sv->sol, &sv->arg, &sv->ws);
}

/* ---- check --------------------------------------------------------------------------------- */

/* y += alpha M x (m × n column-major M), or y += alpha Mᵀ x with trans */
static void gemv(int m, int n, const double *mat, int trans, double alpha, const double *x, double *y)
{
	for (int j = 0; j < n; j++)
		for (int i = 0; i < m; i++) {
			if (trans)
				y[j] += alpha * mat[i + j * m] * x[i];
			else
				y[i] += alpha * mat[i + j * m] * x[j];
		}
}

static double inf_norm(int n, const double *v)
{
	double m = 0.0;
	for (int i = 0; i < n; i++)
		m = fmax(m, fabs(v[i]));
	return m;
}

/* The KKT residuals of HPIPM's (u, x, π) for the problem with x0 not eliminated, the Lagrangian
 * Σ cost + Σ πₖᵀ(A xₖ + B uₖ + f − xₖ₊₁) with x₀ fixed:
 *   uₖ: R uₖ + Nᵀxₖ + r + Bᵀπₖ = 0 (k < T),  xₖ: Q xₖ + N uₖ + q + Aᵀπₖ − πₖ₋₁ = 0 (0 < k < T),
 *   x_T: Q x_T + q − π_{T−1} = 0,  dynamics: A xₖ + B uₖ + f − xₖ₊₁ = 0.
 * Printed as the largest |entry| of each residual (data and solution are O(1), see max_abs_solution). */
static void check(int nx, int nu)
{
	struct solver sv;
	solver_new(&sv, nx, nu, 1);
	solve(&sv);
	int status, iter;
	double res_stat, res_eq;
	d_ocp_qp_ipm_get_status(&sv.ws, &status);
	d_ocp_qp_ipm_get_iter(&sv.ws, &iter);
	d_ocp_qp_ipm_get_max_res_stat(&sv.ws, &res_stat);
	d_ocp_qp_ipm_get_max_res_eq(&sv.ws, &res_eq);

	struct lqr *p = &sv.p;
	double *x = zalloc(sizeof(double) * (T + 1) * nx), *u = zalloc(sizeof(double) * T * nu);
	double *pi = zalloc(sizeof(double) * T * nx), *w = zalloc(sizeof(double) * (nx + nu));
	memcpy(x, p->x0, sizeof(double) * nx);
	for (int k = 0; k < T; k++) {
		d_ocp_qp_sol_get_u(k, &sv.sol, u + k * nu);
		d_ocp_qp_sol_get_pi(k, &sv.sol, pi + k * nx);
	}
	for (int k = 1; k <= T; k++)
		d_ocp_qp_sol_get_x(k, &sv.sol, x + k * nx);

	double r_u = 0.0, r_x = 0.0, r_dyn = 0.0, sol_max = fmax(inf_norm(T * nu, u), inf_norm(T * nx, x + nx));
	for (int k = 0; k < T; k++) {
		const double *xk = x + k * nx, *uk = u + k * nu, *pk = pi + k * nx;
		memcpy(w, p->rv, sizeof(double) * nu);
		gemv(nu, nu, p->r, 0, 1.0, uk, w);
		gemv(nx, nu, p->n, 1, 1.0, xk, w);
		gemv(nx, nu, p->b, 1, 1.0, pk, w);
		r_u = fmax(r_u, inf_norm(nu, w));
		if (k > 0) {
			memcpy(w, p->qv, sizeof(double) * nx);
			gemv(nx, nx, p->q, 0, 1.0, xk, w);
			gemv(nx, nu, p->n, 0, 1.0, uk, w);
			gemv(nx, nx, p->a, 1, 1.0, pk, w);
			for (int i = 0; i < nx; i++)
				w[i] -= pk[i - nx];
			r_x = fmax(r_x, inf_norm(nx, w));
		}
		memcpy(w, p->f, sizeof(double) * nx);
		gemv(nx, nx, p->a, 0, 1.0, xk, w);
		gemv(nx, nu, p->b, 0, 1.0, uk, w);
		for (int i = 0; i < nx; i++)
			w[i] -= xk[nx + i];
		r_dyn = fmax(r_dyn, inf_norm(nx, w));
	}
	memcpy(w, p->qv, sizeof(double) * nx);
	gemv(nx, nx, p->q, 0, 1.0, x + T * nx, w);
	for (int i = 0; i < nx; i++)
		w[i] -= pi[(T - 1) * nx + i];
	r_x = fmax(r_x, inf_norm(nx, w));

	/* the timed set-up (no residuals at exit) after 1000 solves: the same controls */
	struct solver tv;
	solver_new(&tv, nx, nu, 0);
	for (int i = 0; i < 1000; i++)
		solve(&tv);
	double du_repeat = 0.0;
	for (int k = 0; k < T; k++) {
		d_ocp_qp_sol_get_u(k, &tv.sol, w);
		for (int i = 0; i < nu; i++)
			du_repeat = fmax(du_repeat, fabs(w[i] - u[k * nu + i]));
	}

	printf("{\"case\":\"lqr%dx%d\",\"nx\":%d,\"nu\":%d,\"T\":%d,\"status\":%d,\"iter\":%d,"
	       "\"kkt_u\":%.3e,\"kkt_x\":%.3e,\"kkt_dyn\":%.3e,\"max_abs_solution\":%.3e,"
	       "\"hpipm_res_stat\":%.3e,\"hpipm_res_eq\":%.3e,\"du_after_1000_solves\":%.3e,\"u\":[",
	       nx, nu, nx, nu, T, status, iter, r_u, r_x, r_dyn, sol_max, res_stat, res_eq, du_repeat);
	for (int i = 0; i < T * nu; i++)
		printf("%s%.17g", i ? "," : "", u[i]);
	printf("]}\n");
}

/* ---- timing -------------------------------------------------------------------------------- */

static double now_us(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

/* µs per solve over one batch of n */
static double batch(struct solver *sv, int n)
{
	double t = now_us();
	for (int i = 0; i < n; i++)
		solve(sv);
	return (now_us() - t) / n;
}

int main(int argc, char **argv)
{
	int batches = 30, do_check = 0;
	for (int i = 1; i < argc; i++) {
		if (!strcmp(argv[i], "--check"))
			do_check = 1;
		else if (!strcmp(argv[i], "--batches") && i + 1 < argc)
			batches = atoi(argv[++i]);
		else if (!strcmp(argv[i], "--target")) {
			printf("%s\n", blasfeo_target());
			return 0;
		} else {
			fprintf(stderr, "usage: %s [--batches N] [--check] [--target]\n", argv[0]);
			return 2;
		}
	}
	if (do_check) {
		for (int c = 0; c < NCASES; c++)
			check(CASES[c][0], CASES[c][1]);
		return 0;
	}

	static struct solver sv[NCASES];
	int per_batch[NCASES];
	double *times = zalloc(sizeof(double) * NCASES * batches);
	for (int c = 0; c < NCASES; c++) {
		solver_new(&sv[c], CASES[c][0], CASES[c][1], 0);
		solve(&sv[c]);
		int n = (int)(2000.0 / batch(&sv[c], 20));
		per_batch[c] = n > 5 ? n : 5;
	}
	/* batches of ~2 ms per case, the cases alternated batch by batch (the host's speed drifts) */
	for (int b = 0; b < batches; b++)
		for (int c = 0; c < NCASES; c++)
			times[c * batches + b] = batch(&sv[c], per_batch[c]);
	for (int c = 0; c < NCASES; c++) {
		double min = INFINITY, mean = 0.0;
		for (int b = 0; b < batches; b++) {
			min = fmin(min, times[c * batches + b]);
			mean += times[c * batches + b] / batches;
		}
		int iter;
		d_ocp_qp_ipm_get_iter(&sv[c].ws, &iter);
		printf("{\"case\":\"lqr%dx%d\",\"nx\":%d,\"nu\":%d,\"T\":%d,\"hpipm_min_us\":%.3f,"
		       "\"hpipm_mean_us\":%.3f,\"hpipm_iter\":%d}\n",
		       CASES[c][0], CASES[c][1], CASES[c][0], CASES[c][1], T, min, mean, iter);
	}
	return 0;
}
