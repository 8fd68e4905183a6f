//! Influence of one flat triangle with linear (nodal) shape functions on one point: the single layer
//! `S_j(x) = ∫_T N_j(y) G(x, y) dA_y` and the double layer `D_j(x) = ∫_T N_j(y) ∂G/∂n_y(x, y) dA_y`,
//! `G = 1/(4π|x − y|)`, `n` the triangle's unit normal (from the vertex order, counter-clockwise),
//! `j = 0, 1, 2` the vertices.
//!
//! [`influence_exact`] is closed form for every point, on the panel, near it or far away (the
//! potential-integral formulas of Wilton, Rao, Glisson, Schaubert, Al-Bundak & Butler 1984, IEEE
//! TAP 32(3), eqs. 3–7, in the edge form of Graglia 1993, IEEE TAP 41(10); the solid angle of the
//! triangle by van Oosterom & Strackee 1983, IEEE TBME 30(2), eq. 8). With `w = (x − y)·n` the
//! height of `x` over the plane, `ρ₀` its foot, and for each edge `k` its unit tangent `l_k`,
//! in-plane outward normal `u_k = l_k × n`, `t_k = (y_k − x)·u_k`, `l±` the signed distances of its
//! end points along `l_k`, `R±` their distances to `x`, `R₀² = t_k² + w²` and
//! `f_k = ln((R⁺ + l⁺)/(R⁻ + l⁻))`:
//!
//! * `∫ 1/R = Σ t_k f_k − |w| Σ β_k`, `β_k = atan(t_k l⁺/(R₀² + |w|R⁺)) − atan(t_k l⁻/(R₀² + |w|R⁻))`;
//! * `∫ (ρ − ρ₀)/R = ½ Σ u_k (R₀² f_k + l⁺R⁺ − l⁻R⁻)`;
//! * `∫ w/R³ = Ω` (signed solid angle), `∫ (ρ − ρ₀)/R³ = −Σ u_k f_k`;
//!
//! and with `N_j(y) = N_j(ρ₀) + g_j·(y − ρ₀)` (`g_j` the in-plane gradient of the linear shape
//! function): `4π S_j = N_j(ρ₀) ∫1/R + g_j·∫(ρ − ρ₀)/R`, `4π D_j = N_j(ρ₀) Ω + w g_j·∫(ρ − ρ₀)/R³`.
//! The terms `f_k` multiply `t_k`, `R₀²` or `w`, all of which vanish where `f_k` does not exist (the
//! point on an edge's line), so those products are taken as their limit 0: the self panels (the
//! point at a vertex) and points on an edge come out finite and exact, and the near-singular case
//! (a point at 1 % of a panel size) costs the same as any other.
//!
//! [`influence`] uses Gauss rules on the triangle (Strang & Fix 1973 / Radon 7-point, degree 5;
//! 3-point, degree 2) beyond [`Bem3dRules`]' distance ratios and the exact formulas inside them.

use crate::math::{abs, atan2, ln, sqrt};

/// 1/(4π).
const INV_4PI: f64 = 1.0 / (4.0 * crate::math::PI);

/// Single- and double-layer coefficients of a panel's three vertex shape functions at a point
/// (`slp` [m], `dlp` [1]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C)]
pub struct PanelInfluence {
    /// `S_j`, j = vertex 0, 1, 2 of the panel [m].
    pub slp: [f64; 3],
    /// `D_j`, j = vertex 0, 1, 2 of the panel [1].
    pub dlp: [f64; 3],
}

/// When [`influence`] uses quadrature instead of the exact formulas: with `d` the distance of the
/// point from the panel's centroid and `h` the panel's longest edge, the 3-point rule for `d > far·h`,
/// the 7-point rule for `mid·h < d ≤ far·h`, the exact formulas for `d ≤ mid·h`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C)]
pub struct Bem3dRules {
    /// Distance ratio beyond which the 7-point rule is used [1] (≥ 1).
    pub mid: f64,
    /// Distance ratio beyond which the 3-point rule is used [1] (≥ `mid`).
    pub far: f64,
}

