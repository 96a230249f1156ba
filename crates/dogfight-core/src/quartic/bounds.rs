//! Exact powers of two and the power-of-two root bounds of [`super::try_real_roots`]
//! (Fujiwara's bound, rounded up).

use super::Quartic;

/// The leading coefficient is dropped when the root bound B has n log2 B above this.
pub(super) const MAX_LOG2_BOUND_N: i64 = 700;

/// floor(log2 |x|) for finite non-zero x (subnormals included).
#[inline]
pub(super) fn exponent(x: f64) -> i32 {
    let bits = x.abs().to_bits();
    let e = ((bits >> 52) & 0x7ff) as i32;
    if e == 0 {
        let m = bits & ((1u64 << 52) - 1);
        63 - m.leading_zeros() as i32 - 1074
    } else {
        e - 1023
    }
}

/// 2^k for -1022 <= k <= 1023.
#[inline]
pub(super) fn pow2(k: i32) -> f64 {
    debug_assert!((-1022..=1023).contains(&k));
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// x * 2^k, exactly unless the result under- or overflows.
pub(super) fn scale2(x: f64, k: i32) -> f64 {
    let mut x = x;
    let mut k = k;
    while k > 1000 {
        x *= pow2(1000);
        k -= 1000;
    }
    while k < -1000 {
        x *= pow2(-1000);
        k += 1000;
    }
    x * pow2(k)
}

/// ceil(t / k) for k = 1..=4 (constant divisors).
#[inline]
fn ceil_div(t: i32, k: usize) -> i32 {
    match k {
        1 => t,
        2 => (t + 1) >> 1,
        3 => -((-t).div_euclid(3)),
        _ => (t + 3) >> 2,
    }
}

/// An integer L with every root |z| < 2^L (Fujiwara's bound 2 max_k |c_{n-k}/c_n|^(1/k),
/// each ratio rounded up to a power of two). Requires c[n] != 0 and c[0] != 0.
pub(super) fn log2_bound(c: &Quartic, n: usize) -> i32 {
    let en = exponent(c[n]);
    let mut l = i32::MIN;
    for k in 1..=n {
        let a = c[n - k];
        if a != 0.0 {
            // |a / c_n| < 2^t
            l = l.max(ceil_div(exponent(a) - en + 1, k));
        }
    }
    // |z| <= 2 * 2^l, strictly less than 2^(l + 1) because each ratio bound is strict.
    (l + 1).max(-1000)
}

/// 2^-L with every root |z| > 2^-L: the same bound for the reversed polynomial. Requires
/// c[0] != 0.
#[inline]
pub(super) fn lower_bound<const N: usize>(c: &Quartic) -> f64 {
    let e0 = exponent(c[0]);
    let mut l = i32::MIN;
    for (k, &a) in c.iter().enumerate().take(N + 1).skip(1) {
        if a != 0.0 {
            l = l.max(ceil_div(exponent(a) - e0 + 1, k));
        }
    }
    pow2((-(l.saturating_add(1))).clamp(-1022, 1022))
}
