//! Arguments shared by the commands, and their conversion into validated library types.

use clap::{Args, ValueEnum};
use sta_core::Orientation;
use sta_design::PlantSpec;
use sta_sim::{Formulation, Method, SimSettings, Simulator};

use crate::error::CliError;

/// Most durations of `sweep --points`, scan points (`--scan-points`), Fig. 4 points and
/// values per map axis.
pub const MAX_POINTS: usize = 100_000;
/// Most cells of `sta map` (d points × l points).
pub const MAX_MAP_CELLS: usize = 1_000_000;
/// Most samples of `simulate --trace-points`.
pub const MAX_TRACE_POINTS: usize = 1_000_000;
/// Most scan points chosen automatically (4 per unit of ω tf), so that a wide range given
/// without `--scan-points` does not silently ask for millions of simulations.
pub const MAX_AUTO_SCAN_POINTS: usize = 10_000;

/// Checks a count against its documented range `min..=max` (exit 2 with one line outside).
pub fn count(name: &str, value: usize, min: usize, max: usize) -> Result<usize, CliError> {
    if value < min {
        return Err(CliError::Usage(format!(
            "invalid {name} = {value}: need at least {min}"
        )));
    }
    if value > max {
        return Err(CliError::Usage(format!(
            "invalid {name} = {value}: at most {max} (the documented bound; see sta --help)"
        )));
    }
    Ok(value)
}

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum Format {
    /// Human-readable table with units.
    #[default]
    Table,
    /// JSON (a stable interface for scripts).
    Json,
    /// CSV.
    Csv,
}

/// Which equilibrium the pendulum is balanced about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum SystemArg {
    /// Inverted pendulum (cart-pole), the paper's system.
    #[default]
    Inverted,
    /// Hanging pendulum (overhead crane).
    Hanging,
}

impl From<SystemArg> for Orientation {
    fn from(s: SystemArg) -> Self {
        match s {
            SystemArg::Inverted => Orientation::Inverted,
            SystemArg::Hanging => Orientation::Hanging,
        }
    }
}

/// A comma-separated list of numbers (`--l 1,0.8`): one per link, cart outward.
#[derive(Debug, Clone, PartialEq)]
pub struct FloatList(pub Vec<f64>);

/// Parses `1,0.8`: no empty item, every item a number (the plant rejects non-positive and
/// non-finite values, naming the option).
pub fn parse_list(s: &str) -> Result<FloatList, String> {
    if s.trim().is_empty() {
        return Err("an empty list: give at least one value".into());
    }
    s.split(',')
        .map(|item| {
            let item = item.trim();
            if item.is_empty() {
                return Err(format!("an empty item in '{s}'"));
            }
            item.parse::<f64>()
                .map_err(|_| format!("'{item}' is not a number"))
        })
        .collect::<Result<Vec<_>, _>>()
        .map(FloatList)
}

/// The plant model a design assumes: one link (a pendulum), a chain, rigid links with damping
/// and a cart mass (`docs/theory.md` §10), or any registered plant kind (`--plant KIND --set
/// NAME=V`).
#[derive(Debug, Clone, Args)]
pub struct ModelArgs {
    /// The plant from a file written by `sta identify --save-plant` (instead of --l, --m,
    /// --system and the body options).
    #[arg(long, value_name = "FILE.json", conflicts_with_all = [
        "l", "m", "system", "com", "inertia", "rod", "damping", "cart_mass", "cart_friction",
        "plant", "set",
    ])]
    pub plant_file: Option<std::path::PathBuf>,
    /// Link lengths, m, cart outward: `--l 10` is a pendulum, `--l 1,0.8` a double pendulum.
    #[arg(long, value_parser = parse_list, allow_negative_numbers = true)]
    pub l: Option<FloatList>,
    /// Link masses, kg, cart outward (default 1 each; only ratios matter for point masses).
    #[arg(long, value_parser = parse_list, allow_negative_numbers = true)]
    pub m: Option<FloatList>,
    /// Gravity g, m/s².
    #[arg(long, default_value_t = sta_core::STANDARD_GRAVITY, allow_negative_numbers = true)]
    pub g: f64,
    /// Orientation of the plant.
    #[arg(long, value_enum, default_value_t = SystemArg::Inverted)]
    pub system: SystemArg,
    #[command(flatten)]
    pub bodies: BodyArgs,
}

