//! A 3-D BEM bubble run held in `Vec`s ([`crate::bem3d::bubble`] on an [`oriented_icosphere`]): the
//! one set-up of `examples/bubble3d.rs` and `tests/bem3d_bubble.rs`, with optional local refinement
//! next to the wall after every step ([`Bubble3dRun::refine`]) and the field at host points
//! ([`Bubble3dRun::field_at_si`], e.g. a wall-pressure gauge at [`Bubble3dRun::wall_gauge_points`]).

use crate::bem::scaling::BemScaling;
use crate::bem3d::bubble::{node_rates, refine_at_wall, refresh, start, step, workspace_len};
use crate::bem3d::field::{field_at_si, field_workspace_len, Field3dSample};
use crate::bem3d::{
    node_normals, oriented_icosphere, refine_marked, refine_scratch_len, sphere_counts, Bubble3dParams, Bubble3dState,
    EdgeSplit, SphereBase, WallRefine,
};
use crate::error::Result;
use std::vec;
use std::vec::Vec;

/// Parameters, state, mesh, φ and workspace of one 3-D bubble.
#[derive(Debug, Clone)]
pub struct Bubble3dRun {
    /// Nondimensional parameters and numerical controls.
    pub p: Bubble3dParams,
    /// Time-stepping state and diagnostics.
    pub st: Bubble3dState,
    /// Triangles (3 node indices each, counter-clockwise seen from the water).
    pub tri: Vec<u32>,
    /// Node coordinates (3 per node).
    pub x: Vec<f64>,
    /// Potential at the nodes.
    pub phi: Vec<f64>,
    /// Workspace of [`step`] ([`workspace_len`]).
    pub ws: Vec<f64>,
    /// Local refinement next to the wall after every step (None: the mesh stays as started).
    pub refine: Option<WallRefine>,
    /// No refinement pass starts once the mesh has this many triangles (a soft cap: one pass may
    /// go beyond it).
    pub max_triangles: usize,
    /// Refinement passes that changed the mesh so far.
    pub refinements: usize,
    /// Local refinement at the jet after every step (None: none), before the wall refinement.
    pub jet_refine: Option<JetRefine>,
}

/// Local refinement where the jet forms: after a step, one pass of longest-edge bisection
/// (`refine_marked`, edge midpoints) of the triangles larger than `h_min` (the size `√(4A/√3)`
/// of [`WallRefine`]) with a corner whose inward normal speed `−u·n` is at least
/// `m + speed_fraction (M − m)` (`m`, `M` the mean and largest over the nodes), and only while a
/// jet stands out, `M ≥ contrast · m` with `m > 0` (a uniform collapse refines nothing) and
/// `M ≥ min_speed` (the slow flow about the maximum, where the contrast means nothing, refines
/// nothing).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JetRefine {
    /// Smallest triangle size the criterion asks for [-].
    pub h_min: f64,
    /// Share of the range of inward normal speeds above the mean that marks a node [-] (0 … 1).
    pub speed_fraction: f64,
    /// Largest over mean inward normal speed above which the jet criterion acts [-] (> 1).
    pub contrast: f64,
    /// Largest inward normal speed above which the jet criterion acts [-].
    pub min_speed: f64,
}

/// Refinement passes at most after one step (each pass shrinks the longest edge of a refined
/// region by ≈ 0.6).
const MAX_PASSES: usize = 4;

impl Bubble3dRun {
    /// A gas sphere of radius `r0` at rest (φ = 0) from the caller's closed mesh around the origin
    /// (`x`: 3 per node, `tri`: counter-clockwise seen from the water), scaled by [`start`] to the
    /// volume 4/3 π r0³.
    pub fn new(p: Bubble3dParams, tri: Vec<u32>, x: Vec<f64>, r0: f64) -> Result<Self> {
        let nn = x.len() / 3;
        let mut run = Bubble3dRun {
            p,
            st: Bubble3dState::default(),
            tri,
            x,
            phi: vec![0.0; nn],
            ws: vec![0.0; workspace_len(nn)],
            refine: None,
            max_triangles: usize::MAX,
            refinements: 0,
            jet_refine: None,
        };
        start(
            &run.p,
            &run.tri,
            r0,
            [0.0; 3],
            0.0,
            &mut run.st,
            &mut run.x,
            &mut run.phi,
            &mut run.ws,
        )?;
        Ok(run)
    }

