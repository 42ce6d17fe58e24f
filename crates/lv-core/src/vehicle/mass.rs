//! Mass properties: mass, centre of mass and inertia tensor, and how they combine.
//!
//! Positions are body-axis coordinates in metres from the vehicle reference point, the
//! centre of the stage-1 nozzle exit plane, with +x forward (the Minotaur User's Guide
//! convention). Inertia tensors are about the component's own centre of mass, in body axes.

use crate::error::ModelError;
use crate::frames::{Matrix3, Vector3};

/// Mass, centre of mass and inertia of a rigid body or of a stack of them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of mass from the vehicle reference point, body axes, m.
    pub cg_body_m: Vector3,
    /// Inertia tensor about the centre of mass, body axes, kg·m².
    pub inertia_cg_kg_m2: Matrix3,
}

impl MassProperties {
    /// Nothing: zero mass (the identity of [`MassProperties::combine`]).
    pub fn zero() -> Self {
        Self {
            mass_kg: 0.0,
            cg_body_m: Vector3::zeros(),
            inertia_cg_kg_m2: Matrix3::zeros(),
        }
    }

    /// A point mass at station `x_m` on the vehicle axis.
    pub fn point(mass_kg: f64, x_m: f64) -> Self {
        Self {
            mass_kg,
            cg_body_m: Vector3::new(x_m, 0.0, 0.0),
            inertia_cg_kg_m2: Matrix3::zeros(),
        }
    }

    /// A thin-walled open cylinder (a motor case, an interstage) of `radius_m` and
    /// `length_m` on the vehicle axis, its aft end at station `x_aft_m`:
    /// Ixx = m R², Iyy = Izz = m (R²/2 + L²/12).
    pub fn cylinder_shell(mass_kg: f64, radius_m: f64, length_m: f64, x_aft_m: f64) -> Self {
        let r2 = radius_m * radius_m;
        let transverse = mass_kg * (0.5 * r2 + length_m * length_m / 12.0);
        Self {
            mass_kg,
            cg_body_m: Vector3::new(x_aft_m + 0.5 * length_m, 0.0, 0.0),
            inertia_cg_kg_m2: Matrix3::from_diagonal(&Vector3::new(
                mass_kg * r2,
                transverse,
                transverse,
            )),
        }
    }

    /// The inertia tensor about a point `point_body_m` (parallel-axis theorem):
    /// I_P = I_cg + m (|d|² E − d dᵀ), d = cg − P.
    pub fn inertia_about(&self, point_body_m: &Vector3) -> Matrix3 {
        let d = self.cg_body_m - point_body_m;
        let d2 = d.norm_squared();
        // Element by element: I + m (d² δᵢⱼ − dᵢ dⱼ), the off-diagonal δ term kept as
        // d²·0 so that every bit is the matrix expression's.
        Matrix3::from_fn(|i, j| {
            let delta = if i == j { 1.0 } else { 0.0 };
            self.inertia_cg_kg_m2[(i, j)] + self.mass_kg * (d2 * delta - d[i] * d[j])
        })
    }

    /// The rigid combination of this body and `other`, as [`MassProperties::combine`] of the
    /// two (to rounding) in the two-body form: J = J₁ + J₂ + μ (|d|² E − d dᵀ) about the
    /// common centre, with μ = m₁m₂/(m₁ + m₂) and d = c₁ − c₂ (one outer product, not two).
    #[inline]
    pub fn with(&self, other: &MassProperties) -> Self {
        if other.mass_kg <= 0.0 {
            return if self.mass_kg > 0.0 {
                *self
            } else {
                Self::zero()
            };
        }
        if self.mass_kg <= 0.0 {
            return *other;
        }
        let mass_kg = self.mass_kg + other.mass_kg;
        let cg_body_m = (self.mass_kg * self.cg_body_m + other.mass_kg * other.cg_body_m) / mass_kg;
        let reduced_kg = self.mass_kg * other.mass_kg / mass_kg;
        let d = self.cg_body_m - other.cg_body_m;
        let d2 = d.norm_squared();
        let inertia_cg_kg_m2 = Matrix3::from_fn(|i, j| {
            let delta = if i == j { d2 } else { 0.0 };
            self.inertia_cg_kg_m2[(i, j)]
                + other.inertia_cg_kg_m2[(i, j)]
                + reduced_kg * (delta - d[i] * d[j])
        });
        Self {
            mass_kg,
            cg_body_m,
            inertia_cg_kg_m2,
        }
    }

