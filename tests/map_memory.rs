//! A map batch streams: fitting a synthetic 64 × 64 JPK force map (written by `adhfit synth
//! --map`) on 2 threads takes the memory of the archive's directory, a small row per curve and
//! a few curves per thread, not the map's curves (a peak-tracking global allocator over all
//! threads, one test binary). The progress bar is drawn by the command line (on a terminal).

use std::alloc::{GlobalAlloc, Layout, System};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use adhfit::fit::{fit_batch, FitPlan, Quantity, Status};

struct Peak;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Peak {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let now = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
        PEAK.fetch_max(now, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Peak = Peak;

const SCENARIO: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/data/scenarios/paper_silica.toml"
);

/// A synthetic n × n map of 2 × `points`-point curves, E* varying over a disc.
fn synth_map(dir: &Path, n: usize, points: usize) -> PathBuf {
    let path = dir.join(format!("map{n}.jpk-force-map"));
    assert_cmd::Command::cargo_bin("adhfit")
        .unwrap()
        .args(["synth", "--scenario", SCENARIO, "--max-load", "1e-6"])
        .args(["--noise", "2e-9", "--points", &points.to_string()])
        .args(["--map", &format!("{n}x{n}"), "--vary", "E_star=2e10..6e10"])
        .arg("-o")
        .arg(&path)
        .assert()
        .success();
    path
}

/// Fits every curve of `map` on 2 threads; returns the statuses, the peak bytes allocated
/// above the level at the start, and the bytes still held by the rows at the end.
fn batch(map: &Path) -> (Vec<Status>, usize, usize) {
    let plan = FitPlan {
        scenario: Some(SCENARIO.into()),
        free: vec![Quantity::EStar],
        ..FitPlan::default()
    };
    let prepared = plan.prepare().unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let files = vec![map.to_path_buf()];
    let base = LIVE.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    let rows = pool.install(|| fit_batch(&prepared, &files, &()));
    let peak = PEAK.load(Ordering::Relaxed) - base;
    let after = LIVE.load(Ordering::Relaxed).saturating_sub(base);
    (rows.iter().map(|r| r.status).collect(), peak, after)
}

/// The bytes an open map holds (its archive's directory and entry names).
fn directory(map: &Path) -> usize {
    let base = LIVE.load(Ordering::Relaxed);
    let f = adhfit::io::CurveFile::open(map, &Default::default()).unwrap();
    let held = LIVE.load(Ordering::Relaxed).saturating_sub(base);
    drop(f);
    held
}

#[test]
fn a_64_by_64_map_is_fitted_in_bounded_memory() {
    let dir = tempfile::tempdir().unwrap();
    let points = 100;
    let small = synth_map(dir.path(), 16, points);
    let large = synth_map(dir.path(), 64, points);
    let (s16, peak16, rows16) = batch(&small);
    let (s64, peak64, rows64) = batch(&large);
    let (d16, d64) = (directory(&small), directory(&large));
    assert_eq!(s16.len(), 256);
    assert_eq!(s64.len(), 4096);
    assert!(s64.iter().all(|s| *s == Status::Converged));
    // Read whole, the 64 × 64 map's curves alone would take 4096 × 200 points × 6 columns
    // (force, three heights, time, overlap) × 8 bytes = 39 MB. What the batch holds beyond
    // the archive's directory and the rows it returns is a few curves per thread and the
    // rows in flight (the per-file rows are moved into one list at the end): measured 0.3 MB
    // at 16 × 16 and 2.3 MB at 64 × 64, so 8 MB bounds it at both sizes, a fifth of the
    // curves read whole.
    let curves_whole = 4096 * 2 * points * 6 * 8;
    for (n, peak, dir, rows) in [(16, peak16, d16, rows16), (64, peak64, d64, rows64)] {
        let working = peak.saturating_sub(dir + rows);
        assert!(
            working < 8 << 20,
            "{n}×{n}: peak {peak} B = directory {dir} + rows {rows} + {working}"
        );
        // The directory is the zip index and the entry names (measured 7 kB per curve: 13
        // entries each), not curve data.
        assert!(dir < (n * n * 16) << 10, "{n}×{n}: directory {dir} B");
        // Rows are small: the report of a 1-parameter fit (measured 1.5 kB).
        assert!(rows < (n * n * 4) << 10, "{n}×{n}: rows {rows} B");
    }
    let working64 = peak64.saturating_sub(d64 + rows64);
    assert!(
        4 * working64 < curves_whole,
        "64×64: {working64} B held, {curves_whole} B for the curves read whole"
    );
}
