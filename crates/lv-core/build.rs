//! Integrates the US Standard Atmosphere 1976 above 86 km (its diffusion equations) once,
//! when lvs is compiled, into `$OUT_DIR/us1976_upper_table.rs`, so that no process spends
//! its start on it. The integration is the library's own module, compiled here too; a test
//! of the library runs it again and compares every value bit for bit.

use std::fmt::Write as _;

#[path = "src/environment/atmosphere/us1976_constants.rs"]
#[allow(dead_code)]
mod us1976_constants;
#[path = "src/environment/atmosphere/us1976_diffusion.rs"]
#[allow(dead_code)]
mod us1976_diffusion;

fn main() {
    for file in [
        "build.rs",
        "src/environment/atmosphere/us1976_constants.rs",
        "src/environment/atmosphere/us1976_diffusion.rs",
    ] {
        println!("cargo:rerun-if-changed={file}");
    }
    let table = us1976_diffusion::build_table();
    let mut text = String::from(
        "// Written by lv-core's build.rs from us1976_diffusion::build_table(); do not edit.\n",
    );
    writeln!(
        text,
        "/// Table nodes, every 100 m from 86 km to 1000 km.\nconst NODES: usize = {};",
        table.ln_n.len()
    )
    .unwrap();
    for (name, what, values) in [
        ("LN_N", "ln N (N: total number density, 1/m³)", &table.ln_n),
        ("D_LN_N", "d(ln N)/dZ, 1/m", &table.d_ln_n),
        ("LN_RHO", "ln ρ (ρ: kg/m³)", &table.ln_rho),
        ("D_LN_RHO", "d(ln ρ)/dZ, 1/m", &table.d_ln_rho),
    ] {
        assert!(values.iter().all(|v| v.is_finite()), "{name} not finite");
        writeln!(
            text,
            "/// {what} at the nodes.\nstatic {name}: [f64; NODES] = ["
        )
        .unwrap();
        for v in values {
            // `{:?}` is the shortest form that reads back as the same f64.
            writeln!(text, "    {v:?},").unwrap();
        }
        text.push_str("];\n");
    }
    let out =
        std::path::Path::new(&std::env::var("OUT_DIR").unwrap()).join("us1976_upper_table.rs");
    std::fs::write(&out, text).unwrap();
}
