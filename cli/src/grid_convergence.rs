//! The discretisation error of one scalar from runs at three or more spacings: the procedure of
//! Celik, Ghia, Roache, Freitas, Coleman & Raad (2008), "Procedure for estimation and reporting of
//! uncertainty due to discretization in CFD applications", J. Fluids Eng. 130, 078001 (the grid
//! convergence index of ASME V&V 20).
//!
//! With h₁ < h₂ < h₃ the three finest spacings and φ₁, φ₂, φ₃ the scalar on them, r₂₁ = h₂/h₁,
//! r₃₂ = h₃/h₂, ε₂₁ = φ₂ − φ₁ and ε₃₂ = φ₃ − φ₂:
//! - the convergence ratio R = ε₂₁/ε₃₂ says whether the series converges monotonically (0 < R < 1),
//!   oscillates (R < 0) or diverges (R ≥ 1); only a monotone series has an order and an error bar;
//! - the apparent order p solves p = |ln|ε₃₂/ε₂₁| + q(p)| / ln r₂₁ with
//!   q(p) = ln((r₂₁ᵖ − s)/(r₃₂ᵖ − s)), s = sign(ε₃₂/ε₂₁) (Celik's eqs. 3–4; q = 0 for equal ratios);
//! - the extrapolated value φ_ext = (r₂₁ᵖ φ₁ − φ₂)/(r₂₁ᵖ − 1) (eq. 5);
//! - the fine-grid convergence index GCI = 1.25 e_a/(r₂₁ᵖ − 1), e_a = |(φ₁ − φ₂)/φ₁| (eqs. 6–8).

use serde::Serialize;

/// How the three finest values of a series behave as the spacing falls.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Convergence {
    /// 0 < R < 1 (or the three values equal): the differences shrink, keeping their sign.
    Monotone,
    /// R < 0: the differences change sign.
    Oscillatory,
    /// R ≥ 1: the differences grow as the spacing falls.
    Divergent,
}

/// What the three finest values say about the discretisation error.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ErrorEstimate {
    pub convergence: Convergence,
    /// R = ε₂₁/ε₃₂ (undefined when ε₃₂ = 0).
    pub ratio: Option<f64>,
    /// The apparent order p (monotone series only).
    pub order: Option<f64>,
    /// φ_ext (monotone series only).
    pub extrapolated: Option<f64>,
    /// GCI on the finest spacing, relative to |φ₁| (monotone series only).
    pub gci_fine: Option<f64>,
    /// φ₁ − φ₂: the finest pair's difference, the only indicator of a series that is not monotone.
    pub difference_fine: f64,
}

/// Celik's safety factor for three or more spacings.
const SAFETY_FACTOR: f64 = 1.25;
/// Fixed-point iterations for the apparent order, and the change at which they stop.
const ORDER_ITERATIONS: usize = 200;
const ORDER_TOLERANCE: f64 = 1e-12;

/// The estimate from the three finest of `(spacing, value)` pairs (any order; at least three distinct
/// spacings). `None` with fewer than three or a non-finite value.
pub fn estimate(samples: &[(f64, f64)]) -> Option<ErrorEstimate> {
    let mut sorted: Vec<(f64, f64)> = samples.to_vec();
    if sorted
        .iter()
        .any(|&(h, v)| !(h.is_finite() && h > 0.0 && v.is_finite()))
    {
        return None;
    }
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    sorted.dedup_by(|a, b| a.0 == b.0);
    let [(h1, f1), (h2, f2), (h3, f3)] = *sorted.get(..3)? else {
        return None;
    };
    let (r21, r32) = (h2 / h1, h3 / h2);
    let (e21, e32) = (f2 - f1, f3 - f2);
    let difference_fine = f1 - f2;
    let not_monotone = |convergence, ratio| ErrorEstimate {
        convergence,
        ratio,
        order: None,
        extrapolated: None,
        gci_fine: None,
        difference_fine,
    };
    if e32 == 0.0 {
        if e21 == 0.0 {
            // Three equal values: converged to the bit, no error to estimate.
            return Some(ErrorEstimate {
                convergence: Convergence::Monotone,
                ratio: None,
                order: None,
                extrapolated: Some(f1),
                gci_fine: Some(0.0),
                difference_fine,
            });
        }
        return Some(not_monotone(Convergence::Divergent, None));
    }
    let ratio = e21 / e32;
    if ratio < 0.0 {
        return Some(not_monotone(Convergence::Oscillatory, Some(ratio)));
    }
    if ratio >= 1.0 {
        return Some(not_monotone(Convergence::Divergent, Some(ratio)));
    }
    if ratio == 0.0 {
        // The two finest agree to the bit: the finest pair has converged.
        return Some(ErrorEstimate {
            convergence: Convergence::Monotone,
            ratio: Some(0.0),
            order: None,
            extrapolated: Some(f1),
            gci_fine: Some(0.0),
            difference_fine,
        });
    }
    let Some(p) = apparent_order(r21, r32, e21, e32) else {
        return Some(not_monotone(Convergence::Monotone, Some(ratio)));
    };
    let rp = r21.powf(p);
    let extrapolated = (rp * f1 - f2) / (rp - 1.0);
    let gci_fine = (f1 != 0.0).then(|| SAFETY_FACTOR * ((f1 - f2) / f1).abs() / (rp - 1.0));
    Some(ErrorEstimate {
        convergence: Convergence::Monotone,
        ratio: Some(ratio),
        order: Some(p),
        extrapolated: Some(extrapolated),
        gci_fine,
        difference_fine,
    })
}

