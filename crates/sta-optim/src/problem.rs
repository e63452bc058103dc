//! Assembly of the convex problems: the free coordinates of the conditions and the inequality
//! rows of the objective and the limits (`docs/theory.md` (T4.3)–(T4.6), rows by (T7.4)–(T7.5)).
//!
//! The conditions of the linear design (T4.3) are reduced to their independent rows by the
//! core builder; every solution is then `c = c_p + N z` (particular solution plus orthonormal
//! null space), so the conditions hold to rounding whatever the solver's tolerance and the
//! solver sees only the free coordinates `z` and inequalities — no equality block that
//! redundant or identically met conditions could make singular. Every bounded quantity is a
//! row `r(τ)` with value `r·c` ([`Kinematics::row`] for the cart, (T7.4);
//! [`Kinematics::coordinate_row`] for each coordinate of the plant, (T7.5)), hence `r N z + r c_p`
//! in the free coordinates. A motion whose quantities are affine in the coefficients with
//! rows of its own ([`AffineMap`], the hoisting crane's trolley (T11.22)) gives its rows and
//! offsets `r·c + o(τ)` instead, hence `r N z + r c_p + o`.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::sync::Arc;

use nalgebra::{DMatrix, DVector};
use sta_core::builder::Reduction;
use sta_core::{Ansatz, CartForceModel, CartQuantity, Kinematics};

use crate::affine::AffineMap;
use crate::limits::{LimitKind, Limits};
use crate::settings::OptimSettings;

/// The quantity a row bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Quantity {
    /// `d^k x0/dt^k`, k = 0..3 (position, velocity, acceleration, jerk).
    Cart(u8),
    /// The plant's coordinate `q_i` (T7.5).
    Coordinate(usize),
    /// The force on the cart on the linear force model (T10.21).
    Force,
}

impl Quantity {
    /// The cart quantity a limit bounds; `None` for θ-max, which bounds every coordinate.
    pub(crate) fn cart_of(kind: LimitKind) -> Option<Self> {
        match kind {
            LimitKind::VMax => Some(Quantity::Cart(1)),
            LimitKind::AMax => Some(Quantity::Cart(2)),
            LimitKind::JMax => Some(Quantity::Cart(3)),
            LimitKind::XMin | LimitKind::XMax => Some(Quantity::Cart(0)),
            LimitKind::FMax => Some(Quantity::Force),
            LimitKind::ThetaMax => None,
        }
    }

    /// The quantities limit `kind` bounds on a plant with `coordinates` coordinates.
    pub(crate) fn of(kind: LimitKind, coordinates: usize) -> Vec<Self> {
        match Self::cart_of(kind) {
            Some(q) => vec![q],
            None => (0..coordinates).map(Quantity::Coordinate).collect(),
        }
    }
}

/// The cart quantities by order of derivative.
const CART: [CartQuantity; 4] = [
    CartQuantity::Position,
    CartQuantity::Velocity,
    CartQuantity::Acceleration,
    CartQuantity::Jerk,
];

/// What to minimise.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Goal {
    /// The quadratic form of [`Problem::q`] (least acceleration energy, or the design's own
    /// quadratic objective) (T4.4).
    Quadratic,
    /// The peak |x0''| on the grid, an LP in epigraph form (T4.5).
    PeakAcceleration,
}

/// What the exchange rounds add to the constraint grid: points per quantity, and margins per
/// limit grown beyond the settings' one.
#[derive(Debug, Clone, Default)]
pub(crate) struct Refinement {
    pub points: BTreeMap<Quantity, Vec<f64>>,
    pub margins: BTreeMap<LimitKind, f64>,
}

impl Refinement {
    /// The margin imposed on `kind` (a fraction of its bound, or of a track row's room).
    pub(crate) fn margin(&self, kind: LimitKind, default: f64) -> f64 {
        self.margins.get(&kind).copied().unwrap_or(default)
    }

    /// Points added in all.
    pub(crate) fn len(&self) -> usize {
        self.points.values().map(Vec::len).sum()
    }
}

/// Rows of one quantity in the free coordinates and their offsets: `(R N, R c_p)`.
pub(crate) type Block = Arc<(DMatrix<f64>, DVector<f64>)>;

