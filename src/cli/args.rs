//! The command line's arguments, and the load options and assembly they give.

use clap::{Args, Parser, Subcommand};
use ndbg::blocking::{Local, Motion, Translation};
use ndbg::io::{load, LoadOptions};
use ndbg::model::{Units, DEFAULT_RELATIVE_TOLERANCE};
use ndbg::sequences::Weights;
use ndbg::variation::Toleranced;
use ndbg::{Assembly, Error, Result, Strategy};
use std::path::PathBuf;
use std::sync::Arc;

#[derive(Parser)]
#[command(
    name = "ndbg",
    version,
    about = "Assembly planning with non-directional blocking graphs"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// A complete disassembly plan (read backwards: an assembly sequence).
    Plan {
        #[command(flatten)]
        input: Input,
        /// How to choose among the splits of a subassembly.
        #[arg(long, value_enum, default_value_t = StrategyArg::Single)]
        strategy: StrategyArg,
        #[command(flatten)]
        motions: MotionsArgs,
        #[command(flatten)]
        draw: DrawArgs,
    },
    /// One instance of a toleranced product (every face plane at one value of its
    /// zone) written as an ordinary input (a 2D assembly, or a manifest with OBJ
    /// parts), which any tool, `validate` among them, takes as it is.
    Instance {
        #[command(flatten)]
        input: Input,
        /// The parameter values (a JSON list, user units, in the order `plan --json`
        /// lists the parameters).
        #[arg(long, conflicts_with = "random", required_unless_present = "random")]
        params: Option<PathBuf>,
        /// Draw the values uniformly from their zones with this seed.
        #[arg(long)]
        random: Option<u64>,
        /// The folder to write it to.
        #[arg(long)]
        out: PathBuf,
    },
    /// Every minimal subassembly that can be translated away from the rest.
    Partitions {
        #[command(flatten)]
        input: Input,
        /// The motion parts leave by: `translation` (to infinity) or `local` (an
        /// infinitesimal translation, from the contacts alone: the partitions it gives
        /// that no translation to infinity frees are marked).
        #[arg(long, value_enum, default_value_t = MotionArg::Translation)]
        motion: MotionArg,
        /// With `--motion local`: also the partitions infinitesimal twists free about
        /// each line two parts share as an axis (turning, screwing, or advancing along
        /// it; Wilson & Latombe §5.2's suggested motions).
        #[arg(long)]
        turn: bool,
    },
    /// Replays a plan (JSON from `ndbg plan --json`) and reports any interpenetration.
    /// On a toleranced input, a plan for every instance is replayed on the nominal
    /// one, both extremes and `--samples` drawn instances; a plan for one instance
    /// (an "instance" key) on that one.
    Validate {
        #[command(flatten)]
        input: Input,
        /// The plan to replay.
        plan: PathBuf,
        #[command(flatten)]
        draw: DrawArgs,
    },
    /// The AND/OR graph of all feasible assembly sequences, with counts.
    Andor {
        #[command(flatten)]
        input: Input,
        /// The motion parts leave by: `translation` (to infinity), or `local` (the
        /// candidate sequences of infinitesimal translations, Wilson & Latombe §6:
        /// none proves that no sequence of translations of any length per step
        /// takes the product apart monotonically; their least depth bounds a real
        /// plan's).
        #[arg(long, value_enum, default_value_t = MotionArg::Translation)]
        motion: MotionArg,
        /// Allow decompositions whose halves are not connected by contacts.
        #[arg(long)]
        allow_disconnected: bool,
        /// Give up beyond this many AND/OR nodes.
        #[arg(long, default_value_t = 100_000)]
        max_nodes: usize,
        /// Weights k_D,k_C of the weighted evaluation: k_D on each subassembly's
        /// freedom (0 rigid, 1 exact fit, 2 slides, 3 loose), k_C on each task's
        /// complexity (0 any of an open set of directions, 1 arcs, 2 single directions).
        #[arg(long, value_name = "KD,KC", default_value = "1,1", value_parser = parse_weights)]
        weights: Weights,
    },
    /// The graph of connections: part pairs in contact (within the tolerance).
    Connections {
        #[command(flatten)]
        input: Input,
    },
    /// The convex pieces of every part (JSON), with the tolerance: what external
    /// checkers (tools/coal_check.py) replay plans against.
    Pieces {
        #[command(flatten)]
        input: Input,
    },
    /// The DBG at each direction of a JSON list [[x,y,z], ...], with the angular
    /// distance of each direction to the nearest cone boundary.
    Blocking {
        #[command(flatten)]
        input: Input,
        /// A JSON file holding a list of directions.
        directions: PathBuf,
    },
    /// One self-contained HTML page (three.js, no network needed to open it) showing
    /// the assembly and its disassembly as an animated exploded view.
    View {
        #[command(flatten)]
        input: Input,
        /// The plan to show (JSON from `ndbg plan --json`); default: plan it now,
        /// with the motions asked for (as `plan` takes them).
        #[arg(long, conflicts_with_all = ["two_step", "turn"])]
        plan: Option<PathBuf>,
        #[command(flatten)]
        motions: MotionsArgs,
        /// Where to write the page.
        #[arg(long, required_unless_present = "svg")]
        out: Option<PathBuf>,
        /// Also (or only) write the sphere of directions of `--moving` as SVG here:
        /// where that subassembly can leave the rest, exact fits as arcs and points.
        #[arg(long)]
        svg: Option<PathBuf>,
        /// The parts of the subassembly `--svg` draws (comma-separated names);
        /// default: the plan's first step's, within the subassembly it splits.
        #[arg(long, value_delimiter = ',')]
        moving: Vec<String>,
    },
    /// The same exploded view as binary glTF 2.0: one node per part, one animation
    /// per step and one of the whole plan (Blender, any glTF viewer).
    Export {
        #[command(flatten)]
        input: Input,
        /// The plan to show (JSON from `ndbg plan --json`); default: plan it now,
        /// with the motions asked for (as `plan` takes them).
        #[arg(long, conflicts_with_all = ["two_step", "turn"])]
        plan: Option<PathBuf>,
        #[command(flatten)]
        motions: MotionsArgs,
        /// Where to write the .glb file.
        #[arg(long)]
        gltf: PathBuf,
    },
    /// Parts, pieces, triangles and cells of an assembly, with timings per phase and
    /// peak memory.
    Info {
        #[command(flatten)]
        input: Input,
        /// Where single translations leave it stuck, search two per step too, to say
        /// whether it is 2-prismatic (Wilson & Latombe §6).
        #[arg(long)]
        prismatic: bool,
        /// List the axes and threads parts may turn about (`plan --turn`): those the
        /// manifest lists and those found in the meshes.
        #[arg(long)]
        axes: bool,
    },
    /// A prismatic form-closure grasp of order 1 (Wilson & Latombe §6): point-plane
    /// fingers, locked together, after which no subassembly can translate at all
    /// relative to the rest and the fingers; placed greedily, not minimal.
    Grasp {
        #[command(flatten)]
        input: Input,
    },
    /// One line per assembly and a summary: what the intake made of each part, the
    /// outcome, the replay and the timings (`ndbg info` for each, in its own process,
    /// so that memory is per model and a time limit stops it). `batch` is the same,
    /// for runs over whole benchmark suites (`--jobs`, `--out`).
    #[command(visible_alias = "batch")]
    Bench(Bench),
}

