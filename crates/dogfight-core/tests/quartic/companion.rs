//! The reference: eigenvalues of the balanced companion matrix (EISPACK balanc + hqr,
//! 1-based like the original).

#![allow(clippy::needless_range_loop)]

use super::*;

fn sign(a: f64, b: f64) -> f64 {
    if b >= 0.0 {
        a.abs()
    } else {
        -a.abs()
    }
}

type Mat = [[f64; 5]; 5];

fn balanc(a: &mut Mat, n: usize) {
    const RADIX: f64 = 2.0;
    let sqrdx = RADIX * RADIX;
    let mut last = false;
    while !last {
        last = true;
        for i in 1..=n {
            let mut r = 0.0;
            let mut c = 0.0;
            for j in 1..=n {
                if j != i {
                    c += a[j][i].abs();
                    r += a[i][j].abs();
                }
            }
            if c != 0.0 && r != 0.0 {
                let mut g = r / RADIX;
                let mut f = 1.0;
                let s = c + r;
                while c < g {
                    f *= RADIX;
                    c *= sqrdx;
                }
                g = r * RADIX;
                while c > g {
                    f /= RADIX;
                    c /= sqrdx;
                }
                if (c + r) / f < 0.95 * s {
                    last = false;
                    let g = 1.0 / f;
                    for j in 1..=n {
                        a[i][j] *= g;
                    }
                    for j in 1..=n {
                        a[j][i] *= f;
                    }
                }
            }
        }
    }
}

/// Eigenvalues (re, im) of the upper Hessenberg matrix a[1..=n][1..=n]; `None` if the
/// iteration does not converge.
fn hqr(a: &mut Mat, n: usize) -> Option<Vec<(f64, f64)>> {
    let mut wr = [0.0; 5];
    let mut wi = [0.0; 5];
    let mut anorm = 0.0;
    for i in 1..=n {
        for j in i.saturating_sub(1).max(1)..=n {
            anorm += a[i][j].abs();
        }
    }
    let mut nn = n as isize;
    let mut t = 0.0;
    while nn >= 1 {
        let mut its = 0;
        loop {
            let mut l = nn;
            while l >= 2 {
                let lu = l as usize;
                let mut s = a[lu - 1][lu - 1].abs() + a[lu][lu].abs();
                if s == 0.0 {
                    s = anorm;
                }
                if a[lu][lu - 1].abs() + s == s {
                    a[lu][lu - 1] = 0.0;
                    break;
                }
                l -= 1;
            }
            let nu = nn as usize;
            let mut x = a[nu][nu];
            if l == nn {
                wr[nu] = x + t;
                wi[nu] = 0.0;
                nn -= 1;
            } else {
                let mut y = a[nu - 1][nu - 1];
                let mut w = a[nu][nu - 1] * a[nu - 1][nu];
                if l == nn - 1 {
                    let p = 0.5 * (y - x);
                    let q = p * p + w;
                    let mut z = q.abs().sqrt();
                    x += t;
                    if q >= 0.0 {
                        z = p + sign(z, p);
                        wr[nu - 1] = x + z;
                        wr[nu] = x + z;
                        if z != 0.0 {
                            wr[nu] = x - w / z;
                        }
                        wi[nu - 1] = 0.0;
                        wi[nu] = 0.0;
                    } else {
                        wr[nu - 1] = x + p;
                        wr[nu] = x + p;
                        wi[nu - 1] = -z;
                        wi[nu] = z;
                    }
                    nn -= 2;
                } else {
                    if its == 200 {
                        return None;
                    }
                    if its > 0 && its % 10 == 0 {
                        t += x;
                        for i in 1..=nu {
                            a[i][i] -= x;
                        }
                        let s = a[nu][nu - 1].abs() + a[nu - 1][nu - 2].abs();
                        x = 0.75 * s;
                        y = x;
                        w = -0.4375 * s * s;
                    }
                    its += 1;
                    let mut m = nn - 2;
                    let (mut p, mut q, mut r);
                    loop {
                        let mu = m as usize;
                        let z = a[mu][mu];
                        let rr = x - z;
                        let ss = y - z;
                        p = (rr * ss - w) / a[mu + 1][mu] + a[mu][mu + 1];
                        q = a[mu + 1][mu + 1] - z - rr - ss;
                        r = a[mu + 2][mu + 1];
                        let s = p.abs() + q.abs() + r.abs();
                        p /= s;
                        q /= s;
                        r /= s;
                        if m == l {
                            break;
                        }
                        let u = a[mu][mu - 1].abs() * (q.abs() + r.abs());
                        let v =
                            p.abs() * (a[mu - 1][mu - 1].abs() + z.abs() + a[mu + 1][mu + 1].abs());
                        if u + v == v {
                            break;
                        }
                        m -= 1;
                    }
                    let mu = m as usize;
                    for i in (mu + 2)..=nu {
                        a[i][i - 2] = 0.0;
                        if i != mu + 2 {
                            a[i][i - 3] = 0.0;
                        }
                    }
                    let lu = l as usize;
                    for k in mu..nu {
                        if k != mu {
                            p = a[k][k - 1];
                            q = a[k + 1][k - 1];
                            r = 0.0;
                            if k != nu - 1 {
                                r = a[k + 2][k - 1];
                            }
                            x = p.abs() + q.abs() + r.abs();
                            if x != 0.0 {
                                p /= x;
                                q /= x;
                                r /= x;
                            }
                        }
                        let s = sign((p * p + q * q + r * r).sqrt(), p);
                        if s != 0.0 {
                            if k == mu {
                                if lu != mu {
                                    a[k][k - 1] = -a[k][k - 1];
                                }
                            } else {
                                a[k][k - 1] = -s * x;
                            }
                            p += s;
                            x = p / s;
                            y = q / s;
                            let z = r / s;
                            q /= p;
                            r /= p;
                            for j in k..=nu {
                                p = a[k][j] + q * a[k + 1][j];
                                if k != nu - 1 {
                                    p += r * a[k + 2][j];
                                    a[k + 2][j] -= p * z;
                                }
                                a[k + 1][j] -= p * y;
                                a[k][j] -= p * x;
                            }
                            let mmin = if nu < k + 3 { nu } else { k + 3 };
                            for i in lu..=mmin {
                                p = x * a[i][k] + y * a[i][k + 1];
                                if k != nu - 1 {
                                    p += z * a[i][k + 2];
                                    a[i][k + 2] -= p * r;
                                }
                                a[i][k + 1] -= p * q;
                                a[i][k] -= p;
                            }
                        }
                    }
                }
            }
            if l >= nn - 1 {
                break;
            }
        }
    }
    Some((1..=n).map(|i| (wr[i], wi[i])).collect())
}

