//! The vehicle in SI units (segments, joints, point masses, nose to tail), its validation, and
//! its non-dimensional chain of stations and links.
//!
//! References (the vehicle's own, so that a uniform vehicle is the paper's beam exactly):
//! length L = Σ ℓⱼ, bending stiffness EI_ref = Σ EIⱼ·ℓⱼ / L, mass per length m_ref = Σ mⱼ·ℓⱼ / L.
//! Non-dimensional quantities (paper Eq. 6): x̄ = x/L, eⱼ = EIⱼ/EI_ref, μⱼ = mⱼ/m_ref,
//! k̄r = kr·L/EI_ref, k̄s = ks·L³/EI_ref, c̄r = cr·L/(EI_ref·τ), c̄s = cs·L³/(EI_ref·τ),
//! M̄ = M/(m_ref·L), J̄ = J/(m_ref·L³), time t̄ = t/τ with τ = √(m_ref·L⁴/EI_ref), force
//! F̄ = F·L²/EI_ref.
//!
//! Every segment is cut at the point masses inside it into **pieces**; the ends of the pieces are
//! **stations** (deflection w and slope θ), where point masses sit. A joint is a zero-length
//! **link** between the station at the aft end of one segment and the station at the fore end of
//! the next (rotational spring kr, shear spring ks, optional dashpots cr, cs); a joint rigid in
//! both senses is no link at all (the segments share the station). A point mass exactly at a
//! joint is attached to the fore (nose-side) station of the joint.

use crate::error::Compact;
use core::fmt;

/// A uniform segment of the vehicle (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// length, m
    pub length: f64,
    /// bending stiffness EI, N·m²
    pub ei: f64,
    /// mass per unit length, kg/m
    pub mass_per_length: f64,
    /// shear stiffness κGA, N (`f64::INFINITY`: rigid in shear, the Bernoulli–Euler member)
    pub shear_stiffness: f64,
    /// rotary inertia per unit length ρI, kg·m (0: none)
    pub rotary_inertia: f64,
}

impl Segment {
    /// A Bernoulli–Euler segment: rigid in shear, no rotary inertia.
    pub const fn bernoulli(length: f64, ei: f64, mass_per_length: f64) -> Self {
        Self {
            length,
            ei,
            mass_per_length,
            shear_stiffness: f64::INFINITY,
            rotary_inertia: 0.0,
        }
    }

    /// True when the segment deforms in shear or has rotary inertia (a Timoshenko member).
    pub fn is_timoshenko(&self) -> bool {
        self.shear_stiffness != f64::INFINITY || self.rotary_inertia != 0.0
    }
}

/// A joint between two consecutive segments (SI). `f64::INFINITY` makes a sense rigid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint {
    /// rotational spring, N·m/rad (∞: rigid in rotation)
    pub kr: f64,
    /// shear (transverse) spring, N/m (∞: rigid in shear)
    pub ks: f64,
    /// rotational dashpot, N·m·s/rad (0: none)
    pub cr: f64,
    /// shear dashpot, N·s/m (0: none)
    pub cs: f64,
}

/// A concentrated mass with rotary inertia (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointMass {
    /// position from the nose, m
    pub x: f64,
    /// mass, kg
    pub mass: f64,
    /// rotary inertia about the beam's transverse axis through the mass, kg·m²
    pub inertia: f64,
}

/// An input field out of its allowed range: `list[index].field`, e.g. `segments[2].ei`.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldError {
    /// `"segments"`, `"joints"`, `"point_masses"` (or `"vehicle"` for the whole)
    pub list: &'static str,
    /// position in the list
    pub index: usize,
    /// the field's name
    pub field: &'static str,
    /// the allowed range in words
    pub allowed: String,
    /// the offending value
    pub value: f64,
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.list == "vehicle" {
            write!(
                f,
                "{} = {} is out of range; allowed: {}",
                self.field,
                Compact(self.value),
                self.allowed
            )
        } else {
            write!(
                f,
                "{}[{}].{} = {} is out of range; allowed: {}",
                self.list,
                self.index,
                self.field,
                Compact(self.value),
                self.allowed
            )
        }
    }
}

impl std::error::Error for FieldError {}

