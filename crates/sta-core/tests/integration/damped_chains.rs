//! Linear designs on damped chains of rigid links (`docs/theory.md` §10.2, (T10.6)–(T10.8)):
//! they end at rest on the damped linear model, integrated here by a classical RK4 of the test's
//! own, and their robust variants are insensitive to a parameter error per damped mode.

use sta_core::{
    bases, robust::robustness_conditions, CartMotion, Chain, LinearDesign, Move, Orientation, Plant,
};

/// Unequal uniform rods of lengths `l` (m) and masses `m` (kg), joints damped by `beta`.
fn rods(l: &[f64], m: &[f64], beta: &[f64], o: Orientation) -> Chain {
    Chain::new(l.to_vec(), m.to_vec())
        .unwrap()
        .with_orientation(o)
        .with_bodies(
            l.iter().map(|x| 0.5 * x).collect(),
            l.iter().zip(m).map(|(x, w)| w * x * x / 12.0).collect(),
        )
        .unwrap()
        .with_damping(beta.to_vec())
        .unwrap()
}

/// `(θ(tf), θ'(tf))` of `A θ'' + C θ' − σ G0 θ = −h x0''` (the plant's linear model) from rest
/// under `motion`, by RK4 at `steps` equal steps.
fn linear_final_state(
    plant: &Chain,
    motion: &(impl CartMotion + ?Sized),
    steps: usize,
) -> Vec<f64> {
    let n = plant.links();
    let tf = motion.duration();
    let h = tf / steps as f64;
    let f = |t: f64, y: &[f64]| {
        let mut out = vec![0.0; 2 * n];
        out[..n].copy_from_slice(&y[n..]);
        plant.linear_acceleration(&y[..n], &y[n..], motion.acceleration(t), &mut out[n..]);
        out
    };
    let add = |y: &[f64], k: &[f64], s: f64| -> Vec<f64> {
        y.iter().zip(k).map(|(a, b)| a + s * b).collect()
    };
    let mut y = vec![0.0; 2 * n];
    // compensated (Kahan) sums of the increments: the state is a small difference of terms of
    // size e^{s tf} on an inverted chain, and plain sums over 1e4 steps lose their last digits
    let mut carry = vec![0.0; 2 * n];
    for i in 0..steps {
        let t = i as f64 * h;
        let k1 = f(t, &y);
        let k2 = f(t + h / 2.0, &add(&y, &k1, h / 2.0));
        let k3 = f(t + h / 2.0, &add(&y, &k2, h / 2.0));
        let k4 = f(t + h, &add(&y, &k3, h));
        for j in 0..2 * n {
            let step = h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]) - carry[j];
            let next = y[j] + step;
            carry[j] = (next - y[j]) - step;
            y[j] = next;
        }
    }
    y
}

fn cases() -> Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    vec![
        (vec![1.0], vec![3.0], vec![0.5]),
        (vec![1.0, 0.6], vec![2.0, 1.0], vec![0.4, 0.1]),
        (
            vec![0.8, 0.5, 0.4],
            vec![1.5, 1.0, 0.5],
            vec![0.3, 0.2, 0.05],
        ),
    ]
}

