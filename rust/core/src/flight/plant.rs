//! The continuous flight plant `ẋ = A·x + B·u`, `y = C·x + D·u` (docs/theory.md Eq. 9.16–9.19).
//!
//! Generalized coordinates `q = [z, θ, η₁…η_N, ξ₁…ξ_S]` (Eq. 9.2): drift of the structure's
//! centre of mass (m), attitude (rad), elastic coordinates of the mass-normalised modes in SI
//! (√kg·m; y = Φ·η with Φ = φ̄/√(m_ref·L)), lateral displacement of each slosh mass (m). With
//! the rows `h(x) = [1, x_G − x, Φ(x), 0]` (lateral displacement) and `r(x) = [0, 1, −Φ′(x), 0]`
//! (section rotation, Eq. 9.3):
//!
//! ```text
//! M·q̈ + C·q̇ + K·q = B_q·δ + E_q·δ̈                                   Eq. 9.16
//! M   = diag(m_v, I_v, 1…1, m_k…)                                       Eq. 9.4
//! K_ηη = diag(ω²) − T·G + T·Φ(x_g)Φ′(x_g)ᵀ + T·ΔG                         Eq. 9.6
//! K_zθ = −(T − D),  K_zη = T·Φ′(x_g),  K_θη = T·(Φ(x_g) − l_g·Φ′(x_g))    Eq. 9.7
//! B_q = T·h(x_g)ᵀ,  E_q = m_e·l_e·h(x_g)ᵀ − I_G·r(x_g)ᵀ                   Eq. 9.8, 9.10
//! K −= N_α·h(x_cp)ᵀ r(x_cp),  C[:, z] += N_α/V·h(x_cp)ᵀ                   Eq. 9.12
//! K += k_k·g_kᵀg_k (+ Eq. 9.15),  C += c_k·g_kᵀg_k,  g_k = e_ξk − h(x_h)   Eq. 9.14
//! ```
//!
//! State `x = [actuator…, q, q̇]`: the actuator's δ (first and second order) and δ̇ (second order)
//! first (Eq. 9.18). Input: the engine angle command u (rad). Outputs: the blended attitude and
//! rate (Eq. 9.19), those of the kinds present, attitude first. D = 0.

use faer::Mat;
use nalgebra::{Complex, DMatrix, DVector};

use super::engine::{Actuator, Control};
use super::{Aerodynamics, FlightResult, InputError, Sensor, SensorKind, SloshMode};
use crate::error::{CoreError, CoreResult};
use crate::stability::check_damping;
use crate::stability::RitzMatrices;
use crate::vehicle::{Vehicle, VehicleRitz};

/// Largest thrust, N.
pub const MAX_THRUST: f64 = 1e10;

/// Mass, centre of mass and pitch inertia of a vehicle's structure (segments and point masses).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody {
    /// m_v, kg
    pub mass: f64,
    /// x_G, m from the nose
    pub x_cg: f64,
    /// I_v about x_G (point-mass inertias included), kg m²
    pub inertia: f64,
}

impl RigidBody {
    /// From the vehicle's SI description.
    pub fn of(v: &Vehicle) -> Self {
        let (mut m, mut sx, mut x0) = (0.0, 0.0, 0.0);
        for s in &v.segments {
            let ms = s.mass_per_length * s.length;
            m += ms;
            sx += ms * (x0 + 0.5 * s.length);
            x0 += s.length;
        }
        for p in &v.point_masses {
            m += p.mass;
            sx += p.mass * p.x;
        }
        let xg = sx / m;
        let mut inertia = 0.0;
        x0 = 0.0;
        for s in &v.segments {
            let ms = s.mass_per_length * s.length;
            let d = x0 + 0.5 * s.length - xg;
            inertia += ms * (s.length * s.length / 12.0 + d * d);
            x0 += s.length;
        }
        for p in &v.point_masses {
            inertia += p.mass * (p.x - xg).powi(2) + p.inertia;
        }
        Self {
            mass: m,
            x_cg: xg,
            inertia,
        }
    }
}

