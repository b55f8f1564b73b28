/* Dense dual active-set QP solver (Goldfarb-Idnani family, as in DAQP / quadprog), with
 * a factor / solve split for real-time iterations, warm start from the previous active
 * set, hard iteration caps and a proximal outer loop for positive semidefinite H.
 * Problem, status codes and multiplier signs: see qp_common.h.
 *
 * Method. With H = L L' and the active normals N (columns, sign-adjusted so that the
 * active constraints read N' z >= b), the Goldfarb-Idnani basis is J = L^-T Q with
 * L^-1 N = Q [R; 0]. Only L (Cholesky, column-major), the upper triangular R and, with
 * rti_qp_init, Q1 (the first q columns of Q, an orthonormal basis of L^-1 N, by
 * Gram-Schmidt with one re-orthogonalisation when it cancels) are stored: every product
 * with J or J2 J2' is a triangular solve with L and products with Q1, since
 * J2 J2' = L^-T (I - Q1 Q1') L^-1. L (strict lower part; its inverse diagonal in a
 * vector) and R (strict upper part; its diagonal in a vector) share one n x n array, Q1
 * has another: the workspace holds 2 n^2 reals and O(n + m) more (the rows are read
 * where the caller keeps A).
 * A caller whose H array leaves its other half free (H is read in its row-major lower
 * triangle only, its column-major upper one) lends that half to L (rti_qp_init_in_h):
 * then R is packed, n (n - 1) / 2 reals the caller gives (storage it may use for other
 * things outside the factors' lifetime, from a factorisation to the solves after it),
 * and the workspace holds n^2 reals (Q1) and O(n + m) more.
 * rti_qp_init_no_basis does the same and stores no Q1 at all (the range-space form):
 * Q1' x = R^-T N' L^-T x and Q1 y = L^-1 N R^-1 y are solves with L and R and products
 * with the active normals, so the workspace holds O(n + m) reals. The price: a few more
 * solves with L per step, and an accuracy that falls with the condition of L (about
 * eps cond(L) cond(R) against eps): each point of an active set is refined (its active
 * constraints' residual taken out), the final one computed afresh, and a failure that
 * rounding can cause is retried once from a cold start; it suits a regularised, scaled
 * Hessian of moderate condition (the vehicle's condensed ones), not a degenerate LP or
 * Hessian entries of 1e26 (Maros-Meszaros' QBEACONF, a reference of 1e10 in the
 * pendulum's fault tests), which need the stored basis.
 * Adding a constraint costs O(n^2) (one solve, O(n q) for Q1; without Q1 a few solves);
 * dropping one re-triangularises R with Givens rotations applied to Q1. A simple bound
 * has normal e_i and L^-1 e_i is as sparse as column i of L, so bounds on decoupled
 * variables (slacks) cost O(n + q). rti_qp_factor (preparation phase) computes L and
 * rebuilds Q1, R for the active set of the previous solve, never L^-1 itself;
 * rti_qp_solve (feedback phase) takes new g and bounds, computes the primal-dual point
 * of that active set in O(n^2), drops members whose multiplier has the wrong sign or
 * whose bound vanished, and continues the dual iterations from there.
 *
 * Proximal variant (prox = 1, or prox = 2 and H found singular): the factor uses
 * H + eps I and the solve repeats  z_{k+1} = argmin 1/2 z'(H + eps I) z + (g - eps z_k)'z
 * over the constraints, each inner solve warm started, until eps |z_{k+1} - z_k| is
 * below tol_dual.
 *
 * Use:
 *   rti_real rbuf[RTI_QP_WORKSPACE_REALS(N, M)]; rti_int ibuf[RTI_QP_WORKSPACE_INTS(N, M)];
 *   rti_qp_workspace w;
 *   rti_qp_init(&w, N, M, rbuf, ibuf);            once; sets default settings
 *   each sample:  rti_qp_factor(&w, H, A);        preparation (H, A must stay valid)
 *                 rti_qp_solve(&w, g, lb, ub, lbA, ubA);   feedback; result in w.z, w.lam
 *   rti_qp_cold_start(&w) forgets the active set.
 * or, with L in the free half of the caller's H (which must then be h at every factor):
 *   rti_real rbuf[RTI_QP_WORKSPACE_REALS_IN_H(N, M)], rp[RTI_QP_R_REALS(N)]; ...
 *   rti_qp_init_in_h(&w, N, M, rbuf, ibuf, h, rp);
 * or, without the basis Q1: rbuf[RTI_QP_WORKSPACE_REALS_NO_BASIS(N, M)] and
 *   rti_qp_init_no_basis(&w, N, M, rbuf, ibuf, h, rp); */