/// Most segments a vehicle may have.
pub const MAX_SEGMENTS: usize = 64;
/// Most point masses a vehicle may carry.
pub const MAX_POINT_MASSES: usize = 256;
/// Largest ratio of any segment's length, EI or mass per length to the smallest one's.
pub const MAX_PROPERTY_RATIO: f64 = 1e4;
/// Shortest piece a point mass may cut, as a fraction of the vehicle length: point masses closer
/// than this to each other or to a segment end are refused (or must sit exactly at the end; two
/// at the same place are one mass). A short piece costs no digits — it is evaluated by power
/// series in rigid-plus-relative DOFs ([`super::short_piece`]) — so the limit only keeps the
/// description meaningful: at 1e-6·L a mass next to a joint moves every frequency by ~1e-6
/// relative (measured: the change is linear in the distance down to it, to 1e-14).
pub const MIN_PIECE: f64 = 1e-6;
/// Joint spring range (non-dimensional k̄r = kr·L/EI_ref, k̄s = ks·L³/EI_ref), or ∞ (rigid).
pub const JOINT_STIFFNESS_RANGE: (f64, f64) = (1e-6, 1e12);
/// Largest non-dimensional dashpot c̄r, c̄s.
pub const MAX_DASHPOT: f64 = 1e6;
/// Largest non-dimensional point mass M̄ = M/(m_ref·L) and inertia J̄ = J/(m_ref·L³).
pub const MAX_POINT_MASS: f64 = 1e3;
/// Range of a segment's non-dimensional shear stiffness κGA·L²/EI_ref (or ∞, rigid in shear).
pub const SHEAR_STIFFNESS_RANGE: (f64, f64) = (1e-2, 1e14);
/// Largest non-dimensional rotary inertia per length ρI/(m_ref·L²) of a segment (a radius of
/// gyration of the cross-section up to the vehicle's length).
pub const MAX_ROTARY_INERTIA: f64 = 1.0;

/// A uniform piece of one segment between two stations (non-dimensional).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// the segment it belongs to
    pub segment: usize,
    /// position of its fore end, x̄
    pub x0: f64,
    /// length
    pub len: f64,
    /// bending stiffness e = EI/EI_ref
    pub e: f64,
    /// mass per length μ = m/m_ref
    pub mu: f64,
    /// wavenumber ratio r = (μ/e)^(1/4): on this piece β = r·λ with ω̄ = λ²
    pub r: f64,
    /// shear compliance γ = EI_ref/(κGA·L²) (0: rigid in shear)
    pub gamma: f64,
    /// rotary inertia per length ρI/(m_ref·L²)
    pub rot: f64,
    /// axial compression at its fore end per unit thrust, N(x̄0)/P0 (mass ahead / total)
    pub axial0: f64,
    /// station at its fore end
    pub fore: usize,
}

impl Piece {
    /// True when the piece deforms in shear or has rotary inertia (see [`super::timoshenko`]).
    #[inline]
    pub fn is_timoshenko(&self) -> bool {
        self.gamma > 0.0 || self.rot > 0.0
    }
}

/// A station: deflection and slope DOFs, with the point mass attached there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Station {
    /// position x̄
    pub x: f64,
    /// attached mass M̄
    pub mass: f64,
    /// attached rotary inertia J̄
    pub inertia: f64,
}

/// What joins station s to station s + 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Link {
    /// a piece of a segment (index into the pieces)
    Piece(usize),
    /// a joint (index into the vehicle's joints): springs k̄s, k̄r (∞ rigid), dashpots c̄s, c̄r
    Joint {
        /// the joint's index
        index: usize,
        /// shear spring k̄s
        ks: f64,
        /// rotational spring k̄r
        kr: f64,
        /// shear dashpot c̄s
        cs: f64,
        /// rotational dashpot c̄r
        cr: f64,
    },
}

