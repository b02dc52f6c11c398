//! The committed C header is what cbindgen generates from this crate now, with the laws'
//! parameter list (from their descriptions) at its end.
//! `IMPEDANCE_BLESS=1 cargo test -p impedance-ffi --test suite header` rewrites it.

use std::path::Path;

#[test]
fn the_committed_header_is_generated_from_the_crate() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut config = cbindgen::Config::from_file(crate_dir.join("cbindgen.toml")).expect("config");
    // The functions every law has (made by one macro, which cbindgen does not expand) and the
    // laws' parameters, from their descriptions: a new parameter shows here.
    config.trailer = Some(format!(
        "{}\n{}",
        impedance_ffi::c_prototypes(),
        impedance_sim::law_params::c_parameter_list()
    ));
    let bindings = cbindgen::Builder::new()
        .with_crate(crate_dir)
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header");
    let mut fresh = Vec::new();
    bindings.write(&mut fresh);
    let fresh = String::from_utf8(fresh).expect("UTF-8 header");
    let path = crate_dir.join("../../include/impedance.h");
    if std::env::var_os("IMPEDANCE_BLESS").is_some() {
        std::fs::write(&path, &fresh).expect("write the header");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    if committed != fresh {
        let line = committed
            .lines()
            .zip(fresh.lines())
            .position(|(a, b)| a != b)
            .unwrap_or_else(|| committed.lines().count().min(fresh.lines().count()));
        panic!(
            "include/impedance.h is out of date (first difference at line {}); regenerate it with \
             IMPEDANCE_BLESS=1 cargo test -p impedance-ffi --test suite header",
            line + 1
        );
    }
}
