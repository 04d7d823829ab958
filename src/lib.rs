//! ndbg: assembly planning over real meshes with non-directional blocking graphs.
//!
//! Data flow: [`io`] loads an [`Assembly`] ([`model`]: parts, part sets, the one
//! tolerance policy) → [`geom`] gives each pair of convex pieces its blocking cone →
//! [`sphere`] arranges the cones' boundaries on the sphere (or circle) of directions →
//! [`blocking`] holds the directional blocking graph of every cell → [`plan`] finds
//! partitions and disassembly plans, [`sequences`] every assembly sequence → [`validate`]
//! replays plans, [`view`] draws them. [`session`] holds an assembly with its NDBG and answers what every
//! front end asks. [`graph`] holds the graph algorithms they share.
//!
//! See ARCHITECTURE.md for where to add an input format, a motion type or a kind of
//! blocking region.

pub mod blocking;
pub mod error;
pub mod geom;
pub mod graph;
pub mod io;
pub mod model;
pub mod plan;
pub mod report;
pub mod sequences;
pub mod session;
pub mod sphere;
pub mod validate;
pub mod variation;
pub mod view;

pub use blocking::Ndbg;
pub use error::{Error, Result};
pub use io::{load, LoadOptions};
pub use model::{Assembly, Intake, PartId, PartSet, Tolerance};
pub use plan::{Plan, Strategy};
pub use session::Session;