/// Apparent orders outside this range are not those of a method of order 1–2 in its asymptotic range
/// (Celik et al. 2008 warn that p can come out unreasonable when the spacings are not in it).
const ORDER_RANGE: (f64, f64) = (0.5, 4.0);
/// Below this relative difference of the two finest values (`numerics.ppe_tolerance`'s default) the
/// series reflects the solver's tolerances and round-off, not the discretisation.
const TOLERANCE_LEVEL: f64 = 1e-5;

/// What a reader must not take from an estimate at face value, or `None`: a monotone series whose
/// apparent order lies outside 0.5–4 (outside the asymptotic range: its extrapolation and GCI are not to
/// be trusted), or a finest pair that differs by less than 1e-5 of the finest value (any verdict is then
/// the solver's tolerance speaking).
pub fn caution(e: &ErrorEstimate, finest: f64) -> Option<&'static str> {
    if finest != 0.0
        && (e.difference_fine / finest).abs() < TOLERANCE_LEVEL
        && e.difference_fine != 0.0
    {
        return Some(
            "the two finest differ by less than 1e-5 of the value: the solver's tolerance, not the \
             discretisation",
        );
    }
    match e.order {
        Some(p) if p < ORDER_RANGE.0 => Some(
            "apparent order below 0.5: not in the asymptotic range, the extrapolation and GCI are not \
             to be trusted",
        ),
        Some(p) if p > ORDER_RANGE.1 => Some(
            "apparent order above 4: not in the asymptotic range, the extrapolation and GCI are not \
             to be trusted",
        ),
        _ => None,
    }
}

