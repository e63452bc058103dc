//! Input channels: a move may drive more than the cart along x — the trolley across (y) and the
//! rope's length too (`docs/theory.md` §11, (T11.1)). A [`MultiChannelMotion`] gives each of its
//! channels' position, velocity, acceleration and jerk; every single-input motion is one through
//! [`SingleChannel`], so the single-input API ([`CartMotion`], `Plant::acceleration`) stays as it
//! is.

use serde::{Deserialize, Serialize};

use crate::motion::{CartMotion, CartState};

/// One input a motion prescribes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Channel {
    /// The cart (trolley) along x, m.
    CartX,
    /// The trolley along y (a bridge crane's second axis), m.
    CartY,
    /// The rope's length below the trolley, m.
    RopeLength,
}

impl Channel {
    /// The channel's name in reports and column prefixes.
    pub fn as_str(self) -> &'static str {
        match self {
            Channel::CartX => "cart_x",
            Channel::CartY => "cart_y",
            Channel::RopeLength => "rope_length",
        }
    }
}

/// A prescribed motion of one or more input channels on `[0, tf]`, each at rest outside it.
pub trait MultiChannelMotion: Send + Sync {
    /// The channels this motion drives, in a fixed order.
    fn channels(&self) -> &[Channel];

    /// Duration `tf`, s.
    fn duration(&self) -> f64;

    /// The state (value, rate, second and third derivative; SI units of the channel) of
    /// `channel` at time `t` (s), `None` when the motion does not drive it.
    fn channel(&self, channel: Channel, t: f64) -> Option<CartState>;
}

/// A single-input motion seen as a motion of the one channel [`Channel::CartX`].
#[derive(Debug, Clone, Copy)]
pub struct SingleChannel<M>(pub M);

impl<M: CartMotion> MultiChannelMotion for SingleChannel<M> {
    fn channels(&self) -> &[Channel] {
        &[Channel::CartX]
    }

    fn duration(&self) -> f64 {
        self.0.duration()
    }

    fn channel(&self, channel: Channel, t: f64) -> Option<CartState> {
        (channel == Channel::CartX).then(|| self.0.cart(t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{bases, LinearDesign, Move, Pendulum};

    #[test]
    fn a_single_input_motion_is_its_cart_channel_and_nothing_else() {
        let p = LinearDesign::new(
            Pendulum::new(10.0).unwrap(),
            Move::new(2.0, 6.0).unwrap(),
            bases::Polynomial::paper(),
        )
        .solve()
        .unwrap();
        let m = SingleChannel(p.clone());
        assert_eq!(m.channels(), &[Channel::CartX]);
        assert_eq!(m.duration(), 6.0);
        for t in [0.0, 1.3, 6.0] {
            assert_eq!(m.channel(Channel::CartX, t), Some(m.0.cart(t)));
            assert_eq!(m.0.cart(t), p.cart(t));
            assert_eq!(m.channel(Channel::RopeLength, t), None);
        }
    }
}
