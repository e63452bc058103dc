//! The examples each command's `--help` (and the man page) ends with: real invocations, each
//! one run by `tests/cli/cli_help.rs`, so that none of them goes stale.

/// `sta design`.
pub(crate) const DESIGN: &str = "\
Examples:
  sta design --l 10 --d 2 --tf 6
  sta design --l 8,3 --m 50,2000 --system hanging --d 20 --tf 20 --format json
  sta design --l 10 --d 2 --tf 6 --ansatz bernstein:20 --a-max 1 --save move.json
  sta design --l 8 --l-final 3 --d 20 --tf 20 --system hanging --save hoist.json
  sta design --l 5 --system hanging --d 10 --tf 8 --start-theta-deg 5 --start-omega-deg-s -3
  sta design --l 2,1 --m 1,1 --system hanging --d 1 --tf 4 --ansatz optimal --end-accel free
  sta design --l 10 --system hanging --d 10,4 --tf 20 --a-max 0.5,0.3 --a-max-norm 0.3";

/// `sta simulate`.
pub(crate) const SIMULATE: &str = "\
Examples:
  sta simulate --l 10 --d 2 --tf 6
  sta simulate --ansatz exact --l 10 --d 10 --tf 6
  sta simulate --l 10 --d 2 --tf 6 --plant-l 10.5 --trace trace.csv
  sta simulate --l 8 --l-final 3 --d 20 --tf 20 --system hanging --ansatz exact
  sta simulate --l 5 --system hanging --d 10 --tf 8 --start-theta-deg 5 --ansatz exact-shooting
  sta simulate --l 5 --system hanging --d 10 --tf 8 --end-v 0.5
  sta simulate --l 5 --system hanging --d 10 --tf 8 --start-theta-deg 5 --trace swing.csv
  sta simulate --l 10 --system hanging --d 10,4 --tf 20 --ansatz exact --start-theta-y-deg 2 --trace 2d.csv";

/// `sta sweep`.
pub(crate) const SWEEP: &str = "\
Examples:
  sta sweep --l 10 --d 2 --tf-min 2 --tf-max 8 --points 50
  sta sweep --l 1,1 --d 0.5 --tf-min 2 --tf-max 4 --points 20 --format csv
  sta sweep --l 8 --l-final 3 --d 20 --system hanging --tf-min 10 --tf-max 30 --points 5
  sta sweep --l 5 --system hanging --d 10 --tf-min 6 --tf-max 10 --points 5 --start-theta-deg 5";

/// `sta optimal-tf`.
pub(crate) const OPTIMAL_TF: &str = "\
Examples:
  sta optimal-tf --l 10 --d 2 --tf-min 2 --tf-max 8
  sta optimal-tf --l 10 --d 2 --tf-min 2 --tf-max 8 --format json
  sta optimal-tf --l 8 --l-final 3 --d 20 --system hanging --tf-min 10 --tf-max 30
  sta optimal-tf --l 5 --system hanging --d 10 --tf-min 4 --tf-max 12 --start-v 0.5";

/// `sta map`.
pub(crate) const MAP: &str = "\
Examples:
  sta map --d 0.5:2:3 --l 5:10:3
  sta map --d 0.5:1:2 --l 1,1 --l-scale 0.5:1:2 --format csv
  sta map --d 10 --l 5 --system hanging --omega-tf-min 5 --omega-tf-max 8 --start-theta-deg 5";

/// `sta figures`.
pub(crate) const FIGURES: &str = "\
Examples:
  sta figures --out figures --designs= --fig4-points 50";

/// `sta export`.
pub(crate) const EXPORT: &str = "\
Examples:
  sta export --l 10 --d 2 --tf 6 --rate 1000 --out move.csv
  sta export --l 10 --d 2 --tf 6 --dt 0.01 --format json --out move.json
  sta export --l 8 --l-final 3 --d 20 --tf 20 --system hanging --rate 100 --out hoist.csv
  sta export --l 5 --system hanging --d 10 --tf 8 --start-theta-deg 5 --rate 100 --out swing.csv";

/// `sta min-time`.
pub(crate) const MIN_TIME: &str = "\
Examples:
  sta min-time --l 10 --d 2 --a-max 1 --v-max 1 --ansatz bernstein:20 --fixed-basis
  sta min-time --l 0.3 --d 0.2 --a-max 5 --x-min -0.4 --x-max 0.4 --ansatz exact
  sta min-time --l 8 --l-final 3 --d 20 --system hanging --a-max 0.3 --hoist-a-max 0.2
  sta min-time --l 5 --system hanging --d 10 --a-max 1 --ansatz bernstein:20 --start-theta-deg 5
  sta min-time --l 5 --system hanging --d 10 --a-max 1 --start-x -1 --start-v 0.5 --fixed-basis";

/// `sta animate`.
pub(crate) const ANIMATE: &str = "\
Examples:
  sta animate --l 10 --d 2 --tf 6 --fps 10 --width 320 --height 200 --out move.gif
  sta animate --l 1,1 --d 0.3 --tf 4 --system hanging --frames 6 --out strip.svg
  sta animate --l 8 --l-final 3 --d 20 --tf 20 --system hanging --frames 5 --out hoist.svg
  sta animate --l 5 --d 10 --tf 8 --system hanging --start-theta-deg 5 --frames 4 --track tracked --out swing.svg";

/// `sta plot`.
pub(crate) const PLOT: &str = "\
Examples:
  sta plot --l 10 --d 2 --tf 6 --out move.png
  sta plot --l 10 --d 2 --tf 6 --sensitivity l --ratio 0.8:1.2 --out residual.svg
  sta plot --l 10 --d 2 --tf 6 --ansatz exact --beside poly7 --out beside.png";

/// `sta sensitivity`.
pub(crate) const SENSITIVITY: &str = "\
Examples:
  sta sensitivity --l 10 --d 2 --tf 6 --ratio 0.8:1.2 --points 9
  sta sensitivity --l 10 --d 2 --tf 6 --ansatz bernstein:24 --robust --also-plain --points 5
  sta sensitivity --l 5 --d 10 --tf 8 --system hanging --start-theta-deg 5 --points 5";

/// `sta track`.
pub(crate) const TRACK: &str = "\
Examples:
  sta track --l 10 --d 2 --tf 6 --plant-l 10.5
  sta track --l 10 --d 2 --tf 6 --runs 50 --seed 1 --l-error-std 0.02
  sta track --l 10 --d 2 --tf 6 --plant-l 10.5 --measure angle --noise-deg 0.05 --rate 200
  sta track --l 10 --d 2 --tf 6 --theta0-deg 1 --controller replan
  sta track --l 5 --system hanging --d 10 --tf 8 --start-theta-deg 5
  sta track --l 5 --system hanging --d 10 --tf 8 --start-x -1 --start-v 0.5 --start-omega-deg-s 2
  sta track --l 5 --system hanging --d 10 --tf 8 --retarget-at 3 --retarget-d 6 --controller replan
  sta track --l 8 --l-final 3 --d 20 --tf 20 --system hanging --plant-l 8.5";

/// `sta completions`.
pub(crate) const COMPLETIONS: &str = "\
Examples:
  sta completions bash
  sta completions zsh";

/// `sta man`.
pub(crate) const MAN: &str = "\
Examples:
  sta man";

/// `sta identify` (`swing.csv`: a measured free swing, `t_s,theta_deg`).
pub(crate) const IDENTIFY: &str = "\
Examples:
  sta identify --trace swing.csv --m 2
  sta identify --trace swing.csv --m 2 --save-plant plant.json --format json
  sta design --plant-file plant.json --d 1 --tf 6";