/// Every inequality row of one problem, dense and scaled: `G_f y (− s) ≤ h` with
/// `y = (z / c_ref, s)`. Rows come in families (one quantity and sign); a family holds its
/// constraint-grid points in order, then its extra points.
pub(crate) struct Rows {
    pub free: usize,
    /// Row-major, `len × free`: the free-coordinate part of each row.
    pub g: Vec<f64>,
    /// Whether a row carries `− s` (the epigraph rows).
    pub with_s: Vec<bool>,
    pub h: Vec<f64>,
    /// `(first row, grid points, extra points)` of each family.
    pub families: Vec<(usize, usize, usize)>,
    /// Pairs of families `(p, q)` whose grid rows are each other's negation, without the
    /// epigraph variable: together they bound `|G y|` on the grid (a two-sided limit, or both
    /// track limits), which bounds every feasible point (`certificate`).
    pub pairs: Vec<(usize, usize)>,
}

impl Rows {
    pub(crate) fn len(&self) -> usize {
        self.h.len()
    }

    pub(crate) fn row(&self, i: usize) -> &[f64] {
        &self.g[i * self.free..(i + 1) * self.free]
    }

    /// `G_i y (− s) − h_i`: how far row `i` is broken at `y` (≤ 0 when met).
    pub(crate) fn excess(&self, i: usize, y: &[f64]) -> f64 {
        let mut v: f64 = self.row(i).iter().zip(y).map(|(a, b)| a * b).sum();
        if self.with_s[i] {
            v -= y[self.free];
        }
        v - self.h[i]
    }
}

/// Where a problem's rows come from.
pub(crate) enum RowMap<'a> {
    /// The plant's flat form: the cart (T7.4) and the coordinates (T7.5), linear in c.
    Plant(Kinematics),
    /// A map of its own, affine in c.
    Affine(&'a dyn AffineMap),
}

/// Everything the Clarabel problems of one design share: scalings, the grid, the rows.
pub(crate) struct Problem<'a> {
    pub map: RowMap<'a>,
    /// The move's duration, s.
    pub tf: f64,
    pub ansatz: &'a dyn Ansatz,
    pub red: &'a Reduction,
    /// The quadratic objective's matrix (empty for the peak LP).
    pub q: &'a DMatrix<f64>,
    /// The quadratic objective's linear term and constant, `cᵀQc + 2bᵀc + e` (an affine map's
    /// energy (T11.23)); `None` for `cᵀQc`.
    pub linear: Option<(&'a DVector<f64>, f64)>,
    pub settings: &'a OptimSettings,
    /// Coordinates of the plant.
    pub coordinates: usize,
    pub d: f64,
    grid: Vec<f64>,
    pub c_ref: f64,
    rows: RefCell<BTreeMap<Quantity, Block>>,
    /// The final working set of the last solve with an objective, as `(family, point)`: the
    /// next exchange round starts from it.
    pub warm: RefCell<Vec<(usize, usize)>>,
    /// Second-order cones every solve carries whole (no cutting planes: a cone is one
    /// constraint), in the scaled free coordinates.
    pub cones: Vec<ConeRows>,
    /// The plant's linear force model, for the rows of a force limit (T10.24).
    pub force: Option<CartForceModel>,
}

/// One second-order cone `‖B − A y‖ ≤ 1` in the scaled free coordinates `y` (a residual bound
/// over a range, (T7.12), divided by its radius).
pub(crate) struct ConeRows {
    /// `k × free`.
    pub a: DMatrix<f64>,
    /// `k`.
    pub b: DVector<f64>,
}

impl<'a> Problem<'a> {
    pub(crate) fn new(
        kin: Kinematics,
        ansatz: &'a dyn Ansatz,
        red: &'a Reduction,
        q: &'a DMatrix<f64>,
        settings: &'a OptimSettings,
        d: f64,
    ) -> Self {
        let n = settings.grid_points;
        let grid = (0..n).map(|i| i as f64 / (n - 1) as f64).collect();
        let cmax = red.particular.amax();
        Self {
            coordinates: kin.coordinates.len(),
            tf: kin.tf,
            map: RowMap::Plant(kin),
            ansatz,
            red,
            q,
            linear: None,
            settings,
            d,
            grid,
            c_ref: if cmax > 0.0 { cmax } else { 1.0 },
            rows: Default::default(),
            warm: Default::default(),
            cones: Vec::new(),
            force: None,
        }
    }

