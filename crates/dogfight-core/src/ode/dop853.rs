//! DOP853: the explicit Runge-Kutta pair of order 8(5,3) of Dormand & Prince, with the
//! 7th-order dense output, following Hairer's `dop853.f` (Hairer, Nørsett & Wanner,
//! *Solving Ordinary Differential Equations I*, 2nd ed., Sec. II.10).
//!
//! The documentation (design, cost accounting, dense output, step-size control) is on
//! [`Dop853`].

use super::{OdeState, OdeSystem};

// ---------------------------------------------------------------------------------------
// Coefficients (Hairer's dop853.f; identical to SciPy's dop853_coefficients.py).
// Stages are numbered from 0: stages 0..=11 form the method, stage 12 is the FSAL
// derivative f(t + h, y_new) (its row in `A` is `B`), stages 13..=15 are the extra
// stages of the dense output.
// ---------------------------------------------------------------------------------------

/// Number of stages of the 8th-order formula.
pub(crate) const N_STAGES: usize = 12;
/// Number of stages including the FSAL stage and the three dense-output stages.
pub(crate) const N_STAGES_EXT: usize = 16;

/// Nodes `c_i`.
#[allow(clippy::excessive_precision)]
pub(crate) const C: [f64; N_STAGES_EXT] = [
    0.0,
    0.526001519587677318785587544488e-01,
    0.789002279381515978178381316732e-01,
    0.118350341907227396726757197510e+00,
    0.281649658092772603273242802490e+00,
    0.333333333333333333333333333333e+00,
    0.25e+00,
    0.307692307692307692307692307692e+00,
    0.651282051282051282051282051282e+00,
    0.6e+00,
    0.857142857142857142857142857142e+00,
    1.0,
    1.0,
    0.1e+00,
    0.2e+00,
    0.777777777777777777777777777778e+00,
];

/// Runge-Kutta matrix `a_ij` (strictly lower triangular), rows 0..=15.
#[allow(clippy::excessive_precision)]
pub(crate) const A: [[f64; N_STAGES_EXT]; N_STAGES_EXT] = {
    let mut a = [[0.0; N_STAGES_EXT]; N_STAGES_EXT];
    a[1][0] = 5.26001519587677318785587544488e-2;

    a[2][0] = 1.97250569845378994544595329183e-2;
    a[2][1] = 5.91751709536136983633785987549e-2;

    a[3][0] = 2.95875854768068491816892993775e-2;
    a[3][2] = 8.87627564304205475450678981324e-2;

    a[4][0] = 2.41365134159266685502369798665e-1;
    a[4][2] = -8.84549479328286085344864962717e-1;
    a[4][3] = 9.24834003261792003115737966543e-1;

    a[5][0] = 3.7037037037037037037037037037e-2;
    a[5][3] = 1.70828608729473871279604482173e-1;
    a[5][4] = 1.25467687566822425016691814123e-1;

    a[6][0] = 3.7109375e-2;
    a[6][3] = 1.70252211019544039314978060272e-1;
    a[6][4] = 6.02165389804559606850219397283e-2;
    a[6][5] = -1.7578125e-2;

    a[7][0] = 3.70920001185047927108779319836e-2;
    a[7][3] = 1.70383925712239993810214054705e-1;
    a[7][4] = 1.07262030446373284651809199168e-1;
    a[7][5] = -1.53194377486244017527936158236e-2;
    a[7][6] = 8.27378916381402288758473766002e-3;

    a[8][0] = 6.24110958716075717114429577812e-1;
    a[8][3] = -3.36089262944694129406857109825e0;
    a[8][4] = -8.68219346841726006818189891453e-1;
    a[8][5] = 2.75920996994467083049415600797e1;
    a[8][6] = 2.01540675504778934086186788979e1;
    a[8][7] = -4.34898841810699588477366255144e1;

    a[9][0] = 4.77662536438264365890433908527e-1;
    a[9][3] = -2.48811461997166764192642586468e0;
    a[9][4] = -5.90290826836842996371446475743e-1;
    a[9][5] = 2.12300514481811942347288949897e1;
    a[9][6] = 1.52792336328824235832596922938e1;
    a[9][7] = -3.32882109689848629194453265587e1;
    a[9][8] = -2.03312017085086261358222928593e-2;

    a[10][0] = -9.3714243008598732571704021658e-1;
    a[10][3] = 5.18637242884406370830023853209e0;
    a[10][4] = 1.09143734899672957818500254654e0;
    a[10][5] = -8.14978701074692612513997267357e0;
    a[10][6] = -1.85200656599969598641566180701e1;
    a[10][7] = 2.27394870993505042818970056734e1;
    a[10][8] = 2.49360555267965238987089396762e0;
    a[10][9] = -3.0467644718982195003823669022e0;

    a[11][0] = 2.27331014751653820792359768449e0;
    a[11][3] = -1.05344954667372501984066689879e1;
    a[11][4] = -2.00087205822486249909675718444e0;
    a[11][5] = -1.79589318631187989172765950534e1;
    a[11][6] = 2.79488845294199600508499808837e1;
    a[11][7] = -2.85899827713502369474065508674e0;
    a[11][8] = -8.87285693353062954433549289258e0;
    a[11][9] = 1.23605671757943030647266201528e1;
    a[11][10] = 6.43392746015763530355970484046e-1;

    // Row 12 = the weights b (FSAL stage).
    a[12][0] = 5.42937341165687622380535766363e-2;
    a[12][5] = 4.45031289275240888144113950566e0;
    a[12][6] = 1.89151789931450038304281599044e0;
    a[12][7] = -5.8012039600105847814672114227e0;
    a[12][8] = 3.1116436695781989440891606237e-1;
    a[12][9] = -1.52160949662516078556178806805e-1;
    a[12][10] = 2.01365400804030348374776537501e-1;
    a[12][11] = 4.47106157277725905176885569043e-2;

    // Extra stages of the dense output.
    a[13][0] = 5.61675022830479523392909219681e-2;
    a[13][6] = 2.53500210216624811088794765333e-1;
    a[13][7] = -2.46239037470802489917441475441e-1;
    a[13][8] = -1.24191423263816360469010140626e-1;
    a[13][9] = 1.5329179827876569731206322685e-1;
    a[13][10] = 8.20105229563468988491666602057e-3;
    a[13][11] = 7.56789766054569976138603589584e-3;
    a[13][12] = -8.298e-3;

    a[14][0] = 3.18346481635021405060768473261e-2;
    a[14][5] = 2.83009096723667755288322961402e-2;
    a[14][6] = 5.35419883074385676223797384372e-2;
    a[14][7] = -5.49237485713909884646569340306e-2;
    a[14][10] = -1.08347328697249322858509316994e-4;
    a[14][11] = 3.82571090835658412954920192323e-4;
    a[14][12] = -3.40465008687404560802977114492e-4;
    a[14][13] = 1.41312443674632500278074618366e-1;

    a[15][0] = -4.28896301583791923408573538692e-1;
    a[15][5] = -4.69762141536116384314449447206e0;
    a[15][6] = 7.68342119606259904184240953878e0;
    a[15][7] = 4.06898981839711007970213554331e0;
    a[15][8] = 3.56727187455281109270669543021e-1;
    a[15][12] = -1.39902416515901462129418009734e-3;
    a[15][13] = 2.9475147891527723389556272149e0;
    a[15][14] = -9.15095847217987001081870187138e0;
    a
};

