//! Sinks for a run. Each writes under a temporary name beside the target and renames it
//! when complete, so a reader never sees a half-written file ([`atomic`]).
//!
//! The recorders ([`rerun`], [`mcap`]) take a [`RecordedRun`] or a [`FollowedRun`]
//! ([`run`]): the ODE trajectory, and optionally the engine's trajectory of the same
//! motion, drawn by the scene's [`view::View`]. With both, the engine's body is the main
//! drawing, the ODE's a ghost beside it, and the engine − ODE position error is a series of
//! its own. What they share — the logged samples ([`schedule`], [`track`]), the plots
//! ([`layout`]), the colours and trail ([`style`]), the errors ([`error`]) — is in files of
//! its own, which the writers import; this file only starts the writers, so calls go one
//! way: from here to the writers, and from the writers to those files.

pub mod atomic;
pub mod csv;
pub mod error;
pub mod layout;
pub mod live;
pub mod mcap;
pub mod rerun;
pub mod run;
pub mod schedule;
pub mod style;
pub mod track;
pub mod view;

pub use atomic::{
    AtomicFile, check_not_input, check_writable, is_special_file, is_stdout, remove_stale_partials,
    resolve_target, same_file, same_file_handle, stdout_alias, write_atomic,
};
pub use error::RecordError;
pub use layout::{
    Camera, Corner, Plot, PlotLine, camera, legend_corner, plots, series, series_names,
    series_values,
};
pub use run::{FollowedRun, RecordedRun};
pub use schedule::{DEFAULT_LOG_HZ, LogSchedule, logged_count, logged_indices};
pub use style::{
    BODY_COLOR, GHOST_COLOR, LEG_COLOR, PIVOT_COLOR, SLACK_COLOR, TRAIL_COLOR, TRAIL_POINTS,
    TRAIL_SECONDS, tension_color, trail, trail_into,
};
pub use track::{ErrorTrack, Track};

use crate::feed::SampleFeed;
use crate::trajectory::Sample;
use std::path::PathBuf;

/// Where and how a run is recorded (the CLI's `--rrd`, `--mcap`, `--spawn`, `--connect`,
/// `--log-hz`, `--realtime`).
#[derive(Debug, Clone, PartialEq)]
pub struct RecordOptions {
    /// The .rrd file, or `None` for none.
    pub rrd: Option<PathBuf>,
    /// The .mcap file, or `None` for none.
    pub mcap: Option<PathBuf>,
    /// Stream to a Rerun viewer as well.
    pub live: rerun::Live,
    /// Samples logged per simulated second.
    pub log_hz: f64,
    /// Pace the Rerun stream at simulated time (`--realtime`, [`live::Pace`]).
    pub realtime: bool,
}

/// Write every recording `options` asks for, of a finished run.
pub fn record<S: Sample>(run: &RecordedRun<S>, options: &RecordOptions) -> Result<(), RecordError> {
    let engine = run.engine.map(SampleFeed::complete);
    record_following(
        &FollowedRun::new(run.view, run.ode, engine.as_ref()),
        options,
    )
}

/// Write every recording `options` asks for, following the engine's feed while the
/// engine runs (`motion::run_following`, which calls it with the engine's feed).
pub fn record_following<S: Sample>(
    run: &FollowedRun<S>,
    options: &RecordOptions,
) -> Result<(), RecordError> {
    // The two files are independent: write them at once, each on a thread of its own at a
    // lower priority, so that while the engine runs they take the core it leaves free and
    // not its own (measured: at equal priority the recorders slowed the engine of the
    // default whirl command from 160 to 230 ms).
    let (mcap_result, rerun_result) = std::thread::scope(|scope| {
        let mcap = scope.spawn(|| {
            yield_to_the_solvers();
            match &options.mcap {
                Some(path) => mcap::write_following(path, run, options.log_hz),
                None => Ok(()),
            }
        });
        let rerun = scope.spawn(|| {
            yield_to_the_solvers();
            if options.rrd.is_some() || options.live != rerun::Live::None {
                rerun::write_following(
                    options.rrd.as_deref(),
                    &options.live,
                    run,
                    options.log_hz,
                    options.realtime,
                )
            } else {
                Ok(())
            }
        });
        (mcap.join(), rerun.join())
    });
    let resume = |panic| std::panic::resume_unwind(panic);
    mcap_result.unwrap_or_else(resume)?;
    rerun_result.unwrap_or_else(resume)?;
    Ok(())
}

/// How much nicer a recorder thread is than the solvers (`nice` steps; 19 at most).
#[cfg(target_os = "linux")]
const RECORDER_NICENESS: libc::c_int = 10;

/// Lower the calling thread's scheduling priority by [`RECORDER_NICENESS`]. Linux keeps a
/// nice value per thread (`setpriority(PRIO_PROCESS, 0, …)` sets the caller's), and the
/// threads it starts — the Rerun SDK's batcher and sink — inherit it. Lowering needs no
/// privilege; a failure only leaves the priority as it was. Elsewhere: nothing.
fn yield_to_the_solvers() {
    #[cfg(target_os = "linux")]
    // SAFETY: getpriority/setpriority take and return plain integers and touch no memory.
    unsafe {
        let current = libc::getpriority(libc::PRIO_PROCESS, 0);
        let nicer = (current + RECORDER_NICENESS).min(19);
        libc::setpriority(libc::PRIO_PROCESS, 0, nicer);
    }
}

impl RecordOptions {
    /// Whether anything is to be recorded (a file or a live viewer).
    pub fn records(&self) -> bool {
        self.rrd.is_some() || self.mcap.is_some() || self.live != rerun::Live::None
    }
}
