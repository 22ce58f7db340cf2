//! The fuzz targets of `fuzz/` run as an ordinary test:
//! a fixed-seed stream of pseudo-random inputs, plus mutations of valid
//! serialised states of every model, fed through the same target
//! functions the libFuzzer binaries call. No input may crash (panic,
//! fmi2Fatal, abort) or hang. `FUZZ_SMOKE_CASES` scales the count.

#[path = "../fuzz/src/lib.rs"]
mod targets;

use actuator_fmus::fmi2::FmuModel;
use actuator_fmus::models::{for_each_fmu, FmuVisitor};

/// xorshift64*: deterministic, no dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn bytes(&mut self, n: usize) -> Vec<u8> {
        (0..n).map(|_| self.next() as u8).collect()
    }
}

fn cases() -> usize {
    std::env::var("FUZZ_SMOKE_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(300)
}

fn mutate(rng: &mut Rng, mut v: Vec<u8>) -> Vec<u8> {
    for _ in 0..1 + rng.below(4) {
        match rng.below(5) {
            0 if !v.is_empty() => {
                let i = rng.below(v.len());
                v[i] ^= 1 << rng.below(8);
            }
            1 if !v.is_empty() => {
                let i = rng.below(v.len());
                v[i] = rng.next() as u8;
            }
            2 => v.truncate(rng.below(v.len() + 1)),
            3 => {
                let len = rng.below(16);
                let extra = rng.bytes(len);
                v.extend(extra);
            }
            _ if v.len() >= 8 => {
                // Overwrite a little-endian f64 (state values, times).
                let i = rng.below(v.len() - 7);
                let x = [f64::NAN, f64::INFINITY, -1e300, 0.0, 1e-300][rng.below(5)];
                v[i..i + 8].copy_from_slice(&x.to_le_bytes());
            }
            _ => {}
        }
    }
    v
}

#[test]
fn deserialize_state_target_survives_random_and_mutated_states() {
    // A valid serialised state of every registered model, in registry
    // order, so the first byte of a body picks the same model in the target.
    struct Seeds(Vec<Vec<u8>>);
    impl FmuVisitor for Seeds {
        fn visit<M: FmuModel>(&mut self) {
            self.0.push(targets::valid_state::<M>(10));
        }
    }
    let mut seeds = Seeds(Vec::new());
    for_each_fmu(&mut seeds);
    let seeds = seeds.0;
    let mut rng = Rng(0x5EED_0006);
    let n = cases();
    let start = std::time::Instant::now();
    for k in 0..n {
        let model = rng.below(seeds.len());
        let mode = rng.next() as u8;
        let body = match k % 3 {
            // Raw mutated serialised state (envelope checks).
            0 => mutate(&mut rng, seeds[model].clone()),
            // A mutated payload inside a valid envelope (model decoder).
            1 => mutate(&mut rng, targets::payload_of(&seeds[model])),
            _ => {
                let len = rng.below(300);
                rng.bytes(len)
            }
        };
        let mode = if k % 3 == 1 { mode | 1 } else { mode & !1 };
        let mut input = vec![model as u8, mode];
        input.extend(body);
        targets::deserialize_state(&input);
    }
    // The unmodified seeds decode, in both modes.
    for (m, s) in seeds.iter().enumerate() {
        let mut raw = vec![m as u8, 2];
        raw.extend(s);
        targets::deserialize_state(&raw);
        let mut wrapped = vec![m as u8, 3];
        wrapped.extend(targets::payload_of(s));
        targets::deserialize_state(&wrapped);
    }
    println!(
        "deserialize_state: {} inputs in {:.2} s",
        n + 14,
        start.elapsed().as_secs_f64()
    );
}

#[test]
fn call_sequence_target_survives_random_call_sequences() {
    let mut rng = Rng(0xCA11_0006);
    let n = cases();
    let start = std::time::Instant::now();
    for _ in 0..n {
        // Start most sequences with instantiate, enter and exit so they
        // reach the later states.
        let mut input = vec![rng.next() as u8];
        if rng.below(4) != 0 {
            input.extend([0, 0, 3, 4]);
        }
        let len = rng.below(400);
        input.extend(rng.bytes(len));
        targets::call_sequence(&input);
    }
    println!(
        "call_sequence: {n} inputs in {:.2} s",
        start.elapsed().as_secs_f64()
    );
}