/// Weights `b_i` of the 8th-order solution (= row 12 of `A`).
pub(crate) const B: [f64; N_STAGES] = {
    let mut b = [0.0; N_STAGES];
    let mut i = 0;
    while i < N_STAGES {
        b[i] = A[12][i];
        i += 1;
    }
    b
};

/// Weights of the embedded 3rd-order formula (stages 0, 8, 11): `bhh1, bhh2, bhh3`.
#[allow(clippy::excessive_precision)]
pub(crate) const BHH: [f64; 3] = [
    0.244094488188976377952755905512e+00,
    0.733846688281611857341361741547e+00,
    0.220588235294117647058823529412e-01,
];

/// Coefficients `er_i` of the 5th-order error estimate (`b - b̂₅`).
#[allow(clippy::excessive_precision)]
pub(crate) const E5: [f64; N_STAGES] = {
    let mut e = [0.0; N_STAGES];
    e[0] = 0.1312004499419488073250102996e-01;
    e[5] = -0.1225156446376204440720569753e+01;
    e[6] = -0.4957589496572501915214079952e+00;
    e[7] = 0.1664377182454986536961530415e+01;
    e[8] = -0.3503288487499736816886487290e+00;
    e[9] = 0.3341791187130174790297318841e+00;
    e[10] = 0.8192320648511571246570742613e-01;
    e[11] = -0.2235530786388629525884427845e-01;
    e
};

/// Coefficients of the 3rd-order error estimate `b - b̂₃` (derived from `B` and `BHH`;
/// the step computes it as `Σ b k - Σ bhh k`, this form is for the tests).
#[cfg(test)]
pub(crate) const E3: [f64; N_STAGES] = {
    let mut e = B;
    e[0] -= BHH[0];
    e[8] -= BHH[1];
    e[11] -= BHH[2];
    e
};

/// Dense-output coefficients `d_{4..7, j}` (rows = interpolant coefficients 4..7,
/// columns = stages 0..=15).
#[allow(clippy::excessive_precision)]
pub(crate) const D: [[f64; N_STAGES_EXT]; 4] = {
    let mut d = [[0.0; N_STAGES_EXT]; 4];
    d[0][0] = -0.84289382761090128651353491142e+01;
    d[0][5] = 0.56671495351937776962531783590e+00;
    d[0][6] = -0.30689499459498916912797304727e+01;
    d[0][7] = 0.23846676565120698287728149680e+01;
    d[0][8] = 0.21170345824450282767155149946e+01;
    d[0][9] = -0.87139158377797299206789907490e+00;
    d[0][10] = 0.22404374302607882758541771650e+01;
    d[0][11] = 0.63157877876946881815570249290e+00;
    d[0][12] = -0.88990336451333310820698117400e-01;
    d[0][13] = 0.18148505520854727256656404962e+02;
    d[0][14] = -0.91946323924783554000451984436e+01;
    d[0][15] = -0.44360363875948939664310572000e+01;

    d[1][0] = 0.10427508642579134603413151009e+02;
    d[1][5] = 0.24228349177525818288430175319e+03;
    d[1][6] = 0.16520045171727028198505394887e+03;
    d[1][7] = -0.37454675472269020279518312152e+03;
    d[1][8] = -0.22113666853125306036270938578e+02;
    d[1][9] = 0.77334326684722638389603898808e+01;
    d[1][10] = -0.30674084731089398182061213626e+02;
    d[1][11] = -0.93321305264302278729567221706e+01;
    d[1][12] = 0.15697238121770843886131091075e+02;
    d[1][13] = -0.31139403219565177677282850411e+02;
    d[1][14] = -0.93529243588444783865713862664e+01;
    d[1][15] = 0.35816841486394083752465898540e+02;

    d[2][0] = 0.19985053242002433820987653617e+02;
    d[2][5] = -0.38703730874935176555105901742e+03;
    d[2][6] = -0.18917813819516756882830838328e+03;
    d[2][7] = 0.52780815920542364900561016686e+03;
    d[2][8] = -0.11573902539959630126141871134e+02;
    d[2][9] = 0.68812326946963000169666922661e+01;
    d[2][10] = -0.10006050966910838403183860980e+01;
    d[2][11] = 0.77771377980534432092869265740e+00;
    d[2][12] = -0.27782057523535084065932004339e+01;
    d[2][13] = -0.60196695231264120758267380846e+02;
    d[2][14] = 0.84320405506677161018159903784e+02;
    d[2][15] = 0.11992291136182789328035130030e+02;

    d[3][0] = -0.25693933462703749003312586129e+02;
    d[3][5] = -0.15418974869023643374053993627e+03;
    d[3][6] = -0.23152937917604549567536039109e+03;
    d[3][7] = 0.35763911791061412378285349910e+03;
    d[3][8] = 0.93405324183624310003907691704e+02;
    d[3][9] = -0.37458323136451633156875139351e+02;
    d[3][10] = 0.10409964950896230045147246184e+03;
    d[3][11] = 0.29840293426660503123344363579e+02;
    d[3][12] = -0.43533456590011143754432175058e+02;
    d[3][13] = 0.96324553959188282948394950600e+02;
    d[3][14] = -0.39177261675615439165231486172e+02;
    d[3][15] = -0.14972683625798562581422125276e+03;
    d
};

// ---------------------------------------------------------------------------------------
// Public types
// ---------------------------------------------------------------------------------------

/// Integrator options. Build with struct-update syntax from `Options::default()`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Relative tolerance (> 0).
    pub rtol: f64,
    /// Absolute tolerance (>= 0).
    pub atol: f64,
    /// Magnitude of the first step; `None` = Hairer's initial-step heuristic.
    pub h_init: Option<f64>,
    /// Maximal step magnitude (> 0, may be infinite).
    pub h_max: f64,
    /// Maximal number of step attempts (accepted + rejected) over the solver's lifetime.
    pub max_steps: usize,
    /// Safety factor of the step-size controller, in `(0, 1]`.
    pub safety: f64,
    /// Lower bound of `h_new / h`, in `(0, 1]`.
    pub fac_min: f64,
    /// Upper bound of `h_new / h`, `>= 1`.
    pub fac_max: f64,
    /// `Some(h)`: no error control, constant step magnitude `h` (the last step is
    /// shortened to land on `t_end`); `rtol`, `atol`, `h_init`, `h_max` are then unused
    /// (but still validated). Meant for convergence tests.
    pub fixed_step: Option<f64>,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            rtol: 1e-10,
            atol: 1e-12,
            h_init: None,
            h_max: f64::INFINITY,
            max_steps: 100_000,
            safety: 0.9,
            fac_min: 0.333,
            fac_max: 6.0,
            fixed_step: None,
        }
    }
}

