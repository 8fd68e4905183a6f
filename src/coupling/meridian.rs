//! Geometry of an axisymmetric closed surface given by its meridian curve.
//!
//! A meridian is a polyline of nodes (r_k, z_k), k = 0 … n−1, with r ≥ 0, running from one point on
//! the axis (r_0 = 0) to another (r_{n−1} = 0); revolved about the z axis it bounds a body (the
//! bubble). The polygon is closed by the axis segment between the two end nodes. Formulas are the
//! exact ones for the solid of revolution of that polygon (each segment sweeps a conical frustum;
//! Pappus–Guldinus for the centroid), so they converge at second order to a smooth surface.

use crate::error::{Error, Result};
use crate::math::{sqrt, PI};

/// Checks a meridian: equal lengths, at least 3 nodes, finite, r ≥ 0, end nodes on the axis
/// (|r| ≤ `tol`).
pub fn check_meridian(r: &[f64], z: &[f64], tol: f64) -> Result<()> {
    if r.len() != z.len() {
        return Err(Error::LengthMismatch {
            what: "meridian z",
            expected: r.len(),
            got: z.len(),
        });
    }
    if r.len() < 3 {
        return Err(Error::LengthMismatch {
            what: "meridian nodes (at least 3)",
            expected: 3,
            got: r.len(),
        });
    }
    for (&a, &b) in r.iter().zip(z) {
        if !a.is_finite() || !b.is_finite() {
            return Err(Error::NonFinite { what: "meridian node" });
        }
        if a < -tol {
            return Err(Error::OutOfRange {
                what: "meridian radius",
                value: a,
                min: 0.0,
                max: f64::INFINITY,
            });
        }
    }
    let n = r.len();
    if r[0].abs() > tol || r[n - 1].abs() > tol {
        return Err(Error::InvalidParameter {
            what: "meridian end nodes must lie on the axis",
        });
    }
    Ok(())
}

/// Volume [m³] enclosed by the surface of revolution of the meridian (closed along the axis).
///
/// Sum over segments of the frustum volume π (r_a² + r_a r_b + r_b²)(z_a − z_b)/3; positive when the
/// curve runs from the top pole down to the bottom pole (the sign tells the orientation).
pub fn volume(r: &[f64], z: &[f64]) -> f64 {
    let mut v = 0.0;
    for k in 0..r.len().saturating_sub(1) {
        let (ra, rb) = (r[k], r[k + 1]);
        v += (ra * ra + ra * rb + rb * rb) * (z[k] - z[k + 1]);
    }
    PI * v / 3.0
}

/// Axial position [m] of the volume centroid of the body of revolution.
///
/// ∫ z dV over each frustum, exact for the polygon: π ∫ r(z)² z dz with r linear in z on a segment.
pub fn centroid_z(r: &[f64], z: &[f64]) -> f64 {
    let mut m = 0.0;
    for k in 0..r.len().saturating_sub(1) {
        let (ra, rb, za, zb) = (r[k], r[k + 1], z[k], z[k + 1]);
        // ∫_{zb}^{za} r(z)² z dz with r = rb + (ra − rb) t, z = zb + (za − zb) t, t ∈ [0, 1].
        let dz = za - zb;
        let (p0, p1, p2) = (rb * rb, 2.0 * rb * (ra - rb), (ra - rb) * (ra - rb));
        // ∫ (p0 + p1 t + p2 t²)(zb + dz t) dt
        let i = zb * (p0 + p1 / 2.0 + p2 / 3.0) + dz * (p0 / 2.0 + p1 / 3.0 + p2 / 4.0);
        m += i * dz;
    }
    let v = volume(r, z);
    if v == 0.0 {
        return 0.0;
    }
    PI * m / v
}

/// Equivalent-sphere radius [m] of a volume [m³].
pub fn equivalent_radius(v: f64) -> f64 {
    crate::math::cbrt(3.0 * v.abs() / (4.0 * PI))
}

/// Whether the meridian-plane point (pr, pz), pr ≥ 0, lies inside the body (even–odd rule on the
/// polygon closed by the axis; points on the axis are tested at r = 0⁺).
pub fn contains(r: &[f64], z: &[f64], pr: f64, pz: f64) -> bool {
    let n = r.len();
    let pr = if pr <= 0.0 { f64::MIN_POSITIVE } else { pr };
    let mut inside = false;
    // Edges k → k+1 plus the closing axis edge (n−1 → 0), which lies on r = 0 < pr and so is never
    // crossed by a ray towards +r: it can be skipped.
    for k in 0..n.saturating_sub(1) {
        let (ra, za, rb, zb) = (r[k], z[k], r[k + 1], z[k + 1]);
        if (za > pz) != (zb > pz) {
            let rc = ra + (pz - za) / (zb - za) * (rb - ra);
            if rc > pr {
                inside = !inside;
            }
        }
    }
    inside
}

