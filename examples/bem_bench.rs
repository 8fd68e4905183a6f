//! BEM throughput: time per step and for a whole first free-field cycle (ε = 100, λ = 1.4, from
//! R0 = 0.1651 until the first minimum of the volume) at 50, 100 and 200 nodes, on one core.
//! Run: `cargo run --release --example bem_bench`; writes `output/bench/bem.json`.

use std::time::Instant;
use undex::bem::*;

fn main() -> std::io::Result<()> {
    let mut records = Vec::new();
    for &n in &[50usize, 100, 200] {
        let r0 = 0.16510;
        let mut p = BemParams::benchmark(100.0, 1.4, r0);
        p.dphi = 0.02;
        let mut r = vec![0.0; n];
        let mut z = vec![0.0; n];
        let mut phi = vec![0.0; n];
        init_sphere(r0, 0.0, 0.0, &mut r, &mut z, &mut phi).unwrap();
        let mut st = BubbleState::new(n);
        let mut ws = vec![0.0; workspace_len(n)];
        let t0 = Instant::now();
        refresh(&p, &mut st, &r, &z, &phi, &mut ws).unwrap();
        let (mut prev, mut past_max) = (st.diag.volume, false);
        loop {
            step(&p, &mut st, &mut r, &mut z, &mut phi, &mut ws).unwrap();
            let v = st.diag.volume;
            if !past_max && v < prev {
                past_max = true;
            } else if past_max && v > prev {
                break;
            }
            prev = v;
            if st.t > 3.0 {
                break;
            }
        }
        let cycle = t0.elapsed().as_secs_f64();
        let step_s = cycle / st.steps as f64;
        println!(
            "n = {n:3}: first cycle T = {:.4} in {} steps, {cycle:.3} s ({:.2} ms/step, 4 solves/step)",
            st.t,
            st.steps,
            1e3 * step_s
        );
        records.push(format!(
            "  {{\"nodes\": {n}, \"steps\": {}, \"step_s\": {step_s:.6e}, \"cycle_s\": {cycle:.6}}}",
            st.steps
        ));
    }
    std::fs::create_dir_all("output/bench")?;
    std::fs::write("output/bench/bem.json", format!("[\n{}\n]\n", records.join(",\n")))?;
    Ok(())
}