impl Options {
    /// Checks every field; the error names the first offending one.
    pub fn validate(&self) -> Result<(), OdeError> {
        fn bad(field: &'static str, reason: String) -> Result<(), OdeError> {
            Err(OdeError::InvalidOption { field, reason })
        }
        if !(self.rtol.is_finite() && self.rtol > 0.0) {
            return bad("rtol", format!("must be finite and > 0, got {}", self.rtol));
        }
        if !(self.atol.is_finite() && self.atol >= 0.0) {
            return bad(
                "atol",
                format!("must be finite and >= 0, got {}", self.atol),
            );
        }
        if let Some(h) = self.h_init {
            if !(h.is_finite() && h > 0.0) {
                return bad("h_init", format!("must be finite and > 0, got {h}"));
            }
        }
        if self.h_max.is_nan() || self.h_max <= 0.0 {
            return bad(
                "h_max",
                format!("must be > 0 (may be inf), got {}", self.h_max),
            );
        }
        if self.max_steps == 0 {
            return bad("max_steps", "must be >= 1".to_string());
        }
        if !(self.safety > 0.0 && self.safety <= 1.0) {
            return bad("safety", format!("must be in (0, 1], got {}", self.safety));
        }
        if !(self.fac_min > 0.0 && self.fac_min <= 1.0) {
            return bad(
                "fac_min",
                format!("must be in (0, 1], got {}", self.fac_min),
            );
        }
        if !(self.fac_max.is_finite() && self.fac_max >= 1.0) {
            return bad(
                "fac_max",
                format!("must be finite and >= 1, got {}", self.fac_max),
            );
        }
        if let Some(h) = self.fixed_step {
            if !(h.is_finite() && h > 0.0) {
                return bad("fixed_step", format!("must be finite and > 0, got {h}"));
            }
        }
        Ok(())
    }
}

/// Errors of the integrator.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OdeError {
    /// An option is out of range.
    #[error("invalid option `{field}`: {reason}")]
    InvalidOption {
        /// Name of the offending field of [`Options`].
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// Non-finite interval end points, or a new end point / restart point on the wrong
    /// side (against the direction of integration).
    #[error("invalid interval from t = {t0} to t_end = {t_end}: {reason}")]
    InvalidInterval {
        /// Start (current time for `set_t_end`, restart time for `restart`).
        t0: f64,
        /// Requested end.
        t_end: f64,
        /// What is wrong.
        reason: &'static str,
    },
    /// The step size fell to `16 * eps * |t|` or below.
    #[error("step size too small at t = {t} (h = {h})")]
    StepSizeTooSmall {
        /// Time reached.
        t: f64,
        /// Offending (signed) step size.
        h: f64,
    },
    /// `Options::max_steps` step attempts were made.
    #[error("too many steps ({steps}) at t = {t}")]
    TooManySteps {
        /// Time reached.
        t: f64,
        /// Number of step attempts made.
        steps: usize,
    },
    /// A non-finite state or derivative.
    #[error("non-finite state or derivative at t = {t}")]
    NonFinite {
        /// Time at which it occurred.
        t: f64,
    },
}

/// Work counters.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Stats {
    /// Evaluations of the right-hand side (all of them, see [`Dop853`]).
    pub n_rhs: usize,
    /// Accepted steps.
    pub n_accepted: usize,
    /// Rejected step attempts.
    pub n_rejected: usize,
}

/// Result of [`Dop853::step`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepStatus {
    /// One step accepted, `t_end` not reached yet.
    Stepped,
    /// `t() == t_end()` exactly.
    Finished,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Dense {
    /// No step since `new`/`restart`: the last "step" is `[t, t]`.
    Degenerate,
    /// Stages of the last accepted step available, coefficients not yet computed.
    Pending,
    /// Coefficients of the last accepted step computed.
    Ready,
}

/// The DOP853 integrator (Hairer's `dop853.f`), generic over a fixed-size state.
///
/// # Design
///
/// * Generic over a fixed-size [`OdeState`]; every buffer is a stack array of `S`
///   (`[[S; 12]; 2]` for the stages, `[S; 8]` for the dense coefficients). Neither
///   [`Dop853::new`], [`Dop853::step`], [`Dop853::prepare_dense`] nor
///   [`Dop853::interpolate`] allocate.
/// * Works identically forwards and backwards in time: `direction() = +1` if
///   `t_end >= t0`, `-1` otherwise (a solver created with `t_end == t0` has direction `+1`).
/// * FSAL: the derivative at the end of an accepted step is reused as the first stage of
///   the next one, so an accepted step costs 12 evaluations of `f`, a rejected one 11.
///
/// # Cost accounting (`Stats::n_rhs`)
///
/// * `new`: 1 evaluation (`f(t0, y0)`), plus 1 for the initial-step heuristic when
///   `Options::h_init` and `Options::fixed_step` are both `None` and `t_end != t0`.
/// * each step attempt: 11; each accepted step: +1 (the FSAL derivative).
/// * `prepare_dense`: 3, once per accepted step, only if it is called.
/// * `restart`: 1.
///
/// # Dense output: explicit, lazy preparation
///
/// The 7th-order interpolant needs three extra evaluations of `f` per step. They are
/// done only on request: call [`Dop853::prepare_dense`] after a step (it is a no-op if
/// the coefficients for the current step already exist), then [`Dop853::interpolate`]
/// as often as needed. `interpolate` panics (in release builds too) if the current
/// step has not been prepared, because silently interpolating with the coefficients of
/// an older step would be wrong. Before the first step (and right after a
/// [`Dop853::restart`]) the "last step" is the degenerate interval `[t, t]`; it needs no
/// preparation and `interpolate` returns the current state for every `t`.
///
/// The stages of the last *accepted* step are kept in a separate buffer from the ones
/// of the attempt in progress, so a failing `step` (error returned) leaves the previous
/// step, its dense output and `prepare_dense` fully usable.
///
/// # Step-size control
///
/// Exactly as `dop853.f` with `beta = 0`: error `err` = Hairer's combined 5th/3rd-order
/// estimate in the RMS norm with weights `sc_i = atol + rtol * max(|y_i|, |ynew_i|)`;
/// `fac = clamp(err^(1/8) / safety, 1/fac_max, 1/fac_min)`, `h_new = h / fac`; after a
/// rejection the following accepted step may not increase `h`; a rejected step uses
/// `h_new = h / min(1/fac_min, err^(1/8) / safety)`; `|h| <= h_max`. The final step is
/// stretched by up to 1 % (but not beyond `h_max`) to land on `t_end`, which is then hit
/// exactly (`t() == t_end()`). The first step comes from `Options::h_init` or Hairer's
/// `HINIT` heuristic (with RMS norms, as in the book; 1 extra evaluation). A solver
/// created with `t_end == t0` and no `h_init` starts from `|h| = 1e-6` if its interval is
/// later extended with [`Dop853::set_t_end`].
///
/// A step whose error estimate, new state or FSAL derivative is not finite is rejected
/// and `h` is multiplied by `fac_min`; if the proposed `|h|` falls to `16 * eps * |t|`
/// or below, `step` returns [`OdeError::StepSizeTooSmall`]. In fixed-step mode a
/// non-finite value gives [`OdeError::NonFinite`] immediately. `Options::max_steps`
/// bounds the total number of step attempts (accepted + rejected) since `new`.
#[derive(Debug, Clone)]
pub struct Dop853<S> {
    opts: Options,
    t: f64,
    y: S,
    dy: S,
    t_prev: f64,
    y_prev: S,
    t_end: f64,
    dir: f64,
    /// Signed proposal for the next step.
    h: f64,
    /// Signed size of the last accepted step (0 if none).
    h_last: f64,
    /// Two stage buffers; `k[cur]` holds the stages of the last accepted step.
    k: [[S; N_STAGES]; 2],
    cur: usize,
    cont: [S; 8],
    dense: Dense,
    reject: bool,
    finished: bool,
    stats: Stats,
}

