//! The driver's steady-state decode path allocates nothing: framer + scan decoder on a block the
//! simulator wrote, and a device reading a stream over a pseudo-terminal from the simulator.
//! Allocations are counted on the test's own thread only (the simulator runs on its own).

mod common;

use common::{pty_sim, serial};
use hokuyo_sim::{SimConfig, SimSensor};
use scip::{Device, Framer, Model, Scan, ScanEncoding, StreamSpec};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::time::Duration;

struct Counting;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.with(|a| a.set(a.get() + 1));
        }
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.with(|a| a.set(a.get() + 1));
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made on this thread while `f` runs.
fn allocations(f: impl FnOnce()) -> u64 {
    ALLOCATIONS.with(|a| a.set(0));
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    ALLOCATIONS.with(Cell::get)
}

#[test]
fn framer_and_decoder_reuse_their_buffers() {
    let mut sensor = SimSensor::new(SimConfig::for_model(Model::Utm30lx)).unwrap();
    let mut bytes = Vec::new();
    sensor.receive(Duration::ZERO, b"ME0000108000000\n", &mut bytes);
    bytes.clear(); // the acknowledgement
    sensor.poll(Duration::from_millis(25), &mut bytes);
    let mut framer = Framer::default();
    let mut scan = Scan::new();
    let mut run = |times: usize| {
        for _ in 0..times {
            framer.feed(&bytes, |b| {
                scan.decode(&b.unwrap()).unwrap();
            });
        }
    };
    run(1);
    assert_eq!(allocations(|| run(50)), 0);
    assert_eq!((scan.ranges.len(), scan.intensities.len()), (1081, 1081));
}

#[test]
fn device_stream_reads_without_allocating() {
    let (_dir, link, _sim) = pty_sim(SimConfig::for_model(Model::Utm30lx));
    let mut dev = Device::connect(serial(&link).unwrap()).unwrap();
    let spec = StreamSpec::full(&dev.parameters().clone(), ScanEncoding::Range);
    dev.start_stream(spec).unwrap();
    let first = dev.next_scan().unwrap().timestamp;
    let mut last = 0;
    let n = allocations(|| {
        for _ in 0..20 {
            last = dev.next_scan().unwrap().timestamp;
        }
    });
    assert_eq!(n, 0);
    // Twenty scans later, 25 ms apart: none was lost or decoded twice.
    assert_eq!(last, first + 20 * 25);
}