/// The rigid links, joint damping and cart of `docs/theory.md` §10, and the generic choice of
/// a registered plant kind, for the design's plant.
#[derive(Debug, Clone, Default, Args)]
pub struct BodyArgs {
    /// Centre of mass of each link, m from the joint nearer the cart (default: the link's
    /// length, a point mass at its end).
    #[arg(long, value_parser = parse_list, allow_negative_numbers = true)]
    pub com: Option<FloatList>,
    /// Moment of inertia of each link about its centre of mass, kg m² (default 0).
    #[arg(long, value_parser = parse_list, allow_negative_numbers = true)]
    pub inertia: Option<FloatList>,
    /// Uniform rods: each link's centre of mass at half its length, J = m l²/12.
    #[arg(long, conflicts_with_all = ["com", "inertia"])]
    pub rod: bool,
    /// Viscous damping at each joint, N m s/rad (default 0).
    #[arg(long, value_parser = parse_list, allow_negative_numbers = true)]
    pub damping: Option<FloatList>,
    /// The cart's mass, kg: the force that realises the move is reported.
    #[arg(long, allow_negative_numbers = true)]
    pub cart_mass: Option<f64>,
    /// Viscous friction on the cart, N s/m (default 0; with --cart-mass).
    #[arg(long, allow_negative_numbers = true)]
    pub cart_friction: Option<f64>,
    /// A registered plant kind (default chain; `flexure`: a lightly damped mode), its
    /// parameters given by --set.
    #[arg(long, value_name = "KIND")]
    pub plant: Option<String>,
    /// A parameter of the plant kind, `NAME=V1,V2` (repeatable; e.g. `--set omega=125`, or
    /// `--set com=0.5` for the chain).
    #[arg(long, value_name = "NAME=V1,V2", allow_negative_numbers = true)]
    pub set: Vec<String>,
}

impl BodyArgs {
    /// Whether any of the options was given (a plant other than point masses on a cart that
    /// follows any acceleration, or another kind).
    pub fn given(&self) -> bool {
        self.com.is_some()
            || self.inertia.is_some()
            || self.rod
            || self.damping.is_some()
            || self.cart_mass.is_some()
            || self.cart_friction.is_some()
            || self.plant.is_some()
            || !self.set.is_empty()
    }
}

impl ModelArgs {
    /// The validated description of the design model.
    pub fn spec(&self) -> Result<PlantSpec, CliError> {
        if let Some(path) = &self.plant_file {
            return read_plant_file(path);
        }
        plant_spec(
            self.l.as_ref(),
            self.m.as_ref(),
            self.g,
            self.system,
            &self.bodies,
        )
    }
}

/// The plant of a plant file (`sta identify --save-plant`), validated by building it.
fn read_plant_file(path: &std::path::Path) -> Result<PlantSpec, CliError> {
    let text = std::fs::read_to_string(path).map_err(|e| crate::sink::io_err(path, e))?;
    let bad = |why: String| CliError::Usage(format!("--plant-file {}: {why}", path.display()));
    let file: sta_identify::PlantFile =
        serde_json::from_str(&text).map_err(|e| bad(e.to_string()))?;
    if file.format != sta_identify::PLANT_FILE_FORMAT
        || file.version != sta_identify::PlantFile::VERSION
    {
        return Err(bad(format!(
            "format {:?} version {}: this sta reads {:?} version {}",
            file.format,
            file.version,
            sta_identify::PLANT_FILE_FORMAT,
            sta_identify::PlantFile::VERSION
        )));
    }
    file.plant.build()?;
    Ok(file.plant)
}