impl Bem3dRules {
    /// Default: exact within 2 panel sizes, 7 points to 6, 3 points beyond. The quadrature error is
    /// below 5e-4 of a coefficient's size (largest just beyond 6 panel sizes, where the 3-point rule
    /// starts; tests/bem3d_panel.rs) and changes the sphere's Dirichlet → Neumann error by less
    /// than 1e-3 of itself (tests/bem3d_sphere.rs, docs/bem3d.md).
    pub const DEFAULT: Bem3dRules = Bem3dRules { mid: 2.0, far: 6.0 };
    /// Exact formulas for every panel (the reference): the switch distances are beyond any mesh.
    pub const EXACT: Bem3dRules = Bem3dRules { mid: 1e300, far: 1e300 };

    /// Checks `1 ≤ mid ≤ far` (infinite allowed).
    pub fn validate(&self) -> crate::Result<()> {
        if !(self.mid >= 1.0 && self.far >= self.mid) {
            return Err(crate::Error::InvalidParameter {
                what: "bem3d rules: need 1 <= mid <= far",
            });
        }
        Ok(())
    }
}

impl Default for Bem3dRules {
    fn default() -> Self {
        Bem3dRules::DEFAULT
    }
}

#[inline(always)]
pub(super) fn sub(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline(always)]
pub(super) fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
pub(super) fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Unit normal and area of a triangle (`(n, A)`; A = 0 and n = 0 for a degenerate one).
#[inline]
pub fn normal_area(a: &[[f64; 3]; 3]) -> ([f64; 3], f64) {
    let c = cross(&sub(&a[1], &a[0]), &sub(&a[2], &a[0]));
    let m = sqrt(dot(&c, &c));
    if !(m > 0.0) {
        return ([0.0; 3], 0.0);
    }
    ([c[0] / m, c[1] / m, c[2] / m], 0.5 * m)
}

/// Signed solid angle subtended at `x` by the triangle `a` (van Oosterom & Strackee 1983, eq. 8):
/// positive on the side the normal points to, in (−2π, 2π).
#[inline]
pub fn solid_angle(x: &[f64; 3], a: &[[f64; 3]; 3]) -> f64 {
    let r = [sub(&a[0], x), sub(&a[1], x), sub(&a[2], x)];
    let m = [
        sqrt(dot(&r[0], &r[0])),
        sqrt(dot(&r[1], &r[1])),
        sqrt(dot(&r[2], &r[2])),
    ];
    let triple = dot(&r[0], &cross(&r[1], &r[2]));
    let den = m[0] * m[1] * m[2] + dot(&r[0], &r[1]) * m[2] + dot(&r[0], &r[2]) * m[1] + dot(&r[1], &r[2]) * m[0];
    // triple = −2A·w, so the angle seen from the side the normal points to is −2·atan2(triple, den)
    -2.0 * atan2(triple, den)
}