impl Command {
    /// The input of a command that reads one.
    pub fn input(&self) -> Option<&Input> {
        match self {
            Command::Plan { input, .. }
            | Command::Instance { input, .. }
            | Command::Partitions { input, .. }
            | Command::Validate { input, .. }
            | Command::Andor { input, .. }
            | Command::Connections { input }
            | Command::Pieces { input }
            | Command::Blocking { input, .. }
            | Command::View { input, .. }
            | Command::Export { input, .. }
            | Command::Info { input, .. }
            | Command::Grasp { input } => Some(input),
            Command::Bench(_) => None,
        }
    }
}

/// The motions a plan may use beyond one translation to infinity, tried where no
/// such translation splits a subassembly.
#[derive(Args, Clone, Copy)]
pub struct MotionsArgs {
    /// Two translations: a bounded one first (along a direction the contacts leave
    /// free, as far as the side can go or half as far), then one to infinity.
    #[arg(long)]
    pub two_step: bool,
    /// A turn about an axis of revolution the side shares with the rest (found from
    /// the meshes' tessellated cylinders, or listed in a manifest; a listed pitch
    /// makes it a screw), either way until it can leave, then a translation to
    /// infinity.
    #[arg(long)]
    pub turn: bool,
}

impl From<MotionsArgs> for ndbg::plan::Motions {
    fn from(m: MotionsArgs) -> Self {
        ndbg::plan::Motions {
            two_step: m.two_step,
            turn: m.turn,
        }
    }
}