/// The parts of a flight plant; `aero = None` is vacuum, empty `slosh` none.
#[derive(Debug, Clone, Copy)]
pub struct FlightSetup<'a> {
    /// thrust T, N (0 <= T <= 1e10)
    pub thrust: f64,
    /// the engine or the paper's transverse force
    pub control: Control,
    /// command → engine angle
    pub actuator: Actuator,
    /// slosh pendulums
    pub slosh: &'a [SloshMode],
    /// aerodynamics of the flight condition (None: vacuum)
    pub aero: Option<Aerodynamics>,
    /// attitude and rate sensors (at least one)
    pub sensors: &'a [Sensor],
    /// modal damping ratios, one per mode of the Ritz model (empty for a rigid vehicle)
    pub damping: &'a [f64],
}

/// The continuous state space and what it was built from.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightPlant {
    /// A, n×n
    pub a: DMatrix<f64>,
    /// B, n (single input: the engine angle command, rad)
    pub b: Vec<f64>,
    /// C, one row per output
    pub c: DMatrix<f64>,
    /// D, one per output (zero)
    pub d: Vec<f64>,
    /// state names, `delta`, `delta_rate`, `z`, `theta`, `eta1`…, `slosh1`…, then `<name>_rate`
    pub states: Vec<String>,
    /// output names, `attitude` and/or `rate`
    pub outputs: Vec<&'static str>,
    /// number of actuator states
    pub n_actuator: usize,
    /// number of elastic modes
    pub n_modes: usize,
    /// number of slosh modes
    pub n_slosh: usize,
    /// a = (T − D)/m, m/s² (Eq. 9.1)
    pub axial_acceleration: f64,
    /// m = m_v + Σ m_k, kg
    pub total_mass: f64,
    /// the structure's mass, centre of mass and inertia
    pub rigid: RigidBody,
}

/// The name of the engine angle command.
pub const INPUT_NAME: &str = "delta_cmd";

impl FlightPlant {
    /// State dimension.
    pub fn dim(&self) -> usize {
        self.b.len()
    }

    /// Number of generalized coordinates (2 + modes + slosh).
    pub fn n_coordinates(&self) -> usize {
        2 + self.n_modes + self.n_slosh
    }

    /// `C(sI − A)⁻¹B + D` at the complex frequency `s`, one value per output.
    pub fn transfer(&self, s: Complex<f64>) -> CoreResult<Vec<Complex<f64>>> {
        let n = self.dim();
        let m = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| {
            let d = if i == j { s } else { Complex::new(0.0, 0.0) };
            d - Complex::new(self.a[(i, j)], 0.0)
        });
        let rhs = DVector::<Complex<f64>>::from_fn(n, |i, _| Complex::new(self.b[i], 0.0));
        let x = m.lu().solve(&rhs).ok_or(CoreError::InvalidInput {
            name: "s",
            reason: "s is a pole of the plant",
        })?;
        Ok((0..self.c.nrows())
            .map(|k| {
                (0..n).fold(Complex::new(self.d[k], 0.0), |acc, j| {
                    acc + x[j] * self.c[(k, j)]
                })
            })
            .collect())
    }

    /// The eigenvalues of A (nalgebra's real Schur form).
    pub fn poles(&self) -> Vec<Complex<f64>> {
        self.a.complex_eigenvalues().iter().copied().collect()
    }
}

fn position(
    item: &'static str,
    index: Option<usize>,
    field: &'static str,
    x: f64,
    length: f64,
) -> Result<f64, InputError> {
    super::check(
        item,
        index,
        field,
        x,
        (0.0..=length).contains(&x),
        &format!("0 <= {field} <= L = {length} m (from the nose)"),
    )
}

/// The SI mode values at x: Φᵢ(x) (1/√kg) and Φ′ᵢ(x) (1/(√kg·m)).
struct Shapes<'a> {
    ritz: Option<&'a VehicleRitz>,
    length: f64,
    amp: f64,
}

impl Shapes<'_> {
    fn n(&self) -> usize {
        self.ritz.map_or(0, |r| r.modes.len())
    }
    fn at(&self, x: f64, d: usize) -> Vec<f64> {
        let xb = x / self.length;
        let scale = self.amp / self.length.powi(d as i32);
        match self.ritz {
            None => Vec::new(),
            Some(r) => (0..r.modes.len())
                .map(|i| r.modes.value(i, xb, d) * scale)
                .collect(),
        }
    }
}