    /// The rigid combination of several bodies: total mass, mass-weighted centre, and the
    /// inertia of all about that centre. Zero-mass parts contribute nothing.
    /// Takes a slice and allocates nothing: it runs at every integrator step.
    pub fn combine(parts: &[MassProperties]) -> Self {
        // Written as loops (the same sums in the same order as folds over the parts):
        // this runs twice in every 6DOF derivative.
        let mut mass_kg = -0.0;
        let mut moment = Vector3::zeros();
        for p in parts.iter().filter(|p| p.mass_kg > 0.0) {
            mass_kg += p.mass_kg;
            moment += p.mass_kg * p.cg_body_m;
        }
        if mass_kg <= 0.0 {
            return Self::zero();
        }
        let cg_body_m = moment / mass_kg;
        let mut inertia_cg_kg_m2 = Matrix3::zeros();
        for p in parts.iter().filter(|p| p.mass_kg > 0.0) {
            inertia_cg_kg_m2 += p.inertia_about(&cg_body_m);
        }
        Self {
            mass_kg,
            cg_body_m,
            inertia_cg_kg_m2,
        }
    }
}

/// A solid-propellant grain as a hollow cylinder that burns radially outward from its
/// port, at uniform density (the stated propellant-distribution model): with remaining
/// fraction f, the port radius is r_i = R √(1 − f), the centre of mass stays mid-grain,
/// Ixx = m (R² + r_i²)/2 and Iyy = Izz = m (3 (R² + r_i²) + L²)/12.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PropellantGrain {
    /// Loaded propellant mass, kg.
    pub loaded_mass_kg: f64,
    /// Grain outer radius (the case inner radius), m.
    pub outer_radius_m: f64,
    /// Grain length, m.
    pub length_m: f64,
    /// Station of the grain's aft end, m.
    pub x_aft_m: f64,
}

impl PropellantGrain {
    /// Mass properties with `remaining_kg` of propellant left (clamped to [0, loaded]).
    pub fn properties(&self, remaining_kg: f64) -> MassProperties {
        let m = remaining_kg.clamp(0.0, self.loaded_mass_kg);
        if m <= 0.0 {
            return MassProperties::zero();
        }
        let f = m / self.loaded_mass_kg;
        let r2 = self.outer_radius_m.powi(2);
        let ri2 = r2 * (1.0 - f);
        let transverse = m * (3.0 * (r2 + ri2) + self.length_m.powi(2)) / 12.0;
        MassProperties {
            mass_kg: m,
            cg_body_m: Vector3::new(self.x_aft_m + 0.5 * self.length_m, 0.0, 0.0),
            inertia_cg_kg_m2: Matrix3::from_diagonal(&Vector3::new(
                0.5 * m * (r2 + ri2),
                transverse,
                transverse,
            )),
        }
    }
}

/// A liquid propellant as a settled column of uniform density filling a cylindrical tank
/// from its aft end (the thrust settles it): with `remaining_kg` left the column is
/// l = L m/m₀ long, its centre of mass l/2 above the tank's aft end, Ixx = m R²/2 and
/// Iyy = Izz = m (3R² + l²)/12. The liquid is taken to turn with the tank (no slosh, no
/// lag in roll): the stated simplification.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PropellantTank {
    /// Loaded propellant mass, kg.
    pub loaded_mass_kg: f64,
    /// Tank radius, m.
    pub radius_m: f64,
    /// Tank length (the full column's), m.
    pub length_m: f64,
    /// Station of the tank's aft end, m.
    pub x_aft_m: f64,
}