/// How a toleranced product's plan is checked: on instances drawn uniformly from
/// the zones.
#[derive(Args, Clone, Copy)]
pub struct DrawArgs {
    /// Instances to replay the plan on (a toleranced input only).
    #[arg(long, default_value_t = 200)]
    pub samples: usize,
    /// The seed of the draws.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

impl From<DrawArgs> for ndbg::variation::answer::Draw {
    fn from(d: DrawArgs) -> Self {
        ndbg::variation::answer::Draw {
            samples: d.samples,
            seed: d.seed,
        }
    }
}

#[derive(Args)]
pub struct Bench {
    /// Inputs (any form `ndbg plan` takes), or folders of them: a folder holding no
    /// .stl/.obj file stands for the assemblies in it (its sub-folders, .urdf and
    /// .json files), e.g. a dataset with one assembly per sub-folder.
    pub inputs: Vec<PathBuf>,
    /// Seconds each assembly may take (its run then stops and counts as no answer).
    #[arg(long, default_value_t = 60.0)]
    pub time_limit: f64,
    /// One JSON object: every assembly's record and the summary.
    #[arg(long)]
    pub json: bool,
    /// Assemblies run at once (each its own process); 1 keeps the timings clean.
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// List the assemblies a run would run (name and input; JSON lines with
    /// `--json`): those the inputs stand for, less those recorded in `--out`.
    #[arg(long)]
    pub list: bool,
    /// Append each assembly's record to FILE as one JSON line as it finishes;
    /// assemblies already recorded there are not run again (a stopped run resumes),
    /// and the table and summary cover them all.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Options for every run, after `--` (e.g. `-- --interference 3e-2`).
    #[arg(last = true)]
    pub options: Vec<String>,
}

#[derive(Args)]
pub struct Input {
    /// A .urdf file, an assembly.json manifest, or a folder of .stl/.obj parts.
    pub input: PathBuf,
    /// For a toleranced input, which NDBG answers: `nominal` (the loaded geometry),
    /// `strong` (blocked in some instance: its plans work for every instance) or
    /// `weak` (blocked in every instance: where it has no plan, no instance has
    /// one). Default: `plan` weighs both and says what its plan is worth, every
    /// other command answers for the nominal geometry.
    #[arg(long, value_enum)]
    pub ndbg: Option<NdbgArg>,
    /// Print JSON on stdout instead of a human summary.
    #[arg(long)]
    pub json: bool,
    /// No progress output on stderr.
    #[arg(long)]
    pub quiet: bool,
    /// Multiply all coordinates (e.g. 0.001 for mm to m).
    #[arg(long, default_value_t = 1.0)]
    pub scale: f64,
    /// Contact tolerance relative to the model size (the diameter of the bounding
    /// sphere about the surface centroid).
    #[arg(long, default_value_t = DEFAULT_RELATIVE_TOLERANCE)]
    pub tolerance: f64,
    /// Sides of tessellated URDF cylinders and spheres.
    #[arg(long, default_value_t = 16)]
    pub segments: usize,
    /// Resolve package://NAME/ to DIR (repeatable).
    #[arg(long = "package", value_name = "NAME=DIR")]
    pub packages: Vec<String>,
    /// Rotate the whole assembly by Euler angles in degrees (x, then y, then z) after
    /// loading, e.g. to check that answers do not depend on orientation.
    #[arg(
        long,
        value_name = "RX,RY,RZ",
        value_delimiter = ',',
        allow_hyphen_values = true
    )]
    pub rotate: Option<Vec<f64>>,
    /// Build the arrangement from every piece pair instead of contacts first with
    /// distant pairs added where they matter (same answers, slower; for checking).
    #[arg(long)]
    pub all_pairs: bool,
    /// How non-convex parts without given pieces become convex pieces: `exact` (plane
    /// splits, the part exactly) or `approx` (V-HACD hulls: every answer is then
    /// approximate, and says so).
    #[arg(long, value_enum, default_value_t = Decompose::Exact)]
    pub decompose: Decompose,
    /// Accept interference up to this depth (relative to the model size) as contact:
    /// for modelled overlaps, such as a dowel in a hole the panel's mesh lacks. Every
    /// answer then says so.
    #[arg(long, value_name = "DEPTH", default_value_t = 0.0)]
    pub interference: f64,
    /// Where parts without given pieces get them: `auto` (a closed solid is decomposed,
    /// anything else planned as a surface of its faces) or `faces` (every part a
    /// surface).
    #[arg(long, value_enum, default_value_t = Pieces::Auto)]
    pub pieces: Pieces,
    /// The unit of the coordinates (after --scale), for lengths in messages and
    /// JSON: mm, cm, m or in. Default: what the input declares (a manifest's
    /// "units"; a URDF's metres), else none.
    #[arg(long, value_parser = clap::value_parser!(Units))]
    pub units: Option<Units>,
    /// Stop with no answer (exit 3) after this many seconds, naming the phase then
    /// running.
    #[arg(long, value_name = "SECONDS")]
    pub time_limit: Option<f64>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Pieces {
    Auto,
    Faces,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Decompose {
    Exact,
    Approx,
}

/// `KD,KC` as weights.
fn parse_weights(s: &str) -> std::result::Result<Weights, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|e| format!("{s}: {e}"))?;
    match v[..] {
        [freedom, complexity] if v.iter().all(|x| x.is_finite() && *x >= 0.0) => Ok(Weights {
            freedom,
            complexity,
        }),
        _ => Err(format!("{s}: expected two non-negative numbers KD,KC")),
    }
}

