//! In steady state the per-scan path allocates nothing on the Rust side: a counting global
//! allocator sees no allocation while scans run through the pipeline. (ONNX Runtime's own C++
//! allocations do not go through Rust's allocator and are not counted.)

mod common;

use infer::{Pipeline, PipelineConfig, ScanInput};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};
use walker::{Options, Walk};

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

// SAFETY: forwards to the system allocator, only counting.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn steady_state_scans_allocate_nothing() {
    let mut walk = Walk::new(&Options {
        seed: 11,
        crop_to_box: false,
        ..Options::default()
    })
    .unwrap();
    let geometry = *walk.geometry();
    let first = walk.first_step();
    let scans: Vec<(Vec<u32>, u64)> = (0..300)
        .map(|_| {
            let mut r = vec![0u32; walk.beam_count()];
            let t = walk.next_scan(&mut r).unwrap();
            (r, t.time_ms as u64)
        })
        .collect();
    let mut p = Pipeline::new(common::models(), PipelineConfig::default()).unwrap();
    let run = |p: &mut Pipeline, s: &(Vec<u32>, u64)| {
        let input = ScanInput {
            ranges_mm: &s.0,
            first_step: first,
            last_step: first + s.0.len() as u32 - 1,
            cluster: 1,
            sensor_time_ms: s.1,
            host_time_ns: 0,
        };
        p.push_scan(&geometry, &input)
            .unwrap()
            .iter()
            .map(|f| f.prediction.legs.right.x)
            .sum::<f64>()
    };
    for s in &scans[..50] {
        run(&mut p, s);
    }
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let mut sum = 0.0;
    for s in &scans[50..] {
        sum += run(&mut p, s);
    }
    let tail = p.reset().unwrap();
    assert_eq!(tail.len(), 4, "the smoothing window's last frames");
    sum += tail.iter().map(|f| f.prediction.legs.right.x).sum::<f64>();
    for s in &scans[..50] {
        sum += run(&mut p, s);
    }
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert!(sum.is_finite());
    assert_eq!(
        after - before,
        0,
        "allocations in 300 steady-state scans and a reset"
    );
}
