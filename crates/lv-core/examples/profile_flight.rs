//! Flies the nominal mission N times (for profilers): `profile_flight [3|6] [N]`.
use lv_core::dynamics::Dof;
use lv_core::flight::{fly, FlightOptions};
use lv_core::mission::Mission;
fn main() {
    let mut args = std::env::args().skip(1);
    let dof = if args.next().as_deref() == Some("3") {
        Dof::Three
    } else {
        Dof::Six
    };
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(10);
    let m = Mission::default_mission().unwrap();
    let mut alt = 0.0;
    for _ in 0..n {
        alt += fly(&m, FlightOptions { dof })
            .insertion
            .map_or(0.0, |i| i.alt_geodetic_m);
    }
    println!("{}", alt / n as f64);
}
