//! Generates N directions and prints their uniformity figures and timing.
//!
//! `cargo run --release -p viscut-core --example directions -- 15 [iterations]`
use std::time::Instant;
use viscut_core::sphere::{RepulsionParams, generate_directions, uniformity};

fn main() {
    let mut args = std::env::args().skip(1);
    let k: u32 = args.next().and_then(|a| a.parse().ok()).unwrap_or(15);
    let mut p = RepulsionParams::with_log2_n(k);
    if let Some(it) = args.next().and_then(|a| a.parse().ok()) {
        p.iterations = it;
    }
    if let Some(c) = args.next().and_then(|a| a.parse().ok()) {
        p.cutoff = c;
    }
    if let Some(c) = args.next().and_then(|a| a.parse().ok()) {
        p.step = c;
    }
    let t = Instant::now();
    let d = generate_directions(&p).expect("valid parameters");
    let gen_s = t.elapsed().as_secs_f64();
    let u = uniformity(&d);
    println!(
        "N={} iterations={} generate={:.2}s nn_ratio={:.4} min_nn={:.5} mean_nn={:.5} area[min,max]=[{:.4},{:.4}] area_std={:.4} total={:.9}",
        u.count,
        p.iterations,
        gen_s,
        u.nn_ratio,
        u.min_nn_angle,
        u.mean_nn_angle,
        u.area_min,
        u.area_max,
        u.area_std,
        u.area_total
    );
}
