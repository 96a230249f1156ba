//! The DOP853 tableau: coefficients of Hairer's `dop853.f` (identical to SciPy's
//! `dop853_coefficients.py`) and the rooted-tree order conditions that check them.
//!
//! Stages are numbered from 0: stages 0..=11 form the method, stage 12 is the FSAL
//! derivative f(t + h, y_new) (its row in `A` is `B`), stages 13..=15 are the extra
//! stages of the dense output.

/// Number of stages of the 8th-order formula.
pub(super) const N_STAGES: usize = 12;
/// Number of stages including the FSAL stage and the three dense-output stages.
pub(super) const N_STAGES_EXT: usize = 16;

/// Nodes `c_i`.
#[allow(clippy::excessive_precision)]
pub(super) const C: [f64; N_STAGES_EXT] = [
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
pub(super) const A: [[f64; N_STAGES_EXT]; N_STAGES_EXT] = {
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
pub(super) const B: [f64; N_STAGES] = {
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
pub(super) const BHH: [f64; 3] = [
    0.244094488188976377952755905512e+00,
    0.733846688281611857341361741547e+00,
    0.220588235294117647058823529412e-01,
];

/// Coefficients `er_i` of the 5th-order error estimate (`b - b̂₅`).
#[allow(clippy::excessive_precision)]
pub(super) const E5: [f64; N_STAGES] = {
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
pub(super) const E3: [f64; N_STAGES] = {
    let mut e = B;
    e[0] -= BHH[0];
    e[8] -= BHH[1];
    e[11] -= BHH[2];
    e
};

/// Dense-output coefficients `d_{4..7, j}` (rows = interpolant coefficients 4..7,
/// columns = stages 0..=15).
#[allow(clippy::excessive_precision)]
pub(super) const D: [[f64; N_STAGES_EXT]; 4] = {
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
