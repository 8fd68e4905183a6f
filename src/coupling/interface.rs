//! SPH → BEM hand-off (seed §2.3.1): the gas–water interface of an axisymmetric particle set.
//!
//! The seed takes "the parameters at the interface" of the SPH solution when the bubble has formed
//! (t ≈ 0.267 ms) as the BEM's initial conditions, without saying how the interface is found. We use
//! the standard multiphase-SPH colour function (Morris 2000, Int J Numer Meth Fluids 33:333; Brackbill
//! et al. 1992 for the continuum-surface idea): c(x) = Σ_gas A_j W(x − x_j) / Σ_all A_j W(x − x_j),
//! the Shepard-normalised indicator of the products, with the interface at c = ½. In the axisymmetric
//! meridian plane the sums include the mirror image of every particle across the axis (r → −r), the
//! usual axis treatment of axisymmetric SPH (Omang, Børve & Trulsen 2006), so c is smooth on the axis.
//!
//! The meridian is sampled along n rays from the products' centroid on the axis, at polar angles
//! θ_k = π k/(n − 1) from the top pole (θ = 0, +z) to the bottom pole (θ = π), which assumes the
//! bubble is star-shaped about its centroid (true from the column charge's near-spherical products at
//! hand-off, seed Fig. 4). Each ray is sampled out beyond the farthest products particle; the
//! outermost crossing c = ½ is bracketed on that scan and found by bisection.
//!
//! The water velocity at a node (the BEM's initial normal velocity) is the Shepard average of the
//! water particles within the colour kernel, each carried to the node along the monopole afterflow
//! u ∝ 1/d² of the bubble (d the distance from the products' centroid): the BEM's potential flow
//! near a nearly spherical bubble. The plain average of the water within 2 h_c of the interface, whose
//! speed falls as 1/d², read the seed charge's interface speed 33 % low (55.8 m/s against 83.1 m/s
//! near the wall), and the bubble started with 1.96 kJ of afterflow kinetic energy instead of ≈ 4.3 kJ.

use super::meridian;
use crate::error::{Error, Result};
use crate::kernel::{Kernel, SUPPORT};
use crate::math::{cos, sin, sqrt, PI};

/// An axisymmetric particle set in the meridian plane, as the interface extraction reads it.
#[derive(Debug, Clone, Copy)]
pub struct MeridianParticles<'a> {
    /// Positions (r, z) [m], r ≥ 0.
    pub pos: &'a [[f64; 2]],
    /// Velocities (u_r, u_z) [m/s].
    pub vel: &'a [[f64; 2]],
    /// Meridian-plane area A_j of each particle [m²] (its volume is 2π r_j A_j).
    pub area: &'a [f64],
    /// Smoothing lengths [m].
    pub h: &'a [f64],
    /// Mass of each particle [kg] (ring mass).
    pub mass: &'a [f64],
    /// Pressure of each particle [Pa].
    pub pressure: &'a [f64],
    /// Material id of each particle.
    pub material: &'a [u32],
    /// Material id of the explosion products (the gas).
    pub gas_material: u32,
}

