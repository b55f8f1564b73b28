/* The RTI solver's struct. All sizes are fixed by the macros the generated header
 * defines before this text (RTI_NX, RTI_NU, RTI_NS, RTI_NP, RTI_N, RTI_NY, RTI_NYN,
 * RTI_NH, RTI_NHN, RTI_NSN, RTI_NROW, RTI_NROWN and the derived sizes below). */
#define RTI_NV (RTI_NU + RTI_NS)              /* decision variables per stage */
#define RTI_NZ (RTI_N * RTI_NV + RTI_NSN)     /* condensed QP variables: the stages', then
                                                 the terminal constraints' slacks */
#define RTI_NC (RTI_N * RTI_NROW + RTI_NROWN) /* condensed QP rows */
#define RTI_NPP (RTI_NP > 0 ? RTI_NP : 1)
#define RTI_NHP (RTI_NH > 0 ? RTI_NH : 1)
#define RTI_NHNP (RTI_NHN > 0 ? RTI_NHN : 1)
#define RTI_NCP (RTI_NC > 0 ? RTI_NC : 1)
#define RTI_NZQ (RTI_NZ + (RTI_FREE_X0 ? RTI_NX : 0)) /* QP variables (MHE: x0 too) */
#define RTI_NW (RTI_W_PER_STAGE ? RTI_N : 1) /* stage weights: one per stage (`weight ...
                                                per stage`) or one for all */
#define RTI_STAGE_W(s, k) ((s)->W + (RTI_W_PER_STAGE ? (k) : 0) * RTI_NY * RTI_NY)
#define RTI_CLAIM_STRIDE (64 / sizeof(rti_int)) /* a 64-byte cache line of rti_int */
/* Arrays whose lifetimes do not overlap share storage. The condensing stores neither
   the sensitivities Gam nor the free response M: its column tasks use each block as
   they make it. The cost-to-go P and the products E (one array, PME) matter only to the
   condensing's tasks that its last one, the QP's factorisation, waits for; the QP's R
   (packed, rti_qp_init_in_h) matters from the end of that factorisation (the last task
   rebuilds it) to the feedback's solves, and no QP is solved from then to the next
   factorisation (feedback needs a successful prepare): R lives in PME, which is as
   large as the larger of the two. So does, in the MHE's shift, when neither matters,
   the arrival update's scratch where it fits (RTI_QR_IN_PME; else it is in qr). The
   MHE's condensed Hessian Hc is a block of its QP Hessian Hm, where the condensing
   writes it (RTI_HC) and the QP Hessian's parts scale it in place. */
#define RTI_PE_REALS ((RTI_N + 1) * RTI_NX * RTI_NX + RTI_N * RTI_NU * RTI_NX)
#define RTI_PME_REALS \
  (RTI_PE_REALS > RTI_QP_R_REALS(RTI_NZQ) ? RTI_PE_REALS : RTI_QP_R_REALS(RTI_NZQ))
#define RTI_P(s) ((s)->PME)                                 /* P_k: NX x NX, P_0 = Lambda_0 */
#define RTI_E(s) ((s)->PME + (RTI_N + 1) * RTI_NX * RTI_NX) /* E_k: NU x NX, k < N */
#define RTI_QR_REALS ((2 * RTI_NX + RTI_NY) * (2 * RTI_NX + RTI_NV + 1)) /* MHE: the arrival
                                                                        update's QR */
#define RTI_QR_IN_PME (RTI_FREE_X0 && RTI_PME_REALS >= RTI_QR_REALS)
/* The condensed Hessian Hc (column-major, NZ x NZ, upper triangle) and its leading
   dimension, the dx0 part of the gradient G (NZ x NX, column-major: entry (r, i)) and
   row r of the constraint rows Ac (NZ entries) and of their dx0 part AX0 (NX): the
   NMPC's own arrays; the MHE's are blocks of its QP's Hm (Hc from (NX, NX) on, G' in
   x_0's rows) and Am (each row [AX0, Ac]), where the condensing writes them and the
   QP's parts and row tasks scale them in place. */
#if RTI_FREE_X0
#define RTI_HC(s) ((s)->Hm + RTI_NX * (RTI_NZQ + 1))
#define RTI_HC_LD RTI_NZQ
#define RTI_G_AT(s, r, i) ((s)->Hm[(i) + RTI_NZQ * (RTI_NX + (r))])
#define RTI_AC_ROW(s, r) ((s)->Am + (r) * RTI_NZQ + RTI_NX)
#define RTI_AX0_ROW(s, r) ((s)->Am + (r) * RTI_NZQ)
#else
#define RTI_HC(s) ((s)->Hc)
#define RTI_HC_LD RTI_NZ
#define RTI_G_AT(s, r, i) ((s)->G[(r) + RTI_NZ * (i)])
#define RTI_AC_ROW(s, r) ((s)->Ac + (r) * RTI_NZ)
#define RTI_AX0_ROW(s, r) ((s)->AX0 + (r) * RTI_NX)
#endif
/* The stage blocks Q_k, S_k, R_k. An affine stage residual (RTI_LS_CONST) has the same
   blocks at every stage (one, computed once per weight), and Q_N of its own. */
#define RTI_Q_BLOCKS (RTI_LS_CONST ? 2 : RTI_N + 1)
#define RTI_STAGE_BLOCKS (RTI_LS_CONST ? 1 : RTI_N)
#define RTI_QK(s, k) ((s)->Q + (RTI_LS_CONST ? ((k) < RTI_N ? 0 : 1) : (k)) * RTI_NX * RTI_NX)
#define RTI_SK(s, k) ((s)->S + (RTI_LS_CONST ? 0 : (k)) * RTI_NX * RTI_NU)
#define RTI_RK(s, k) ((s)->R + (RTI_LS_CONST ? 0 : (k)) * RTI_NU * RTI_NU)

/* Status of every solver call. Whatever feedback returns, it writes a control (an MHE:
 * an estimate) that is finite and, for a controller, within stage 0's control bounds: the
 * step's for SOLVED and QP_ITERATION_LIMIT, else the fallback (the control given with
 * set_fallback_control, else the last good plan's first control, clamped to the bounds;
 * an MHE: the last good plan's newest node). No call is needed to recover from a
 * failure: the next prepare re-initialises the plan from the last good one (the plan of
 * the last successful prepare, shifted with the plan), clears the warm starts and tries
 * again once; reset() does the same on request. */
typedef enum {
  RTI_SOLVED = 0,             /* the QP was solved; the step was taken */
  RTI_QP_ITERATION_LIMIT = 1, /* QP hit its iteration cap; its last iterate was used
                                 (finite and within the bounds, else QP_FAILED) */
  RTI_QP_FAILED = 2,          /* QP infeasible or broke down, or its step was not finite or
                                 left the control bounds: the plan of this sample's
                                 prepare was kept; u0 is the fallback */
  RTI_INTEGRATOR_FAILED = 3,  /* prepare: singular Newton matrix or non-finite state, also
                                 from the last good plan: not prepared, the plan is the
                                 last good one; the next prepare tries again */
  RTI_NAN_INPUT = 4,          /* NaN or Inf in an argument: nothing was changed (feedback:
                                 u0 is the fallback) */
  RTI_BAD_ARGUMENT = 5,       /* index out of range, lower > upper, ...: nothing changed */
  RTI_NOT_PREPARED = 6,       /* feedback without a successful prepare: u0 is the fallback */
  RTI_IMPLAUSIBLE_INPUT = 7,  /* a measurement outside its plausibility (see above) or a
                                 reference beyond 1e8: refused, nothing changed (feedback:
                                 the fallback is written). An MHE's feedback: entries of y
                                 outside their plausibility or far from their prediction,
                                 or applied controls far from the plan's, were refused and
                                 entered the window with weight 0, the rest was used and
                                 the step's estimate is written (get_refused: which) */
  RTI_STATUS_COUNT
} rti_status;

/* The struct's tag: the generated public header declares the typedef (rti_solver),
 * so that its prototypes come before this definition (in the internal header). */
struct rti_solver {
  /* settable data (through the rti_set_* calls) */
  rti_real x[(RTI_N + 1) * RTI_NX]; /* state trajectory: the linearisation point */
  rti_real u[RTI_NZ];               /* controls and slacks per stage, then the terminal
                                       slacks (NSN) */
  rti_real p[(RTI_N + 1) * RTI_NPP];/* online parameters per stage */
  rti_real yref[RTI_N * RTI_NY];    /* stage references */
  rti_real yrefN[RTI_NYN > 0 ? RTI_NYN : 1]; /* terminal reference */
  rti_real W[RTI_NW * RTI_NY * RTI_NY]; /* stage weight(s) (column-major) */
  rti_real WN[RTI_NYN > 0 ? RTI_NYN * RTI_NYN : 1]; /* terminal weight */
  rti_real lbu[RTI_NZ], ubu[RTI_NZ]; /* bounds of the entries of u (slacks: >= 0) */
  rti_real lbh[RTI_N * RTI_NHP], ubh[RTI_N * RTI_NHP]; /* path constraint bounds */
  rti_real lbhN[RTI_NHNP], ubhN[RTI_NHNP];              /* terminal constraint bounds */
  rti_real levenberg;               /* added to the condensed Hessian's diagonal */
  rti_int threads;                  /* OpenMP threads for the preparation phase */
  rti_int team;                     /* its parallel region's: threads, at most the processors
                                       (rti_qp_team, read when threads is set: a system call) */

  /* linearisation (preparation phase) */
  rti_real WJx[RTI_NY * RTI_NX], WJu[RTI_NY * RTI_NU]; /* W Jx, W Ju when RTI_LS_CONST */
  rti_int ls_ready;                 /* RTI_LS_CONST: Q, S, R, WJx, WJu hold the current W */
  rti_int w_diag;                   /* no W has a nonzero off its diagonal (set with W) */
  rti_real xend[RTI_N * RTI_NX];          /* end states of the intervals */
  rti_real A[RTI_N * RTI_NX * RTI_NX];    /* d xend / d x_k */
  rti_real B[RTI_N * RTI_NX * RTI_NU];    /* d xend / d u_k */
  rti_real Q[RTI_Q_BLOCKS * RTI_NX * RTI_NX]; /* the stage blocks: RTI_QK, RTI_SK, RTI_RK */
  rti_real S[RTI_STAGE_BLOCKS * RTI_NX * RTI_NU];
  rti_real R[RTI_STAGE_BLOCKS * RTI_NU * RTI_NU];
  rti_real q[(RTI_N + 1) * RTI_NX];
  rti_real r[RTI_N * RTI_NU];
  rti_real res[(RTI_N + 1) * (RTI_NY > RTI_NYN ? RTI_NY : RTI_NYN)]; /* residual - ref */
  /* residual Jacobians (zeros never written): stage 0's (the MHE's arrival update reads
     them), then one pair per thread of the preparation for the stages it linearises */
  rti_real Jx[(RTI_THREADS_MAX + 1) * RTI_NY * RTI_NX];
  rti_real Ju[(RTI_THREADS_MAX + 1) * RTI_NY * RTI_NU];
  rti_real JxN[RTI_NYN > 0 ? RTI_NYN * RTI_NX : 1];
  rti_real h[RTI_N * RTI_NHP], Dx[RTI_N * RTI_NHP * RTI_NX], Du[RTI_N * RTI_NHP * RTI_NU];
  rti_real hN[RTI_NHNP], DxN[RTI_NHNP * RTI_NX];
  rti_real d[(RTI_N + 1) * RTI_NX];           /* x_k offsets from the defects */
  rti_real Wk[RTI_NX * RTI_NU], Wk2[RTI_NX * RTI_NU];  /* condensing scratch */
  rti_real PME[RTI_PME_REALS]; /* the cost-to-go P_k and E_k = S_k' + B_k' P_{k+1} A_k
                                  (RTI_P, RTI_E); the QP's R afterwards (see above) */
  rti_real lam[RTI_NX], lam2[RTI_NX];
  rti_real rowtmp[RTI_NHP * RTI_NU];

  /* condensed QP: g = g0 + G dx0, row bounds = bA0 - AX0 dx0 */
  rti_real Hc[RTI_FREE_X0 ? 1 : RTI_NZ * RTI_NZ]; /* column-major, upper triangle only (the
                                   QP reads that and keeps its factor L in the other
                                   half); the MHE's is in Hm (RTI_HC) */
  rti_real g0[RTI_NZ], G[RTI_FREE_X0 ? 1 : RTI_NZ * RTI_NX], g[RTI_NZ]; /* G, Ac, AX0: the
                                       MHE's are in Hm and Am (RTI_G_AT, RTI_AC_ROW, ..) */
  rti_real Ac[RTI_FREE_X0 ? 1 : RTI_NCP * RTI_NZ]; /* row-major */
  rti_real AX0[RTI_FREE_X0 ? 1 : RTI_NCP * RTI_NX];
  rti_real lbA0[RTI_NCP], ubA0[RTI_NCP], lbA[RTI_NCP], ubA[RTI_NCP];
  rti_real lbz[RTI_NZ], ubz[RTI_NZ];
  rti_real dx0[RTI_NX];
  rti_qp_workspace qp;
  rti_real qp_reals[RTI_QP_BASIS_STORED ? RTI_QP_WORKSPACE_REALS_IN_H(RTI_NZQ, RTI_NC)
                                       : RTI_QP_WORKSPACE_REALS_NO_BASIS(RTI_NZQ, RTI_NC)];
  rti_int qp_ints[RTI_QP_WORKSPACE_INTS(RTI_NZQ, RTI_NC)];

  /* estimation (MHE) only: arrival cost, the QP with the free initial state */
  RTI_MHE_MEMBERS

  /* integrator workspaces, one per interval (no sharing between threads) */
  RTI_INTEGRATOR_MEMBERS

  /* information on the last calls */
  rti_int prepared;
  rti_int qp_status, qp_iterations, status;
  rti_int qp_hessian_status;        /* rti_qp_factor_hessian's, from the condensing */
  rti_int qp_sharing;               /* the condensing's Hessian task factors H */
  rti_int qp_rows_status[2];        /* rti_qp_factor_rows_range's of the
                                       RTI_ROW_TASKS (2) row tasks */
  rti_int hrow_finite[RTI_N];       /* block row k of Hc is finite (its task's check) */
  rti_int hpart_finite[4];          /* MHE: part p of RTI_HESSIAN_PARTS (4) of the QP
                                       Hessian is finite (its task's check) */
  /* MHE: what the QP's factorisation would scan H for on the preparation's serial path,
     found by the parts of H as they write it (rti_qp_hessian_part): each part's largest
     |H_ii|; whether row j of H's lower triangle (column j of Hm above its diagonal)
     holds a nonzero off the diagonal (habove); for the variables whose rows held none
     in the sample before (hcand, ncand of them, -1 before the first), each part's marks
     of a nonzero in their columns (hcmark); and the coupling handed to the QP
     (hcoupled) */
  rti_real hpart_hmax[4];
  rti_int habove[RTI_FREE_X0 ? RTI_NZQ : 1];
  rti_int hcand[RTI_FREE_X0 ? RTI_NZQ : 1], ncand;
  rti_int hcmark[RTI_FREE_X0 ? 4 * RTI_NZQ : 1];
  rti_int hcoupled[RTI_FREE_X0 ? RTI_NZQ : 1];
  rti_int qp_factor_status;         /* the whole factorisation's (round 2) */
  rti_int qp_predict_status;        /* NMPC: the QP at the predicted state, in prepare */
  rti_int qp_predict_iterations;    /* and its iterations */

  /* fault recovery and the fallback output (ocp_recovery.c) */
  rti_real good_x[(RTI_N + 1) * RTI_NX]; /* the last good plan: a successful prepare's, */
  rti_real good_u[RTI_NZ];               /* shifted with the plan */
  rti_real good_Pa[RTI_FREE_X0 ? RTI_NX * RTI_NX : 1]; /* MHE: its arrival cost */
  rti_real good_xbar[RTI_FREE_X0 ? RTI_NX : 1];
  rti_real fallback_u[RTI_NU > 0 ? RTI_NU : 1]; /* set_fallback_control's */
  rti_int good_valid, fallback_set;
  rti_real x_meas[RTI_NX];          /* the last accepted measurement (NMPC: x0; MHE: the
                                       estimate), the held state of a recovery */
  rti_int have_meas;
  rti_int recover;                  /* the next prepare starts from the last good plan (1)
                                       or from the held state (2) */
  rti_int retried;                  /* prepares in a row whose first try failed */
  rti_int recoveries, fallbacks;    /* counts: plans re-initialised, fallbacks written */

  /* the preparation's claims on its intervals (rti_claim_intervals, interval_claims.c):
     interval task t is taken by the thread that first sets claim[(t + 1) *
     RTI_CLAIM_STRIDE] to this prepare's claim_epoch; a cache line each, so that a
     thread's claims on its own intervals stay in its cache from one sample to the next */
  rti_int claim_epoch;
  rti_int claim[(RTI_N + 2) * RTI_CLAIM_STRIDE];
};
