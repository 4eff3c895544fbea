//! Reading a large recording needs about the memory of its data, not of its text or its padding.
//!
//! A counting global allocator (this file's own test binary) records the peak of live heap bytes
//! while a 30,000-frame, 700-beam recording is read. A `realloc` is counted as if the old and the
//! new block were both alive until it returns (an upper bound: glibc may grow in place).

use dataset::{read_recording, write_recording, Recording, Segment};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn note_peak(candidate: usize) {
    PEAK.fetch_max(candidate, Relaxed);
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note_peak(LIVE.fetch_add(layout.size(), Relaxed) + layout.size());
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size(), Relaxed);
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note_peak(LIVE.load(Relaxed) + new_size);
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            LIVE.fetch_add(new_size, Relaxed);
            LIVE.fetch_sub(layout.size(), Relaxed);
        }
        p
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

const FRAMES: usize = 30_000;
const BEAMS: usize = 700;

/// Frames with 100-299 real points out of 700 beams (the rest is zero padding in the file).
fn large_recording() -> Recording {
    let mut rec = Recording::new("large");
    for i in 0..FRAMES {
        let n = 100 + (i * 37) % 200;
        let points = (0..n).map(|k| {
            let angle = (k as f32 + 0.5) / BEAMS as f32 * std::f32::consts::PI;
            let range = 0.3 + 0.001 * ((i + k) % 500) as f32;
            [-range * angle.cos(), range * angle.sin()]
        });
        rec.push_frame(points, [-0.1, 0.5, 0.1, 0.5]).unwrap();
    }
    let all = vec![Segment {
        start: 0,
        end: FRAMES - 1,
    }];
    rec.set_gait((0..FRAMES).map(|i| (i % 5) as u8).collect(), all.clone())
        .unwrap();
    rec.set_segments(all).unwrap();
    rec
}

#[test]
fn reading_needs_about_the_size_of_the_data() {
    let dir = tempfile::tempdir().unwrap();
    let written = large_recording();
    // The file has all 700 beams per row, padded with 0,0 like recordings from a simulated laser.
    write_recording(dir.path(), &written).unwrap();
    let max_points = written.max_points();
    drop(written);

    let file_bytes = std::fs::metadata(dir.path().join("laserpoints.csv"))
        .unwrap()
        .len() as usize;
    let before = LIVE.load(Relaxed);
    PEAK.store(before, Relaxed);
    let rec = read_recording(dir.path()).unwrap();
    let peak_growth = PEAK.load(Relaxed) - before;
    let retained = LIVE.load(Relaxed) - before;

    assert_eq!(rec.frames(), FRAMES);
    assert_eq!(rec.max_points(), max_points);
    let data =
        rec.points().len() * 8 + rec.frame_starts().len() * 8 + rec.centers().len() * 16 + FRAMES;
    let padded = FRAMES * BEAMS * 8;
    eprintln!(
        "{FRAMES} frames, {} points, laserpoints.csv {file_bytes} bytes ({} per frame); data {} bytes per \
         frame; reading: peak growth {} bytes per frame ({:.3}x the data), retained {} per frame ({:.3}x); \
         a padded f32 array would take {} per frame",
        rec.points().len(),
        file_bytes / FRAMES,
        data / FRAMES,
        peak_growth / FRAMES,
        peak_growth as f64 / data as f64,
        retained / FRAMES,
        retained as f64 / data as f64,
        padded / FRAMES,
    );
    assert!(
        retained as f64 <= 1.07 * data as f64,
        "retained {retained} bytes for {data} bytes of data"
    );
    assert!(
        peak_growth as f64 <= 1.25 * data as f64,
        "peak {peak_growth} bytes for {data} bytes of data"
    );
    drop(rec);

    // The real recordings start with hundreds of empty frames, which defeats the density estimate
    // for a while: capacity then grows by at least an eighth at a time, so the bound is looser.
    let Some(root) = dataset::testdata::real_data_dir(env!("CARGO_MANIFEST_DIR")) else {
        return;
    };
    let real = root.join("p11_2.a");
    let before = LIVE.load(Relaxed);
    PEAK.store(before, Relaxed);
    let rec = read_recording(&real).unwrap();
    let peak_growth = PEAK.load(Relaxed) - before;
    let retained = LIVE.load(Relaxed) - before;
    let frames = rec.frames();
    let data =
        rec.points().len() * 8 + rec.frame_starts().len() * 8 + rec.centers().len() * 16 + frames;
    eprintln!(
        "p11_2.a: {frames} frames, data {} bytes per frame; peak growth {} ({:.3}x), retained {} ({:.3}x)",
        data / frames,
        peak_growth / frames,
        peak_growth as f64 / data as f64,
        retained / frames,
        retained as f64 / data as f64
    );
    assert!(
        retained as f64 <= 1.07 * data as f64,
        "retained {retained} bytes for {data} bytes of data"
    );
    assert!(
        peak_growth as f64 <= 2.3 * data as f64,
        "peak {peak_growth} bytes for {data} bytes of data"
    );
}