// ---------------------------------------------------------------------------------------
// Kernels
// ---------------------------------------------------------------------------------------

/// `out = y + h * sum_j coef[j] * ks[j]`, one pass over the components.
#[inline(always)]
fn combine<S: OdeState, const M: usize>(out: &mut S, y: &S, h: f64, coef: [f64; M], ks: [&S; M]) {
    let n = S::LEN;
    let ks = ks.map(|k| &k.as_slice()[..n]);
    let y = &y.as_slice()[..n];
    let out = &mut out.as_mut_slice()[..n];
    for i in 0..n {
        let mut acc = coef[0] * ks[0][i];
        for j in 1..M {
            acc += coef[j] * ks[j][i];
        }
        out[i] = y[i] + h * acc;
    }
}

#[inline]
fn all_finite<S: OdeState>(s: &S) -> bool {
    s.as_slice().iter().all(|v| v.is_finite())
}

/// Evaluates stages 1..=11 into `k` (`k[0]` must hold `f(t, y)`).
#[inline(always)]
fn rk_stages<S: OdeState, F: OdeSystem<S>>(
    sys: &mut F,
    t: f64,
    t_new: f64,
    h: f64,
    y: &S,
    k: &mut [S; N_STAGES],
) {
    let a = &A;
    let mut yt = *y;
    combine(&mut yt, y, h, [a[1][0]], [&k[0]]);
    sys.rhs(t + C[1] * h, &yt, &mut k[1]);
    combine(&mut yt, y, h, [a[2][0], a[2][1]], [&k[0], &k[1]]);
    sys.rhs(t + C[2] * h, &yt, &mut k[2]);
    combine(&mut yt, y, h, [a[3][0], a[3][2]], [&k[0], &k[2]]);
    sys.rhs(t + C[3] * h, &yt, &mut k[3]);
    combine(
        &mut yt,
        y,
        h,
        [a[4][0], a[4][2], a[4][3]],
        [&k[0], &k[2], &k[3]],
    );
    sys.rhs(t + C[4] * h, &yt, &mut k[4]);
    combine(
        &mut yt,
        y,
        h,
        [a[5][0], a[5][3], a[5][4]],
        [&k[0], &k[3], &k[4]],
    );
    sys.rhs(t + C[5] * h, &yt, &mut k[5]);
    combine(
        &mut yt,
        y,
        h,
        [a[6][0], a[6][3], a[6][4], a[6][5]],
        [&k[0], &k[3], &k[4], &k[5]],
    );
    sys.rhs(t + C[6] * h, &yt, &mut k[6]);
    combine(
        &mut yt,
        y,
        h,
        [a[7][0], a[7][3], a[7][4], a[7][5], a[7][6]],
        [&k[0], &k[3], &k[4], &k[5], &k[6]],
    );
    sys.rhs(t + C[7] * h, &yt, &mut k[7]);
    combine(
        &mut yt,
        y,
        h,
        [a[8][0], a[8][3], a[8][4], a[8][5], a[8][6], a[8][7]],
        [&k[0], &k[3], &k[4], &k[5], &k[6], &k[7]],
    );
    sys.rhs(t + C[8] * h, &yt, &mut k[8]);
    combine(
        &mut yt,
        y,
        h,
        [
            a[9][0], a[9][3], a[9][4], a[9][5], a[9][6], a[9][7], a[9][8],
        ],
        [&k[0], &k[3], &k[4], &k[5], &k[6], &k[7], &k[8]],
    );
    sys.rhs(t + C[9] * h, &yt, &mut k[9]);
    combine(
        &mut yt,
        y,
        h,
        [
            a[10][0], a[10][3], a[10][4], a[10][5], a[10][6], a[10][7], a[10][8], a[10][9],
        ],
        [&k[0], &k[3], &k[4], &k[5], &k[6], &k[7], &k[8], &k[9]],
    );
    sys.rhs(t + C[10] * h, &yt, &mut k[10]);
    combine(
        &mut yt,
        y,
        h,
        [
            a[11][0], a[11][3], a[11][4], a[11][5], a[11][6], a[11][7], a[11][8], a[11][9],
            a[11][10],
        ],
        [
            &k[0], &k[3], &k[4], &k[5], &k[6], &k[7], &k[8], &k[9], &k[10],
        ],
    );
    // c_11 = 1: evaluate exactly at the end of the step.
    sys.rhs(t_new, &yt, &mut k[11]);
}

