//! doStep cost of every FMU at 0.1 ms and 1 ms communication steps, from a
//! native caller through the runtime (inputs varying every step).

use actuator_fmus::fmi2::instance::Value;
use actuator_fmus::fmi2::{BaseType, Causality, FmuModel, Instance, Kind};
use actuator_fmus::models::{
    ElectricActuator, HydraulicActuator, SeaImpedanceController, SeaPlant,
};
use criterion::{criterion_group, criterion_main, Criterion};

fn real_inputs<M: FmuModel>() -> Vec<u32> {
    M::variables()
        .iter()
        .filter(|v| v.causality == Causality::Input && matches!(v.kind, Kind::Real { .. }))
        .map(|v| v.value_reference)
        .collect()
}

fn bench_model<M: FmuModel>(c: &mut Criterion, amplitude: f64) {
    let inputs = real_inputs::<M>();
    for h in [1e-4, 1e-3] {
        c.bench_function(&format!("{} doStep {} ms", M::NAME, h * 1e3), |b| {
            let mut inst = Instance::<M>::in_process("bench");
            inst.enter_initialization_mode().unwrap();
            inst.exit_initialization_mode().unwrap();
            let mut t = 0.0;
            b.iter(|| {
                // A slow square wave on the first input keeps the model moving but bounded.
                let u = if (t * 5.0) as i64 % 2 == 0 {
                    amplitude
                } else {
                    -amplitude
                };
                inst.set(BaseType::Real, &inputs[..1], |_| Value::Real(u))
                    .unwrap();
                inst.do_step(t, h).unwrap();
                t += h;
            });
        });
    }
}

fn all(c: &mut Criterion) {
    bench_model::<HydraulicActuator>(c, 0.1);
    bench_model::<ElectricActuator>(c, 5.0);
    bench_model::<SeaPlant>(c, 0.5);
    bench_model::<SeaImpedanceController>(c, 0.1);
}

criterion_group!(benches, all);
criterion_main!(benches);
