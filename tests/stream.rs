//! Curve files are read line by line: with `stride`, the memory a read takes does not grow
//! with the file (a peak-tracking global allocator, one test binary).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::io::Write;

use adhfit::io::{read_curve_with, ReadOptions};

struct Peak;

thread_local! {
    // Per thread: the test harness allocates on its own threads while a test runs.
    static LIVE: Cell<usize> = const { Cell::new(0) };
    static PEAK: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Peak {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = LIVE.try_with(|l| {
            l.set(l.get() + layout.size());
            let _ = PEAK.try_with(|p| p.set(p.get().max(l.get())));
        });
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        let _ = LIVE.try_with(|l| l.set(l.get().saturating_sub(layout.size())));
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Peak = Peak;

/// Peak bytes allocated on this thread above the level at the call, while `f` runs.
fn peak_during<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let base = LIVE.with(Cell::get);
    PEAK.with(|p| p.set(base));
    let out = f();
    (out, PEAK.with(Cell::get) - base)
}

#[test]
fn a_decimated_read_of_a_large_file_takes_memory_for_the_kept_rows_only() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("long.csv");
    let n = 600_000; // per segment: 1.2 M rows, 32 MB of text
    {
        let mut w = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
        writeln!(w, "# a long synthetic curve\nh_nm,force_nN,segment").unwrap();
        for i in 0..2 * n {
            let h = if i < n { i } else { 2 * n - 1 - i } as f64 * 1e-5;
            let seg = if i < n { "approach" } else { "retract" };
            writeln!(w, "{h:.6},{:.6},{seg}", 3.0 * h).unwrap();
        }
    }
    let size = std::fs::metadata(&path).unwrap().len() as usize;
    assert!(size > 25_000_000, "{size} bytes");
    let opts = ReadOptions {
        stride: 1000,
        ..ReadOptions::default()
    };
    let (curve, peak) = peak_during(|| read_curve_with(&path, &opts).unwrap());
    // Every 1000th row: 1200 points, the retract starting at the first kept retract row.
    assert_eq!(curve.h.len(), 1200);
    assert_eq!(curve.retract_start, 600);
    assert_eq!(curve.lines[1], 3 + 1000);
    assert!((curve.force[1] - 3.0 * curve.h[1]).abs() < 1e-15);
    // Far below the file: a whole-file read would hold at least its 32 MB.
    assert!(peak < 1_000_000, "peak {peak} bytes for a {size}-byte file");
}

#[test]
fn every_row_is_checked_even_when_not_kept() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.csv");
    let mut text = String::from("h_nm,force_nN\n");
    for i in 0..40 {
        let h = if i < 20 { i } else { 39 - i };
        text += &format!(
            "{h},{}\n",
            if i == 7 {
                "x".to_string()
            } else {
                h.to_string()
            }
        );
    }
    std::fs::write(&path, text).unwrap();
    let opts = ReadOptions {
        stride: 4,
        ..ReadOptions::default()
    };
    let e = read_curve_with(&path, &opts).unwrap_err().to_string();
    assert!(e.contains("line 9") && e.contains("force_nN"), "{e}");
}