/// `ynew = y + h * sum b_j k_j`; returns Hairer's error norm (`NaN` if `ynew` is not finite).
///
/// Two passes: a vectorisable component-wise pass that stores the squared scaled
/// estimates, then lane-blocked sums (a single running sum would serialise the loop).
#[inline(always)]
fn solution_and_error<S: OdeState>(
    y: &S,
    k: &[S; N_STAGES],
    h: f64,
    ynew: &mut S,
    atol: f64,
    rtol: f64,
) -> f64 {
    let n = S::LEN;
    if n == 0 {
        return 0.0;
    }
    let mut sq3 = S::zeros();
    let mut sq5 = S::zeros();
    {
        let y = &y.as_slice()[..n];
        let yn = &mut ynew.as_mut_slice()[..n];
        let q3 = &mut sq3.as_mut_slice()[..n];
        let q5 = &mut sq5.as_mut_slice()[..n];
        let k0 = &k[0].as_slice()[..n];
        let k5 = &k[5].as_slice()[..n];
        let k6 = &k[6].as_slice()[..n];
        let k7 = &k[7].as_slice()[..n];
        let k8 = &k[8].as_slice()[..n];
        let k9 = &k[9].as_slice()[..n];
        let k10 = &k[10].as_slice()[..n];
        let k11 = &k[11].as_slice()[..n];
        for i in 0..n {
            let bs = B[0] * k0[i]
                + B[5] * k5[i]
                + B[6] * k6[i]
                + B[7] * k7[i]
                + B[8] * k8[i]
                + B[9] * k9[i]
                + B[10] * k10[i]
                + B[11] * k11[i];
            let v = y[i] + h * bs;
            yn[i] = v;
            let sk = (atol + rtol * y[i].abs().max(v.abs())).max(f64::MIN_POSITIVE);
            let inv = 1.0 / sk;
            let e3 = (bs - BHH[0] * k0[i] - BHH[1] * k8[i] - BHH[2] * k11[i]) * inv;
            let e5 = (E5[0] * k0[i]
                + E5[5] * k5[i]
                + E5[6] * k6[i]
                + E5[7] * k7[i]
                + E5[8] * k8[i]
                + E5[9] * k9[i]
                + E5[10] * k10[i]
                + E5[11] * k11[i])
                * inv;
            q3[i] = e3 * e3;
            // `v * 0.0` is NaN iff `v` is not finite: poisons the estimate without a branch.
            q5[i] = e5 * e5 + v * 0.0;
        }
    }
    let err3 = lane_sum(sq3.as_slice());
    let err5 = lane_sum(sq5.as_slice());
    let mut deno = err5 + 0.01 * err3;
    if deno <= 0.0 {
        deno = 1.0;
    }
    h.abs() * err5 * (1.0 / (n as f64 * deno)).sqrt()
}

/// Sum with four independent accumulators (vectorises; order differs from a plain sum).
#[inline(always)]
fn lane_sum(x: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let chunks = x.chunks_exact(4);
    let rest = chunks.remainder();
    for c in chunks {
        for l in 0..4 {
            acc[l] += c[l];
        }
    }
    let mut s = (acc[0] + acc[2]) + (acc[1] + acc[3]);
    for &v in rest {
        s += v;
    }
    s
}

/// `ynew = y + h * sum b_j k_j` (fixed-step mode, no error estimate).
#[inline(always)]
fn solution_only<S: OdeState>(y: &S, k: &[S; N_STAGES], h: f64, ynew: &mut S) {
    combine(
        ynew,
        y,
        h,
        [B[0], B[5], B[6], B[7], B[8], B[9], B[10], B[11]],
        [&k[0], &k[5], &k[6], &k[7], &k[8], &k[9], &k[10], &k[11]],
    );
}

/// RMS norm of `v / sk` with `sk = atol + rtol |y|`.
fn weighted_rms<S: OdeState>(v: &S, y: &S, atol: f64, rtol: f64) -> f64 {
    if S::LEN == 0 {
        return 0.0;
    }
    let s: f64 = v
        .as_slice()
        .iter()
        .zip(y.as_slice())
        .map(|(&vi, &yi)| {
            let sk = (atol + rtol * yi.abs()).max(f64::MIN_POSITIVE);
            (vi / sk) * (vi / sk)
        })
        .sum();
    (s / S::LEN as f64).sqrt()
}

/// Hairer's `HINIT` (with RMS norms, as in the book): returns a signed initial step.
fn initial_step<S: OdeState, F: OdeSystem<S>>(
    sys: &mut F,
    t0: f64,
    y0: &S,
    f0: &S,
    dir: f64,
    opts: &Options,
    stats: &mut Stats,
) -> f64 {
    let (atol, rtol) = (opts.atol, opts.rtol);
    let dnf = weighted_rms(f0, y0, atol, rtol);
    let dny = weighted_rms(y0, y0, atol, rtol);
    let mut h = if dnf <= 1e-5 || dny <= 1e-5 {
        1e-6
    } else {
        0.01 * dny / dnf
    };
    h = h.min(opts.h_max);
    let hs = dir * h;
    let mut y1 = *y0;
    for ((o, &yi), &fi) in y1
        .as_mut_slice()
        .iter_mut()
        .zip(y0.as_slice())
        .zip(f0.as_slice())
    {
        *o = yi + hs * fi;
    }
    let mut f1 = S::zeros();
    sys.rhs(t0 + hs, &y1, &mut f1);
    stats.n_rhs += 1;
    for (d, &fi) in f1.as_mut_slice().iter_mut().zip(f0.as_slice()) {
        *d -= fi;
    }
    let der2 = weighted_rms(&f1, y0, atol, rtol) / h;
    let der12 = der2.max(dnf);
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / 8.0)
    };
    let mut h = (100.0 * h).min(h1).min(opts.h_max);
    if !(h.is_finite() && h > 0.0) {
        h = 1e-6f64.min(opts.h_max);
    }
    dir * h
}

// ---------------------------------------------------------------------------------------
// The integrator
// ---------------------------------------------------------------------------------------

impl<S: OdeState> Dop853<S> {
    /// Creates the integrator at `(t0, y0)` heading for `t_end` (either direction;
    /// `t_end == t0` is allowed and gives an immediately finished solver). Evaluates
    /// `f(t0, y0)` (and once more for the initial-step heuristic, see the type docs).
    pub fn new<F: OdeSystem<S>>(
        sys: &mut F,
        t0: f64,
        y0: S,
        t_end: f64,
        opts: &Options,
    ) -> Result<Self, OdeError> {
        opts.validate()?;
        if !(t0.is_finite() && t_end.is_finite()) {
            return Err(OdeError::InvalidInterval {
                t0,
                t_end,
                reason: "end points must be finite",
            });
        }
        if !all_finite(&y0) {
            return Err(OdeError::NonFinite { t: t0 });
        }
        let dir = if t_end >= t0 { 1.0 } else { -1.0 };
        let mut stats = Stats::default();
        let mut dy = S::zeros();
        sys.rhs(t0, &y0, &mut dy);
        stats.n_rhs += 1;
        if !all_finite(&dy) {
            return Err(OdeError::NonFinite { t: t0 });
        }
        let h = if let Some(hf) = opts.fixed_step {
            dir * hf
        } else if let Some(h0) = opts.h_init {
            dir * h0.min(opts.h_max)
        } else if t_end == t0 {
            0.0
        } else {
            initial_step(sys, t0, &y0, &dy, dir, opts, &mut stats)
        };
        Ok(Self {
            opts: *opts,
            t: t0,
            y: y0,
            dy,
            t_prev: t0,
            y_prev: y0,
            t_end,
            dir,
            h,
            h_last: 0.0,
            k: [[S::zeros(); N_STAGES]; 2],
            cur: 0,
            cont: [S::zeros(); 8],
            dense: Dense::Degenerate,
            reject: false,
            finished: t_end == t0,
            stats,
        })
    }

