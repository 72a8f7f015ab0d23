//! `include/contour.h` is what cbindgen generates from `contour-ffi` now: a change to the ABI
//! without regenerating the header fails here. `CONTOUR_BLESS=1` rewrites the header.

use std::path::Path;

#[test]
fn the_checked_in_header_is_up_to_date() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).unwrap();
    let mut generated = Vec::new();
    cbindgen::Builder::new()
        .with_crate(dir.join("../ffi"))
        .with_config(config)
        .generate()
        .expect("cbindgen parses the crate")
        .write(&mut generated);
    let generated = String::from_utf8(generated).unwrap();
    let path = dir.join("include/contour.h");
    if std::env::var_os("CONTOUR_BLESS").is_some() {
        std::fs::write(&path, &generated).unwrap();
    }
    let checked_in = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        generated == checked_in,
        "include/contour.h is stale: run `CONTOUR_BLESS=1 cargo test -p contour-capi --test header`"
    );
    for f in [
        "contour_new_from_toml",
        "contour_cycle",
        "contour_plan_ahead",
        "contour_add_nurbs",
    ] {
        assert!(generated.contains(f), "{f} is in the header");
    }
}
