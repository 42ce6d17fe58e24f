//! The planet's shape: what altitude, latitude, longitude and the NED frame mean.
//!
//! - **WGS-84** (the default): the ellipsoid of [`super::wgs84`], geodetic latitude and
//!   height, the NED frame along the ellipsoid normal ([`super::geodesy`]).
//! - **Sphere** of radius R: geocentric latitude, height |r| − R, the NED frame along the
//!   radius.
//! - **Flat**: a plane. Its fixed frame has the origin on the surface, x up, y east and
//!   z north, so that it is the WGS-84 ECEF frame's orientation at (0°, 0°); latitude and
//!   longitude are northward and eastward distances over a reference radius R
//!   (lat = z/R, lon = y/R, height = x), which keeps a launch site in degrees meaningful.
//!   Its NED frame is the same everywhere and does not turn as a body moves (no transport
//!   rate). Latitude is not limited to ±90° on a plane.

use super::geodesy::{self, Geodetic};
use super::{wgs84, Matrix3, Vector3};

/// The shape of the planet (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PlanetShape {
    /// The WGS-84 ellipsoid.
    Wgs84,
    /// A sphere.
    Sphere {
        /// Radius, m.
        radius_m: f64,
    },
    /// A plane.
    Flat {
        /// The radius that turns latitude and longitude into distances, m.
        reference_radius_m: f64,
    },
}

/// `dcm_ned_from_ecef` of a flat planet: north is +z, east +y, down −x.
const FLAT_NED_FROM_ECEF: Matrix3 = Matrix3::new(0.0, 0.0, 1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0);

impl PlanetShape {
    /// The radius orbit altitudes are measured above, m: the equatorial radius (the
    /// sphere's radius; on a plane, its reference radius, though a plane has no orbits).
    pub fn equatorial_radius_m(&self) -> f64 {
        match *self {
            Self::Wgs84 => wgs84::A_M,
            Self::Sphere { radius_m } => radius_m,
            Self::Flat { reference_radius_m } => reference_radius_m,
        }
    }

    /// The polar radius, m: the surface's lowest point (the sphere's radius; on a plane,
    /// its reference radius).
    pub fn polar_radius_m(&self) -> f64 {
        match *self {
            Self::Wgs84 => wgs84::B_M,
            Self::Sphere { radius_m } => radius_m,
            Self::Flat { reference_radius_m } => reference_radius_m,
        }
    }

    /// Whether a body can orbit it (not a plane): orbital elements and the status `orbit`
    /// mean something.
    pub fn has_orbits(&self) -> bool {
        !matches!(self, Self::Flat { .. })
    }