    /// Performs one accepted step (rejected attempts are retried internally), never
    /// beyond `t_end`. Returns `Finished` once `t() == t_end()` (on the step that gets
    /// there, and without doing any work on later calls).
    pub fn step<F: OdeSystem<S>>(&mut self, sys: &mut F) -> Result<StepStatus, OdeError> {
        if self.finished {
            return Ok(StepStatus::Finished);
        }
        let w = 1 - self.cur;
        let facc1 = 1.0 / self.opts.fac_min;
        let facc2 = 1.0 / self.opts.fac_max;
        loop {
            let attempts = self.stats.n_accepted + self.stats.n_rejected;
            if attempts >= self.opts.max_steps {
                return Err(OdeError::TooManySteps {
                    t: self.t,
                    steps: attempts,
                });
            }
            let (h, last) = if let Some(hf) = self.opts.fixed_step {
                let h = self.dir * hf;
                // Absorb rounding of the accumulated time only.
                if (self.t + h * (1.0 + 1e-9) - self.t_end) * self.dir >= 0.0 {
                    (self.t_end - self.t, true)
                } else {
                    (h, false)
                }
            } else {
                let mut h = self.h;
                if h.abs() > self.opts.h_max {
                    h = self.dir * self.opts.h_max;
                }
                if h.is_nan() || h.abs() <= 16.0 * f64::EPSILON * self.t.abs() {
                    return Err(OdeError::StepSizeTooSmall { t: self.t, h });
                }
                let rest = self.t_end - self.t;
                // Stretch the final step by up to 1 % (as dop853.f), but never beyond h_max.
                if (self.t + 1.01 * h - self.t_end) * self.dir >= 0.0
                    && rest.abs() <= self.opts.h_max
                {
                    (rest, true)
                } else {
                    (h, false)
                }
            };
            let t_new = if last { self.t_end } else { self.t + h };

            let k = &mut self.k[w];
            k[0] = self.dy;
            rk_stages(sys, self.t, t_new, h, &self.y, k);
            self.stats.n_rhs += N_STAGES - 1;
            let mut ynew = self.y;

            if self.opts.fixed_step.is_some() {
                solution_only(&self.y, k, h, &mut ynew);
                if !all_finite(&ynew) {
                    return Err(OdeError::NonFinite { t: t_new });
                }
                let mut fsal = S::zeros();
                sys.rhs(t_new, &ynew, &mut fsal);
                self.stats.n_rhs += 1;
                if !all_finite(&fsal) {
                    return Err(OdeError::NonFinite { t: t_new });
                }
                let hnext = self.h;
                return Ok(self.commit(w, h, t_new, ynew, fsal, hnext, last));
            }

            let err = solution_and_error(&self.y, k, h, &mut ynew, self.opts.atol, self.opts.rtol);
            // err^(1/8) (expo1 of dop853 with beta = 0); three square roots beat powf.
            let fac11 = err.sqrt().sqrt().sqrt();
            if err <= 1.0 {
                let mut fsal = S::zeros();
                sys.rhs(t_new, &ynew, &mut fsal);
                self.stats.n_rhs += 1;
                if !all_finite(&fsal) {
                    self.stats.n_rejected += 1;
                    self.reject = true;
                    self.h = h * self.opts.fac_min;
                    continue;
                }
                let fac = (fac11 / self.opts.safety).min(facc1).max(facc2);
                let mut hnew = h / fac;
                if hnew.abs() > self.opts.h_max {
                    hnew = self.dir * self.opts.h_max;
                }
                if self.reject {
                    hnew = self.dir * hnew.abs().min(h.abs());
                }
                return Ok(self.commit(w, h, t_new, ynew, fsal, hnew, last));
            }
            // Rejected (this branch also catches a NaN error estimate: `min` ignores NaN).
            self.stats.n_rejected += 1;
            self.reject = true;
            self.h = h / facc1.min(fac11 / self.opts.safety);
        }
    }

    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn commit(
        &mut self,
        w: usize,
        h: f64,
        t_new: f64,
        ynew: S,
        fsal: S,
        hnew: f64,
        last: bool,
    ) -> StepStatus {
        self.t_prev = self.t;
        self.y_prev = self.y;
        self.t = t_new;
        self.y = ynew;
        self.dy = fsal;
        self.h_last = h;
        self.h = hnew;
        self.cur = w;
        self.dense = Dense::Pending;
        self.reject = false;
        self.stats.n_accepted += 1;
        if last {
            self.finished = true;
            StepStatus::Finished
        } else {
            StepStatus::Stepped
        }
    }

    /// Computes the dense-output coefficients of the last accepted step (3 evaluations
    /// of `f`, counted in `stats`). No-op if already done for this step, or if no step
    /// was taken since `new`/`restart`. `sys` must be the system that took the step.
    pub fn prepare_dense<F: OdeSystem<S>>(&mut self, sys: &mut F) {
        if self.dense != Dense::Pending {
            return;
        }
        let h = self.h_last;
        let t0 = self.t_prev;
        let y0 = &self.y_prev;
        let k = &self.k[self.cur];
        let f1 = &self.dy; // stage 12 (FSAL)
        let a = &A;
        let mut yt = *y0;
        let mut k13 = S::zeros();
        let mut k14 = S::zeros();
        let mut k15 = S::zeros();
        combine(
            &mut yt,
            y0,
            h,
            [
                a[13][0], a[13][6], a[13][7], a[13][8], a[13][9], a[13][10], a[13][11], a[13][12],
            ],
            [&k[0], &k[6], &k[7], &k[8], &k[9], &k[10], &k[11], f1],
        );
        sys.rhs(t0 + C[13] * h, &yt, &mut k13);
        combine(
            &mut yt,
            y0,
            h,
            [
                a[14][0], a[14][5], a[14][6], a[14][7], a[14][10], a[14][11], a[14][12], a[14][13],
            ],
            [&k[0], &k[5], &k[6], &k[7], &k[10], &k[11], f1, &k13],
        );
        sys.rhs(t0 + C[14] * h, &yt, &mut k14);
        combine(
            &mut yt,
            y0,
            h,
            [
                a[15][0], a[15][5], a[15][6], a[15][7], a[15][8], a[15][12], a[15][13], a[15][14],
            ],
            [&k[0], &k[5], &k[6], &k[7], &k[8], f1, &k13, &k14],
        );
        sys.rhs(t0 + C[15] * h, &yt, &mut k15);
        self.stats.n_rhs += 3;

        let zero = S::zeros();
        let ks: [&S; 12] = [
            &k[0], &k[5], &k[6], &k[7], &k[8], &k[9], &k[10], &k[11], f1, &k13, &k14, &k15,
        ];
        const IDX: [usize; 12] = [0, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15];
        for (c, d) in self.cont[4..].iter_mut().zip(&D) {
            combine(c, &zero, h, IDX.map(|j| d[j]), ks);
        }
        let n = S::LEN;
        let y0 = &self.y_prev.as_slice()[..n];
        let y1 = &self.y.as_slice()[..n];
        let f0 = &k[0].as_slice()[..n];
        let f1 = &self.dy.as_slice()[..n];
        let [c0, c1, c2, c3, ..] = &mut self.cont;
        let (c0, c1) = (&mut c0.as_mut_slice()[..n], &mut c1.as_mut_slice()[..n]);
        let (c2, c3) = (&mut c2.as_mut_slice()[..n], &mut c3.as_mut_slice()[..n]);
        for i in 0..n {
            let ydiff = y1[i] - y0[i];
            let bspl = h * f0[i] - ydiff;
            c0[i] = y0[i];
            c1[i] = ydiff;
            c2[i] = bspl;
            c3[i] = ydiff - h * f1[i] - bspl;
        }
        self.dense = Dense::Ready;
    }