impl MeridianParticles<'_> {
    fn check(&self) -> Result<usize> {
        let n = self.pos.len();
        for (len, what) in [
            (self.vel.len(), "velocities"),
            (self.area.len(), "areas"),
            (self.h.len(), "smoothing lengths"),
            (self.mass.len(), "masses"),
            (self.pressure.len(), "pressures"),
            (self.material.len(), "materials"),
        ] {
            if len != n {
                return Err(Error::LengthMismatch {
                    what,
                    expected: n,
                    got: len,
                });
            }
        }
        if !self.material.contains(&self.gas_material) {
            return Err(Error::InvalidState {
                what: "no products particle in the set",
            });
        }
        Ok(n)
    }

    /// Colour c and water-side Shepard velocity at meridian point x (mirror images included).
    ///
    /// With `centre` = Some(z_c), each water particle's velocity is first carried to x along the
    /// monopole afterflow of a bubble centred at (0, z_c), u ∝ 1/d² (d the distance from the
    /// centre): it enters the average as u_j d_j²/d_x². The kernel reaches 2 h_c into the water,
    /// over which the afterflow speed of a bubble of radius R falls by (R/(R + 2h_c))², so the plain
    /// average reads low by a fraction of order h_c/R (−12 % for 2 h_c = 0.3 R in the tests; the
    /// products' kernel is wide after their expansion); the carried average is exact for a spherical
    /// source flow.
    fn sample<K: Kernel>(&self, k: &K, x: [f64; 2], hc: f64, centre: Option<f64>) -> (f64, [f64; 2], f64) {
        let (mut num, mut den, mut wsum) = (0.0, 0.0, 0.0);
        let mut v = [0.0; 2];
        // (z_c, d_x²) when the velocities are carried.
        let carried = centre.map(|zc| (zc, x[0] * x[0] + (x[1] - zc) * (x[1] - zc)));
        for j in 0..self.pos.len() {
            let hj = hc;
            let [rj, zj] = self.pos[j];
            let carry = match carried {
                Some((zc, d2)) if d2 > 0.0 => (rj * rj + (zj - zc) * (zj - zc)) / d2,
                _ => 1.0,
            };
            for (img, sign) in [(rj, 1.0), (-rj, -1.0)] {
                let dx = [x[0] - img, x[1] - zj];
                let r2 = dx[0] * dx[0] + dx[1] * dx[1];
                if r2 >= (SUPPORT * hj) * (SUPPORT * hj) {
                    continue;
                }
                let (w, _) = k.w_dw::<2>(sqrt(r2), hj);
                let aw = self.area[j] * w;
                den += aw;
                if self.material[j] == self.gas_material {
                    num += aw;
                } else {
                    wsum += aw;
                    v[0] += aw * sign * self.vel[j][0] * carry;
                    v[1] += aw * self.vel[j][1] * carry;
                }
            }
        }
        if wsum > 0.0 {
            v[0] /= wsum;
            v[1] /= wsum;
        }
        (if den > 0.0 { num / den } else { 0.0 }, v, wsum)
    }
}

/// The state handed from SPH to the BEM, and what was measured to check it (plain scalars, shared
/// with the C ABI).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SphToBemState {
    /// Bubble volume from the extracted meridian [m³].
    pub v0: f64,
    /// Volume of the products particles, Σ 2π r A [m³] (should match `v0`).
    pub v_particles: f64,
    /// Mass-weighted mean pressure of the products [Pa].
    pub p0: f64,
    /// Total mass of the products [kg].
    pub gas_mass: f64,
    /// Axial position of the centroid used for the rays [m].
    pub z_centre: f64,
    /// Surface-area-weighted mean outward normal speed of the interface [m/s].
    pub mean_normal_speed: f64,
}