/// `NAME=V1,V2` of `--set` (`option` names it in errors).
fn parse_param(text: &str, option: &str) -> Result<(String, Vec<f64>), CliError> {
    let bad = |why: String| CliError::Usage(format!("invalid {option} '{text}': {why}"));
    let (name, values) = text
        .split_once('=')
        .ok_or_else(|| bad("write NAME=V1,V2 (e.g. omega=125)".into()))?;
    let name = name.trim();
    if name.is_empty() {
        return Err(bad("no name before '='".into()));
    }
    let values = parse_list(values).map_err(bad)?;
    Ok((name.to_string(), values.0))
}

/// Sets `name` on `spec` once: a parameter given by two options is an error naming both.
fn set_once(
    spec: PlantSpec,
    name: &str,
    values: Vec<f64>,
    option: &str,
) -> Result<PlantSpec, CliError> {
    if spec.values_given(name).is_some() {
        return Err(CliError::Usage(format!(
            "{name} is given twice ({option} and another option): give it once"
        )));
    }
    Ok(spec.with_parameter(name, values))
}

/// The validated description of a plant: lengths, masses, gravity, orientation, and the §10
/// bodies or another registered kind ([`BodyArgs`]).
pub fn plant_spec(
    l: Option<&FloatList>,
    m: Option<&FloatList>,
    g: f64,
    system: SystemArg,
    bodies: &BodyArgs,
) -> Result<PlantSpec, CliError> {
    let kind = bodies.plant.as_deref().unwrap_or(sta_design::CHAIN);
    sta_design::plant_kind(kind)?;
    let mut spec = if kind == sta_design::CHAIN {
        // the chain's description as before kinds existed: `m` empty when not given
        let l = l.ok_or_else(|| CliError::Usage("missing --l (the link lengths, m)".into()))?;
        PlantSpec::chain(l.0.clone(), m.map(|m| m.0.clone()).unwrap_or_default())
    } else {
        let mut s = PlantSpec::of_kind(kind);
        if let Some(l) = l {
            s = s.with_parameter("l", l.0.clone());
        }
        if let Some(m) = m {
            s = s.with_parameter("m", m.0.clone());
        }
        s
    }
    .with_gravity(g)
    .with_system(system.into());
    let options: [(&str, Option<Vec<f64>>, &str); 5] = [
        ("com", bodies.com.as_ref().map(|v| v.0.clone()), "--com"),
        (
            "inertia",
            bodies.inertia.as_ref().map(|v| v.0.clone()),
            "--inertia",
        ),
        (
            "damping",
            bodies.damping.as_ref().map(|v| v.0.clone()),
            "--damping",
        ),
        (
            "cart_mass",
            bodies.cart_mass.map(|v| vec![v]),
            "--cart-mass",
        ),
        (
            "cart_friction",
            bodies.cart_friction.map(|v| vec![v]),
            "--cart-friction",
        ),
    ];
    for (name, values, option) in options {
        if let Some(v) = values {
            spec = set_once(spec, name, v, option)?;
        }
    }
    for text in &bodies.set {
        let (name, values) = parse_param(text, "set")?;
        spec = set_once(spec, &name, values, "--set")?;
    }
    if bodies.rod {
        spec = spec.with_rods();
    }
    spec.build()?;
    Ok(spec)
}

/// ω of the plant's slowest mode, rad/s (`√(g/l)` for a pendulum): the scale of durations.
pub fn slowest_omega(spec: &PlantSpec) -> Result<f64, CliError> {
    spec.build()?
        .flat()
        .modes
        .first()
        .map(|m| m.omega())
        .ok_or_else(|| CliError::Usage("the plant has no mode".into()))
}

/// The move: distance and duration.
#[derive(Debug, Clone, Args)]
pub struct MoveArgs {
    /// Cart displacement d, m.
    #[arg(long, allow_negative_numbers = true)]
    pub d: f64,
    /// Duration tf, s.
    #[arg(long, allow_negative_numbers = true)]
    pub tf: f64,
}

