//! The steady-state decode path allocates nothing: framer + scan decoder, and a device reading a
//! stream over a pseudo-terminal. Allocations are counted on the test's own thread only.

mod common;

use common::{pty_sensor, Script};
use scip::{Command, Device, Framer, Request, Scan, ScanEncoding, ScanRange, StreamSpec};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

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
    let range = ScanRange {
        start: 0,
        end: 1080,
        cluster: 0,
    };
    let command = Command::Stream {
        encoding: ScanEncoding::RangeIntensity,
        range,
        skip: 0,
        count: 0,
    };
    let echo = Request::new(command).encode().unwrap();
    let bytes = common::scan_block(&echo[..echo.len() - 1], b"99", 7, 0, &command, b"\n");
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
    assert_eq!(scan.intensities.len(), 1081);
}

#[test]
fn device_stream_reads_without_allocating() {
    let (port, _log) = pty_sensor(Script::default());
    let mut dev = Device::connect(port).unwrap();
    let spec = StreamSpec::full(&dev.parameters().clone(), ScanEncoding::Range);
    dev.start_stream(spec).unwrap();
    dev.next_scan().unwrap();
    let mut last = 0;
    let n = allocations(|| {
        for _ in 0..20 {
            last = dev.next_scan().unwrap().timestamp;
        }
    });
    assert_eq!(n, 0);
    assert_eq!(last, 1000 + 20 * 28);
}
