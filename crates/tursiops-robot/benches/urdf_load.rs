//! Loading a robot from its URDF and hydro texts as the URDF grows: the dolphin with N
//! extra fixed links hung on its body (1k, 10k, 100k), so that the cost per link of the
//! reader, the tree and the validation is visible.

use std::hint::black_box;
use std::path::Path;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use tursiops_robot::Robot;

const DOLPHIN_URDF: &str = include_str!("../../../robots/dolphin.urdf");
const DOLPHIN_HYDRO: &str = include_str!("../../../robots/dolphin.hydro.toml");

/// The dolphin's URDF with `n` massless-in-effect fixed links hung on the body at its origin
/// (they leave the centre of mass where it is).
fn big_urdf(n: usize) -> String {
    let (head, _) = DOLPHIN_URDF
        .rsplit_once("</robot>")
        .expect("the dolphin's URDF ends its robot element");
    let mut s = String::with_capacity(head.len() + n * 300);
    s.push_str(head);
    for i in 0..n {
        s.push_str(&format!(
            "  <link name=\"x{i}\"><inertial><origin xyz=\"0 0 0\"/><mass value=\"0.0001\"/>\
             <inertia ixx=\"1e-9\" ixy=\"0\" ixz=\"0\" iyy=\"1e-9\" iyz=\"0\" izz=\"1e-9\"/>\
             </inertial></link>\n  <joint name=\"j{i}\" type=\"fixed\"><parent link=\"body\"/>\
             <child link=\"x{i}\"/><origin xyz=\"0 0 0\" rpy=\"0 0 0\"/></joint>\n"
        ));
    }
    s.push_str("</robot>\n");
    s
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("urdf_load");
    group.sample_size(10);
    for n in [1_000usize, 10_000, 100_000] {
        let urdf = big_urdf(n);
        group.bench_with_input(BenchmarkId::from_parameter(n), &urdf, |b, urdf| {
            b.iter(|| {
                black_box(
                    Robot::from_strs(
                        urdf,
                        Path::new("big.urdf"),
                        DOLPHIN_HYDRO,
                        Path::new("big.hydro.toml"),
                        "bench",
                    )
                    .expect("the big dolphin loads"),
                )
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