/// The validated vehicle: SI description, references and the non-dimensional chain.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    /// segments, nose to tail
    pub segments: Vec<Segment>,
    /// joints, one between each pair of consecutive segments
    pub joints: Vec<Joint>,
    /// point masses (in the order given)
    pub point_masses: Vec<PointMass>,
    /// total length L, m
    pub length: f64,
    /// reference bending stiffness EI_ref, N·m²
    pub ei_ref: f64,
    /// reference mass per length m_ref, kg/m
    pub m_ref: f64,
    /// pieces
    pub pieces: Vec<Piece>,
    /// stations, nose to tail
    pub stations: Vec<Station>,
    /// links, `links[s]` joins station s to s + 1
    pub links: Vec<Link>,
    /// total non-dimensional mass (distributed + point masses)
    pub total_mass: f64,
}

fn field(
    list: &'static str,
    index: usize,
    name: &'static str,
    allowed: impl Into<String>,
    value: f64,
) -> FieldError {
    FieldError {
        list,
        index,
        field: name,
        allowed: allowed.into(),
        value,
    }
}

fn positive(
    list: &'static str,
    i: usize,
    name: &'static str,
    v: f64,
    hi: f64,
    unit: &str,
) -> Result<(), FieldError> {
    if v.is_finite() && v > 0.0 && v <= hi {
        Ok(())
    } else {
        Err(field(
            list,
            i,
            name,
            format!("finite, 0 < {name} <= {} {unit}", Compact(hi)),
            v,
        ))
    }
}

