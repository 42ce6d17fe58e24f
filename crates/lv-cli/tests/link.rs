//! How the `lvs` binary is linked on Linux with glibc (see `build.rs`): the GNU unwinder
//! linked in, `libgcc_s.so` not loaded, and panics still unwinding. This test binary is
//! linked as `lvs` is (the build script's libraries are the package's).

#![cfg(all(target_os = "linux", target_env = "gnu"))]

/// The shared libraries `lvs` loads, as its dynamic loader lists them without running it.
fn libraries_of_lvs() -> String {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_lvs"))
        .env("LD_TRACE_LOADED_OBJECTS", "1")
        .output()
        .unwrap();
    assert!(out.status.success());
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn lvs_loads_libc_but_not_libgcc_s() {
    let libraries = libraries_of_lvs();
    assert!(libraries.contains("libc.so"), "{libraries}");
    assert!(!libraries.contains("libgcc_s"), "{libraries}");
}

#[test]
fn a_panic_unwinds_with_the_linked_in_unwinder() {
    let maps = std::fs::read_to_string("/proc/self/maps").unwrap();
    assert!(!maps.contains("libgcc_s"), "{maps}");
    // Caught where it is raised, and passed from a thread to the one that joins it, with
    // what is on the unwound stack dropped on the way.
    let dropped = std::sync::atomic::AtomicBool::new(false);
    struct Flag<'a>(&'a std::sync::atomic::AtomicBool);
    impl Drop for Flag<'_> {
        fn drop(&mut self) {
            self.0.store(true, std::sync::atomic::Ordering::SeqCst);
        }
    }
    let caught = std::panic::catch_unwind(|| {
        let _flag = Flag(&dropped);
        panic!("raised on purpose");
    });
    assert!(caught.is_err());
    assert!(dropped.load(std::sync::atomic::Ordering::SeqCst));
    let joined = std::thread::spawn(|| panic!("raised on purpose in a thread")).join();
    let message = joined.unwrap_err();
    assert_eq!(
        message.downcast_ref::<&str>(),
        Some(&"raised on purpose in a thread")
    );
}