#ifndef RTI_QP_DENSE_H
#define RTI_QP_DENSE_H

#include "rti_types.h"
#include "qp_common.h"

/* The body of a spin-wait's loop (the threads of a shared Cholesky and of the solvers'
 * parallel preparation wait for each other's counters): the processor's hint that this
 * is one, pause on x86 and yield on ARM, so that the spinning thread re-reads the line
 * it waits on less often (the thread that writes it takes it back sooner) and leaves a
 * sibling hyperthread its share of the core. Only with OpenMP, where the waits are;
 * nothing without GNU C's inline assembly. */
#if defined(_OPENMP) && defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define RTI_SPIN_PAUSE() __asm__ __volatile__("pause")
#elif defined(_OPENMP) && defined(__GNUC__) && (defined(__aarch64__) || defined(__arm__))
#define RTI_SPIN_PAUSE() __asm__ __volatile__("yield")
#else
#define RTI_SPIN_PAUSE() ((void)0)
#endif

/* Workspace sizes (numbers of rti_real and rti_int) for n variables and m rows. */
#define RTI_QP_WORKSPACE_REALS(n, m) (2 * (n) * (n) + 23 * (n) + 6 * (m) + 4)
#define RTI_QP_WORKSPACE_REALS_IN_H(n, m) ((n) * (n) + 23 * (n) + 6 * (m) + 4)
#define RTI_QP_WORKSPACE_REALS_NO_BASIS(n, m) (23 * (n) + 6 * (m) + 4)
#define RTI_QP_R_REALS(n) ((n) * ((n) - 1) / 2) /* R packed (rti_qp_init_in_h) */
#define RTI_QP_WORKSPACE_INTS(n, m) (12 * (n) + (m) + 4)

/* Settings (set by rti_qp_init; change between calls as needed). */
typedef struct {
    rti_int max_iter;      /* cap on active-set changes per solve (all prox rounds) */
    rti_int max_prox_iter; /* cap on proximal rounds per solve */
    rti_int prox;          /* 0: never, 1: always, 2: when H is (near) singular */
    rti_real eps_prox;     /* proximal weight, relative to max(1, max_i H_ii) */
    rti_real tol_primal;   /* constraint violation accepted, times max(1, |bound|) */
    rti_real tol_dual;     /* proximal stop: eps |z_{k+1} - z_k|_inf <= tol_dual */
    rti_real tol_dep;      /* linear dependence test of a new normal (relative) */
    rti_real tol_singular; /* Cholesky pivot below tol_singular * max H_ii: singular */
    rti_int threads;       /* OpenMP threads for the factorisation (compiled with
                              OpenMP; the result is the same at any count) */
    rti_int reduce;        /* 1: the reduced factorisation where the kept active set
                              allows it (see rti_qp_factor); 0: always the whole H */
} rti_qp_settings;

