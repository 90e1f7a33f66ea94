//! The committed header `include/adhfit.h` is what cbindgen generates from `src/lib.rs` now:
//! this test fails when they differ (run with `ADHFIT_BLESS=1` to rewrite it).

use std::path::PathBuf;

#[test]
fn the_committed_header_is_current() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml");
    let mut generated = Vec::new();
    cbindgen::Builder::new()
        .with_crate(&dir)
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header")
        .write(&mut generated);
    let path = dir.join("include/adhfit.h");
    if std::env::var_os("ADHFIT_BLESS").is_some() {
        std::fs::write(&path, &generated).unwrap();
    }
    let committed = std::fs::read(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "{} is not the header cbindgen generates from src/lib.rs; regenerate it with \
         ADHFIT_BLESS=1 cargo test -p adhfit-capi --test header",
        path.display()
    );
}