/// Exact single- and double-layer coefficients of the panel `a` (vertices counter-clockwise about its
/// normal) at `x` (see the module doc). `x_in_plane` declares that `x` lies in the panel's plane (a
/// collocation node that is a vertex of the panel): the height `w` is then taken as exactly 0 and
/// the double layer vanishes. A degenerate (zero-area) panel gives zeros.
pub fn influence_exact(x: &[f64; 3], a: &[[f64; 3]; 3], x_in_plane: bool) -> PanelInfluence {
    let (n, area) = normal_area(a);
    if !(area > 0.0) {
        return PanelInfluence::default();
    }
    let w = if x_in_plane { 0.0 } else { dot(&sub(x, &a[0]), &n) };
    let aw = abs(w);
    let dv = [sub(&a[0], x), sub(&a[1], x), sub(&a[2], x)];
    let rv = [
        sqrt(dot(&dv[0], &dv[0])),
        sqrt(dot(&dv[1], &dv[1])),
        sqrt(dot(&dv[2], &dv[2])),
    ];
    let mut i1 = 0.0; // ∫ 1/R
    let mut irho = [0.0; 3]; // ∫ (ρ − ρ₀)/R
    let mut irho3 = [0.0; 3]; // ∫ (ρ − ρ₀)/R³, times w
    for k in 0..3 {
        let (p, q) = (k, (k + 1) % 3);
        let e = sub(&a[q], &a[p]);
        let len = sqrt(dot(&e, &e));
        let l = [e[0] / len, e[1] / len, e[2] / len];
        let u = cross(&l, &n);
        let t = dot(&dv[p], &u);
        let (lm, lp) = (dot(&dv[p], &l), dot(&dv[q], &l));
        let (rm, rp) = (rv[p], rv[q]);
        let r02 = t * t + w * w;
        // f = ln((R⁺ + l⁺)/(R⁻ + l⁻)), in the form without cancellation
        let f = if r02 <= (1e-14 * len) * (1e-14 * len) {
            0.0 // multiplied below by t, R₀² or w, all 0 here
        } else if lm >= 0.0 {
            ln((rp + lp) / (rm + lm))
        } else if lp <= 0.0 {
            ln((rm - lm) / (rp - lp))
        } else {
            ln((rp + lp) * (rm - lm) / r02)
        };
        let beta = atan2(t * lp, r02 + aw * rp) - atan2(t * lm, r02 + aw * rm);
        i1 += t * f - aw * beta;
        let s = 0.5 * (r02 * f + lp * rp - lm * rm);
        for d in 0..3 {
            irho[d] += s * u[d];
            irho3[d] -= w * f * u[d];
        }
    }
    let omega = if x_in_plane { 0.0 } else { solid_angle(x, a) };
    let mut out = PanelInfluence::default();
    let two_a = 2.0 * area;
    for j in 0..3 {
        // g_j = n × (a_{j+2} − a_{j+1}) / 2A; N_j(ρ₀) = g_j·(x − a_{j+1})
        let opp = sub(&a[(j + 2) % 3], &a[(j + 1) % 3]);
        let c = cross(&n, &opp);
        let g = [c[0] / two_a, c[1] / two_a, c[2] / two_a];
        let nj = dot(&g, &sub(x, &a[(j + 1) % 3]));
        out.slp[j] = INV_4PI * (nj * i1 + dot(&g, &irho));
        out.dlp[j] = INV_4PI * (nj * omega + dot(&g, &irho3));
    }
    out
}

/// 3-point rule (degree 2): barycentric coordinates, weights summing to 1.
const TRI3: [([f64; 3], f64); 3] = [
    ([2.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0], 1.0 / 3.0),
    ([1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0], 1.0 / 3.0),
    ([1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0], 1.0 / 3.0),
];

// Radon's 7-point rule (degree 5): a1 = (6 − √15)/21, a2 = (6 + √15)/21, weights (155 ∓ √15)/1200.
const A1: f64 = 0.101_286_507_323_456_33;
const B1: f64 = 0.797_426_985_353_087_3;
const W1: f64 = 0.125_939_180_544_827_15;
const A2: f64 = 0.470_142_064_105_115_05;
const B2: f64 = 0.059_715_871_789_769_82;
const W2: f64 = 0.132_394_152_788_506_2;

/// 7-point rule (degree 5): barycentric coordinates, weights summing to 1.
pub(super) const TRI7: [([f64; 3], f64); 7] = [
    ([1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0], 0.225),
    ([B1, A1, A1], W1),
    ([A1, B1, A1], W1),
    ([A1, A1, B1], W1),
    ([B2, A2, A2], W2),
    ([A2, B2, A2], W2),
    ([A2, A2, B2], W2),
];

/// A panel's vertices with what the quadrature needs precomputed: centroid, squared longest edge,
/// unit normal, area and the points of the 3- and 7-point rules. Build it once per panel and reuse
/// it for many points ([`influence_geom`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PanelGeom {
    /// Vertices [m] (counter-clockwise about the normal).
    pub a: [[f64; 3]; 3],
    /// Centroid [m].
    pub c: [f64; 3],
    /// Squared longest edge [m²].
    pub h2: f64,
    /// Unit normal (zero for a degenerate panel).
    pub n: [f64; 3],
    /// Area [m²].
    pub area: f64,
    q3: [[f64; 3]; 3],
    q7: [[f64; 3]; 7],
}