/// The second-order system of Eq. 9.16 in the generalized coordinates, with the blended sensor
/// rows: what the state space of [`flight_plant`] and the loop's airframe
/// ([`super::airframe::loop_airframe`]) are both built from (one formula).
#[derive(Debug, Clone)]
pub(crate) struct Coordinates {
    /// number of generalized coordinates (2 + modes + slosh)
    pub nq: usize,
    /// number of elastic modes
    pub nm: usize,
    /// number of slosh modes
    pub ns: usize,
    /// M (diagonal)
    pub mass: Vec<f64>,
    /// K
    pub kq: DMatrix<f64>,
    /// C
    pub cq: DMatrix<f64>,
    /// B_q (Eq. 9.8)
    pub bq: Vec<f64>,
    /// E_q (Eq. 9.10)
    pub eq: Vec<f64>,
    /// blended sensor rows over q, `(kind name, rotation row r, lateral row h)` (Eq. 9.19),
    /// attitude first
    pub sensors: Vec<(&'static str, Vec<f64>, Vec<f64>)>,
    /// a = (T − D)/m
    pub acc: f64,
    /// m_v + Σ m_k
    pub total_mass: f64,
    /// the structure's rigid body
    pub rb: RigidBody,
}

impl Coordinates {
    /// `[[0, I], [−M⁻¹K, −M⁻¹C]]` of the state `[q, q̇]` (Eq. 9.18 without the actuator) after
    /// `offset` leading states, in a square matrix of `offset + 2·nq`.
    pub fn state_matrix(&self, offset: usize) -> DMatrix<f64> {
        let nq = self.nq;
        let n = offset + 2 * nq;
        let (p0, v0) = (offset, offset + nq);
        let mut a = DMatrix::<f64>::zeros(n, n);
        for i in 0..nq {
            a[(p0 + i, v0 + i)] = 1.0;
            for j in 0..nq {
                a[(v0 + i, p0 + j)] = -self.kq[(i, j)] / self.mass[i];
                a[(v0 + i, v0 + j)] = -self.cq[(i, j)] / self.mass[i];
            }
        }
        a
    }
}

/// Builds the flight plant of `vehicle` with the Ritz model `ritz` (None: a rigid vehicle).
pub fn flight_plant(
    vehicle: &Vehicle,
    ritz: Option<&VehicleRitz>,
    setup: &FlightSetup<'_>,
) -> FlightResult<FlightPlant> {
    setup.actuator.validate()?;
    let co = coordinates(vehicle, ritz, setup)?;
    let (nq, nm, ns) = (co.nq, co.nm, co.ns);
    // the state space, Eq. 9.18
    let has_reaction = co.eq.iter().any(|v| *v != 0.0);
    if has_reaction && !matches!(setup.actuator, Actuator::SecondOrder { .. }) {
        return Err(CoreError::InvalidInput {
            name: "actuator",
            reason: "the engine has mass or inertia: its reaction (tail-wags-dog) needs the \
                     engine's angular acceleration, i.e. a second-order actuator",
        }
        .into());
    }
    let na = setup.actuator.n_states();
    let mut a = co.state_matrix(na);
    let n = a.nrows();
    let (p0, v0) = (na, na + nq);
    let mut b = vec![0.0; n];
    match setup.actuator {
        Actuator::Ideal => {
            for i in 0..nq {
                b[v0 + i] = co.bq[i] / co.mass[i];
            }
        }
        Actuator::FirstOrder { tau } => {
            a[(0, 0)] = -1.0 / tau;
            b[0] = 1.0 / tau;
            for i in 0..nq {
                a[(v0 + i, 0)] = co.bq[i] / co.mass[i];
            }
        }
        Actuator::SecondOrder { omega, zeta } => {
            let w2 = omega * omega;
            a[(0, 1)] = 1.0;
            a[(1, 0)] = -w2;
            a[(1, 1)] = -2.0 * zeta * omega;
            b[1] = w2;
            for i in 0..nq {
                a[(v0 + i, 0)] = (co.bq[i] - w2 * co.eq[i]) / co.mass[i];
                a[(v0 + i, 1)] = -2.0 * zeta * omega * co.eq[i] / co.mass[i];
                b[v0 + i] = w2 * co.eq[i] / co.mass[i];
            }
        }
    }

    // blended sensors, Eq. 9.19
    let mut outputs = Vec::new();
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for (name, rot, _) in &co.sensors {
        let mut row = vec![0.0; n];
        let off = if *name == SensorKind::Attitude.name() {
            p0
        } else {
            v0
        };
        row[off..off + nq].copy_from_slice(rot);
        outputs.push(*name);
        rows.push(row);
    }
    let c = DMatrix::<f64>::from_fn(rows.len(), n, |i, j| rows[i][j]);

    let mut names: Vec<String> = match setup.actuator {
        Actuator::Ideal => vec![],
        Actuator::FirstOrder { .. } => vec!["delta".into()],
        Actuator::SecondOrder { .. } => vec!["delta".into(), "delta_rate".into()],
    };
    let mut coords: Vec<String> = vec!["z".into(), "theta".into()];
    coords.extend((1..=nm).map(|i| format!("eta{i}")));
    coords.extend((1..=ns).map(|k| format!("slosh{k}")));
    names.extend(coords.iter().cloned());
    names.extend(coords.iter().map(|c| format!("{c}_rate")));

    Ok(FlightPlant {
        a,
        b,
        d: vec![0.0; c.nrows()],
        c,
        states: names,
        outputs,
        n_actuator: na,
        n_modes: nm,
        n_slosh: ns,
        axial_acceleration: co.acc,
        total_mass: co.total_mass,
        rigid: co.rb,
    })
}

/// ΔG of Eq. 9.6: `∫_{x_g}^{L} Φ′ᵢΦ′ⱼ dx` (row-major N×N), by Gauss–Legendre between the
/// stations (the slope may kink at a joint).
fn slope_product_aft(vehicle: &Vehicle, shapes: &Shapes<'_>, x_g: f64) -> Vec<f64> {
    let n = shapes.n();
    let mut out = vec![0.0; n * n];
    let (len, xg) = (vehicle.length, x_g / vehicle.length);
    if n == 0 || xg >= 1.0 {
        return out;
    }
    let lam_max = shapes
        .ritz
        .map_or(0.0, |r| r.modes.lam.iter().cloned().fold(0.0, f64::max));
    let r_max = vehicle.pieces.iter().map(|p| p.r).fold(1.0, f64::max);
    let mut cuts: Vec<f64> = vehicle
        .stations
        .iter()
        .map(|s| s.x)
        .filter(|&x| x > xg && x < 1.0)
        .collect();
    cuts.insert(0, xg);
    cuts.push(1.0);
    for w in cuts.windows(2) {
        let (lo, hi) = (w[0], w[1]);
        for (s, wt) in crate::vehicle::quadrature::segment_rule(hi - lo, lam_max * r_max) {
            let d = shapes.at((lo + s) * len, 1);
            for i in 0..n {
                for j in 0..n {
                    out[i * n + j] += wt * len * d[i] * d[j];
                }
            }
        }
    }
    out
}

/// The generalized-coordinate system of Eq. 9.2–9.16 and the sensor blends of Eq. 9.19.
pub(crate) fn coordinates(
    vehicle: &Vehicle,
    ritz: Option<&VehicleRitz>,
    setup: &FlightSetup<'_>,
) -> FlightResult<Coordinates> {
    let t = super::check(
        "plant",
        None,
        "thrust",
        setup.thrust,
        (0.0..=MAX_THRUST).contains(&setup.thrust),
        "0 <= thrust <= 1e10 N",
    )?;
    if vehicle.segments.iter().any(|s| s.is_timoshenko()) {
        // the sensor rows and the gimbal's lateral force read the slope w′ here (Eq. 9.3–9.9),
        // which on a Timoshenko segment is not the section rotation ψ: refused, not approximated
        return Err(CoreError::InvalidInput {
            name: "vehicle",
            reason: "the flight plant takes Bernoulli-Euler segments only (shear_stiffness=None, \
                     rotary_inertia=0); a Timoshenko segment's sensors and gimbal read the section \
                     rotation, which the flight plant does not model yet",
        }
        .into());
    }
    let len = vehicle.length;
    let rb = RigidBody::of(vehicle);
    let shapes = Shapes {
        ritz,
        length: len,
        amp: 1.0 / (vehicle.m_ref * len).sqrt(),
    };
    let nm = shapes.n();
    if let Some(r) = ritz {
        check_damping(setup.damping, r.modes.len())?;
    }
    let ns = setup.slosh.len();
    let nq = 2 + nm + ns;
    let (iz, ith, ie, is) = (0, 1, 2, 2 + nm);
    // rows h(x) and r(x) of Eq. 9.3
    let h = |x: f64| -> Vec<f64> {
        let mut v = vec![0.0; nq];
        v[iz] = 1.0;
        v[ith] = rb.x_cg - x;
        for (k, p) in shapes.at(x, 0).into_iter().enumerate() {
            v[ie + k] = p;
        }
        v
    };
    let r = |x: f64| -> Vec<f64> {
        let mut v = vec![0.0; nq];
        v[ith] = 1.0;
        for (k, p) in shapes.at(x, 1).into_iter().enumerate() {
            v[ie + k] = -p;
        }
        v
    };

    // validate the parts against the vehicle
    if setup.sensors.is_empty() {
        return Err(CoreError::InvalidInput {
            name: "sensors",
            reason: "at least one attitude or rate sensor",
        }
        .into());
    }
    for (k, s) in setup.sensors.iter().enumerate() {
        position("sensors", Some(k), "x", s.x, len)?;
    }
    for (k, s) in setup.slosh.iter().enumerate() {
        position("slosh", Some(k), "x_hinge", s.x_hinge, len)?;
    }
    let (drag, n_alpha) = match &setup.aero {
        Some(ae) => {
            position("aero", None, "x_cp", ae.x_cp, len)?;
            (ae.drag(), ae.normal_force_slope())
        }
        None => (0.0, 0.0),
    };
    let (x_g, b_scale, engine) = match setup.control {
        Control::Engine(e) => (
            position("engine", None, "x_gimbal", e.x_gimbal, len)?,
            t,
            Some(e),
        ),
        Control::TransverseForce { x, force_per_rad } => {
            super::check(
                "transverse_force",
                None,
                "force_per_rad",
                force_per_rad,
                force_per_rad.abs() <= 1e12,
                "finite, |force_per_rad| <= 1e12 N/rad",
            )?;
            position("transverse_force", None, "x", x, len)?;
            (len, force_per_rad, None)
        }
    };
    let total_mass = super::defaults::total_mass(rb.mass, setup.slosh);
    let acc = super::defaults::axial_acceleration(rb.mass, t, drag, setup.slosh);
    if ns > 0 && acc < 0.0 {
        return Err(InputError {
            item: "plant",
            index: None,
            field: "axial_acceleration",
            allowed: "(thrust - drag)/mass >= 0 m/s^2 with slosh modes".to_string(),
            value: acc,
        }
        .into());
    }

    let mut mass = vec![1.0; nq];
    mass[iz] = rb.mass;
    mass[ith] = rb.inertia;
    for (k, s) in setup.slosh.iter().enumerate() {
        mass[is + k] = s.mass;
    }
    let mut kq = DMatrix::<f64>::zeros(nq, nq);
    let mut cq = DMatrix::<f64>::zeros(nq, nq);

    // elastic block, Eq. 9.6
    if let Some(rz) = ritz {
        let omega = 1.0 / vehicle.time_scale();
        let kbar = rz.stiffness(t / vehicle.force_scale());
        let cbar: Mat<f64> = rz.damping_matrix(setup.damping);
        let (pg, dg) = (shapes.at(x_g, 0), shapes.at(x_g, 1));
        let (pl, dl) = (shapes.at(len, 0), shapes.at(len, 1));
        let dgm = slope_product_aft(vehicle, &shapes, x_g);
        for i in 0..nm {
            for j in 0..nm {
                kq[(ie + i, ie + j)] = kbar[(i, j)] * omega * omega
                    + t * (pg[i] * dg[j] - pl[i] * dl[j] + dgm[i * nm + j]);
                cq[(ie + i, ie + j)] = cbar[(i, j)] * omega;
            }
        }
    }
    // thrust on the rigid body and its coupling, Eq. 9.7–9.8, and the engine's reaction, Eq. 9.10
    let hg = h(x_g);
    let bq: Vec<f64> = match setup.control {
        Control::Engine(_) => hg.iter().map(|v| v * b_scale).collect(),
        Control::TransverseForce { x, .. } => h(x).iter().map(|v| v * b_scale).collect(),
    };
    let mut eq = vec![0.0; nq];
    if let Some(e) = engine {
        let lg = x_g - rb.x_cg;
        kq[(iz, ith)] -= t;
        let (pg, dg) = (shapes.at(x_g, 0), shapes.at(x_g, 1));
        for j in 0..nm {
            kq[(iz, ie + j)] += t * dg[j];
            kq[(ith, ie + j)] += t * (pg[j] - lg * dg[j]);
        }
        let rg = r(x_g);
        let (mel, ig) = (e.mass * e.cg_offset, e.inertia_about_gimbal());
        for k in 0..nq {
            eq[k] = mel * hg[k] - ig * rg[k];
        }
    }
    // aerodynamics, Eq. 9.12 (drag along the body axis: +D in K_zθ)
    if let Some(ae) = &setup.aero {
        kq[(iz, ith)] += drag;
        if n_alpha != 0.0 {
            let (hc, rc) = (h(ae.x_cp), r(ae.x_cp));
            for i in 0..nq {
                for j in 0..nq {
                    kq[(i, j)] -= n_alpha * hc[i] * rc[j];
                }
                cq[(i, iz)] += n_alpha / ae.speed * hc[i];
            }
        }
    }
    // slosh, Eq. 9.14–9.15
    for (k, s) in setup.slosh.iter().enumerate() {
        let mut g: Vec<f64> = h(s.x_hinge).iter().map(|v| -v).collect();
        g[is + k] = 1.0;
        let (ks, cs) = (s.stiffness(acc), s.dashpot(acc));
        for i in 0..nq {
            for j in 0..nq {
                kq[(i, j)] += ks * g[i] * g[j];
                cq[(i, j)] += cs * g[i] * g[j];
            }
        }
        let f = s.mass * acc;
        kq[(ith, ith)] += f * (s.x_hinge - rb.x_cg);
        for (j, p) in shapes.at(s.x_hinge, 0).into_iter().enumerate() {
            kq[(ith, ie + j)] -= f * p;
            kq[(ie + j, ith)] -= f * p;
        }
    }
    // blended sensors, Eq. 9.19
    let mut blends = Vec::new();
    for kind in [SensorKind::Attitude, SensorKind::Rate] {
        let of_kind: Vec<&Sensor> = setup.sensors.iter().filter(|s| s.kind == kind).collect();
        if of_kind.is_empty() {
            continue;
        }
        let (sw, sa) = of_kind
            .iter()
            .fold((0.0, 0.0), |(a, b), s| (a + s.weight, b + s.weight.abs()));
        if sw.abs() <= 1e-9 * sa {
            return Err(InputError {
                item: "sensors",
                index: None,
                field: "weight",
                allowed: format!(
                    "the weights of the {} sensors must not sum to zero",
                    kind.name()
                ),
                value: sw,
            }
            .into());
        }
        let (mut rot, mut lat) = (vec![0.0; nq], vec![0.0; nq]);
        for s in of_kind {
            for (j, v) in r(s.x).into_iter().enumerate() {
                rot[j] += s.weight / sw * v;
            }
            for (j, v) in h(s.x).into_iter().enumerate() {
                lat[j] += s.weight / sw * v;
            }
        }
        blends.push((kind.name(), rot, lat));
    }
    Ok(Coordinates {
        nq,
        nm,
        ns,
        mass,
        kq,
        cq,
        bq,
        eq,
        sensors: blends,
        acc,
        total_mass,
        rb,
    })
}
