//! How the `lvs` binary is linked on Linux, for a faster start (a short run takes a few
//! milliseconds, so its start-up is a large part of it):
//!
//! - as a fixed-address executable (`-no-pie`): the dynamic loader then has no relocations
//!   of its own to apply at every start (5,700 of them, 27 of its page faults), 0.1-0.3 ms.
//!   The cost is that the binary's own code is not placed at a random address (the
//!   libraries it loads still are).
//! - with the GNU unwinder linked in (`libgcc_eh.a`, as gcc's `-static-libgcc`) rather than
//!   loaded (`libgcc_s.so`, which Rust's standard library asks for): one library fewer to
//!   map at every start, and no run of its constructor, which queries the processor with a
//!   dozen `cpuid` instructions (10-13 µs each on this project's virtual machines: a
//!   `cpuid` traps to the hypervisor). Linked first, the archive resolves the unwinder's
//!   symbols, and the linker's `--as-needed` (rustc's default) then leaves `libgcc_s.so`
//!   out. Panics unwind as before (`tests/link.rs`). 9 % of the bench mission's whole
//!   `lvs run --dof 3` on such a machine.
//!
//! Other platforms link as their default.

fn main() {
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    let env = std::env::var("CARGO_CFG_TARGET_ENV").unwrap_or_default();
    if os == "linux" {
        println!("cargo:rustc-link-arg-bins=-no-pie");
    }
    if os == "linux" && env == "gnu" {
        println!("cargo:rustc-link-lib=static=gcc_eh");
    }
}
