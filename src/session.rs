//! An assembly with its NDBG, and the questions every front end (the command line,
//! the Python package) asks of it, answered as the reports they print: one place
//! where a question meets the lazy NDBG's refinement ([`Ndbg::settle`]).

use crate::blocking::{Motion, Ndbg, Pairs, Translation};
use crate::error::Result;
use crate::model::{Assembly, PartId, PartSet};
use crate::plan::{self, Context, Extended, Motions, Plan};
use crate::report::{Blocking, Connections, Partitions};
use crate::sequences::{self, AndOrGraph, Weights};
use crate::validate::unit_direction;
use crate::Strategy;
use std::sync::Arc;

/// The assembly, its NDBG for one motion, and the part names and volumes answers use.
pub struct Session {
    pub assembly: Assembly,
    pub ndbg: Ndbg,
    names: Vec<String>,
    weights: Vec<f64>,
    /// A toleranced product's relations, which make its floats.
    relations: Vec<(PartId, PartId)>,
}

impl Session {
    /// The lazy NDBG of `assembly` for translations to infinity ([`Ndbg::build`]).
    pub fn new(assembly: Assembly) -> Result<Session> {
        Session::build_with(assembly, Pairs::Lazy, Arc::new(Translation))
    }

    /// The NDBG of `assembly` for `motion`, over `pairs` ([`Ndbg::build_with`]).
    pub fn build_with(
        assembly: Assembly,
        pairs: Pairs,
        motion: Arc<dyn Motion>,
    ) -> Result<Session> {
        let ndbg = Ndbg::build_with(&assembly, assembly.tolerance, pairs, motion)?;
        Ok(Session {
            names: assembly.part_names(),
            weights: assembly.part_volumes(),
            relations: assembly
                .variation
                .as_ref()
                .map_or(Vec::new(), |v| v.relations().to_vec()),
            assembly,
            ndbg,
        })
    }

    /// The same session for a product placed by `relations` (an instance of a
    /// toleranced one, whose floats they make).
    pub fn with_relations(self, relations: Vec<(PartId, PartId)>) -> Session {
        Session { relations, ..self }
    }

    pub fn names(&self) -> &[String] {
        &self.names
    }

    pub fn context(&self) -> Context<'_> {
        Context::new(&self.ndbg, &self.names, &self.weights).with_relations(&self.relations)
    }

    /// `query`'s answer (from the context and the assembly) once the NDBG is refined
    /// for the subassemblies it names.
    pub fn settle<T>(
        self,
        mut query: impl FnMut(&Context, &Assembly) -> Result<(T, Vec<PartSet>)>,
    ) -> Result<(T, Session)> {
        let Session {
            assembly,
            ndbg,
            names,
            weights,
            relations,
        } = self;
        let (answer, ndbg) = ndbg.settle(&assembly, |n| {
            query(
                &Context::new(n, &names, &weights).with_relations(&relations),
                &assembly,
            )
        })?;
        let session = Session {
            assembly,
            ndbg,
            names,
            weights,
            relations,
        };
        Ok((answer, session))
    }

    /// A complete disassembly plan; subassemblies no translation to infinity splits
    /// are re-checked in a refined NDBG (one may only look unsplit in a lazy cell),
    /// and split by the further `motions` where they can be.
    pub fn plan(self, strategy: Strategy, motions: Motions) -> Result<(Plan, Session)> {
        let extended = motions.any().then(|| Extended::new(motions));
        self.settle(|ctx, assembly| {
            let found = plan::disassemble(ctx, strategy, extended.as_ref().map(|t| (t, assembly)));
            Ok((found.report(ctx), found.unsplit))
        })
    }

    /// The AND/OR graph of every assembly sequence, with its measures.
    pub fn and_or(
        self,
        allow_disconnected: bool,
        max_nodes: usize,
        weights: Weights,
    ) -> Result<(AndOrGraph, Session)> {
        self.settle(|ctx, _| sequences::and_or_graph(ctx, allow_disconnected, max_nodes, weights))
    }

    /// Every minimal subassembly that can leave; with `translation`, the translation
    /// NDBG of the same assembly, each says whether it leaves along a translation to
    /// infinity too.
    pub fn partitions(&self, translation: Option<&Ndbg>) -> Partitions {
        let global = translation.map(|t| Context::new(t, &self.names, &self.weights));
        Partitions::of(&self.context(), global.as_ref())
    }

    /// What infinitesimal twists about the lines parts share free (this session's
    /// NDBG that of infinitesimal translations).
    pub fn turn_partitions(&self) -> Vec<crate::report::LinePartitions> {
        crate::report::LinePartitions::all(&self.context(), &self.assembly)
    }

    pub fn connections(&self) -> Connections {
        Connections::of(&self.names, &self.ndbg)
    }

    /// The DBG at each direction; `Err(k)` names the first direction (0-based) that
    /// is not a finite non-zero vector.
    pub fn blocking(&self, directions: &[[f64; 3]]) -> std::result::Result<Vec<Blocking>, usize> {
        directions
            .iter()
            .enumerate()
            .map(|(k, &d)| {
                let unit = unit_direction(d).ok_or(k)?;
                Ok(Blocking::at(&self.names, &self.ndbg, unit))
            })
            .collect()
    }
}
