use std::f64::consts::PI;
use webdyn::model::web3d::{self, Web3dInitial, Web3dParams, Web3dStrategy};
use webdyn::ode::OdeSettings;
#[test]
#[ignore]
fn cost() {
    let periods: f64 = std::env::var("P").unwrap().parse().unwrap();
    for &r in &[0.25f64, 0.5, 0.8] {
        for &n in &[3usize, 6] {
            let r2 = r * r;
            let stretch = 0.17 * r2 / (2.0 * (1.0 - r2)) + 0.025;
            let p = Web3dParams::regular(
                n,
                0.2e-3,
                18.0 * PI * 1e-2,
                0.17,
                stretch,
                0.025,
                30f64.to_radians(),
                0.0,
                Web3dStrategy::Pump,
            );
            let lin = p.linearise(0.0);
            let t_end = periods / lin.out_of_plane_frequency();
            let (s, c) = 20f64.to_radians().sin_cos();
            let x0 = lin.equilibrium;
            let init = Web3dInitial {
                position: [x0[0] + 1e-6 * c, x0[1] + 1e-6 * s, x0[2] + 1e-3],
                velocity: [0.0; 3],
                phi: 0.0,
            };
            let st = OdeSettings {
                rtol: 1e-9,
                atol: 1e-12,
                ..OdeSettings::default()
            };
            let t0 = std::time::Instant::now();
            let run = web3d::solve(&p, &init, t_end, &st);
            let el = t0.elapsed().as_secs_f64();
            let sm = &run.trajectory.samples;
            // growth per period
            let tp = 1.0 / lin.out_of_plane_frequency();
            let mut line = String::new();
            let mut k = 1.0;
            let mut mi: f64 = 0.0;
            let mut mn: f64 = 0.0;
            for q in sm {
                let d = (q.position[0] - x0[0]).hypot(q.position[1] - x0[1]);
                mi = mi.max(d);
                mn = mn.max((q.position[2] - x0[2]).abs());
                if q.t >= k * tp * (periods / 8.0) {
                    line += &format!(" {:.0}:{:.2e}/{:.2}", k * periods / 8.0, mi / 1e-6, mn);
                    k += 1.0;
                }
            }
            eprintln!(
                "r={r} n={n} {el:.2}s steps={} failed={} t={:.2} switches={} {}",
                run.steps,
                run.trajectory.failed(),
                sm.last().unwrap().t,
                run.switches.len(),
                line
            );
        }
    }
}