impl Vehicle {
    /// Validates the description (every field, before any work) and builds the chain.
    ///
    /// # Errors
    /// A [`FieldError`] naming the first bad field: non-finite, zero or negative properties,
    /// property ratios beyond [`MAX_PROPERTY_RATIO`], the wrong number of joints, joint springs
    /// outside [`JOINT_STIFFNESS_RANGE`] (non-dimensional) and not ∞, point masses off the vehicle,
    /// at the same place or closer than [`MIN_PIECE`]·L to another station.
    pub fn new(
        segments: &[Segment],
        joints: &[Joint],
        point_masses: &[PointMass],
    ) -> Result<Self, FieldError> {
        if segments.is_empty() || segments.len() > MAX_SEGMENTS {
            return Err(field(
                "vehicle",
                0,
                "len(segments)",
                format!("1 <= len(segments) <= {MAX_SEGMENTS}"),
                segments.len() as f64,
            ));
        }
        for (i, s) in segments.iter().enumerate() {
            positive("segments", i, "length", s.length, 1e5, "m")?;
            positive("segments", i, "ei", s.ei, 1e16, "N m^2")?;
            positive(
                "segments",
                i,
                "mass_per_length",
                s.mass_per_length,
                1e7,
                "kg/m",
            )?;
        }
        if joints.len() + 1 != segments.len() {
            return Err(field(
                "vehicle",
                0,
                "len(joints)",
                format!(
                    "len(joints) = len(segments) - 1 = {} (one joint between each pair of consecutive segments)",
                    segments.len() - 1
                ),
                joints.len() as f64,
            ));
        }
        if point_masses.len() > MAX_POINT_MASSES {
            return Err(field(
                "vehicle",
                0,
                "len(point_masses)",
                format!("len(point_masses) <= {MAX_POINT_MASSES}"),
                point_masses.len() as f64,
            ));
        }
        let length: f64 = segments.iter().map(|s| s.length).sum();
        let ei_ref = segments.iter().map(|s| s.ei * s.length).sum::<f64>() / length;
        let m_ref = segments
            .iter()
            .map(|s| s.mass_per_length * s.length)
            .sum::<f64>()
            / length;
        // property ratios
        type Getter = fn(&Segment) -> f64;
        let props: [(&'static str, Getter); 3] = [
            ("length", |s| s.length),
            ("ei", |s| s.ei),
            ("mass_per_length", |s| s.mass_per_length),
        ];
        for (name, get) in props {
            let hi = segments.iter().map(get).fold(0.0, f64::max);
            for (i, s) in segments.iter().enumerate() {
                if get(s) * MAX_PROPERTY_RATIO < hi {
                    return Err(field(
                        "segments",
                        i,
                        name,
                        format!(
                            "{name} >= {} (the largest {name} / {})",
                            Compact(hi / MAX_PROPERTY_RATIO),
                            Compact(MAX_PROPERTY_RATIO)
                        ),
                        get(s),
                    ));
                }
            }
        }
        let (slo, shi) = SHEAR_STIFFNESS_RANGE;
        for (i, s) in segments.iter().enumerate() {
            let scale = length * length / ei_ref;
            let v = s.shear_stiffness;
            if !(v == f64::INFINITY || (v.is_finite() && (slo..=shi).contains(&(v * scale)))) {
                return Err(field(
                    "segments",
                    i,
                    "shear_stiffness",
                    format!(
                        "{} <= shear_stiffness <= {} N ({} ... {} in units of EI_ref/L^2, with L the sum of the segments' length and EI_ref their mean ei), or None (rigid in shear)",
                        Compact(slo / scale),
                        Compact(shi / scale),
                        Compact(slo),
                        Compact(shi)
                    ),
                    v,
                ));
            }
            let jmax = MAX_ROTARY_INERTIA * m_ref * length * length;
            let v = s.rotary_inertia;
            if !(v.is_finite() && (0.0..=jmax).contains(&v)) {
                return Err(field(
                    "segments",
                    i,
                    "rotary_inertia",
                    format!(
                        "0 <= rotary_inertia <= {} kg m ({} m_ref L^2, with m_ref the mean mass_per_length)",
                        Compact(jmax),
                        Compact(MAX_ROTARY_INERTIA)
                    ),
                    v,
                ));
            }
        }
        let tau = (m_ref * length.powi(4) / ei_ref).sqrt();
        let (klo, khi) = JOINT_STIFFNESS_RANGE;
        for (i, j) in joints.iter().enumerate() {
            for (name, v, scale, unit) in [
                ("kr", j.kr, length / ei_ref, "N m/rad"),
                ("ks", j.ks, length.powi(3) / ei_ref, "N/m"),
            ] {
                let ok =
                    v == f64::INFINITY || (v.is_finite() && (klo..=khi).contains(&(v * scale)));
                if !ok {
                    return Err(field(
                        "joints",
                        i,
                        name,
                        format!(
                            "{} <= {name} <= {} {unit} ({} ... {} in units of EI_ref/L{}, with L the sum of the segments' length and EI_ref their mean ei), or inf (rigid)",
                            Compact(klo / scale),
                            Compact(khi / scale),
                            Compact(klo),
                            Compact(khi),
                            if name == "kr" { "" } else { "^3" }
                        ),
                        v,
                    ));
                }
            }
            for (name, v, scale, unit) in [
                ("cr", j.cr, length / (ei_ref * tau), "N m s/rad"),
                ("cs", j.cs, length.powi(3) / (ei_ref * tau), "N s/m"),
            ] {
                if !(v.is_finite() && v >= 0.0 && v * scale <= MAX_DASHPOT) {
                    return Err(field(
                        "joints",
                        i,
                        name,
                        format!(
                            "0 <= {name} <= {} {unit} ({} in units of the segments' length, ei and mass_per_length)",
                            Compact(MAX_DASHPOT / scale),
                            Compact(MAX_DASHPOT)
                        ),
                        v,
                    ));
                }
            }
        }
        for (i, p) in point_masses.iter().enumerate() {
            if !(p.x.is_finite() && (0.0..=length).contains(&p.x)) {
                return Err(field(
                    "point_masses",
                    i,
                    "x",
                    format!("0 <= x <= L = {} m (from the nose)", Compact(length)),
                    p.x,
                ));
            }
            let mmax = MAX_POINT_MASS * m_ref * length;
            if !(p.mass.is_finite() && p.mass > 0.0 && p.mass <= mmax) {
                return Err(field(
                    "point_masses",
                    i,
                    "mass",
                    format!(
                        "0 < mass <= {} kg ({} times the distributed mass)",
                        Compact(mmax),
                        Compact(MAX_POINT_MASS)
                    ),
                    p.mass,
                ));
            }
            let jmax = MAX_POINT_MASS * m_ref * length.powi(3);
            if !(p.inertia.is_finite() && p.inertia >= 0.0 && p.inertia <= jmax) {
                return Err(field(
                    "point_masses",
                    i,
                    "inertia",
                    format!(
                        "0 <= inertia <= {} kg m^2 ({} m_ref L^3)",
                        Compact(jmax),
                        Compact(MAX_POINT_MASS)
                    ),
                    p.inertia,
                ));
            }
        }
        // segment boundaries (non-dimensional)
        let mut bounds = Vec::with_capacity(segments.len() + 1);
        let mut acc = 0.0;
        bounds.push(0.0);
        for s in segments {
            acc += s.length;
            bounds.push(acc / length);
        }
        *bounds.last_mut().expect("nonempty") = 1.0;
        // point masses: sorted, distinct, away from boundaries unless exactly on one
        let mut order: Vec<usize> = (0..point_masses.len()).collect();
        order.sort_by(|&a, &b| point_masses[a].x.total_cmp(&point_masses[b].x));
        let xbar = |i: usize| point_masses[i].x / length;
        for w in order.windows(2) {
            if xbar(w[1]) - xbar(w[0]) < MIN_PIECE {
                return Err(field(
                    "point_masses",
                    w[1],
                    "x",
                    format!(
                        "at least {} m ({} of the vehicle length) from point_masses[{}] (x = {} m): two point masses at the same place are one",
                        Compact(MIN_PIECE * length),
                        Compact(MIN_PIECE),
                        w[0],
                        Compact(point_masses[w[0]].x)
                    ),
                    point_masses[w[1]].x,
                ));
            }
        }
        // snap a mass exactly at a boundary (to round-off) onto it
        let mut pm_at: Vec<(f64, usize)> = Vec::with_capacity(order.len());
        for &i in &order {
            let x = xbar(i);
            let nearest = bounds
                .iter()
                .copied()
                .min_by(|a, b| (a - x).abs().total_cmp(&(b - x).abs()))
                .expect("bounds");
            let d = (nearest - x).abs();
            if d <= 1e-12 {
                pm_at.push((nearest, i));
            } else if d < MIN_PIECE {
                return Err(field(
                    "point_masses",
                    i,
                    "x",
                    format!(
                        "exactly at the segment end x = {} m or at least {} m ({} of the vehicle length) from it",
                        Compact(nearest * length),
                        Compact(MIN_PIECE * length),
                        Compact(MIN_PIECE)
                    ),
                    point_masses[i].x,
                ));
            } else {
                pm_at.push((x, i));
            }
        }
        // build the chain
        let kr_scale = length / ei_ref;
        let ks_scale = length.powi(3) / ei_ref;
        let cr_scale = kr_scale / tau;
        let cs_scale = ks_scale / tau;
        let mut stations = vec![Station {
            x: 0.0,
            mass: 0.0,
            inertia: 0.0,
        }];
        let mut links = Vec::new();
        let mut pieces: Vec<Piece> = Vec::new();
        let mut next_pm = 0usize;
        let attach = |st: &mut Station, i: usize| {
            st.mass += point_masses[i].mass / (m_ref * length);
            st.inertia += point_masses[i].inertia / (m_ref * length.powi(3));
        };
        // masses at the nose
        while next_pm < pm_at.len() && pm_at[next_pm].0 <= 0.0 {
            attach(&mut stations[0], pm_at[next_pm].1);
            next_pm += 1;
        }
        for (si, seg) in segments.iter().enumerate() {
            let (a, b) = (bounds[si], bounds[si + 1]);
            let e = seg.ei / ei_ref;
            let mu = seg.mass_per_length / m_ref;
            let r = (mu / e).powf(0.25);
            let gamma = if seg.shear_stiffness == f64::INFINITY {
                0.0
            } else {
                ei_ref / (seg.shear_stiffness * length * length)
            };
            let rot = seg.rotary_inertia / (m_ref * length * length);
            let mut x = a;
            loop {
                // next cut: a point mass strictly inside (a, b), or b itself
                let mut cut = if next_pm < pm_at.len() && pm_at[next_pm].0 < b {
                    pm_at[next_pm].0
                } else {
                    b
                };
                // a vehicle of one piece is cut in two: the free–free frequencies of a uniform
                // member coincide with its clamped–clamped ones, where the count is ill-posed
                if segments.len() == 1 && x == a && cut == b {
                    cut = 0.5 * (a + b);
                }
                let fore = stations.len() - 1;
                pieces.push(Piece {
                    segment: si,
                    x0: x,
                    len: cut - x,
                    e,
                    mu,
                    r,
                    gamma,
                    rot,
                    axial0: 0.0,
                    fore,
                });
                links.push(Link::Piece(pieces.len() - 1));
                stations.push(Station {
                    x: cut,
                    mass: 0.0,
                    inertia: 0.0,
                });
                let last = stations.len() - 1;
                while next_pm < pm_at.len() && pm_at[next_pm].0 <= cut {
                    attach(&mut stations[last], pm_at[next_pm].1);
                    next_pm += 1;
                }
                x = cut;
                if cut >= b {
                    break;
                }
            }
            if si + 1 < segments.len() {
                let j = joints[si];
                if j.kr == f64::INFINITY && j.ks == f64::INFINITY {
                    continue; // rigid: the next segment starts at the same station
                }
                links.push(Link::Joint {
                    index: si,
                    ks: j.ks * ks_scale,
                    kr: j.kr * kr_scale,
                    cs: j.cs * cs_scale,
                    cr: j.cr * cr_scale,
                });
                stations.push(Station {
                    x: b,
                    mass: 0.0,
                    inertia: 0.0,
                });
            }
        }
        // axial load: mass ahead of each piece's fore end
        let total_mass: f64 = pieces.iter().map(|p| p.mu * p.len).sum::<f64>()
            + stations.iter().map(|s| s.mass).sum::<f64>();
        let mut ahead = 0.0;
        let mut p_iter = 0;
        for (s, link) in links.iter().enumerate() {
            ahead += stations[s].mass;
            if let Link::Piece(p) = *link {
                pieces[p].axial0 = ahead / total_mass;
                ahead += pieces[p].mu * pieces[p].len;
                p_iter += 1;
            }
        }
        debug_assert_eq!(p_iter, pieces.len());
        Ok(Self {
            segments: segments.to_vec(),
            joints: joints.to_vec(),
            point_masses: point_masses.to_vec(),
            length,
            ei_ref,
            m_ref,
            pieces,
            stations,
            links,
            total_mass,
        })
    }

    /// τ = √(m_ref·L⁴/EI_ref), s: t = τ·t̄.
    pub fn time_scale(&self) -> f64 {
        (self.m_ref * self.length.powi(4) / self.ei_ref).sqrt()
    }

    /// EI_ref/L², N: P0 = force_scale·P̄0.
    pub fn force_scale(&self) -> f64 {
        self.ei_ref / (self.length * self.length)
    }

    /// Total mass, kg.
    pub fn mass(&self) -> f64 {
        self.total_mass * self.m_ref * self.length
    }

    /// Axial compression per unit thrust N(x̄)/P0 at x̄ (mass ahead of x̄ over the total mass;
    /// just aft of a point mass it includes that mass).
    pub fn axial_load(&self, x: f64) -> f64 {
        let x = x.clamp(0.0, 1.0);
        let p = self.piece_at(x);
        let pc = &self.pieces[p];
        pc.axial0 + pc.mu * (x - pc.x0) / self.total_mass
    }

    /// Index of the piece holding x̄ (the fore one at a station).
    pub fn piece_at(&self, x: f64) -> usize {
        let i = self.pieces.partition_point(|p| p.x0 + p.len < x);
        i.min(self.pieces.len() - 1)
    }

    /// True when every segment has the same EI and mass per length, no point mass, no dashpot:
    /// the paper's kind of beam.
    pub fn is_uniform(&self) -> bool {
        let s0 = self.segments[0];
        self.point_masses.is_empty()
            && self
                .segments
                .iter()
                .all(|s| s.ei == s0.ei && s.mass_per_length == s0.mass_per_length)
            && !self.has_timoshenko()
            && self.joints.iter().all(|j| j.cr == 0.0 && j.cs == 0.0)
    }

    /// True when some segment is a Timoshenko member (shear deformation or rotary inertia).
    pub fn has_timoshenko(&self) -> bool {
        self.segments.iter().any(Segment::is_timoshenko)
    }

    /// True when some joint has a dashpot.
    pub fn has_dashpots(&self) -> bool {
        self.joints.iter().any(|j| j.cr > 0.0 || j.cs > 0.0)
    }
}
