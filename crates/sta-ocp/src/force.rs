//! The force on a cart with a mass at the shooting knots and its derivatives
//! (`docs/theory.md` (T12.32)–(T12.34)): what `∫F² dt` and `|F| ≤ F_max` are made of.
//!
//! At knot `k` the plant's state `s_k = (q, q')`, the input `u_k` and the cart's velocity
//! `v_k = v_s + T I_k·c` give the exact force (T10.20) with `q''` from the plant's own
//! equation. The force is affine in `u` and `v` (T10.22), so those derivatives are a single
//! difference each; the derivatives in `(q, q')` are central differences, accurate to about
//! `1e-10` of the force, enough for the SQP's linearisation.

use sta_core::{Plant, MAX_COORDINATES};

/// The force at one knot and its derivatives.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct KnotForce {
    /// `F`, N.
    pub value: f64,
    /// `∂F/∂(q, q')`, length `2n`.
    pub state: Vec<f64>,
    /// `∂F/∂u`, kg (the effective mass the force sees).
    pub input: f64,
    /// `∂F/∂v`, N s/m (the cart's friction).
    pub velocity: f64,
}

/// `F(x, u, v)` by (T10.20), `None` when the plant has no cart mass.
pub(crate) fn force(plant: &dyn Plant, x: &[f64], u: f64, v: f64) -> Option<f64> {
    let n = plant.coordinates();
    let mut qdd = [0.0; MAX_COORDINATES];
    plant.acceleration(&x[..n], &x[n..2 * n], u, &mut qdd[..n]);
    plant.cart_force(&x[..n], &x[n..2 * n], &qdd[..n], v, u)
}

/// The force at state `x`, input `u` and cart velocity `v` with its derivatives.
pub(crate) fn knot_force(plant: &dyn Plant, x: &[f64], u: f64, v: f64) -> Option<KnotForce> {
    let value = force(plant, x, u, v)?;
    let input = force(plant, x, u + 1.0, v)? - value;
    let velocity = force(plant, x, u, v + 1.0)? - value;
    let mut state = vec![0.0; x.len()];
    let mut y = x.to_vec();
    for (i, d) in state.iter_mut().enumerate() {
        let step = 1e-6 * (1.0 + x[i].abs());
        y[i] = x[i] + step;
        let up = force(plant, &y, u, v)?;
        y[i] = x[i] - step;
        let down = force(plant, &y, u, v)?;
        y[i] = x[i];
        *d = (up - down) / (2.0 * step);
    }
    Some(KnotForce {
        value,
        state,
        input,
        velocity,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use sta_core::{Chain, Orientation};

    #[test]
    fn the_derivatives_are_those_of_the_force() {
        let plant = Chain::new(vec![0.5, 0.4], vec![0.3, 0.2])
            .unwrap()
            .with_orientation(Orientation::Inverted)
            .with_cart(1.0, 0.3)
            .unwrap();
        let x = [2.0, -0.4, 0.7, -1.1];
        let (u, v) = (1.5, -0.8);
        let k = knot_force(&plant, &x, u, v).unwrap();
        // a five-point stencil with a larger step, independent of the three-point one
        for i in 0..4 {
            let h = 1e-3;
            let at = |dx: f64| {
                let mut y = x;
                y[i] += dx;
                force(&plant, &y, u, v).unwrap()
            };
            let d = (-at(2.0 * h) + 8.0 * at(h) - 8.0 * at(-h) + at(-2.0 * h)) / (12.0 * h);
            assert!((k.state[i] - d).abs() < 1e-7 * (1.0 + d.abs()), "{i}");
        }
        assert!((k.velocity - 0.3).abs() < 1e-12);
        let affine = force(&plant, &x, u + 2.5, v).unwrap() - k.value;
        assert!((affine - 2.5 * k.input).abs() < 1e-9 * (1.0 + affine.abs()));
        assert!(k.input > 0.0);
    }

    #[test]
    fn no_cart_mass_no_force() {
        let plant = Chain::new(vec![0.5], vec![0.3]).unwrap();
        assert!(knot_force(&plant, &[0.1, 0.0], 1.0, 0.0).is_none());
    }
}