typedef struct {
    rti_int n, m;
    rti_qp_settings settings;
    /* outputs of the last solve */
    rti_real *z;    /* n: primal solution */
    rti_real *lam;  /* n + m: multipliers, [bounds; rows] */
    rti_int iter;      /* active-set changes in the last solve */
    rti_int prox_iter; /* proximal rounds in the last solve (0 without prox) */
    rti_int solver;    /* rti_qp_solver_id of the last answer */
    rti_int nact;      /* size of the active set */
    rti_int *act;      /* n: active constraint indices (0..n-1 bounds, n.. rows) */
    rti_int *side;     /* n: +1 lower side active, -1 upper side active */
    /* internal state */
    const rti_real *H, *A; /* data of the last factor */
    rti_real eps;          /* proximal weight in use (0: none) */
    rti_int factored;
    rti_int h_factored;    /* rti_qp_factor_hessian done, rti_qp_factor_rows next */
    rti_int have_z;        /* z holds a previous solution (proximal start point) */
    rti_int rpacked;       /* R's columns packed (rti_qp_init_in_h), else in L's array */
    rti_real *L, *Q, *R, *zdir, *d, *r, *u, *y, *av, *anorm, *gk, *zk, *tmp, *dinv;
                           /* Q: Q1, or 0: not stored (rti_qp_init_no_basis) */
    rti_real *s1, *s2;     /* n each: scratch of the implicit basis's products */
    rti_real *rdiag, *rsub; /* n each: R's diagonal; the subdiagonal a drop leaves until
                               its rotations clear it (rti_qp_init: R's strict upper
                               triangle is in L's array, R = L, one n x n array holds
                               both factors; rti_qp_init_in_h: L is the caller's H
                               array, whose strict lower triangle (column-major) H
                               leaves free, and R is packed) */
    rti_int *cstate;       /* n + m: 0 inactive, 1 active, 2 dependent (skip) */
    rti_int *perm, *pinv;  /* n: internal order of the variables (see rti_qp_factor) */
    rti_int ncpl, nfree;   /* coupled variables first (free ones, then bounded ones) */
    rti_int *qlo, *qhi;    /* n: column k of Q1 vanishes outside qlo[k] .. qhi[k] */
    rti_int tlo, thi;      /* the same for the last projection's t */
    rti_int *iscr;         /* 3 n: scratch */
    /* the reduced factorisation (see rti_qp_factor): the kept active bounds of coupled
     * variables fixed, the rest of the QP factored and solved without them */
    rti_int reduced;       /* the factor in place is the reduced one */
    rti_int nfix;          /* number of fixed variables */
    rti_int nown;          /* members of the active set the factor holds (the fixed
                              bounds follow them in act after a reduced solve) */
    rti_int need_full;     /* the next solve factors H in full first (cold start) */
    rti_int *fix;          /* n: 0, or the side of the fixed bound */
    rti_real *gr, *lbr, *ubr, *lbAr, *ubAr; /* the reduced problem's vectors */
    rti_real *bf, *hb, *ab; /* the fixed values b, H_{:,fix} b and A_{:,fix} b, kept
                               while b stays the same (hb_valid) */
    rti_int nf;            /* variables not fixed (n - nfix) */
    rti_int *fidx;         /* n: their indices, increasing */
    rti_real *zf;          /* nf: z gathered at them (the reduced problem's rows are
                              A's, read through fidx) */
    rti_int hb_valid;
    /* the Cholesky's blocks, which several threads may share (rti_qp_chol_blocks):
       the two counters on cache lines of their own (the pads, 64 bytes each), as one
       thread spins on chol_done while another claims the next block, and each block
       reads chol_thr and chol_status */
    rti_real hmax;         /* max |H_ii| of the factor in progress */
    rti_real chol_eps, chol_thr; /* its weight eps and its smallest pivot */
    rti_int chol_status;   /* 1: a pivot below chol_thr */
    rti_int chol_pad0[64 / sizeof(rti_int)];
    rti_int chol_next;     /* the next block to claim */
    rti_int chol_pad1[64 / sizeof(rti_int)];
    rti_int chol_done;     /* the blocks done (in order) */
    rti_int chol_pad2[64 / sizeof(rti_int)];
} rti_qp_workspace;

/* Lays the workspace out in the caller's buffers (sizes above); default settings. */
rti_int rti_qp_init(rti_qp_workspace *w, rti_int n, rti_int m, rti_real *rbuf,
                    rti_int *ibuf);
/* rti_qp_init with the factor L in the strict lower triangle (column-major) of the n x n
 * array h, which the caller's H must leave free: every factor call then takes h as H
 * (or an H that does not overlap h's lower half), and nothing else may write h's lower
 * half while the workspace is in use; rbuf: RTI_QP_WORKSPACE_REALS_IN_H(n, m) reals;
 * R packed in rp, RTI_QP_R_REALS(n) reals, whose contents matter only from a
 * factorisation (rti_qp_factor, rti_qp_factor_rows_finish) to the solves after it: the
 * caller may use rp for other things before the next factorisation, as long as it
 * solves no QP in between. */
rti_int rti_qp_init_in_h(rti_qp_workspace *w, rti_int n, rti_int m, rti_real *rbuf,
                         rti_int *ibuf, rti_real *h, rti_real *rp);
/* rti_qp_init_in_h without the basis Q1 (see Method above); rbuf:
 * RTI_QP_WORKSPACE_REALS_NO_BASIS(n, m) reals. The answers are those of a stored basis
 * to rounding (the same active sets on a well-conditioned QP). */
rti_int rti_qp_init_no_basis(rti_qp_workspace *w, rti_int n, rti_int m, rti_real *rbuf,
                             rti_int *ibuf, rti_real *h, rti_real *rp);
void rti_qp_default_settings(rti_qp_settings *s);

