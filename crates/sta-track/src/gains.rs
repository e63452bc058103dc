//! The time-varying LQR as a table a drive can run (`docs/theory.md` §14.3, (T14.27)–(T14.29)):
//! at each instant of the control grid the feedforward and reference state (x_ref, v_ref, a_ref,
//! q_ref, q_ref') and the gain row K(t) = R⁻¹B(t)ᵀS(t) of (T9.3), so that the drive computes
//! u = a_ref − K (state − state_ref) itself (T14.27) with no Riccati equation on board.

use crate::tvlqr::Tvlqr;

/// Column names, with units, of [`gain_row`] for a plant of `n` coordinates: time, the cart's
/// reference (x, v, a), each coordinate's reference angle and rate, then one gain per state
/// component in the order of the state `(x0, x0', q_1 … q_n, q_1' … q_n')` (the command u is
/// an acceleration, m/s²: K on x0 in 1/s², on x0' in 1/s, on an angle in m/s² per rad, on a
/// rate in m/s per rad).
pub fn gain_columns(n: usize) -> Vec<String> {
    let link = |i: usize| {
        if n == 1 {
            String::new()
        } else {
            (i + 1).to_string()
        }
    };
    let mut c: Vec<String> = ["t_s", "x_ref_m", "v_ref_m_s", "a_ref_m_s2"]
        .map(String::from)
        .into();
    c.extend((0..n).map(|i| format!("theta{}_ref_rad", link(i))));
    c.extend((0..n).map(|i| format!("omega{}_ref_rad_s", link(i))));
    c.extend(["k_x_1_s2".to_owned(), "k_v_1_s".to_owned()]);
    c.extend((0..n).map(|i| format!("k_theta{}_m_s2_rad", link(i))));
    c.extend((0..n).map(|i| format!("k_omega{}_m_s_rad", link(i))));
    c
}

/// The row of [`gain_columns`] at `t` (s) into `out` (cleared first): after tf the target at
/// rest and the terminal (time-invariant) gain, which K(t) reaches continuously at tf because
/// the Riccati equation starts there from the infinite-horizon solution (T14.28).
pub fn gain_row(tvlqr: &Tvlqr, t: f64, out: &mut Vec<f64>) {
    let m = tvlqr.state_size();
    let mut x = vec![0.0; m];
    let mut k = vec![0.0; m];
    let a = tvlqr.nominal(t, &mut x);
    tvlqr.gain(t, &mut k);
    out.clear();
    out.push(t);
    out.extend_from_slice(&x[..2]);
    out.push(a);
    out.extend_from_slice(&x[2..]);
    out.extend_from_slice(&k);
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use sta_core::{bases, LinearDesign, Move, Pendulum};

    use super::*;
    use crate::{Lqr, TvlqrSettings, Weights};

    #[test]
    fn the_rows_are_the_reference_and_reach_the_terminal_lqr_at_tf() {
        let design = LinearDesign::new(
            Pendulum::new(1.0).unwrap(),
            Move::new(0.5, 2.0).unwrap(),
            bases::from_name("poly7").unwrap(),
        )
        .solve()
        .unwrap();
        let motion: Arc<dyn sta_core::CartMotion> = Arc::new(design);
        let tv = Tvlqr::new(motion.clone(), &TvlqrSettings::default()).unwrap();
        let cols = gain_columns(1);
        assert_eq!(cols.len(), 4 + 2 + 4);
        let mut row = Vec::new();
        gain_row(&tv, 0.7, &mut row);
        assert_eq!(row.len(), cols.len());
        let c = motion.cart(0.7);
        assert_eq!(&row[..4], &[0.7, c.position, c.velocity, c.acceleration]);
        // at tf: the gain of the time-invariant LQR at rest, computed here from the CARE
        gain_row(&tv, 2.0, &mut row);
        let terminal = Lqr::at_rest(&Pendulum::new(1.0).unwrap(), &Weights::default(), 0.5)
            .unwrap()
            .gain()
            .to_vec();
        // the reference at tf: rest at d (the position to rounding)
        assert!((row[1] - 0.5).abs() <= 1e-12, "{}", row[1]);
        assert_eq!(&row[2..6], &[0.0, 0.0, 0.0, 0.0]);
        assert_eq!(&row[6..], terminal.as_slice());
        let just_before = {
            let mut r = Vec::new();
            gain_row(&tv, 2.0 - 1e-6, &mut r);
            r
        };
        for j in 6..10 {
            let scale = terminal[j - 6].abs().max(1.0);
            assert!(
                (just_before[j] - row[j]).abs() < 1e-3 * scale,
                "K jumps at tf: {} against {}",
                just_before[j],
                row[j]
            );
        }
    }
}