impl PanelGeom {
    /// Precomputes the geometry of panel `a`.
    #[inline]
    pub fn new(a: &[[f64; 3]; 3]) -> PanelGeom {
        let mut h2: f64 = 0.0;
        for k in 0..3 {
            let e = sub(&a[(k + 1) % 3], &a[k]);
            h2 = h2.max(dot(&e, &e));
        }
        let at =
            |l: &[f64; 3]| -> [f64; 3] { core::array::from_fn(|d| l[0] * a[0][d] + l[1] * a[1][d] + l[2] * a[2][d]) };
        let (n, area) = normal_area(a);
        PanelGeom {
            a: *a,
            c: at(&[1.0 / 3.0; 3]),
            h2,
            n,
            area,
            q3: core::array::from_fn(|q| at(&TRI3[q].0)),
            q7: core::array::from_fn(|q| at(&TRI7[q].0)),
        }
    }
}

#[inline(always)]
fn influence_rule<const Q: usize>(
    x: &[f64; 3],
    g: &PanelGeom,
    pts: &[[f64; 3]; Q],
    rule: &[([f64; 3], f64); Q],
) -> PanelInfluence {
    let w = dot(&sub(x, &g.c), &g.n);
    let mut out = PanelInfluence::default();
    for q in 0..Q {
        let d = sub(x, &pts[q]);
        let inv_r = 1.0 / sqrt(dot(&d, &d));
        let (lam, wq) = rule[q];
        let s = wq * g.area * INV_4PI * inv_r;
        let dl = s * w * inv_r * inv_r;
        for j in 0..3 {
            out.slp[j] += s * lam[j];
            out.dlp[j] += dl * lam[j];
        }
    }
    out
}

/// Single- and double-layer coefficients of panel `a` at `x`: exact near the panel, Gauss rules
/// farther away (see [`Bem3dRules`]); `x_in_plane` as for [`influence_exact`].
#[inline]
pub fn influence(x: &[f64; 3], a: &[[f64; 3]; 3], x_in_plane: bool, rules: &Bem3dRules) -> PanelInfluence {
    influence_geom(x, &PanelGeom::new(a), x_in_plane, rules)
}

/// [`influence`] with the panel's geometry precomputed.
#[inline]
pub fn influence_geom(x: &[f64; 3], g: &PanelGeom, x_in_plane: bool, rules: &Bem3dRules) -> PanelInfluence {
    let dc = sub(x, &g.c);
    let d2 = dot(&dc, &dc);
    if x_in_plane || d2 <= rules.mid * rules.mid * g.h2 {
        influence_exact(x, &g.a, x_in_plane)
    } else if d2 > rules.far * rules.far * g.h2 {
        influence_rule(x, g, &g.q3, &TRI3)
    } else {
        influence_rule(x, g, &g.q7, &TRI7)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rules_integrate_polynomials() {
        // ∫ over the unit right triangle of x^p y^q = p! q! / (p + q + 2)!, times 1/area = 2
        let fact = |n: u32| (1..=n).map(f64::from).product::<f64>();
        for (rule, deg) in [(&TRI3[..], 2), (&TRI7[..], 5)] {
            for p in 0..=deg {
                for q in 0..=deg - p {
                    let s: f64 = rule.iter().map(|&(l, w)| w * l[1].powi(p) * l[2].powi(q)).sum();
                    let exact = 2.0 * fact(p as u32) * fact(q as u32) / fact((p + q + 2) as u32);
                    assert!((s - exact).abs() < 1e-15, "deg {deg} p {p} q {q}");
                }
            }
        }
    }

    #[test]
    fn solid_angle_of_octant_face() {
        // the face x + y + z = 1 of the unit octant subtends 4π/8 at the origin (seen from behind)
        let a = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let om = solid_angle(&[0.0; 3], &a);
        assert!((om + 4.0 * crate::math::PI / 8.0).abs() < 1e-14, "{om}");
        // shape functions sum to 1: Σ_j D_j = Ω/4π
        let f = influence_exact(&[0.0; 3], &a, false);
        assert!((f.dlp.iter().sum::<f64>() - om * INV_4PI).abs() < 1e-15);
    }
}
