//! Whole gait solves (footsteps → sampled pattern with diagnostics) per
//! generator, for 10 and 100 steps at dt = 5 ms on FORREST, without and
//! with joint trajectories by Newton CoM IK at every sample.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use gaitlab_core::api::Cancel;
use gaitlab_core::gait::extended_capture_point::EcpParams;
use gaitlab_core::gait::footsteps::WalkParameters;
use gaitlab_core::gait::joints::{ComIkSettings, joint_trajectory};
use gaitlab_core::gait::preview_control::PreviewParams;
use gaitlab_core::gait::solve::{GaitSettings, Generator, solve};
use gaitlab_core::gait::zmp_qp::ZmpQpParams;
use gaitlab_core::kinematics::com_ik::NewtonConfig;
use gaitlab_core::model::presets::preset;
use std::hint::black_box;

fn walk(steps: usize) -> WalkParameters {
    WalkParameters::straight(steps, 0.2, 0.24)
}

fn gait(c: &mut Criterion) {
    let model = preset("forrest").expect("preset");
    let generators = [
        Generator::Lipm,
        Generator::CapturePoint,
        Generator::ExtendedCapturePoint(EcpParams::default(), None),
        Generator::PreviewControl(PreviewParams::default()),
        Generator::ZmpQp(ZmpQpParams::default()),
    ];
    let mut group = c.benchmark_group("gait_plan");
    group.sample_size(20);
    for generator in generators {
        for steps in [10, 100] {
            let plan = walk(steps).plan();
            let settings = GaitSettings {
                dt: 0.005,
                com_height: 0.7,
                step_height: 0.05,
                gravity: gaitlab_core::STANDARD_GRAVITY,
                generator: generator.clone(),
            };
            group.bench_with_input(BenchmarkId::new(generator.name(), steps), &plan, |b, plan| {
                b.iter(|| black_box(solve(model, plan, &settings, Cancel::never()).expect("solves")))
            });
            let newton = ComIkSettings::Newton(NewtonConfig::default());
            group.bench_with_input(
                BenchmarkId::new(format!("{}+newton_ik", generator.name()), steps),
                &plan,
                |b, plan| {
                    b.iter(|| {
                        let solved = solve(model, plan, &settings, Cancel::never()).expect("solves");
                        black_box(
                            joint_trajectory(model, &solved.pattern, &newton, Cancel::never()).expect("reachable"),
                        )
                    })
                },
            );
        }
    }
    group.finish();
}

criterion_group!(benches, gait);
criterion_main!(benches);