/// Integrator settings and the plant the design is tried on.
#[derive(Debug, Clone, Args)]
pub struct SimArgs {
    /// Relative tolerance of the integrator.
    #[arg(long, default_value = "1e-10", allow_negative_numbers = true)]
    pub rtol: f64,
    /// Absolute tolerance of the integrator (rad, rad/s), at least 1e-18.
    #[arg(long, default_value = "1e-12", allow_negative_numbers = true)]
    pub atol: f64,
    /// Integration method.
    #[arg(long, value_enum, default_value_t = MethodArg::Dop853)]
    pub method: MethodArg,
    /// Integrate the deviation from the designed angle (about 1e-11 relative instead of 1e-6);
    /// the default for a single pendulum's exact design, whose designed angle is a formula (a
    /// shooting design is integrated directly, with its tolerances on the final state). The
    /// simulated plant must have the design's number of links.
    #[arg(long)]
    pub high_accuracy: bool,
    #[command(flatten)]
    pub truth: TruePlantArgs,
}

/// The true plant a design is tried on: the design's with these options applied.
#[derive(Debug, Clone, Default, Args)]
pub struct TruePlantArgs {
    /// True lengths of the simulated plant, m, cart outward (default: the design's --l).
    #[arg(long, value_parser = parse_list, allow_negative_numbers = true)]
    pub plant_l: Option<FloatList>,
    /// True masses of the simulated plant, kg (default: the design's --m, or 1 each for a
    /// --plant-l of another number of links).
    #[arg(long, value_parser = parse_list, allow_negative_numbers = true)]
    pub plant_m: Option<FloatList>,
    /// True gravity of the simulated plant, m/s² (default: the design's --g).
    #[arg(long, allow_negative_numbers = true)]
    pub plant_g: Option<f64>,
    /// True centres of mass, m from the joint nearer the cart (default: the design's --com;
    /// a --plant-l keeps the design's centres and inertias: give --plant-rod for rods of it).
    #[arg(long, value_parser = parse_list, allow_negative_numbers = true)]
    pub plant_com: Option<FloatList>,
    /// True moments of inertia about the centres of mass, kg m² (default: the design's).
    #[arg(long, value_parser = parse_list, allow_negative_numbers = true)]
    pub plant_inertia: Option<FloatList>,
    /// The true links are uniform rods of the true lengths and masses.
    #[arg(long, conflicts_with_all = ["plant_com", "plant_inertia"])]
    pub plant_rod: bool,
    /// True joint damping, N m s/rad (default: the design's --damping).
    #[arg(long, value_parser = parse_list, allow_negative_numbers = true)]
    pub plant_damping: Option<FloatList>,
    /// True cart mass, kg (default: the design's --cart-mass).
    #[arg(long, allow_negative_numbers = true)]
    pub plant_cart_mass: Option<f64>,
    /// True cart friction, N s/m (default: the design's --cart-friction).
    #[arg(long, allow_negative_numbers = true)]
    pub plant_cart_friction: Option<f64>,
    /// A true parameter of the plant kind, `NAME=V1,V2` (repeatable; default: the design's).
    #[arg(long, value_name = "NAME=V1,V2", allow_negative_numbers = true)]
    pub plant_set: Vec<String>,
}

/// Integration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Dormand–Prince 8(5,3).
    Dop853,
    /// Dormand–Prince 5(4).
    Dopri5,
    /// Dormand–Prince 8(5,3) from ode_solvers (a cross-check of dop853).
    Dop853OdeSolvers,
}