/// Outward unit normals (n_r, n_z) at the nodes, from centred differences of the polyline (one-sided
/// at the poles, where the normal is axial), for a curve oriented from the top pole to the bottom
/// pole (positive [`volume`]).
pub fn outward_normals(r: &[f64], z: &[f64], nr: &mut [f64], nz: &mut [f64]) -> Result<()> {
    let n = r.len();
    if nr.len() != n || nz.len() != n || z.len() != n {
        return Err(Error::LengthMismatch {
            what: "normal arrays",
            expected: n,
            got: nr.len().min(nz.len()),
        });
    }
    for k in 0..n {
        let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
        let (tr, tz) = (r[b] - r[a], z[b] - z[a]);
        let l = sqrt(tr * tr + tz * tz);
        if l == 0.0 {
            return Err(Error::InvalidParameter {
                what: "coincident meridian nodes",
            });
        }
        // Walking top → bottom with the body on the left-hand side of (dr, dz) seen from +θ:
        // outward normal = (−tz, tr)/l rotated so that it points away from the axis at the equator.
        nr[k] = -tz / l;
        nz[k] = tr / l;
    }
    // Poles: exactly axial.
    nr[0] = 0.0;
    nz[0] = if nz[0] >= 0.0 { 1.0 } else { -1.0 };
    nr[n - 1] = 0.0;
    nz[n - 1] = if nz[n - 1] >= 0.0 { 1.0 } else { -1.0 };
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere(n: usize, radius: f64, zc: f64, r: &mut [f64], z: &mut [f64]) {
        for k in 0..n {
            let th = PI * k as f64 / (n - 1) as f64;
            r[k] = radius * th.sin();
            z[k] = zc + radius * th.cos();
        }
        r[n - 1] = 0.0;
    }

    #[test]
    fn sphere_volume_centroid_and_normals_converge() {
        let mut prev_err = f64::INFINITY;
        for &n in &[17usize, 33, 65, 129] {
            let mut r = [0.0; 129];
            let mut z = [0.0; 129];
            sphere(n, 0.3, -1.2, &mut r[..n], &mut z[..n]);
            check_meridian(&r[..n], &z[..n], 1e-12).unwrap();
            let v = volume(&r[..n], &z[..n]);
            let exact = 4.0 / 3.0 * PI * 0.027;
            let err = (v / exact - 1.0).abs();
            std::println!("sphere n={n}: V = {v:.6e}, exact {exact:.6e}, rel err {err:.2e}");
            assert!(err < prev_err / 3.5, "second-order convergence expected");
            prev_err = err;
            assert!((centroid_z(&r[..n], &z[..n]) + 1.2).abs() < 1e-12);
            let mut nr = [0.0; 129];
            let mut nz = [0.0; 129];
            outward_normals(&r[..n], &z[..n], &mut nr[..n], &mut nz[..n]).unwrap();
            for k in 1..n - 1 {
                // Outward = radial direction from the centre.
                let (dr, dz) = (r[k], z[k] + 1.2);
                let l = (dr * dr + dz * dz).sqrt();
                assert!((nr[k] - dr / l).abs() < 0.01 && (nz[k] - dz / l).abs() < 0.01);
            }
            assert_eq!((nr[0], nz[0]), (0.0, 1.0));
            assert_eq!((nr[n - 1], nz[n - 1]), (0.0, -1.0));
        }
        assert!((equivalent_radius(4.0 / 3.0 * PI * 8.0) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn cone_and_cylinder_are_exact() {
        // Cylinder radius 2, height 3 (top pole → rim → rim → bottom pole): V = π·4·3.
        let r = [0.0, 2.0, 2.0, 0.0];
        let z = [3.0, 3.0, 0.0, 0.0];
        assert!((volume(&r, &z) - 12.0 * PI).abs() < 1e-12);
        assert!((centroid_z(&r, &z) - 1.5).abs() < 1e-12);
        // Cone, apex at z = 1, base radius 1 at z = 0: V = π/3, centroid at 1/4 above the base.
        let r = [0.0, 1.0, 0.0];
        let z = [1.0, 0.0, 0.0];
        assert!((volume(&r, &z) - PI / 3.0).abs() < 1e-12);
        assert!((centroid_z(&r, &z) - 0.25).abs() < 1e-12);
    }

    #[test]
    fn containment_matches_analytic_sphere() {
        let n = 200;
        let mut r = [0.0; 200];
        let mut z = [0.0; 200];
        sphere(n, 1.0, 0.0, &mut r, &mut z);
        let mut checked = 0;
        for i in 0..60 {
            for j in 0..120 {
                let (pr, pz) = (i as f64 * 0.021, -1.26 + j as f64 * 0.021);
                let d = (pr * pr + pz * pz).sqrt();
                if (d - 1.0).abs() > 2e-3 {
                    assert_eq!(contains(&r, &z, pr, pz), d < 1.0, "({pr}, {pz})");
                    checked += 1;
                }
            }
        }
        assert!(checked > 7000);
        assert!(check_meridian(&r[..5], &z[..4], 1e-9).is_err());
        assert!(check_meridian(&[0.1, 1.0, 0.0], &[1.0, 0.0, -1.0], 1e-9).is_err());
    }
}
