//! 10,000 live instances of each FMU in one process, each stepped once, and
//! the memory they take: size_of::<Instance<M>>() and the live heap bytes per
//! instance (counted by a global allocator: the boxed instance and everything
//! it owns, its name included). The figures are
//! printed, not asserted (`cargo test --release --test memory -- --nocapture`;
//! docs/performance.md).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicIsize, Ordering};

use actuator_fmus::each_fmu;
use actuator_fmus::fmi2::instance::Value;
use actuator_fmus::fmi2::{BaseType, FmuModel, Instance};

const N: usize = 10_000;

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
    for inst in &mut all {
        inst.do_step(0.0, 1e-4).unwrap();
    }
    let heap = (LIVE.load(Ordering::Relaxed) - heap_before) as f64 / N as f64;
    assert_eq!(all.len(), N);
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