impl SimArgs {
    /// The validated simulator: the deviation form when `--high-accuracy` asks for it, the
    /// simulator's own choice per motion otherwise ([`Formulation::Auto`],
    /// [`sta_sim::ErrorControl::Auto`]): a linear design's angles directly; the deviation from
    /// a designed angle given by a formula (the single pendulum's exact design), which stays at
    /// rounding level where θ itself would carry the integrator's e^{ω tf}-amplified error; a
    /// shooting design's angles, sampled from an integration, directly with tolerances on the
    /// final state.
    pub fn simulator(&self) -> Result<Simulator, CliError> {
        let method = match self.method {
            MethodArg::Dop853 => Method::Dop853,
            MethodArg::Dopri5 => Method::Dopri5,
            MethodArg::Dop853OdeSolvers => Method::Dop853OdeSolvers,
        };
        let formulation = if self.high_accuracy {
            Formulation::Deviation
        } else {
            Formulation::Auto
        };
        Ok(Simulator::new(
            SimSettings::default()
                .method(method)
                .rtol(self.rtol)
                .atol(self.atol)
                .formulation(formulation),
        )?)
    }

    /// Whether any of the true plant's options (`--plant-l`, `--plant-m`, `--plant-g`, …) was
    /// given.
    pub fn mismatched(&self) -> bool {
        self.truth.mismatched()
    }

    /// The simulated plant's description: the design model with the `--plant-*` options applied.
    pub fn plant_spec(&self, design: &PlantSpec) -> Result<PlantSpec, CliError> {
        self.truth.plant_spec(design)
    }
}

impl TruePlantArgs {
    /// Whether any option was given.
    pub fn mismatched(&self) -> bool {
        self.plant_l.is_some()
            || self.plant_m.is_some()
            || self.plant_g.is_some()
            || self.plant_com.is_some()
            || self.plant_inertia.is_some()
            || self.plant_rod
            || self.plant_damping.is_some()
            || self.plant_cart_mass.is_some()
            || self.plant_cart_friction.is_some()
            || !self.plant_set.is_empty()
    }

    /// The true plant's description: `design` with the options applied (each replaces the
    /// design's value of its parameter).
    pub fn plant_spec(&self, design: &PlantSpec) -> Result<PlantSpec, CliError> {
        let mut p = design.clone();
        if let Some(l) = &self.plant_l {
            if l.0.len() != p.stored("l").len() {
                // per-link values of another number of links no longer apply
                for name in ["m", "com", "inertia", "damping"] {
                    p = p.without_parameter(name);
                }
                if design.parameter_names().any(|n| n == "m") {
                    // the chain's description keeps its `m` key (empty: 1 kg each)
                    p = p.with_parameter("m", Vec::new());
                }
            }
            p = p.with_parameter("l", l.0.clone());
        }
        let lists = [
            ("m", &self.plant_m),
            ("com", &self.plant_com),
            ("inertia", &self.plant_inertia),
            ("damping", &self.plant_damping),
        ];
        for (name, v) in lists {
            if let Some(v) = v {
                p = p.with_parameter(name, v.0.clone());
            }
        }
        if let Some(v) = self.plant_cart_mass {
            p = p.with_parameter("cart_mass", vec![v]);
        }
        if let Some(v) = self.plant_cart_friction {
            p = p.with_parameter("cart_friction", vec![v]);
        }
        for text in &self.plant_set {
            let (name, values) = parse_param(text, "plant-set")?;
            p = p.with_parameter(&name, values);
        }
        if self.plant_rod {
            p = p.with_rods();
        }
        if let Some(g) = self.plant_g {
            p = p.with_gravity(g);
        }
        let plant = |e: String| {
            let mut e = e
                .replace("invalid l", "invalid plant-l")
                .replace("invalid g", "invalid plant-g")
                .replace("invalid m", "invalid plant-m");
            for option in [
                "l",
                "m",
                "com",
                "inertia",
                "damping",
                "cart-mass",
                "cart-friction",
            ] {
                e = e.replace(&format!("(--{option})"), &format!("(--plant-{option})"));
            }
            CliError::Usage(e)
        };
        if self.mismatched() {
            p.build().map_err(|e| plant(e.to_string()))?;
        }
        Ok(p)
    }
}