    /// The same on an icosphere of `k` divisions (`20 k²` triangles) whose base vertex points along
    /// `pole` and whose mirror plane holds `pole` and `in_plane` ([`oriented_icosphere`]; for a
    /// wall, `pole` along its normal puts a node where the jet forms, `in_plane` = `up` makes the
    /// mesh symmetric about the problem's plane of symmetry).
    pub fn icosphere(p: Bubble3dParams, k: usize, r0: f64, pole: [f64; 3], in_plane: [f64; 3]) -> Result<Self> {
        let (nn, nt) = sphere_counts(SphereBase::Icosahedron, k)?;
        let (mut x, mut tri) = (vec![0.0; 3 * nn], vec![0; 3 * nt]);
        oriented_icosphere(k, r0, [0.0; 3], pole, in_plane, &mut x, &mut tri)?;
        Self::new(p, tri, x, r0)
    }

    /// One RK4 step ([`step`]), then, with [`Self::jet_refine`], one pass of the refinement at
    /// the jet ([`Self::refine_at_jet`]) and, with [`Self::refine`], the refinement next to the
    /// wall ([`Self::refine_at_wall`]), and the velocity of a refined surface. On an error of the
    /// step the run is as it was.
    pub fn step(&mut self) -> Result<()> {
        step(
            &self.p,
            &mut self.st,
            &self.tri,
            &mut self.x,
            &mut self.phi,
            &mut self.ws,
        )?;
        self.refine_at_jet()?;
        self.refine_at_wall()?;
        if self.st.velocity_valid != 1 {
            self.ws.resize(workspace_len(self.phi.len()), 0.0);
            refresh(&self.p, &mut self.st, &self.tri, &self.x, &self.phi, &mut self.ws)?;
        }
        Ok(())
    }