/* Preparation phase: Cholesky of H (+ eps I), and Q1, R for the kept active set.
 * H (n x n) and A (m x n, row-major) are referenced, not copied, until the next factor.
 * Reduced factorisation: when the kept active set holds bounds of coupled variables
 * (the brakes of a vehicle resting at zero torque), those variables are fixed at their
 * bounds and only the rest of H is factored, so a warm start with many active bounds
 * costs the Cholesky of the free block instead of the whole of H plus a triangular
 * inverse for the bounds. rti_qp_solve then solves the QP over the other variables
 * and checks the fixed bounds' multipliers; bounds whose multiplier has the wrong sign
 * (or that vanished) are released and the reduced factorisation is repeated without
 * them, at most 4 times, after which (or when the reduced problem itself fails) H is
 * factored in full; each round continues from the active set reached, so the answer
 * is that of the full QP either way. settings.reduce = 0 turns this off. */
rti_int rti_qp_factor(rti_qp_workspace *w, const rti_real *H, const rti_real *A);

/* rti_qp_factor in two parts, for a caller that has H before A (the condensing, which
 * factors H while its other threads build the constraint rows): the first reads H
 * only (its check, the coupling, the order, the Cholesky factor), the second A (its
 * check, the rows' norms, Q1 and R). Together they do what rti_qp_factor does, with
 * the same bits. Between the two nothing else may use the workspace; until the second
 * has succeeded a solve returns RTI_QP_NOT_FACTORED. rti_qp_factor_rows returns
 * RTI_QP_NOT_FACTORED unless a successful rti_qp_factor_hessian came just before it,
 * and RTI_QP_BAD_INPUT for a non-finite A (the workspace then needs both parts again). */
rti_int rti_qp_factor_hessian(rti_qp_workspace *w, const rti_real *H);
rti_int rti_qp_factor_rows(rti_qp_workspace *w, const rti_real *A);

/* rti_qp_factor_hessian without its check of H, for a caller that has checked every
 * entry of H's lower triangle itself (the condensing, each block row in its own task
 * as it writes it, so the check is off the factorisation's serial path). A non-finite
 * H given to it is undefined behaviour of the solver's results (no memory is touched
 * outside the workspace). */
rti_int rti_qp_factor_hessian_prechecked(rti_qp_workspace *w, const rti_real *H);

/* rti_qp_factor_hessian_prechecked with its Cholesky's blocks of columns shared among
 * the threads of the caller's own parallel region: one thread calls
 * rti_qp_factor_hessian_begin; then any of them call rti_qp_factor_hessian_share,
 * each taking blocks until none is left to take (threads that come late return at
 * once); then one calls rti_qp_factor_hessian_end, which takes the blocks still left,
 * waits until every block is done and returns what rti_qp_factor_hessian_prechecked
 * would (with no thread sharing, it factors them all). Same bits as that call, with
 * any number of sharing threads. */
void rti_qp_factor_hessian_begin(rti_qp_workspace *w, const rti_real *H);
/* rti_qp_factor_hessian_begin for a caller that found what the begin's scan of H would,
 * as it wrote H (the MHE's condensing, in parallel parts): coupled[i] nonzero when row
 * or column i of H's lower triangle holds a nonzero off the diagonal, hmax the largest
 * |H_ii|. The same bits as rti_qp_factor_hessian_begin when they are right. */
void rti_qp_factor_hessian_begin_known(rti_qp_workspace *w, const rti_real *H,
                                       const rti_int *coupled, rti_real hmax);
void rti_qp_factor_hessian_share(rti_qp_workspace *w);
rti_int rti_qp_factor_hessian_end(rti_qp_workspace *w);

/* rti_qp_factor_rows in parts, for a caller that builds A's rows in parallel: the
 * row-by-row work (the rows' check, their gather over the free variables, their norms)
 * for rows r0 .. r1-1, then the rest (Q1, R) once every row has been through it.
 * Disjoint ranges may run at the same time on different threads, between
 * rti_qp_factor_hessian and rti_qp_factor_rows_finish. A range returns
 * RTI_QP_BAD_INPUT for a non-finite row (or a bad range): the caller does not finish,
 * and solves return RTI_QP_NOT_FACTORED until the workspace is factored again.
 * Together they do what rti_qp_factor_rows does, with the same bits. */
rti_int rti_qp_factor_rows_range(rti_qp_workspace *w, const rti_real *A, rti_int r0,
                                 rti_int r1);
rti_int rti_qp_factor_rows_finish(rti_qp_workspace *w, const rti_real *A);

/* Feedback phase: solve with linear term g and bounds, warm started. Inputs are checked
 * first; on RTI_QP_BAD_INPUT the workspace is untouched. */
rti_int rti_qp_solve(rti_qp_workspace *w, const rti_real *g, const rti_real *lb,
                     const rti_real *ub, const rti_real *lbA, const rti_real *ubA);

/* Forget the active set (next solve starts from the unconstrained minimiser). */
void rti_qp_cold_start(rti_qp_workspace *w);

#endif
