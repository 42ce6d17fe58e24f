//! The `lvs` binary is linked as a fixed-address executable on Linux (`-no-pie`): the
//! dynamic loader then has no relocations of its own to apply at every start (5,700 of
//! them, 27 of its page faults), 0.1-0.3 ms of a run that takes a few. The cost is that
//! the binary's own code is not placed at a random address (the libraries it loads still
//! are). Other platforms link as their default.

fn main() {
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-link-arg-bins=-no-pie");
    }
}