    /// Whether [`interpolate`](Self::interpolate) may be called (the dense output of the
    /// last step is prepared, or no step was taken since `new`/`restart`).
    pub fn dense_ready(&self) -> bool {
        self.dense != Dense::Pending
    }

    /// 7th-order dense output over the last accepted step `[t_prev(), t()]`, either
    /// direction; exact (bit for bit) at both end points. Outside the step it
    /// extrapolates (inaccurately). Before the first step / after `restart` it returns
    /// the current state.
    ///
    /// # Panics
    /// If [`prepare_dense`](Self::prepare_dense) was not called for the last step.
    #[inline]
    pub fn interpolate(&self, t: f64) -> S {
        let mut out = self.y;
        self.interpolate_into(t, &mut out);
        out
    }

    /// Like [`interpolate`](Self::interpolate), writing into `out`.
    #[inline]
    pub fn interpolate_into(&self, t: f64, out: &mut S) {
        assert!(
            self.dense != Dense::Pending,
            "Dop853::interpolate: call prepare_dense() after each step before interpolating"
        );
        if t == self.t || self.dense == Dense::Degenerate {
            *out = self.y;
            return;
        }
        if t == self.t_prev {
            *out = self.y_prev;
            return;
        }
        let s = (t - self.t_prev) / self.h_last;
        let s1 = 1.0 - s;
        let n = S::LEN;
        let c = self.cont.each_ref().map(|c| &c.as_slice()[..n]);
        let o = &mut out.as_mut_slice()[..n];
        for i in 0..n {
            let mut v = c[7][i];
            v = c[6][i] + s * v;
            v = c[5][i] + s1 * v;
            v = c[4][i] + s * v;
            v = c[3][i] + s1 * v;
            v = c[2][i] + s * v;
            v = c[1][i] + s1 * v;
            o[i] = c[0][i] + s * v;
        }
    }

    /// Restarts at `(t, y)` (after an event or a discontinuity of `f`): evaluates
    /// `f(t, y)` (1 evaluation), keeps `stats`, `t_end`, the direction and the proposed
    /// step size. `t` must not lie beyond `t_end`.
    pub fn restart<F: OdeSystem<S>>(&mut self, sys: &mut F, t: f64, y: S) -> Result<(), OdeError> {
        if !t.is_finite() || (self.t_end - t) * self.dir < 0.0 {
            return Err(OdeError::InvalidInterval {
                t0: t,
                t_end: self.t_end,
                reason: "restart point must be finite and not beyond t_end",
            });
        }
        if !all_finite(&y) {
            return Err(OdeError::NonFinite { t });
        }
        let mut dy = S::zeros();
        sys.rhs(t, &y, &mut dy);
        self.stats.n_rhs += 1;
        if !all_finite(&dy) {
            return Err(OdeError::NonFinite { t });
        }
        self.t = t;
        self.y = y;
        self.dy = dy;
        self.t_prev = t;
        self.y_prev = y;
        self.h_last = 0.0;
        self.dense = Dense::Degenerate;
        self.reject = false;
        self.finished = t == self.t_end;
        if self.h == 0.0 {
            // Only possible for a solver created with t_end == t0 and adaptive steps.
            self.h = self.dir * self.opts.h_init.unwrap_or(1e-6).min(self.opts.h_max);
        }
        Ok(())
    }

    /// Moves the end point. It must be finite and not behind `t()` in the direction of
    /// integration (`t_end == t()` is allowed and finishes the solver).
    pub fn set_t_end(&mut self, t_end: f64) -> Result<(), OdeError> {
        if !t_end.is_finite() || (t_end - self.t) * self.dir < 0.0 {
            return Err(OdeError::InvalidInterval {
                t0: self.t,
                t_end,
                reason: "new t_end must be finite and not behind t in the direction of integration",
            });
        }
        self.t_end = t_end;
        self.finished = self.t == t_end;
        if self.h == 0.0 && !self.finished {
            self.h = self.dir * self.opts.h_init.unwrap_or(1e-6).min(self.opts.h_max);
        }
        Ok(())
    }