    /// The problem of an affine `map` whose admissible coefficients are `red`'s, minimising
    /// `cᵀQc + 2bᵀc + e` (`quadratic` = `(Q, b, e)`; the peak LP ignores it); coefficients are
    /// scaled by `c_ref` (m) when the particular solution is zero (homogeneous conditions).
    pub(crate) fn affine(
        map: &'a dyn AffineMap,
        red: &'a Reduction,
        quadratic: (&'a DMatrix<f64>, &'a DVector<f64>, f64),
        settings: &'a OptimSettings,
        c_ref: f64,
    ) -> Self {
        let n = settings.grid_points;
        let grid = (0..n).map(|i| i as f64 / (n - 1) as f64).collect();
        let cmax = red.particular.amax();
        let c_ref = [cmax, c_ref, 1.0]
            .into_iter()
            .find(|v| *v > 0.0 && v.is_finite());
        Self {
            coordinates: map.coordinates(),
            tf: map.duration(),
            ansatz: map.ansatz(),
            map: RowMap::Affine(map),
            red,
            q: quadratic.0,
            linear: Some((quadratic.1, quadratic.2)),
            settings,
            d: map.distance(),
            grid,
            c_ref: c_ref.unwrap_or(1.0),
            rows: Default::default(),
            warm: Default::default(),
            cones: Vec::new(),
            force: None,
        }
    }

    /// With the plant's linear force model (`Plant::cart_force_model`), which a force limit
    /// needs.
    pub(crate) fn with_force(mut self, force: Option<CartForceModel>) -> Self {
        self.force = force;
        self
    }

    /// With the cones `‖W c‖ ≤ radius` (rows `W` over the coefficients), each carried by every
    /// solve: `W c = W c_p + W N z`, scaled by the radius.
    pub(crate) fn with_cones(mut self, cones: &[(&DMatrix<f64>, f64)]) -> Self {
        self.cones = cones
            .iter()
            .map(|&(w, radius)| ConeRows {
                a: -(w * &self.red.null_space) * (self.c_ref / radius),
                b: (w * &self.red.particular) / radius,
            })
            .collect();
        self
    }

    /// Rows of `quantity` at `taus`, in the free coordinates: `(R N, R c_p)`.
    pub(crate) fn rows_at(&self, quantity: Quantity, taus: &[f64]) -> (DMatrix<f64>, DVector<f64>) {
        let n = self.ansatz.len();
        let mut r = DMatrix::zeros(taus.len(), n);
        let mut row = vec![0.0; n];
        let kin = match &self.map {
            RowMap::Plant(kin) => kin,
            RowMap::Affine(map) => {
                let mut offsets = DVector::zeros(taus.len());
                for (i, &t) in taus.iter().enumerate() {
                    offsets[i] = match quantity {
                        Quantity::Cart(k) => map.cart_row(CART[k as usize], t, &mut row),
                        Quantity::Coordinate(c) => map.coordinate_row(c, t, &mut row),
                        // refused before the problem is built: an affine map has no force
                        Quantity::Force => {
                            row.iter_mut().for_each(|v| *v = 0.0);
                            0.0
                        }
                    };
                    for (k, v) in row.iter().enumerate() {
                        r[(i, k)] = *v;
                    }
                }
                return (
                    &r * &self.red.null_space,
                    &r * &self.red.particular + offsets,
                );
            }
        };
        for (i, &t) in taus.iter().enumerate() {
            match quantity {
                Quantity::Coordinate(c) => kin.coordinate_row(self.ansatz, c, 0, t, &mut row),
                Quantity::Force => match &self.force {
                    Some(m) => crate::force::force_row(kin, self.ansatz, m, t, &mut row),
                    // checked before the problem is built: no force limit without a model
                    None => row.iter_mut().for_each(|v| *v = 0.0),
                },
                Quantity::Cart(k) => kin.row(self.ansatz, CART[k as usize], t, &mut row),
            }
            for (k, v) in row.iter().enumerate() {
                r[(i, k)] = *v;
            }
        }
        (&r * &self.red.null_space, &r * &self.red.particular)
    }

    /// The grid rows of `quantity` (cached), then those at the extra points.
    fn rows(&self, quantity: Quantity, extra: &[f64]) -> Vec<Block> {
        let base = self
            .rows
            .borrow_mut()
            .entry(quantity)
            .or_insert_with(|| Arc::new(self.rows_at(quantity, &self.grid)))
            .clone();
        let mut out = vec![base];
        if !extra.is_empty() {
            out.push(Arc::new(self.rows_at(quantity, extra)));
        }
        out
    }