    /// The name mission files use: `wgs84`, `sphere` or `flat`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Wgs84 => "wgs84",
            Self::Sphere { .. } => "sphere",
            Self::Flat { .. } => "flat",
        }
    }

    /// Planet-fixed (ECEF) position of a point, m.
    pub fn geodetic_to_ecef(&self, p: &Geodetic) -> Vector3 {
        match *self {
            Self::Wgs84 => geodesy::geodetic_to_ecef(p),
            Self::Sphere { radius_m } => {
                let (s_lat, c_lat) = p.lat_rad.sin_cos();
                let (s_lon, c_lon) = p.lon_rad.sin_cos();
                (radius_m + p.alt_m) * Vector3::new(c_lat * c_lon, c_lat * s_lon, s_lat)
            }
            Self::Flat { reference_radius_m } => Vector3::new(
                p.alt_m,
                reference_radius_m * p.lon_rad,
                reference_radius_m * p.lat_rad,
            ),
        }
    }

    /// The point at a planet-fixed position (m) and the NED frame there.
    pub fn ecef_to_geodetic_and_ned(&self, r_ecef: &Vector3) -> (Geodetic, Matrix3) {
        match *self {
            Self::Wgs84 => geodesy::ecef_to_geodetic_and_ned(r_ecef),
            Self::Sphere { radius_m } => {
                let s = Spherical::of(r_ecef);
                let g = Geodetic {
                    lat_rad: crate::math::atan2(r_ecef.z, s.p),
                    lon_rad: if s.p > 0.0 {
                        crate::math::atan2(r_ecef.y, r_ecef.x)
                    } else {
                        0.0
                    },
                    alt_m: s.r - radius_m,
                };
                (g, s.dcm_ned_from_ecef())
            }
            Self::Flat { reference_radius_m } => (
                Geodetic {
                    lat_rad: r_ecef.z / reference_radius_m,
                    lon_rad: r_ecef.y / reference_radius_m,
                    alt_m: r_ecef.x,
                },
                FLAT_NED_FROM_ECEF,
            ),
        }
    }

    /// The point at a planet-fixed position, m.
    pub fn ecef_to_geodetic(&self, r_ecef: &Vector3) -> Geodetic {
        self.ecef_to_geodetic_and_ned(r_ecef).0
    }

    /// The height (m) and the NED frame at a planet-fixed position, without the angles:
    /// the per-evaluation form of [`Self::ecef_to_geodetic_and_ned`], the same bits.
    #[inline]
    pub fn altitude_and_ned(&self, r_ecef: &Vector3) -> (f64, Matrix3) {
        match *self {
            Self::Wgs84 => geodesy::altitude_and_ned(r_ecef),
            Self::Sphere { radius_m } => {
                let s = Spherical::of(r_ecef);
                (s.r - radius_m, s.dcm_ned_from_ecef())
            }
            Self::Flat { .. } => (r_ecef.x, FLAT_NED_FROM_ECEF),
        }
    }

    /// The height above the surface at a planet-fixed position, m: the same bits as
    /// [`Self::ecef_to_geodetic`]'s.
    #[inline]
    pub fn altitude_m(&self, r_ecef: &Vector3) -> f64 {
        match *self {
            Self::Wgs84 => geodesy::altitude_m(r_ecef),
            _ => self.altitude_and_ned(r_ecef).0,
        }
    }

    /// Where a planet-fixed (or inertial: it does not depend on the turn about the polar
    /// axis) position `r` lies against the surface, without the height's inversion:
    /// (x² + y²)/a² + z²/b² − 1 on the ellipsoid of semi-axes a, b, r²/R² − 1 on a sphere;
    /// negative inside, zero on the surface, positive outside (the height's sign), and
    /// smooth: the function a root finder locates a path's meeting with the surface on.
    /// On a plane, the height.
    #[inline]
    pub fn surface_level(&self, r: &Vector3) -> f64 {
        match *self {
            Self::Wgs84 => {
                let (a2, b2) = (wgs84::A_M * wgs84::A_M, wgs84::B_M * wgs84::B_M);
                (r.x * r.x + r.y * r.y) / a2 + r.z * r.z / b2 - 1.0
            }
            Self::Sphere { radius_m } => r.norm_squared() / (radius_m * radius_m) - 1.0,
            Self::Flat { .. } => r.x,
        }
    }

    /// The gradient of [`Self::surface_level`] at `r` (m⁻¹, in `r`'s axes): (2x/a², 2y/a²,
    /// 2z/b²) on the ellipsoid, 2r/R² on a sphere, the x axis on a plane. For a root
    /// finder's Newton steps.
    #[inline]
    pub fn surface_level_gradient(&self, r: &Vector3) -> Vector3 {
        match *self {
            Self::Wgs84 => {
                let (a2, b2) = (wgs84::A_M * wgs84::A_M, wgs84::B_M * wgs84::B_M);
                Vector3::new(2.0 * r.x / a2, 2.0 * r.y / a2, 2.0 * r.z / b2)
            }
            Self::Sphere { radius_m } => 2.0 * r / (radius_m * radius_m),
            Self::Flat { .. } => Vector3::x(),
        }
    }

    /// The offset of `point` from `origin` in the local NED frame at `origin` (north, east,
    /// down), m: the local tangent plane of a map about `origin` (for WGS-84, pymap3d's
    /// `geodetic2ned`).
    pub fn ned_offset_m(&self, origin: &Geodetic, point: &Geodetic) -> Vector3 {
        let c_ned_ecef = self.dcm_ned_from_ecef(origin.lat_rad, origin.lon_rad);
        c_ned_ecef * (self.geodetic_to_ecef(point) - self.geodetic_to_ecef(origin))
    }

    /// The point at `ned_m` (north, east, down) from `origin` in its local NED frame: the
    /// inverse of [`Self::ned_offset_m`].
    pub fn from_ned_offset(&self, origin: &Geodetic, ned_m: &Vector3) -> Geodetic {
        let c_ned_ecef = self.dcm_ned_from_ecef(origin.lat_rad, origin.lon_rad);
        self.ecef_to_geodetic(&(self.geodetic_to_ecef(origin) + c_ned_ecef.transpose() * ned_m))
    }

    /// The point on the surface (height 0) whose offset from `origin` in `origin`'s NED frame
    /// has the north and east components `north_m`, `east_m` (its down component is what
    /// the surface's curvature makes it): the inverse of [`Self::ned_offset_m`] for points on
    /// the ground, as a map's tangent plane needs (found by fixed-point iteration, each step
    /// removing all but the square of the frames' tilt, to 1 µm).
    pub fn ground_point_at(&self, origin: &Geodetic, north_m: f64, east_m: f64) -> Geodetic {
        let mut aim = Vector3::new(north_m, east_m, 0.0);
        let mut p = *origin;
        for _ in 0..12 {
            p = self.from_ned_offset(origin, &aim);
            p.alt_m = 0.0;
            let got = self.ned_offset_m(origin, &p);
            let (dn, de) = (north_m - got.x, east_m - got.y);
            if dn.abs().max(de.abs()) < 1e-6 {
                break;
            }
            aim.x += dn;
            aim.y += de;
        }
        p
    }

    /// `dcm_ned_from_ecef` at a latitude and longitude (rad).
    pub fn dcm_ned_from_ecef(&self, lat_rad: f64, lon_rad: f64) -> Matrix3 {
        match self {
            Self::Wgs84 | Self::Sphere { .. } => geodesy::dcm_ned_from_ecef(lat_rad, lon_rad),
            Self::Flat { .. } => FLAT_NED_FROM_ECEF,
        }
    }

    /// Transport rate: the angular velocity of the NED frame relative to the planet, NED
    /// axes, rad/s, for a body at `p` moving at `v_ned_mps` relative to it. On a sphere both
    /// radii of curvature are R; on a plane it is zero.
    pub fn transport_rate_ned_rad_s(&self, p: &Geodetic, v_ned_mps: &Vector3) -> Vector3 {
        match *self {
            Self::Wgs84 => geodesy::transport_rate_ned_rad_s(p, v_ned_mps),
            Self::Sphere { radius_m } => {
                let r = radius_m + p.alt_m;
                Vector3::new(
                    v_ned_mps.y / r,
                    -v_ned_mps.x / r,
                    -v_ned_mps.y * p.lat_rad.tan() / r,
                )
            }
            Self::Flat { .. } => Vector3::zeros(),
        }
    }
}

