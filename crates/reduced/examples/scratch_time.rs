use rmct_core::{Design, Scenario};
use rmct_reduced::{Integrator, ReducedModel, ReducedOptions};
use std::time::Instant;
fn main() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../geometry/chocron2014.toml"
    ))
    .unwrap();
    let design = Design::from_toml_str(&text).unwrap();
    let law = design.fem_fit_law();
    let sc = Scenario::step(6.44, 30f64.to_radians(), 20.0);
    let m = ReducedModel::new(
        &design,
        ReducedOptions::default().with_integrator(Integrator::DOP853_SIMULATE),
    )
    .unwrap();
    let mut v = vec![];
    for _ in 0..15 {
        let t = Instant::now();
        let r = m.run(&law, &sc).unwrap();
        v.push(t.elapsed().as_secs_f64() * 1e3);
        std::hint::black_box(r);
    }
    v.sort_by(f64::total_cmp);
    println!("run ms: min {:.2} median {:.2}", v[0], v[7]);
}