#[test]
fn damped_designs_end_at_rest_on_the_damped_linear_model() {
    for (l, m, beta) in cases() {
        let n = l.len();
        for o in [Orientation::Inverted, Orientation::Hanging] {
            let plant = rods(&l, &m, &beta, o);
            assert!(plant
                .flat()
                .accel
                .iter()
                .skip(1)
                .step_by(2)
                .all(|&a| a != 0.0));
            // an inverted chain amplifies the rounding of any integration by e^{s_max tf}: a
            // duration with s_max tf ≤ 8 keeps that below 1e-10 for a move of 5 cm (the floor is the
            // same for undamped chains: 7e-9 for this triple rod undamped at tf = 1 s)
            let growth = plant
                .flat()
                .modes
                .iter()
                .map(|m| m.root().0)
                .fold(0.0, f64::max);
            let tf = if growth > 0.0 {
                (8.0 / growth).min(2.5)
            } else {
                2.5
            };
            let mv = Move::new(0.05, tf).unwrap();
            let ansatz = format!("poly:{}", 4 * n + 3);
            let p = LinearDesign::with_shared_ansatz(
                plant.clone(),
                mv,
                bases::from_name(&ansatz).unwrap().into(),
            )
            .solve()
            .unwrap();
            let end = p.cart(tf);
            assert!((end.position - 0.05).abs() < 1e-12 && end.velocity.abs() < 1e-12);
            let y = linear_final_state(&plant, &p, 20_000);
            // angles to 1e-10 rad, rates to 1e-10 rad times the fastest root (the scale on
            // which a rate and an angle error are alike: measured 3.1e-10 rad/s on the triple)
            let rate_scale = plant
                .flat()
                .modes
                .iter()
                .map(|m| m.omega().max(m.root().0))
                .fold(1.0, f64::max);
            let angle = y[..n].iter().fold(0.0f64, |w, x| w.max(x.abs()));
            let rate = y[n..].iter().fold(0.0f64, |w, x| w.max(x.abs()));
            assert!(angle <= 1e-10, "{n} links {o}: |θ(tf)| = {angle:e}");
            assert!(
                rate <= 1e-10 * rate_scale,
                "{n} links {o}: |θ'(tf)| = {rate:e}"
            );
            // the same design is not at rest on the undamped chain: the damping is designed for
            let undamped = rods(&l, &m, &vec![0.0; n], o);
            let off = linear_final_state(&undamped, &p, 20_000);
            assert!(off.iter().any(|x| x.abs() > 1e-6), "{n} links {o}: {off:?}");
        }
    }
}

/// The final state's derivative in a parameter error, by central differences of the test's own
/// integration: the robust design's is smaller than the plain one's by orders of magnitude, for
/// an error in every length (all modes move) and in the damping alone.
#[test]
fn robust_damped_designs_are_insensitive_per_mode() {
    for (l, m, beta) in cases().into_iter().take(2) {
        let n = l.len();
        for o in [Orientation::Inverted, Orientation::Hanging] {
            let plant = rods(&l, &m, &beta, o);
            let mv = Move::new(0.2, 2.5).unwrap();
            let basis: std::sync::Arc<dyn sta_core::Ansatz> =
                bases::from_name(&format!("bernstein:{}", 4 * n + 10))
                    .unwrap()
                    .into();
            let plain = LinearDesign::with_shared_ansatz(plant.clone(), mv, basis.clone())
                .solve()
                .unwrap();
            let robust = LinearDesign::with_shared_ansatz(plant.clone(), mv, basis)
                .with_conditions(robustness_conditions(&plant, &mv))
                .solve()
                .unwrap();
            let eps = 1e-4;
            let perturbations: [Box<dyn Fn(f64) -> Chain>; 2] = [
                Box::new(|f: f64| plant.with_length_factor(f).unwrap()),
                Box::new(|f: f64| rods(&l, &m, &beta.iter().map(|b| b * f).collect::<Vec<_>>(), o)),
            ];
            for (which, perturbed) in perturbations.iter().enumerate() {
                let derivative = |p: &sta_core::Protocol| {
                    let plus = linear_final_state(&perturbed(1.0 + eps), p, 4000);
                    let minus = linear_final_state(&perturbed(1.0 - eps), p, 4000);
                    plus.iter()
                        .zip(&minus)
                        .map(|(a, b)| ((a - b) / (2.0 * eps)).abs())
                        .fold(0.0f64, f64::max)
                };
                let (dp, dr) = (derivative(&plain), derivative(&robust));
                assert!(
                    dr < 1e-5 * dp,
                    "{n} links {o} perturbation {which}: robust {dr:e} vs plain {dp:e}"
                );
            }
        }
    }
}