impl std::fmt::Display for PlanetShape {
    /// One line for `lvs check`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Self::Wgs84 => f.write_str("WGS-84 ellipsoid"),
            Self::Sphere { radius_m } => write!(f, "sphere of radius {radius_m} m"),
            Self::Flat { reference_radius_m } => write!(
                f,
                "flat (latitude and longitude over a {reference_radius_m} m radius)"
            ),
        }
    }
}

/// A position's coordinates and its distances from the axis and from the centre, for the
/// sphere.
struct Spherical {
    x: f64,
    y: f64,
    z: f64,
    p: f64,
    r: f64,
}

impl Spherical {
    fn of(r_ecef: &Vector3) -> Self {
        let (x, y, z) = (r_ecef.x, r_ecef.y, r_ecef.z);
        let p = (x * x + y * y).sqrt();
        Self {
            x,
            y,
            z,
            p,
            r: (p * p + z * z).sqrt(),
        }
    }

    /// The NED frame along the radius; on the polar axis, longitude 0.
    fn dcm_ned_from_ecef(&self) -> Matrix3 {
        let (s_lat, c_lat) = (self.z / self.r, self.p / self.r);
        let (s_lon, c_lon) = if self.p > 0.0 {
            (self.y / self.p, self.x / self.p)
        } else {
            (0.0, 1.0)
        };
        geodesy::ned_from_sines(s_lat, c_lat, s_lon, c_lon)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SHAPES: [PlanetShape; 3] = [
        PlanetShape::Wgs84,
        PlanetShape::Sphere {
            radius_m: 6_371_000.0,
        },
        PlanetShape::Flat {
            reference_radius_m: 6_378_137.0,
        },
    ];

    #[test]
    fn the_surface_level_has_the_heights_sign_and_vanishes_on_the_surface() {
        for shape in SHAPES {
            for lat_deg in [-90.0, -61.0, -5.0, 0.0, 34.6, 89.0, 90.0] {
                for lon_deg in [-179.0, -120.6, 0.0, 143.5] {
                    let at = |alt_m: f64| {
                        let p = Geodetic::from_degrees(lat_deg, lon_deg, alt_m);
                        shape.surface_level(&shape.geodetic_to_ecef(&p))
                    };
                    assert!(
                        at(1e-3) > 0.0 && at(-1e-3) < 0.0,
                        "{shape:?} {lat_deg} {lon_deg}"
                    );
                    assert!(at(500e3) > 0.0 && at(-50e3) < 0.0);
                    // On the surface: zero to rounding (a metre of height is ~3e-7).
                    assert!(at(0.0).abs() < 1e-15, "{shape:?} {lat_deg}: {}", at(0.0));
                }
            }
        }
    }

    #[test]
    fn a_local_tangent_plane_offset_round_trips_and_is_north_east_down() {
        for shape in SHAPES {
            let origin = Geodetic::from_degrees(34.6, -120.6, 0.0);
            let north = Geodetic::from_degrees(34.7, -120.6, 0.0);
            let east = Geodetic::from_degrees(34.6, -120.5, 0.0);
            let n = shape.ned_offset_m(&origin, &north);
            let e = shape.ned_offset_m(&origin, &east);
            // 0.1 deg is about 11 km north and 9 km east at 34.6 deg (a plane: R · 0.1 deg);
            // the curved surface falls below the tangent plane (down ≥ 0; 0 on a plane).
            assert!(
                n.x > 10.0e3 && n.y.abs() < 1.0 && n.z >= 0.0,
                "{shape:?} {n}"
            );
            assert!(
                e.y > 9.0e3 && e.x.abs() < 5.0 && e.z >= 0.0,
                "{shape:?} {e}"
            );
            for p in [north, east, Geodetic::from_degrees(31.0, -126.0, 120.0)] {
                let back = shape.from_ned_offset(&origin, &shape.ned_offset_m(&origin, &p));
                assert!((back.lat_rad - p.lat_rad).abs() < 1e-12, "{shape:?}");
                assert!((back.lon_rad - p.lon_rad).abs() < 1e-12, "{shape:?}");
                assert!((back.alt_m - p.alt_m).abs() < 1e-6, "{shape:?}");
            }
        }
    }

    #[test]
    fn a_ground_point_has_the_north_and_east_offset_asked_for() {
        for shape in SHAPES {
            let origin = Geodetic::from_degrees(-3.0, -131.0, 0.0);
            for (n, e) in [(0.0, 0.0), (120e3, -3e3), (-800e3, 450e3)] {
                let p = shape.ground_point_at(&origin, n, e);
                assert_eq!(p.alt_m, 0.0);
                let got = shape.ned_offset_m(&origin, &p);
                assert!(
                    (got.x - n).abs() < 1e-6 && (got.y - e).abs() < 1e-6,
                    "{shape:?} {got}"
                );
            }
        }
    }

    #[test]
    fn every_shape_round_trips_and_its_altitude_and_frame_are_the_full_inversions() {
        for shape in SHAPES {
            for lat in (-85..=85).step_by(17) {
                for lon in (-180..180).step_by(40) {
                    for alt in [-400.0, 0.0, 11_800.0, 741.3e3] {
                        let p = Geodetic::from_degrees(f64::from(lat), f64::from(lon), alt);
                        let r = shape.geodetic_to_ecef(&p);
                        let (g, c) = shape.ecef_to_geodetic_and_ned(&r);
                        assert!((g.lat_rad - p.lat_rad).abs() < 1e-12, "{shape:?} {p:?}");
                        assert!((g.lon_rad - p.lon_rad).abs() < 1e-12, "{shape:?} {p:?}");
                        assert!((g.alt_m - alt).abs() < 1e-6, "{shape:?} {p:?}");
                        let (alt_m, c_alone) = shape.altitude_and_ned(&r);
                        assert_eq!(alt_m.to_bits(), g.alt_m.to_bits());
                        assert_eq!(shape.altitude_m(&r).to_bits(), g.alt_m.to_bits());
                        assert_eq!(c, c_alone);
                        let c_angles = shape.dcm_ned_from_ecef(g.lat_rad, g.lon_rad);
                        assert!((c - c_angles).norm() < 1e-12, "{shape:?} {p:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn the_flat_frame_is_wgs84_ecef_at_zero_zero() {
        let c = PlanetShape::Wgs84.dcm_ned_from_ecef(0.0, 0.0);
        assert!((c - FLAT_NED_FROM_ECEF).norm() < 1e-15);
    }
}