/// Extracts the gas–water interface as `r_out.len()` meridian nodes (top pole → bottom pole) with the
/// water velocity at each node (`u_out`), and returns the hand-off state.
///
/// Errors: length mismatches, no products particles, fewer than 3 nodes, or a ray on which no
/// crossing c = ½ is found (the bubble is not star-shaped about its centroid or not resolved).
pub fn extract_interface<K: Kernel>(
    kernel: &K,
    p: &MeridianParticles<'_>,
    r_out: &mut [f64],
    z_out: &mut [f64],
    u_out: &mut [[f64; 2]],
) -> Result<SphToBemState> {
    let n_part = p.check()?;
    let n = r_out.len();
    if z_out.len() != n || u_out.len() != n {
        return Err(Error::LengthMismatch {
            what: "interface output arrays",
            expected: n,
            got: z_out.len(),
        });
    }
    if n < 3 {
        return Err(Error::LengthMismatch {
            what: "interface nodes (at least 3)",
            expected: 3,
            got: n,
        });
    }
    // Products: mass, centroid, mass-weighted pressure, particle volume.
    let (mut m, mut mz, mut mp, mut vol, mut hmax) = (0.0, 0.0, 0.0, 0.0, 0.0f64);
    for j in 0..n_part {
        if p.material[j] == p.gas_material {
            m += p.mass[j];
            mz += p.mass[j] * p.pos[j][1];
            mp += p.mass[j] * p.pressure[j];
            vol += 2.0 * PI * p.pos[j][0] * p.area[j];
            hmax = hmax.max(p.h[j]);
        }
    }
    if m <= 0.0 || m.is_nan() {
        return Err(Error::NonPositive {
            what: "products mass",
            value: m,
        });
    }
    let zc = mz / m;
    // One kernel width for the whole colour field: with each particle's own h the Shepard sums
    // are biased towards the expanded products (their h is several times the water's), and the
    // c = ½ level drifts into the water. The products' largest h resolves their side.
    let hc = hmax;
    // Farthest products particle from the centre: every ray is scanned out beyond it.
    let mut d_far = 0.0f64;
    for j in 0..n_part {
        if p.material[j] == p.gas_material {
            let (xr, xz) = (p.pos[j][0], p.pos[j][1] - zc);
            d_far = d_far.max(sqrt(xr * xr + xz * xz));
        }
    }
    for k in 0..n {
        let th = PI * k as f64 / (n - 1) as f64;
        let (dr, dz) = (sin(th), cos(th));
        let at = |s: f64| [s * dr, zc + s * dz];
        // Scan out to beyond the outermost products particle and keep the last sample with c ≥ ½:
        // the outermost crossing (the products may have left a low-c core or mixed cells inside).
        let s_max = d_far + 2.0 * SUPPORT * hc;
        let steps = 128;
        let mut last = None;
        for i in 0..=steps {
            let s = s_max * i as f64 / steps as f64;
            if p.sample(kernel, at(s), hc, None).0 >= 0.5 {
                last = Some(i);
            }
        }
        let Some(i_last) = last else {
            return Err(Error::NotConverged {
                what: "interface ray: no products (c >= 1/2) along a ray",
            });
        };
        if i_last == steps {
            return Err(Error::NotConverged {
                what: "interface ray: colour still >= 1/2 beyond the products",
            });
        }
        let mut lo = s_max * i_last as f64 / steps as f64;
        let mut hi = s_max * (i_last + 1) as f64 / steps as f64;
        for _ in 0..50 {
            let mid = 0.5 * (lo + hi);
            if p.sample(kernel, at(mid), hc, None).0 >= 0.5 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let s = 0.5 * (lo + hi);
        let x = at(s);
        r_out[k] = if k == 0 || k == n - 1 { 0.0 } else { x[0] };
        z_out[k] = x[1];
        u_out[k] = p.sample(kernel, x, hc, Some(zc)).1;
    }
    // Mean outward normal speed, weighted by the area of each node's surface band.
    let (mut a_sum, mut un_sum) = (0.0, 0.0);
    for k in 0..n - 1 {
        let (ra, rb) = (r_out[k], r_out[k + 1]);
        let l = sqrt((rb - ra) * (rb - ra) + (z_out[k + 1] - z_out[k]) * (z_out[k + 1] - z_out[k]));
        let band = PI * (ra + rb) * l;
        // Segment normal (outward for top → bottom orientation).
        let (nr, nz) = (-(z_out[k + 1] - z_out[k]) / l, (rb - ra) / l);
        let u = [
            (u_out[k][0] + u_out[k + 1][0]) * 0.5,
            (u_out[k][1] + u_out[k + 1][1]) * 0.5,
        ];
        a_sum += band;
        un_sum += band * (u[0] * nr + u[1] * nz);
    }
    Ok(SphToBemState {
        v0: meridian::volume(r_out, z_out),
        v_particles: vol,
        p0: mp / m,
        gas_mass: m,
        z_centre: zc,
        mean_normal_speed: if a_sum > 0.0 { un_sum / a_sum } else { 0.0 },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::CubicSpline;
    use std::vec;
    use std::vec::Vec;

    /// A lattice in the meridian plane: gas inside a sphere of radius `a` centred at z = zc, water
    /// outside moving radially with u = U a²/ρ², all with known pressure.
    #[allow(clippy::type_complexity)]
    fn lattice(
        a: f64,
        zc: f64,
        dx: f64,
        u: f64,
    ) -> (Vec<[f64; 2]>, Vec<[f64; 2]>, Vec<f64>, Vec<f64>, Vec<u32>, Vec<f64>) {
        let (mut pos, mut vel, mut area, mut mass, mut mat, mut p) = (vec![], vec![], vec![], vec![], vec![], vec![]);
        let nr = (2.5 * a / dx) as usize;
        let nz = (5.0 * a / dx) as usize;
        for i in 0..nr {
            for j in 0..nz {
                let r = (i as f64 + 0.5) * dx;
                let z = zc - 2.5 * a + (j as f64 + 0.5) * dx;
                let d = (r * r + (z - zc) * (z - zc)).sqrt();
                pos.push([r, z]);
                area.push(dx * dx);
                if d < a {
                    mat.push(0);
                    vel.push([0.0, 0.0]);
                    mass.push(2.0 * PI * r * dx * dx * 10.0);
                    p.push(1.0e7 + 1.0e5 * (z - zc));
                } else {
                    mat.push(1);
                    let s = u * a * a / (d * d * d);
                    vel.push([s * r, s * (z - zc)]);
                    mass.push(2.0 * PI * r * dx * dx * 1000.0);
                    p.push(1.0e5);
                }
            }
        }
        (pos, vel, area, mass, mat, p)
    }

    /// The set over the given arrays, products = material 0.
    fn particles<'a>(
        pos: &'a [[f64; 2]],
        vel: &'a [[f64; 2]],
        area: &'a [f64],
        h: &'a [f64],
        mass: &'a [f64],
        pressure: &'a [f64],
        material: &'a [u32],
    ) -> MeridianParticles<'a> {
        MeridianParticles {
            pos,
            vel,
            area,
            h,
            mass,
            pressure,
            material,
            gas_material: 0,
        }
    }

    /// Runs the extraction with `n` nodes and returns (r, z, u, state).
    #[allow(clippy::type_complexity)]
    fn extract(set: &MeridianParticles<'_>, n: usize) -> (Vec<f64>, Vec<f64>, Vec<[f64; 2]>, SphToBemState) {
        let (mut r, mut z, mut u) = (vec![0.0; n], vec![0.0; n], vec![[0.0; 2]; n]);
        let st = extract_interface(&CubicSpline, set, &mut r, &mut z, &mut u).unwrap();
        (r, z, u, st)
    }

    #[test]
    fn sphere_interface_volume_pressure_and_velocity() {
        let (a, zc, dx, u) = (0.02, -0.3, 0.0005, 40.0);
        let (pos, vel, area, mass, mat, p) = lattice(a, zc, dx, u);
        let h: Vec<f64> = vec![1.3 * dx; pos.len()];
        let set = particles(&pos, &vel, &area, &h, &mass, &p, &mat);
        let n = 33;
        let (r, z, _, st) = extract(&set, n);
        let v_exact = 4.0 / 3.0 * PI * a * a * a;
        std::println!(
            "sphere a = {a} m: V0 = {:.4e} (exact {v_exact:.4e}, particles {:.4e}), P0 = {:.4e}, centre {:.5}, mean u_n = {:.3} (exact {u})",
            st.v0, st.v_particles, st.p0, st.z_centre, st.mean_normal_speed
        );
        assert!((st.v0 / v_exact - 1.0).abs() < 0.03);
        assert!((st.v_particles / v_exact - 1.0).abs() < 0.03);
        assert!((st.z_centre - zc).abs() < dx);
        // Mass-weighted pressure of a linear field about the centroid is its centre value.
        assert!((st.p0 - 1.0e7).abs() < 1e2);
        for k in 0..n {
            let d = (r[k] * r[k] + (z[k] - zc) * (z[k] - zc)).sqrt();
            assert!((d - a).abs() < 0.75 * dx, "node {k}: radius {d}");
        }
        // The water-side average, carried to the interface along the source flow, is exact for it
        // up to the lattice quadrature (measured −0.09 %; the plain average: −3.1 %).
        assert!(
            (st.mean_normal_speed / u - 1.0).abs() < 0.01,
            "{}",
            st.mean_normal_speed
        );
    }

    #[test]
    fn source_flow_speed_with_a_wide_products_kernel() {
        // After a large expansion the products' h (which sets the colour kernel) is several water
        // spacings: here 6 dx. The water-side average then spans 12 dx = 0.3 a of a flow that falls
        // as 1/d²; carried along the source flow it must still give U (measured +0.36 %; the plain average
        // reads 35.15, −12 %).
        let (a, zc, dx, u) = (0.02, 0.0, 0.0005, 40.0);
        let (pos, vel, area, mass, mat, p) = lattice(a, zc, dx, u);
        let h: Vec<f64> = mat.iter().map(|&m| if m == 0 { 6.0 * dx } else { 1.3 * dx }).collect();
        let set = particles(&pos, &vel, &area, &h, &mass, &p, &mat);
        let (_, _, un, st) = extract(&set, 33);
        std::println!(
            "wide kernel (h_c = 6 dx): mean u_n = {:.3} (exact {u}), V0 / exact = {:.4}",
            st.mean_normal_speed,
            st.v0 / (4.0 / 3.0 * PI * a * a * a)
        );
        assert!(
            (st.mean_normal_speed / u - 1.0).abs() < 0.02,
            "{}",
            st.mean_normal_speed
        );
        assert!(un.iter().all(|v| v[0].is_finite() && v[1].is_finite()));
    }

    #[test]
    fn coarse_expanded_products_in_fine_water() {
        // Products on a lattice 3× coarser than the water (as after a large expansion, with h ∝
        // spacing): the interface must still sit at the material boundary.
        let (a, zc, dx) = (0.03, 0.0, 0.001);
        let (pos0, _, _, _, mat0, _) = lattice(a, zc, dx, 0.0);
        let (mut pos, mut area, mut h, mut mat) = (vec![], vec![], vec![], vec![]);
        for (x, m) in pos0.iter().zip(&mat0) {
            if *m == 1 {
                pos.push(*x);
                area.push(dx * dx);
                h.push(1.3 * dx);
                mat.push(1);
            }
        }
        let dg = 3.0 * dx;
        for i in 0..(a / dg) as usize + 1 {
            for j in 0..(2.0 * a / dg) as usize + 2 {
                let x = [(i as f64 + 0.5) * dg, zc - a + (j as f64 + 0.5) * dg];
                if (x[0] * x[0] + (x[1] - zc) * (x[1] - zc)).sqrt() < a - 0.5 * dg {
                    pos.push(x);
                    area.push(dg * dg);
                    h.push(1.3 * dg);
                    mat.push(0);
                }
            }
        }
        let n_all = pos.len();
        let (vel, mass, p) = (vec![[0.0; 2]; n_all], vec![1.0; n_all], vec![1.0e6; n_all]);
        let set = particles(&pos, &vel, &area, &h, &mass, &p, &mat);
        let n = 33;
        let (r, z, _, st) = extract(&set, n);
        let v_exact = 4.0 / 3.0 * PI * a * a * a;
        let mut worst = 0.0f64;
        for k in 0..n {
            let d = (r[k] * r[k] + (z[k] - zc) * (z[k] - zc)).sqrt();
            worst = worst.max((d - a).abs());
        }
        std::println!(
            "coarse products: V0 = {:.4e} (exact {v_exact:.4e}), worst radius error {:.2e} m",
            st.v0,
            worst
        );
        // The products fill their lattice out to a − dg/2 … a: every node within one coarse spacing of
        // the boundary, and on average within half of one, i.e. |ΔV/V| ≤ 3 (dg/2)/a.
        assert!(worst < dg, "{worst}");
        assert!(
            (st.v0 / v_exact - 1.0).abs() < 1.5 * dg / a,
            "{}",
            st.v0 / v_exact - 1.0
        );
    }

    #[test]
    fn no_products_is_an_error() {
        let pos = [[0.1, 0.0]];
        let one = [1.0];
        let set = MeridianParticles {
            pos: &pos,
            vel: &[[0.0; 2]],
            area: &one,
            h: &one,
            mass: &one,
            pressure: &one,
            material: &[1],
            gas_material: 0,
        };
        let (mut r, mut z, mut u) = ([0.0; 5], [0.0; 5], [[0.0; 2]; 5]);
        assert!(extract_interface(&CubicSpline, &set, &mut r, &mut z, &mut u).is_err());
    }
}