    /// Current time.
    #[inline]
    pub fn t(&self) -> f64 {
        self.t
    }
    /// Current state.
    #[inline]
    pub fn y(&self) -> &S {
        &self.y
    }
    /// `f(t, y)` at the current point (the FSAL derivative).
    #[inline]
    pub fn dy(&self) -> &S {
        &self.dy
    }
    /// Start of the last accepted step (`== t()` before the first step / after `restart`).
    #[inline]
    pub fn t_prev(&self) -> f64 {
        self.t_prev
    }
    /// State at `t_prev()`.
    #[inline]
    pub fn y_prev(&self) -> &S {
        &self.y_prev
    }
    /// Signed proposal for the next step.
    #[inline]
    pub fn h_next(&self) -> f64 {
        self.h
    }
    /// End point.
    #[inline]
    pub fn t_end(&self) -> f64 {
        self.t_end
    }
    /// `+1.0` or `-1.0`.
    #[inline]
    pub fn direction(&self) -> f64 {
        self.dir
    }
    /// Work counters.
    #[inline]
    pub fn stats(&self) -> Stats {
        self.stats
    }
    /// The options in use.
    #[inline]
    pub fn options(&self) -> &Options {
        &self.opts
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `A * c^(k) etc.`: elementary weights of all rooted trees up to order 8.
    /// A tree is a multiset of children (indices into the tree list, non-increasing).
    struct Tree {
        order: usize,
        gamma: f64,
        children: Vec<usize>,
    }

    fn trees_up_to(max_order: usize) -> Vec<Tree> {
        let mut trees = vec![Tree {
            order: 1,
            gamma: 1.0,
            children: vec![],
        }];
        for n in 2..=max_order {
            // all non-increasing index sequences with total order n - 1
            let mut new = Vec::new();
            fn rec(
                trees: &[Tree],
                remaining: usize,
                max_idx: usize,
                cur: &mut Vec<usize>,
                out: &mut Vec<Vec<usize>>,
            ) {
                if remaining == 0 {
                    out.push(cur.clone());
                    return;
                }
                for i in (0..=max_idx).rev() {
                    if trees[i].order <= remaining {
                        cur.push(i);
                        rec(trees, remaining - trees[i].order, i, cur, out);
                        cur.pop();
                    }
                }
            }
            let mut seqs = Vec::new();
            rec(&trees, n - 1, trees.len() - 1, &mut Vec::new(), &mut seqs);
            for ch in seqs {
                let gamma = n as f64 * ch.iter().map(|&i| trees[i].gamma).product::<f64>();
                new.push(Tree {
                    order: n,
                    gamma,
                    children: ch,
                });
            }
            trees.extend(new);
        }
        trees
    }

    /// Elementary weight vectors Φ_i(t) for a tableau of `s` stages.
    fn phis(trees: &[Tree], a: &[[f64; N_STAGES_EXT]], s: usize) -> Vec<Vec<f64>> {
        let mut out: Vec<Vec<f64>> = Vec::new();
        for t in trees {
            let mut v = vec![1.0; s];
            for &c in &t.children {
                let u = &out[c];
                for (i, vi) in v.iter_mut().enumerate() {
                    let aphi: f64 = (0..s).map(|j| a[i][j] * u[j]).sum();
                    *vi *= aphi;
                }
            }
            out.push(v);
        }
        out
    }

    #[test]
    fn tree_counts() {
        let trees = trees_up_to(8);
        let mut counts = [0usize; 9];
        for t in &trees {
            counts[t.order] += 1;
        }
        assert_eq!(&counts[1..], &[1, 1, 2, 4, 9, 20, 48, 115]);
    }

    #[test]
    fn row_sums_equal_nodes() {
        for i in 0..N_STAGES_EXT {
            let s: f64 = A[i].iter().sum();
            assert!(
                (s - C[i]).abs() < 1e-14,
                "stage {i}: sum a = {s}, c = {}",
                C[i]
            );
        }
        for (i, row) in A.iter().enumerate() {
            for (j, &v) in row.iter().enumerate() {
                assert!(
                    j < i || v == 0.0,
                    "A not strictly lower triangular at {i},{j}"
                );
            }
        }
        assert!((B.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        assert!((BHH.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        assert!(E5.iter().sum::<f64>().abs() < 1e-14);
        assert!(E3.iter().sum::<f64>().abs() < 1e-14);
    }

    #[test]
    fn quadrature_conditions() {
        for k in 0..8 {
            let s: f64 = (0..N_STAGES).map(|i| B[i] * C[i].powi(k)).sum();
            let exact = 1.0 / (k as f64 + 1.0);
            assert!((s - exact).abs() < 1e-13, "sum b c^{k} = {s}, want {exact}");
        }
        // b_i a_ij c_j = 1/6, b_i c_i a_ij c_j = 1/8, b_i a_ij c_j^2 = 1/12
        let bac = |p: i32, q: i32| -> f64 {
            (0..N_STAGES)
                .map(|i| {
                    B[i] * C[i].powi(p) * (0..N_STAGES).map(|j| A[i][j] * C[j].powi(q)).sum::<f64>()
                })
                .sum()
        };
        assert!((bac(0, 1) - 1.0 / 6.0).abs() < 1e-13);
        assert!((bac(1, 1) - 1.0 / 8.0).abs() < 1e-13);
        assert!((bac(0, 2) - 1.0 / 12.0).abs() < 1e-13);
    }

    /// All 200 order conditions of order <= 8 for the 8th-order weights, order <= 5 for
    /// the 5th-order embedded formula and <= 3 for the 3rd-order one, and the fact that
    /// both error estimators are not of higher order (they are not identically zero).
    #[test]
    fn all_order_conditions() {
        let trees = trees_up_to(8);
        let ph = phis(&trees, &A, N_STAGES);
        let mut max_err: f64 = 0.0;
        for (t, p) in trees.iter().zip(&ph) {
            let s: f64 = (0..N_STAGES).map(|i| B[i] * p[i]).sum();
            let e = (s - 1.0 / t.gamma).abs();
            max_err = max_err.max(e);
            assert!(e < 1e-12, "order-{} condition violated by {e}", t.order);
            let e5: f64 = (0..N_STAGES).map(|i| E5[i] * p[i]).sum();
            if t.order <= 5 {
                assert!(e5.abs() < 1e-12, "err5 weights, order {}: {e5}", t.order);
            }
            let e3: f64 = (0..N_STAGES).map(|i| E3[i] * p[i]).sum();
            if t.order <= 3 {
                assert!(e3.abs() < 1e-12, "err3 weights, order {}: {e3}", t.order);
            }
        }
        // The embedded formulas are really of order 5 and 3 (some condition fails next).
        let fails = |e: &[f64; N_STAGES], ord: usize| {
            trees.iter().zip(&ph).any(|(t, p)| {
                t.order == ord + 1 && (0..N_STAGES).map(|i| e[i] * p[i]).sum::<f64>().abs() > 1e-6
            })
        };
        assert!(fails(&E5, 5));
        assert!(fails(&E3, 3));
        assert!(max_err < 1e-12);
    }

    /// The dense output at s = 1 / 2 (built with the FSAL stage and the extra stages) must
    /// satisfy the order conditions of order <= 7 for the weights b_i(s) at any s.
    #[test]
    fn dense_output_order_conditions() {
        // b_i(s) such that y(t0 + s h) = y0 + h sum b_i(s) k_i, from the Horner form:
        // u(s) = y0 + s (c1 + s1 (c2 + s (c3 + s1 (c4 + s (c5 + s1 (c6 + s c7))))))
        // with c1 = h Σ b k, c2 = h k0 - c1, c3 = c1 - h k12 - c2, c_{4+r} = h Σ D[r] k.
        let trees = trees_up_to(7);
        let ph = phis(&trees, &A, N_STAGES_EXT);
        for &s in &[0.1, 0.37, 0.5, 0.8] {
            let s1 = 1.0 - s;
            let mut c: [[f64; N_STAGES_EXT]; 8] = [[0.0; N_STAGES_EXT]; 8];
            c[1][..N_STAGES].copy_from_slice(&B);
            for j in 0..N_STAGES_EXT {
                c[2][j] = if j == 0 { 1.0 } else { 0.0 } - c[1][j];
                c[3][j] = c[1][j] - if j == 12 { 1.0 } else { 0.0 } - c[2][j];
                for r in 0..4 {
                    c[4 + r][j] = D[r][j];
                }
            }
            let mut bs = [0.0; N_STAGES_EXT];
            for (j, b) in bs.iter_mut().enumerate() {
                let mut v = c[7][j];
                v = c[6][j] + s * v;
                v = c[5][j] + s1 * v;
                v = c[4][j] + s * v;
                v = c[3][j] + s1 * v;
                v = c[2][j] + s * v;
                v = c[1][j] + s1 * v;
                *b = s * v;
            }
            for (t, p) in trees.iter().zip(&ph) {
                let lhs: f64 = (0..N_STAGES_EXT).map(|i| bs[i] * p[i]).sum();
                let exact = s.powi(t.order as i32) / t.gamma;
                assert!(
                    (lhs - exact).abs() < 1e-12,
                    "dense s={s}, order {}: {lhs} vs {exact}",
                    t.order
                );
            }
        }
    }
}