    /// How far a row `r` (in the free coordinates) can move its quantity, capped at `scale`:
    /// a track limit's margin shrinks with it, as the ends are fixed at 0 and d.
    fn room(&self, r: impl Iterator<Item = f64>, scale: f64) -> f64 {
        (r.map(|v| v * v).sum::<f64>().sqrt() * self.c_ref).min(scale)
    }

    /// [`Self::room`] of the cart-position row at `tau`.
    pub(crate) fn position_room(&self, tau: f64, scale: f64) -> f64 {
        let (rz, _) = self.rows_at(Quantity::Cart(0), &[tau]);
        self.room(rz.row(0).iter().copied(), scale)
    }

    /// The coefficients `c = c_p + N z` of a solver solution `y = (z / c_ref, …)`.
    pub(crate) fn coefficients(&self, y: &[f64]) -> DVector<f64> {
        let free = self.red.free();
        let z = DVector::from_iterator(free, y.iter().take(free).map(|v| v * self.c_ref));
        &self.red.particular + &self.red.null_space * z
    }

    /// The inequality rows of the peak epigraph (when `peak`) and of `limits`, and the
    /// acceleration scale of the epigraph variable.
    pub(crate) fn inequalities(
        &self,
        limits: &Limits,
        peak: bool,
        extra: &Refinement,
    ) -> (Rows, f64) {
        let free = self.red.free();
        let mut rows = Rows {
            free,
            g: Vec::new(),
            with_s: Vec::new(),
            h: Vec::new(),
            families: Vec::new(),
            pairs: Vec::new(),
        };
        // one inequality `sign · (r·z)/scale (− s) ≤ rhs(offset, room)` per row of each
        // block, `room` being how far the row can move the quantity
        let mut push = |blocks: &[Block],
                        sign: f64,
                        scale: f64,
                        rhs: &dyn Fn(f64, f64) -> f64,
                        with_s: bool| {
            let first = rows.h.len();
            for blk in blocks {
                let (rz, off) = (&blk.0, &blk.1);
                for i in 0..rz.nrows() {
                    let row = rz.row(i);
                    let room = self.room(row.iter().copied(), scale);
                    rows.g
                        .extend(row.iter().map(|v| sign * v * self.c_ref / scale));
                    rows.with_s.push(with_s);
                    rows.h.push(rhs(off[i], room) / scale);
                }
            }
            let grid = blocks[0].0.nrows();
            rows.families
                .push((first, grid, rows.h.len() - first - grid));
            rows.families.len() - 1
        };
        let no_extra = Vec::new();
        let extra_of = |q: Quantity| extra.points.get(&q).unwrap_or(&no_extra);
        let mut a_ref = 1.0;
        if peak {
            let accel = Quantity::Cart(2);
            let blocks = self.rows(accel, extra_of(accel));
            let amax = blocks[0].1.amax();
            a_ref = if amax > 0.0 { amax } else { 1.0 };
            push(&blocks, 1.0, a_ref, &|o, _| -o, true);
            push(&blocks, -1.0, a_ref, &|o, _| o, true);
        }
        let pscale = limits.position_scale(self.d);
        let mut pairs = Vec::new();
        let (mut upper_track, mut lower_track) = (None, None);
        for kind in limits.kinds() {
            let v = limits.get(kind).unwrap_or(0.0);
            let margin = extra.margin(kind, self.settings.limit_margin);
            for quantity in Quantity::of(kind, self.coordinates) {
                let blocks = self.rows(quantity, extra_of(quantity));
                match kind {
                    // the ends are fixed at 0 and d: the margin shrinks with the room a row has
                    LimitKind::XMax => {
                        upper_track = Some(push(
                            &blocks,
                            1.0,
                            pscale,
                            &|o, room| v - margin * room - o,
                            false,
                        ));
                    }
                    LimitKind::XMin => {
                        lower_track = Some(push(
                            &blocks,
                            -1.0,
                            pscale,
                            &|o, room| o - v - margin * room,
                            false,
                        ));
                    }
                    _ => {
                        let bound = limits.bound(kind);
                        let eff = bound * (1.0 - margin);
                        let p = push(&blocks, 1.0, bound, &|o, _| eff - o, false);
                        let q = push(&blocks, -1.0, bound, &|o, _| eff + o, false);
                        pairs.push((p, q));
                    }
                }
            }
        }
        if let (Some(p), Some(q)) = (upper_track, lower_track) {
            pairs.push((p, q));
        }
        rows.pairs = pairs;
        (rows, a_ref)
    }
}