/// The motion an NDBG is built for ([`ndbg::blocking::Motion`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum MotionArg {
    Translation,
    Local,
}

impl MotionArg {
    pub fn motion(self) -> Arc<dyn Motion> {
        match self {
            MotionArg::Translation => Arc::new(Translation),
            MotionArg::Local => Arc::new(Local),
        }
    }
}

/// Which NDBG of a toleranced product answers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum NdbgArg {
    Nominal,
    Strong,
    Weak,
}

impl Input {
    /// The motion `--ndbg` asks for over `assembly` (translations to infinity).
    pub fn translation(&self, assembly: &Assembly) -> Result<Arc<dyn Motion>> {
        let missing = || {
            Error::Usage(format!(
                "--ndbg strong and weak need a toleranced input (a \"tolerances\" key); {} has none",
                self.input.display()
            ))
        };
        Ok(match self.ndbg {
            None | Some(NdbgArg::Nominal) => Arc::new(Translation),
            Some(NdbgArg::Strong) => Arc::new(Toleranced::strong(assembly).ok_or_else(missing)?),
            Some(NdbgArg::Weak) => Arc::new(Toleranced::weak(assembly).ok_or_else(missing)?),
        })
    }
}

/// The planner's [`Strategy`], as the command line spells it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum StrategyArg {
    /// One part at a time where possible (the smaller side moves).
    Single,
    /// The split whose smaller side is smallest.
    MinMoving,
    /// The most even split, for the least deep plan.
    Balanced,
    /// The split into the fewest floats (a toleranced product's parts not placed by
    /// relations among themselves): the fewest hands per assembly operation.
    MinFloats,
}

impl From<StrategyArg> for Strategy {
    fn from(s: StrategyArg) -> Strategy {
        match s {
            StrategyArg::Single => Strategy::Single,
            StrategyArg::MinMoving => Strategy::MinMoving,
            StrategyArg::Balanced => Strategy::Balanced,
            StrategyArg::MinFloats => Strategy::MinFloats,
        }
    }
}

/// A time limit in seconds, checked to be positive and finite.
pub fn checked_time_limit(seconds: f64) -> Result<f64> {
    if seconds > 0.0 && seconds.is_finite() {
        Ok(seconds)
    } else {
        Err(Error::Usage(format!(
            "--time-limit must be positive and finite, got {seconds}"
        )))
    }
}

impl Input {
    pub fn time_limit(&self) -> Result<Option<f64>> {
        self.time_limit.map(checked_time_limit).transpose()
    }

    pub fn options(&self) -> Result<LoadOptions> {
        let packages = self
            .packages
            .iter()
            .map(|p| {
                p.split_once('=')
                    .map(|(n, d)| (n.to_string(), PathBuf::from(d)))
                    .ok_or_else(|| Error::Usage(format!("--package expects NAME=DIR, got '{p}'")))
            })
            .collect::<Result<Vec<_>>>()?;
        let options = LoadOptions {
            scale: self.scale,
            segments: self.segments,
            packages,
            relative_tolerance: self.tolerance,
            approximate: self.decompose == Decompose::Approx,
            faces: self.pieces == Pieces::Faces,
            interference: self.interference,
            units: self.units,
        };
        options.check()?;
        Ok(options)
    }

    /// The assembly as loaded, rotated if asked.
    pub fn assembly(&self) -> Result<Assembly> {
        let mut a = load(&self.input, &self.options()?)?;
        if let Some(r) = &self.rotate {
            let degrees: [f64; 3] = r.as_slice().try_into().map_err(|_| {
                Error::Usage("--rotate expects three angles RX,RY,RZ in degrees".into())
            })?;
            a.rotate(degrees)?;
        }
        Ok(a)
    }
}
