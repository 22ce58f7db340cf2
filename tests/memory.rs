//! 10,000 live instances of each FMU in one process, each stepped 10 times, and
//! the memory they take: size_of::<Instance<M>>() and the live heap bytes per
//! instance (counted by a global allocator: the boxed instance and everything
//! it owns, its name included), printed for docs/performance.md
//! (`cargo test --release --test memory -- --nocapture`). Asserted: an
//! instance's heap stays under `HEAP_LIMIT`, and stepping allocates nothing
//! that stays: 100 more steps of every instance leave the live heap as it was
//! after the first 10 (a per-step leak of one byte would show as 1e6 bytes;
//! the first steps fill the controllers' delay lines, whose length the
//! delays bound).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicIsize, Ordering};

use actuator_fmus::each_fmu;
use actuator_fmus::fmi2::instance::Value;
use actuator_fmus::fmi2::{BaseType, FmuModel, Instance};

const N: usize = 10_000;
/// Live heap per instance, at most (the largest, HydraulicForceController,
/// takes under 3 KB: docs/performance.md section 5).
const HEAP_LIMIT: f64 = 4096.0;

struct Counting;
static LIVE: AtomicIsize = AtomicIsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        LIVE.fetch_add(l.size() as isize, Ordering::Relaxed);
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        LIVE.fetch_sub(l.size() as isize, Ordering::Relaxed);
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, new: usize) -> *mut u8 {
        LIVE.fetch_add(new as isize - l.size() as isize, Ordering::Relaxed);
        unsafe { System.realloc(p, l, new) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn many<M: FmuModel>() {
    // Warm the lazily built variable tables before measuring.
    drop(Instance::<M>::in_process("warm"));
    let mut all: Vec<Box<Instance<M>>> = Vec::with_capacity(N);
    let heap_before = LIVE.load(Ordering::Relaxed);
    all.extend((0..N).map(|i| {
        let mut inst = Instance::<M>::in_process(&format!("i{i}"));
        inst.enter_initialization_mode().unwrap();
        // The controllers' auto-tuning (tens of ms each) is not what is
        // measured here: they run with their manual gains.
        if let Some(v) = M::variables().iter().find(|v| v.name == "auto_tune") {
            inst.set(BaseType::Boolean, &[v.value_reference], |_| {
                Value::Boolean(false)
            })
            .unwrap();
        }
        inst.exit_initialization_mode().unwrap();
        inst
    }));
    let mut steps = |from: usize, to: usize| {
        for k in from..to {
            for inst in &mut all {
                inst.do_step(k as f64 * 1e-4, 1e-4).unwrap();
            }
        }
    };
    steps(0, 10);
    let after_ten = LIVE.load(Ordering::Relaxed);
    let heap = (after_ten - heap_before) as f64 / N as f64;
    steps(10, 110);
    let growth = LIVE.load(Ordering::Relaxed) - after_ten;
    assert_eq!(
        growth,
        0,
        "{}: 100 steps of {N} instances kept {growth} B more heap",
        M::NAME
    );
    assert!(
        heap < HEAP_LIMIT,
        "{}: {heap:.0} B of heap per instance",
        M::NAME
    );
    println!(
        "{:<26} size_of::<Instance>() = {:>5} B, live heap per instance = {:>6.0} B",
        M::NAME,
        std::mem::size_of::<Instance<M>>(),
        heap
    );
    drop(all);
}

#[test]
fn ten_thousand_live_instances_of_each_fmu() {
    each_fmu!(many);
}