impl PropellantTank {
    /// Mass properties with `remaining_kg` of propellant left (clamped to [0, loaded]).
    pub fn properties(&self, remaining_kg: f64) -> MassProperties {
        let m = remaining_kg.clamp(0.0, self.loaded_mass_kg);
        if m <= 0.0 {
            return MassProperties::zero();
        }
        let l = self.length_m * m / self.loaded_mass_kg;
        let r2 = self.radius_m.powi(2);
        let transverse = m * (3.0 * r2 + l * l) / 12.0;
        MassProperties {
            mass_kg: m,
            cg_body_m: Vector3::new(self.x_aft_m + 0.5 * l, 0.0, 0.0),
            inertia_cg_kg_m2: Matrix3::from_diagonal(&Vector3::new(
                0.5 * m * r2,
                transverse,
                transverse,
            )),
        }
    }
}

/// Explicit mass properties of one stage against its propellant fraction, as a CAD tool
/// (the paper used CATIA) reports them: mass, x_cg, and the principal inertias, linearly
/// interpolated between rows.
#[derive(Debug, Clone, PartialEq)]
pub struct MassTable {
    /// Propellant fraction remaining, strictly increasing in [0, 1].
    propellant_fraction: Vec<f64>,
    /// Rows: mass (kg), x_cg (m), Ixx, Iyy, Izz (kg·m², about the cg).
    rows: Vec<[f64; 5]>,
}

impl MassTable {
    /// Builds a table; fractions must increase strictly from 0 to 1, masses and inertias
    /// must be ≥ 0 and finite.
    pub fn new(propellant_fraction: Vec<f64>, rows: Vec<[f64; 5]>) -> Result<Self, ModelError> {
        if propellant_fraction.len() != rows.len() || rows.len() < 2 {
            return Err(ModelError::new(
                "mass table needs at least two rows, one per propellant fraction",
            ));
        }
        if propellant_fraction[0] != 0.0 || propellant_fraction[rows.len() - 1] != 1.0 {
            return Err(ModelError::new(
                "mass table propellant fraction must run from 0 to 1",
            ));
        }
        if let Some(i) = super::first_non_increasing(&propellant_fraction) {
            return Err(ModelError::new(format!(
                "mass table propellant fraction must increase strictly (row {})",
                i + 1
            )));
        }
        for (i, r) in rows.iter().enumerate() {
            if r.iter().any(|v| !v.is_finite())
                || r[0] < 0.0
                || r[2] < 0.0
                || r[3] < 0.0
                || r[4] < 0.0
            {
                return Err(ModelError::new(format!(
                    "mass table row {i}: mass and inertias must be finite and >= 0, got {r:?}"
                )));
            }
        }
        Ok(Self {
            propellant_fraction,
            rows,
        })
    }