/// All complex roots of the polynomial (ascending coefficients, degree = last non-zero one)
/// as eigenvalues of its balanced companion matrix, after removing exact roots x = 0 (zero
/// trailing coefficients).
pub fn eig_roots(c: &[f64; 5]) -> Vec<(f64, f64)> {
    try_eig_roots(c).expect("hqr converges")
}

pub fn try_eig_roots(c: &[f64; 5]) -> Option<Vec<(f64, f64)>> {
    let mut n = 4;
    while n > 0 && c[n] == 0.0 {
        n -= 1;
    }
    let mut zeros = vec![];
    let mut c = *c;
    while n > 0 && c[0] == 0.0 {
        zeros.push((0.0, 0.0));
        c.copy_within(1..5, 0);
        c[4] = 0.0;
        n -= 1;
    }
    if n == 0 {
        return Some(zeros);
    }
    let mut a: Mat = [[0.0; 5]; 5];
    for k in 1..=n {
        a[1][k] = -c[n - k] / c[n];
    }
    for j in 2..=n {
        a[j][j - 1] = 1.0;
    }
    balanc(&mut a, n);
    let mut e = hqr(&mut a, n)?;
    e.extend(zeros);
    Some(e)
}

// ------------------------------------------------------------------------------------
// The reference itself
// ------------------------------------------------------------------------------------

#[test]
fn reference_eigenvalues_are_right() {
    let c = from_roots(2.0, &[-3.0, 0.5, 1.25, 7.0]);
    let mut e: Vec<f64> = eig_roots(&c).iter().map(|z| z.0).collect();
    e.sort_by(|a, b| a.partial_cmp(b).unwrap());
    for (a, b) in e.iter().zip([-3.0, 0.5, 1.25, 7.0]) {
        assert!(rel(*a, b) < 1e-12, "{e:?}");
    }
    // (x^2 + 1)(x^2 + 2x + 5): +-i, -1 +- 2i
    let c = Builder::new(1.0).quad(0.0, 1.0).quad(2.0, 5.0).build();
    let mut e = eig_roots(&c);
    e.sort_by(|a, b| (a.0, a.1).partial_cmp(&(b.0, b.1)).unwrap());
    let want = [(-1.0, -2.0), (-1.0, 2.0), (0.0, -1.0), (0.0, 1.0)];
    for (z, w) in e.iter().zip(want) {
        assert!(
            (z.0 - w.0).abs() < 1e-12 && (z.1 - w.1).abs() < 1e-12,
            "{e:?}"
        );
    }
}
