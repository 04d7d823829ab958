//! Loading an input as every command does: progress on stderr, notes, and the NDBG.

use super::args::{Input, MotionArg};
use indicatif::{ProgressBar, ProgressStyle};
use ndbg::blocking::{progress, Motion, Pairs};
use ndbg::{Assembly, Error, Result, Session};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// The phase running now and what it works on, for the time limit's message.
static PHASE: Mutex<(&str, String)> = Mutex::new(("starting", String::new()));

/// Enters a phase (`loading`, `blocking`, `answering`): shown by the progress bar,
/// and named if the time limit stops it.
fn enter(bar: &ProgressBar, phase: &'static str, detail: String) {
    bar.set_message(detail.clone());
    *PHASE.lock().unwrap_or_else(|e| e.into_inner()) = (phase, detail);
}

/// Ends the process after `seconds` with [`Error::TimeLimit`] naming the phase then
/// running (exit 3): a bound on every phase without checks inside the geometry.
pub fn stop_after(seconds: f64, json: bool) {
    std::thread::spawn(move || {
        std::thread::sleep(Duration::from_secs_f64(seconds));
        let (phase, detail) = PHASE.lock().unwrap_or_else(|e| e.into_inner()).clone();
        let e = Error::TimeLimit {
            seconds,
            phase: phase.to_string(),
            detail,
        };
        super::print_error(&e, json);
        std::process::exit(super::exit_code(&e).into());
    });
}

/// `x` left unfreed at the end of a command: the process exits next, and the
/// system takes back a large NDBG's millions of allocations at once, faster than
/// freeing them one by one (about 0.1 s of a 1000-part plan).
pub fn leave<T>(x: T) {
    std::mem::forget(x);
}

/// An assembly loaded with its NDBG, and how long each took.
pub struct Loaded {
    pub session: Session,
    pub load_s: f64,
    pub ndbg_s: f64,
}

/// The NDBG's counts on `bar` after `detail` until `stop`: piece pairs and cell
/// sites done, of those asked, and the pairs' rate.
fn counting(bar: &ProgressBar, detail: &str, start: Instant, stop: &AtomicBool) {
    if bar.is_hidden() {
        return;
    }
    while !stop.load(Ordering::Relaxed) {
        let p = progress();
        let rate = p.pairs_done as f64 / start.elapsed().as_secs_f64().max(1e-3);
        bar.set_message(format!(
            "{detail}: {}/{} piece pairs ({rate:.0}/s), {}/{} cell sites",
            p.pairs_done, p.pairs_asked, p.sites_done, p.sites_asked
        ));
        std::thread::sleep(Duration::from_millis(100));
    }
}

impl Input {
    /// The notes on stderr (unless quiet), and what makes every answer below
    /// qualified on stdout (unless JSON, which carries it in fields).
    pub fn announce(&self, assembly: &Assembly) {
        if !self.quiet {
            for note in &assembly.notes {
                eprintln!("note: {note}");
            }
            if assembly.tolerance.is_coarse() {
                eprintln!(
                    "note: --tolerance {} is coarse: interference up to {} counts as contact and parts may pass through features that small",
                    self.tolerance,
                    assembly.tolerance.show(assembly.tolerance.length())
                );
            }
        }
        if self.json {
            return;
        }
        if let Some(depth) = assembly.tolerance.accepted_interference() {
            println!(
                "INTERFERENCE ACCEPTED: overlaps up to {depth:.1e} of the model size ({}) count as contact; the answers below hold for parts that may interpenetrate that deep",
                assembly.tolerance.show(assembly.tolerance.contact())
            );
        }
        if assembly.approximate() {
            println!("APPROXIMATE: some parts were decomposed by V-HACD (--decompose approx); the answers below hold for those hulls, not exactly for the parts");
        }
    }

    fn progress(&self) -> ProgressBar {
        if self.quiet || !std::io::stderr().is_terminal() {
            return ProgressBar::hidden();
        }
        let bar = ProgressBar::new_spinner();
        bar.set_style(
            ProgressStyle::with_template("{spinner} {elapsed} {msg}").expect("valid template"),
        );
        bar.enable_steady_tick(std::time::Duration::from_millis(100));
        bar
    }

    /// The input loaded with its NDBG for translations to infinity.
    pub fn load(&self) -> Result<Loaded> {
        let (assembly, load_s) = self.loaded()?;
        let motion = self.translation(&assembly)?;
        self.built(assembly, load_s, motion)
    }

    /// The input loaded with its NDBG for the motion the command line names: `--ndbg`
    /// chooses among translations to infinity, and local motion takes none.
    pub fn load_with(&self, motion: MotionArg) -> Result<Loaded> {
        match motion {
            MotionArg::Translation => self.load(),
            MotionArg::Local if self.ndbg.is_some() => Err(Error::Usage(
                "--ndbg applies to translations to infinity, not to --motion local".into(),
            )),
            MotionArg::Local => self.load_for(motion.motion()),
        }
    }

    /// The input loaded with its NDBG for `motion`.
    pub fn load_for(&self, motion: Arc<dyn Motion>) -> Result<Loaded> {
        let (assembly, load_s) = self.loaded()?;
        self.built(assembly, load_s, motion)
    }

    /// The assembly as loaded (with progress and notes), and how long it took.
    pub fn loaded(&self) -> Result<(Assembly, f64)> {
        let bar = self.progress();
        enter(&bar, "loading", format!("loading {}", self.input.display()));
        let t = Instant::now();
        let assembly = self.assembly()?;
        bar.finish_and_clear();
        self.announce(&assembly);
        Ok((assembly, t.elapsed().as_secs_f64()))
    }

    /// `assembly` (loaded in `load_s`) with its NDBG for `motion`.
    pub fn built(
        &self,
        assembly: Assembly,
        load_s: f64,
        motion: Arc<dyn Motion>,
    ) -> Result<Loaded> {
        let bar = self.progress();
        let detail = format!(
            "blocking cones and arrangement: {} parts, {} pieces, {} triangles",
            assembly.parts.len(),
            assembly.piece_count(),
            assembly.triangle_count()
        );
        enter(&bar, "blocking", detail.clone());
        let t = Instant::now();
        let pairs = if self.all_pairs {
            Pairs::All
        } else {
            Pairs::Lazy
        };
        let stop = AtomicBool::new(false);
        let session = std::thread::scope(|scope| {
            scope.spawn(|| counting(&bar, &detail, t, &stop));
            let built = Session::build_with(assembly, pairs, motion);
            stop.store(true, Ordering::Relaxed);
            built
        })?;
        let ndbg_s = t.elapsed().as_secs_f64();
        bar.finish_and_clear();
        let c = session.ndbg.counts();
        let detail = format!(
            "answering over {} cells ({} vertices, {} edges, {} faces)",
            c.vertices + c.edges + c.faces,
            c.vertices,
            c.edges,
            c.faces
        );
        enter(&bar, "answering", detail);
        Ok(Loaded {
            session,
            load_s,
            ndbg_s,
        })
    }
}
