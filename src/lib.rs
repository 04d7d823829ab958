//! ndbg: assembly planning over real meshes with non-directional blocking graphs.
//!
//! Data flow: [`io`] loads an [`geom::Assembly`] → [`geom`] gives each pair of convex
//! pieces its blocking cone → [`sphere`] arranges the cones' boundaries on the sphere of
//! directions → [`ndbg`] holds the directional blocking graph of every cell → [`plan`]
//! finds partitions and disassembly plans → [`validate`] replays plans.
//!
//! The one tolerance rule, the model size it is relative to and the model frame live
//! in [`geom::tolerance`].

pub mod andor;
pub mod error;
pub mod geom;
pub mod io;
pub mod ndbg;
pub mod plan;
pub mod precedence;
pub mod sphere;
pub mod validate;

pub use error::{Error, Result};
pub use geom::{Assembly, Tolerance};
pub use io::{load, LoadOptions};
pub use ndbg::Ndbg;
pub use plan::{Plan, Strategy};