    /// Per-triangle marks of [`Self::jet_refine`] from the velocity of the current state (None:
    /// no jet criterion, no velocity, or no jet standing out).
    fn jet_marks(&self) -> Result<Option<Vec<bool>>> {
        let Some(j) = self.jet_refine else {
            return Ok(None);
        };
        if self.st.velocity_valid != 1 {
            return Ok(None);
        }
        let (n, nt) = (self.phi.len(), self.tri.len() / 3);
        let (mut vel, mut dpdt, mut nrm) = (vec![0.0; 3 * n], vec![0.0; n], vec![0.0; 3 * n]);
        node_rates(&self.st, &self.ws, &mut vel, &mut dpdt)?;
        node_normals(&self.x, n, &self.tri, nt, &mut nrm)?;
        let un: Vec<f64> = (0..n)
            .map(|i| -(0..3).map(|k| vel[3 * i + k] * nrm[3 * i + k]).sum::<f64>())
            .collect();
        let mean = un.iter().sum::<f64>() / n as f64;
        let top = un.iter().copied().fold(f64::MIN, f64::max);
        if !(mean > 0.0 && top >= j.contrast * mean && top >= j.min_speed) {
            return Ok(None);
        }
        let lim = mean + j.speed_fraction * (top - mean);
        let h2min = j.h_min * j.h_min;
        let marks = (0..nt)
            .map(|t| {
                let idx = [0, 1, 2].map(|c| self.tri[3 * t + c] as usize);
                let a = idx.map(|i| [self.x[3 * i], self.x[3 * i + 1], self.x[3 * i + 2]]);
                let e1: [f64; 3] = core::array::from_fn(|k| a[1][k] - a[0][k]);
                let e2: [f64; 3] = core::array::from_fn(|k| a[2][k] - a[0][k]);
                let c = [
                    e1[1] * e2[2] - e1[2] * e2[1],
                    e1[2] * e2[0] - e1[0] * e2[2],
                    e1[0] * e2[1] - e1[1] * e2[0],
                ];
                let h2 = 2.0 * (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt() / 3.0f64.sqrt();
                h2 > h2min && idx.iter().any(|&i| un[i] >= lim)
            })
            .collect();
        Ok(Some(marks))
    }

    /// One pass of [`Self::jet_refine`] (if set and a jet stands out), within
    /// [`Self::max_triangles`]; returns whether the mesh changed (the velocity is then stale: the
    /// caller refreshes).
    pub fn refine_at_jet(&mut self) -> Result<bool> {
        let Some(marks) = self.jet_marks()? else {
            return Ok(false);
        };
        let (nn, nt) = (self.phi.len(), self.tri.len() / 3);
        if nt >= self.max_triangles || !marks.iter().any(|&m| m) {
            return Ok(false);
        }
        self.x.resize(3 * (nn + 3 * nt / 2), 0.0);
        self.phi.resize(nn + 3 * nt / 2, 0.0);
        self.tri.resize(12 * nt, 0);
        let sl = refine_scratch_len(nt);
        let (mut keys, mut mids) = (vec![0u64; sl], vec![0u32; sl]);
        let res = refine_marked(
            &mut self.x,
            &mut self.phi,
            nn,
            &mut self.tri,
            nt,
            EdgeSplit::Midpoint,
            &mut keys,
            &mut mids,
            |t, _| marks[t],
        );
        let (nn2, nt2) = res.unwrap_or((nn, nt));
        self.x.truncate(3 * nn2);
        self.phi.truncate(nn2);
        self.tri.truncate(3 * nt2);
        res?;
        if nt2 == nt {
            return Ok(false);
        }
        self.st.n_nodes = nn2;
        self.st.velocity_valid = 0;
        self.refinements += 1;
        Ok(true)
    }

    /// Refines next to the wall ([`refine_at_wall`] with [`Self::refine`]) until no triangle asks
    /// for it, [`MAX_PASSES`] passes or [`Self::max_triangles`], then solves for the velocity of
    /// the refined surface ([`refresh`]; the energy reference stays the start's). Returns whether
    /// the mesh changed.
    pub fn refine_at_wall(&mut self) -> Result<bool> {
        let Some(r) = self.refine else {
            return Ok(false);
        };
        let mut changed = false;
        for _ in 0..MAX_PASSES {
            let (nn, nt) = (self.phi.len(), self.tri.len() / 3);
            if nt >= self.max_triangles {
                break;
            }
            // at most one node per edge (3T/2) and four children per triangle
            self.x.resize(3 * (nn + 3 * nt / 2), 0.0);
            self.phi.resize(nn + 3 * nt / 2, 0.0);
            self.tri.resize(12 * nt, 0);
            let s = refine_scratch_len(nt);
            let (mut keys, mut mids) = (vec![0u64; s], vec![0u32; s]);
            let res = refine_at_wall(
                &self.p,
                &r,
                &mut self.st,
                &mut self.x,
                &mut self.phi,
                &mut self.tri,
                nt,
                &mut keys,
                &mut mids,
            );
            let (nn2, nt2) = res.unwrap_or((nn, nt));
            self.x.truncate(3 * nn2);
            self.phi.truncate(nn2);
            self.tri.truncate(3 * nt2);
            res?;
            if nt2 == nt {
                break;
            }
            changed = true;
            self.refinements += 1;
        }
        if changed {
            self.ws.resize(workspace_len(self.phi.len()), 0.0);
            refresh(&self.p, &mut self.st, &self.tri, &self.x, &self.phi, &mut self.ws)?;
        }
        Ok(changed)
    }

    /// The field (φ, ∇φ, ∂φ/∂t, pressure; SI with the scales `sc`) of the current state at the
    /// host points `points_m` [m, the run's frame × `sc.length`] into `out` (one sample each):
    /// [`field_at_si`] (both boundary problems of the state solved afresh, ≈ half a step's cost,
    /// then one pass over the panels per point; its workspace allocated here). All or nothing.
    pub fn field_at_si(&self, sc: &BemScaling, points_m: &[[f64; 3]], out: &mut [Field3dSample]) -> Result<()> {
        let mut ws = vec![0.0; field_workspace_len(self.phi.len(), points_m.len())];
        field_at_si(&self.p, sc, &self.tri, &self.x, &self.phi, points_m, out, &mut ws)
    }

    /// Wall-gauge points [-]: the foot on the wall of the point `c` (the charge centre: the
    /// origin of [`Self::icosphere`]) and the wall points at the distances `offsets` from it along
    /// `along` projected on the wall plane (unit length after the projection). `None` without a
    /// wall or when `along` is normal to the wall.
    pub fn wall_gauge_points(&self, c: [f64; 3], along: [f64; 3], offsets: &[f64]) -> Option<Vec<[f64; 3]>> {
        let p = &self.p;
        if p.has_wall == 0 {
            return None;
        }
        let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let n = p.wall_normal;
        let h = dot(&core::array::from_fn(|k| c[k] - p.wall_point[k]), &n);
        let foot: [f64; 3] = core::array::from_fn(|k| c[k] - h * n[k]);
        let an = dot(&along, &n);
        let t: [f64; 3] = core::array::from_fn(|k| along[k] - an * n[k]);
        let tl = dot(&t, &t).sqrt();
        if tl.is_nan() || tl <= 1e-12 {
            return None;
        }
        let mut pts = vec![foot];
        pts.extend(
            offsets
                .iter()
                .map(|&d| core::array::from_fn(|k| foot[k] + d * t[k] / tl)),
        );
        Some(pts)
    }
}