/// The apparent order by fixed-point iteration of Celik's eq. 3 from q = 0; `None` if it does not settle.
fn apparent_order(r21: f64, r32: f64, e21: f64, e32: f64) -> Option<f64> {
    let s = (e32 / e21).signum();
    let log_ratio = (e32 / e21).abs().ln();
    let mut p = (log_ratio / r21.ln()).abs();
    for _ in 0..ORDER_ITERATIONS {
        let q = ((r21.powf(p) - s) / (r32.powf(p) - s)).ln();
        let next = ((log_ratio + q) / r21.ln()).abs();
        if !next.is_finite() {
            return None;
        }
        if (next - p).abs() <= ORDER_TOLERANCE * next.max(1.0) {
            return Some(next);
        }
        p = next;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// φ(h) = φ₀ + C hᵖ sampled exactly gives back p and φ₀, for equal and for unequal ratios.
    #[test]
    fn recovers_order_and_limit_of_a_power_law() {
        for (hs, p) in [
            ([1.0f64, 2.0, 4.0], 2.0f64),
            ([2.5, 5.0, 10.0], 1.0),
            ([2.5, 4.0, 10.0], 1.5),
        ] {
            let samples: Vec<(f64, f64)> = hs.iter().map(|&h| (h, 3.0 + 0.2 * h.powf(p))).collect();
            let e = estimate(&samples).unwrap();
            assert_eq!(e.convergence, Convergence::Monotone);
            assert!((e.order.unwrap() - p).abs() < 1e-8, "{hs:?}: {e:?}");
            assert!(
                (e.extrapolated.unwrap() - 3.0).abs() < 1e-9,
                "{hs:?}: {e:?}"
            );
            // GCI = 1.25 |φ₁ − φ₂| / (|φ₁| (r^p − 1)), with φ₁ − φ_ext = (φ₂ − φ₁)/(r^p − 1).
            let (f1, f_ext) = (samples[0].1, 3.0);
            let expected = 1.25 * (f1 - f_ext).abs() / f1.abs();
            assert!((e.gci_fine.unwrap() - expected).abs() < 1e-9, "{e:?}");
        }
    }

    /// Celik et al.'s Table 1 (the reattachment length): r₂₁ = 1.5, r₃₂ = 1.333, φ 6.063 / 5.972 / 5.863
    /// from fine to coarse give p = 1.53, φ_ext = 6.1685 and GCI_fine = 2.2 %.
    #[test]
    fn reproduces_celik_table_1() {
        let h1 = 1.0;
        let samples = [(h1, 6.063), (1.5 * h1, 5.972), (1.5 * 1.333 * h1, 5.863)];
        let e = estimate(&samples).unwrap();
        assert_eq!(e.convergence, Convergence::Monotone);
        assert!((e.order.unwrap() - 1.53).abs() < 0.01, "{e:?}");
        assert!((e.extrapolated.unwrap() - 6.1685).abs() < 2e-3, "{e:?}");
        assert!((e.gci_fine.unwrap() - 0.0217).abs() < 5e-4, "{e:?}");
    }

    /// Differences that change sign or grow are flagged, with no order, limit or bar: only φ₁ − φ₂.
    #[test]
    fn flags_oscillatory_and_divergent_series() {
        let oscillatory = estimate(&[(5.0, 1.0), (10.0, 1.2), (20.0, 0.9)]).unwrap();
        assert_eq!(oscillatory.convergence, Convergence::Oscillatory);
        assert_eq!((oscillatory.order, oscillatory.gci_fine), (None, None));
        assert!((oscillatory.difference_fine + 0.2).abs() < 1e-12);
        // The Greenhow & Lin penetration at 0.12 s on 1c82bb1: 0.1459 / 0.1409 / 0.1394 m at dx 5 / 10 / 20 mm.
        let divergent = estimate(&[(0.02, 0.1394), (0.01, 0.1409), (0.005, 0.1459)]).unwrap();
        assert_eq!(divergent.convergence, Convergence::Divergent);
        assert_eq!(divergent.extrapolated, None);
        assert!((divergent.difference_fine - 0.005).abs() < 1e-12);
    }

    /// A clean second-order series raises no caution; an order outside 0.5–4 or a finest pair within
    /// the solver's tolerance does.
    #[test]
    fn cautions_name_what_the_estimate_cannot_say() {
        let clean = [(1.0, 3.2), (2.0, 3.8), (4.0, 6.2)];
        assert_eq!(caution(&estimate(&clean).unwrap(), 3.2), None);
        // φ = 3 + 0.2 h^0.2 and φ = 3 + 0.2 h^5: monotone, with orders no SPH method of order 1–2 shows.
        for p in [0.2f64, 5.0] {
            let samples: Vec<(f64, f64)> = [1.0f64, 2.0, 4.0]
                .iter()
                .map(|&h| (h, 3.0 + 0.2 * h.powf(p)))
                .collect();
            let e = estimate(&samples).unwrap();
            assert_eq!(e.convergence, Convergence::Monotone);
            assert!(
                caution(&e, samples[0].1).unwrap().contains("asymptotic"),
                "{p}: {e:?}"
            );
        }
        let flat = [(1.0, 441.450), (2.0, 441.452), (4.0, 441.46)];
        let e = estimate(&flat).unwrap();
        assert!(caution(&e, 441.450).unwrap().contains("tolerance"), "{e:?}");
    }

    /// Only the three finest spacings count; fewer than three distinct ones or a NaN give no estimate.
    #[test]
    fn uses_the_three_finest_and_refuses_too_few() {
        let four = [
            (8.0, 100.0),
            (4.0, 3.0 + 0.2 * 16.0),
            (2.0, 3.0 + 0.2 * 4.0),
            (1.0, 3.2),
        ];
        let e = estimate(&four).unwrap();
        assert!((e.order.unwrap() - 2.0).abs() < 1e-8);
        assert_eq!(estimate(&[(1.0, 1.0), (2.0, 2.0)]), None);
        assert_eq!(estimate(&[(1.0, 1.0), (1.0, 1.5), (2.0, 2.0)]), None);
        assert_eq!(estimate(&[(1.0, f64::NAN), (2.0, 1.0), (4.0, 2.0)]), None);
    }
}