    /// Mass properties at remaining propellant fraction `f` (clamped to [0, 1]).
    pub fn properties(&self, f: f64) -> MassProperties {
        let f = f.clamp(0.0, 1.0);
        let i = super::interval_index(&self.propellant_fraction, f);
        let s = (f - self.propellant_fraction[i])
            / (self.propellant_fraction[i + 1] - self.propellant_fraction[i]);
        let v: [f64; 5] =
            std::array::from_fn(|k| self.rows[i][k] + s * (self.rows[i + 1][k] - self.rows[i][k]));
        MassProperties {
            mass_kg: v[0],
            cg_body_m: Vector3::new(v[1], 0.0, 0.0),
            inertia_cg_kg_m2: Matrix3::from_diagonal(&Vector3::new(v[2], v[3], v[4])),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The two-body form agrees with the general combination (the parallel-axis theorem
    /// about the common centre, part by part), off-axis centres and a full tensor included,
    /// and a massless part changes nothing.
    #[test]
    fn a_pair_combines_as_the_general_combination_does() {
        let a = MassProperties {
            mass_kg: 11_500.0,
            cg_body_m: Vector3::new(7.3, 0.02, -0.01),
            inertia_cg_kg_m2: Matrix3::new(
                3_900.0, 12.0, -7.0, 12.0, 61_000.0, 3.0, -7.0, 3.0, 60_500.0,
            ),
        };
        let b = PropellantGrain {
            loaded_mass_kg: 20_800.0,
            outer_radius_m: 0.8,
            length_m: 7.0,
            x_aft_m: 0.6,
        }
        .properties(9_000.0);
        for (x, y) in [(a, b), (b, a)] {
            let pair = x.with(&y);
            let general = MassProperties::combine(&[x, y]);
            assert!((pair.mass_kg - general.mass_kg).abs() <= 1e-12 * general.mass_kg);
            assert!((pair.cg_body_m - general.cg_body_m).norm() <= 1e-13);
            let scale = general.inertia_cg_kg_m2.norm();
            assert!((pair.inertia_cg_kg_m2 - general.inertia_cg_kg_m2).norm() <= 1e-13 * scale);
        }
        let none = MassProperties::point(0.0, 3.0);
        assert_eq!(a.with(&none), a);
        assert_eq!(none.with(&a), a);
        assert_eq!(none.with(&none), MassProperties::zero());
    }

    #[test]
    fn a_tank_drains_from_the_top_as_a_solid_cylinder_column() {
        let tank = PropellantTank {
            loaded_mass_kg: 1000.0,
            radius_m: 1.0,
            length_m: 8.0,
            x_aft_m: 2.0,
        };
        let full = tank.properties(1000.0);
        assert_eq!(full.cg_body_m.x, 6.0);
        assert!((full.inertia_cg_kg_m2[(0, 0)] - 500.0).abs() < 1e-12);
        assert!((full.inertia_cg_kg_m2[(1, 1)] - 1000.0 * (3.0 + 64.0) / 12.0).abs() < 1e-9);
        // Half left: a 4 m column from the tank's bottom.
        let half = tank.properties(500.0);
        assert_eq!(half.cg_body_m.x, 4.0);
        assert!((half.inertia_cg_kg_m2[(2, 2)] - 500.0 * (3.0 + 16.0) / 12.0).abs() < 1e-9);
        assert_eq!(tank.properties(-1.0).mass_kg, 0.0);
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-9 * b.abs().max(1.0)
    }

    /// A test stack: a 100 kg case (R = 0.5 m, L = 4 m, aft end at x = 0), a grain of
    /// 900 kg (R = 0.5 m, L = 4 m, aft end at x = 0) and a 50 kg payload at x = 6 m.
    fn stack(remaining_kg: f64) -> MassProperties {
        let case = MassProperties::cylinder_shell(100.0, 0.5, 4.0, 0.0);
        let grain = PropellantGrain {
            loaded_mass_kg: 900.0,
            outer_radius_m: 0.5,
            length_m: 4.0,
            x_aft_m: 0.0,
        }
        .properties(remaining_kg);
        let payload = MassProperties::point(50.0, 6.0);
        MassProperties::combine(&[case, grain, payload])
    }

    #[test]
    fn stack_at_full_propellant_matches_hand_calculation() {
        let s = stack(900.0);
        // Mass 1050 kg; cg = (100·2 + 900·2 + 50·6)/1050 = 2300/1050 = 2.190476 m.
        assert!(close(s.mass_kg, 1050.0));
        let cg = 2300.0 / 1050.0;
        assert!(close(s.cg_body_m.x, cg));
        // Ixx: case m R² = 25; full grain (r_i = 0) m R²/2 = 112.5; point mass 0 → 137.5.
        assert!(close(s.inertia_cg_kg_m2[(0, 0)], 137.5));
        // Iyy about own cg: case 100 (0.125 + 16/12) = 145.8333; grain 900 (0.75 + 16)/12
        // = 1256.25; payload 0. Parallel axis: 100 (2 − cg)² + 900 (2 − cg)² + 50 (6 − cg)².
        let iyy = 145.833_333_333_333_3
            + 1256.25
            + 1000.0 * (2.0 - cg).powi(2)
            + 50.0 * (6.0 - cg).powi(2);
        assert!(
            close(s.inertia_cg_kg_m2[(1, 1)], iyy),
            "{}",
            s.inertia_cg_kg_m2
        );
        assert!(close(s.inertia_cg_kg_m2[(2, 2)], iyy));
        assert!(s.inertia_cg_kg_m2[(0, 1)].abs() < 1e-12);
    }

    #[test]
    fn stack_at_half_propellant_matches_hand_calculation() {
        let s = stack(450.0);
        // Mass 600 kg; cg = (100·2 + 450·2 + 50·6)/600 = 1400/600 = 2.3333 m.
        assert!(close(s.mass_kg, 600.0));
        let cg = 1400.0 / 600.0;
        assert!(close(s.cg_body_m.x, cg));
        // Grain at f = ½: r_i² = 0.125, Ixx = 450 (0.25 + 0.125)/2 = 84.375; + case 25.
        assert!(close(s.inertia_cg_kg_m2[(0, 0)], 109.375));
        // Grain Iyy = 450 (3·0.375 + 16)/12 = 642.1875.
        let iyy = 145.833_333_333_333_3
            + 642.1875
            + 550.0 * (2.0 - cg).powi(2)
            + 50.0 * (6.0 - cg).powi(2);
        assert!(close(s.inertia_cg_kg_m2[(1, 1)], iyy));
    }

    #[test]
    fn stack_at_empty_propellant_matches_hand_calculation() {
        let s = stack(0.0);
        // Mass 150 kg; cg = (100·2 + 50·6)/150 = 3.3333 m.
        assert!(close(s.mass_kg, 150.0));
        let cg = 500.0 / 150.0;
        assert!(close(s.cg_body_m.x, cg));
        assert!(close(s.inertia_cg_kg_m2[(0, 0)], 25.0));
        let iyy = 145.833_333_333_333_3 + 100.0 * (2.0 - cg).powi(2) + 50.0 * (6.0 - cg).powi(2);
        assert!(close(s.inertia_cg_kg_m2[(1, 1)], iyy));
    }

    #[test]
    fn inertia_is_continuous_and_decreasing_as_the_grain_burns() {
        let mut prev = stack(900.0);
        for k in (0..900).rev() {
            let s = stack(k as f64);
            assert!(s.mass_kg < prev.mass_kg);
            assert!(s.inertia_cg_kg_m2[(0, 0)] < prev.inertia_cg_kg_m2[(0, 0)]);
            assert!((s.inertia_cg_kg_m2[(1, 1)] - prev.inertia_cg_kg_m2[(1, 1)]).abs() < 10.0);
            prev = s;
        }
    }

    #[test]
    fn off_axis_parallel_axis_terms_are_symmetric() {
        let a = MassProperties {
            mass_kg: 2.0,
            cg_body_m: Vector3::new(1.0, 2.0, 3.0),
            inertia_cg_kg_m2: Matrix3::zeros(),
        };
        let i = a.inertia_about(&Vector3::zeros());
        // m (|d|² E − d dᵀ) with d = (1, 2, 3): diag 2·(13, 10, 5), Ixy = −2·2 …
        assert!(close(i[(0, 0)], 26.0) && close(i[(1, 1)], 20.0) && close(i[(2, 2)], 10.0));
        assert!(close(i[(0, 1)], -4.0) && close(i[(0, 2)], -6.0) && close(i[(1, 2)], -12.0));
        assert_eq!(i, i.transpose());
    }

    #[test]
    fn mass_table_interpolates_and_rejects_bad_tables() {
        let t = MassTable::new(
            vec![0.0, 0.5, 1.0],
            vec![
                [100.0, 3.0, 10.0, 50.0, 50.0],
                [550.0, 2.5, 60.0, 400.0, 400.0],
                [1000.0, 2.2, 110.0, 700.0, 700.0],
            ],
        )
        .unwrap();
        let p = t.properties(0.75);
        assert!(close(p.mass_kg, 775.0) && close(p.cg_body_m.x, 2.35));
        assert!(close(p.inertia_cg_kg_m2[(1, 1)], 550.0));
        assert_eq!(t.properties(1.0).mass_kg, 1000.0);
        assert!(MassTable::new(vec![0.0, 0.5, 0.4, 1.0], vec![[1.0; 5]; 4]).is_err());
        assert!(
            MassTable::new(vec![0.0, 1.0], vec![[1.0; 5], [-1.0, 0.0, 1.0, 1.0, 1.0]]).is_err()
        );
    }
}
